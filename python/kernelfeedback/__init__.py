# SPDX-License-Identifier: BSD-3-Clause
"""KernelFeedback from Python: the GST benchmark and any descriptor system, the LQR, the
open-loop optimal control solver (PMP boundary-value problems by collocation), VKOGA kernel
surrogates of the value function's gradient, feedback laws and closed loops (SUNDIALS), and the
kfb pipeline's steps. The API tour: docs/python.md.

Conventions: a point is a 1-D array, a batch of points a 2-D array with one point per row (as
VKOGA and scikit-learn take data); trajectories are N x K arrays over the time grid t (as
scipy's solve_bvp and solve_ivp return them). Bad input raises ValueError (TypeError for a wrong
type) with the kfb CLI's message; numerical failure raises NumericalError.
"""
from ._core import (
    FileError,
    Interrupted,
    NumericalError,
    __version__,
    ClosedLoopResult,
    CrossValidation,
    FeedbackLaw,
    FunctionLaw,
    GstModel,
    Kernel,
    KernelExpansion,
    Lqr,
    LqrLaw,
    Model,
    OpenLoopAttempt,
    OpenLoopResult,
    ReplannedLoop,
    StageReport,
    SampleSet,
    Surrogate,
    SurrogateLaw,
    Trainer,
    closed_loop,
    cross_validate_gamma,
    data,
    fit,
    import_model,
    lqr,
    open_loop,
    replanning_closed_loop,
    reproduce,
    train,
)
from .estimator import KernelRegressor

__all__ = [name for name in dir() if not name.startswith("_")] + ["__version__"]
