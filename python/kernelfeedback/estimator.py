# SPDX-License-Identifier: BSD-3-Clause
"""A scikit-learn style estimator around kernelfeedback.fit (no scikit-learn needed)."""
import numpy as np

from ._core import Surrogate, fit


class KernelRegressor:
    """VKOGA regression with the fit/predict interface of scikit-learn.

    >>> model = KernelRegressor(kernel="gauss", gamma=1.0, max_centers=50).fit(X, y)
    >>> model.predict(X_new)

    The keyword arguments are those of kernelfeedback.fit. A 1-D target y gives 1-D predictions.
    After fit: surrogate_ (the Surrogate), report_ (its StageReport), n_features_in_.
    """

    def __init__(self, kernel="lingauss", gamma=None, max_centers=100, rule="f", **options):
        self.kernel = kernel
        self.gamma = gamma
        self.max_centers = max_centers
        self.rule = rule
        self.options = options

    def get_params(self, deep=True):
        return {"kernel": self.kernel, "gamma": self.gamma, "max_centers": self.max_centers,
                "rule": self.rule, **self.options}

    def set_params(self, **params):
        for key, value in params.items():
            if key in ("kernel", "gamma", "max_centers", "rule"):
                setattr(self, key, value)
            else:
                self.options[key] = value
        return self

    def fit(self, X, y):
        X = np.asarray(X, dtype=float)
        y = np.asarray(y, dtype=float)
        self._flat_target = y.ndim == 1
        Y = y.reshape(-1, 1) if self._flat_target else y
        self.surrogate_ = fit(X, Y, kernel=self.kernel, gamma=self.gamma,
                              max_centers=self.max_centers, rule=self.rule, **self.options)
        self.report_ = self.surrogate_.reports[-1]
        self.n_features_in_ = X.shape[1]
        return self

    def predict(self, X):
        if not hasattr(self, "surrogate_"):
            raise ValueError("KernelRegressor.predict: call fit first")
        Y = self.surrogate_(np.atleast_2d(np.asarray(X, dtype=float)))
        return Y[:, 0] if self._flat_target else Y

    def score(self, X, y):
        """R^2 of the prediction, as scikit-learn's regressors define it."""
        y = np.asarray(y, dtype=float)
        residual = ((y - self.predict(X)) ** 2).sum()
        total = ((y - y.mean(axis=0)) ** 2).sum()
        return 1.0 - residual / total
