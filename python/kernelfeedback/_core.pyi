# SPDX-License-Identifier: BSD-3-Clause
# Type stubs of the compiled module (python/src); the docstrings are in the module itself
# (help(kernelfeedback.open_loop)) and the tour in docs/python.md.
import os
from typing import Callable, Optional, Sequence, Union

import numpy as np
import numpy.typing as npt
import scipy.sparse

__version__: str

ArrayLike = npt.ArrayLike
Array = npt.NDArray[np.float64]
Config = Union[None, dict, str, os.PathLike]
Progress = Callable[[str, int, int], object]

class NumericalError(RuntimeError):
    result: object
class FileError(OSError): ...
class Interrupted(RuntimeError): ...

class Model:
    @property
    def state_dim(self) -> int: ...
    @property
    def control_dim(self) -> int: ...
    @property
    def horizon(self) -> float: ...
    @property
    def E(self) -> scipy.sparse.csc_matrix: ...
    @property
    def A(self) -> scipy.sparse.csc_matrix: ...
    @property
    def D(self) -> scipy.sparse.csc_matrix: ...
    @property
    def Q(self) -> scipy.sparse.csc_matrix: ...
    @property
    def R(self) -> Array: ...
    @property
    def has_obstacle(self) -> bool: ...
    @property
    def source(self) -> str: ...
    @property
    def config(self) -> dict: ...
    @property
    def reduction(self) -> Union[str, dict]: ...
    def start_state(self, dx: float, dy: float, vx: float = 0.0, vy: float = 0.0) -> Array: ...
    def max_constraint(self, x: ArrayLike) -> float: ...
    def export(self, directory: str) -> None: ...

def GstModel(config: Config = None) -> Model: ...
def import_model(directory: str) -> Model: ...

class Lqr:
    @property
    def P(self) -> Array: ...
    @property
    def gain(self) -> Array: ...
    @property
    def a_tilde(self) -> Array: ...
    @property
    def b_tilde(self) -> Array: ...
    @property
    def riccati_residual(self) -> float: ...
    @property
    def spectral_abscissa(self) -> float: ...
    def value(self, x: ArrayLike) -> Union[float, Array]: ...
    def value_gradient(self, x: ArrayLike) -> Array: ...
    def control(self, x: ArrayLike) -> Array: ...

def lqr(model: Model) -> Lqr: ...

class OpenLoopAttempt:
    strategy: str
    status: str
    message: str
    cost: float
    max_penetration: float
    factorizations: int
    seconds: float
    x: Array
    p: Array
    u: Array
    converged: bool

class OpenLoopResult:
    t: Array
    x: Array
    p: Array
    u: Array
    cost: float
    max_penetration: float
    converged: bool
    status: str
    message: str
    mesh_nodes: int
    max_error_estimate: float
    continuation_betas: list[float]
    rejected_steps: int
    newton_iterations: int
    factorizations: int
    strategy: str
    attempts: list[OpenLoopAttempt]
    seconds: float

def open_loop(model: Model, x0: ArrayLike, *, tol: float = 1e-6, order: int = 4,
              with_obstacle: bool = True, max_nodes: int = 0,
              anchors: Sequence[ArrayLike] = (), all_strategies: bool = False) -> OpenLoopResult: ...

class Kernel:
    def __init__(self, name: str, gamma: Optional[float] = None) -> None: ...
    @property
    def name(self) -> str: ...
    @property
    def gamma(self) -> float: ...
    def matrix(self, X: ArrayLike, Y: ArrayLike) -> Array: ...

class KernelExpansion:
    @property
    def kernel(self) -> Kernel: ...
    @property
    def centers(self) -> Array: ...
    @property
    def coefficients(self) -> Array: ...
    @property
    def input_map(self) -> Optional[Array]: ...
    @property
    def num_centers(self) -> int: ...

class CrossValidation:
    gammas: list[float]
    rms_error: list[float]
    max_error: list[float]
    mean_centers: list[float]
    best_gamma: float
    seconds: float

class StageReport:
    kernel: Kernel
    centers: list[int]
    max_residual_history: list[float]
    max_power_history: list[float]
    max_residual: float
    max_residual_before: float
    center_error: float
    stop: str
    message: str
    cross_validation: Optional[CrossValidation]
    seconds: float

class SampleSet:
    def __init__(self, X: ArrayLike, Y: ArrayLike, trajectory: Optional[Sequence[int]] = None,
                 t: Optional[ArrayLike] = None) -> None: ...
    X: Array
    Y: Array
    trajectory: list[int]
    t: Array
    def __len__(self) -> int: ...
    def save(self, path: str) -> None: ...
    @staticmethod
    def load(path: str) -> SampleSet: ...

class Surrogate:
    def __init__(self, input_dim: int, output_dim: int) -> None: ...
    @property
    def input_dim(self) -> int: ...
    @property
    def output_dim(self) -> int: ...
    @property
    def num_centers(self) -> int: ...
    @property
    def stages(self) -> list[KernelExpansion]: ...
    coordinates: str
    reports: list[StageReport]
    def __call__(self, x: ArrayLike) -> Array: ...
    def residual(self, X: ArrayLike, Y: ArrayLike) -> Array: ...
    def save(self, path: str, coordinates: str = "") -> None: ...
    @staticmethod
    def load(path: str) -> Surrogate: ...

class Trainer:
    def __init__(self, *args: Union[int, Surrogate]) -> None: ...
    def add_stage(self, X: ArrayLike, Y: ArrayLike, *, kernel: str = "lingauss",
                  gamma: Optional[float] = None, gamma_grid: Sequence[float] = (), folds: int = 5,
                  max_centers: int = 100, rule: str = "f", residual_tol: float = 1e-10,
                  power_tol: float = 1e-12, regularization: float = 0.0,
                  noise_reference: float = 0.0, threads: int = 0,
                  groups: Optional[Sequence[int]] = None,
                  progress: Optional[Progress] = None,
                  input_map: Optional[ArrayLike] = None) -> StageReport: ...
    @property
    def surrogate(self) -> Surrogate: ...
    @property
    def reports(self) -> list[StageReport]: ...

def fit(X: ArrayLike, Y: ArrayLike, *, kernel: str = "lingauss", gamma: Optional[float] = None,
        gamma_grid: Sequence[float] = (), folds: int = 5, max_centers: int = 100,
        rule: str = "f", residual_tol: float = 1e-10, power_tol: float = 1e-12,
        regularization: float = 0.0, noise_reference: float = 0.0, threads: int = 0,
        base: Optional[Surrogate] = None,
        groups: Optional[Sequence[int]] = None,
        progress: Optional[Progress] = None,
        input_map: Optional[ArrayLike] = None) -> Surrogate: ...
def cross_validate_gamma(X: ArrayLike, Y: ArrayLike, *, kernel: str = "lingauss",
                         gammas: Sequence[float], folds: int = 5, max_centers: int = 100,
                         rule: str = "f",
                         groups: Optional[Sequence[int]] = None) -> CrossValidation: ...

class FeedbackLaw:
    @property
    def state_dim(self) -> int: ...
    @property
    def control_dim(self) -> int: ...
    def __call__(self, x: ArrayLike) -> Array: ...
    def jacobian(self, x: ArrayLike) -> Array: ...
    def seconds_per_call_in_cpp(self, x: ArrayLike, repeats: int = 100000) -> float: ...

def SurrogateLaw(surrogate: Surrogate, model: Model) -> FeedbackLaw: ...
def LqrLaw(lqr: Lqr) -> FeedbackLaw: ...
def FunctionLaw(function: Callable[[Array], ArrayLike], state_dim: int,
                control_dim: int) -> FeedbackLaw: ...

class ClosedLoopResult:
    t: Array
    x: Array
    u: Array
    cost: float
    max_penetration: float
    steps: int
    rhs_evaluations: int
    jacobian_evaluations: int
    nonlinear_iterations: int
    linear_iterations: int
    seconds: float
    total_seconds: float

def closed_loop(model: Model, law: Union[FeedbackLaw, Callable[[Array], ArrayLike]],
                x0: ArrayLike, *, horizon: Optional[float] = None, output_step: float = 0.01,
                rtol: float = 1e-6, atol: float = 1e-8, max_steps: int = 100000,
                method: str = "bdf", newton_solver: str = "auto", with_obstacle: bool = True,
                disturbance: Optional[Callable[[float], ArrayLike]] = None) -> ClosedLoopResult: ...

class ReplannedLoop:
    loop: ClosedLoopResult
    replanned_at: float
    trigger_power: float
    replans: int
    plan_converged: bool
    plan_status: str
    plan_seconds: float
    warm_replans: int

def replanning_closed_loop(model: Model, surrogate: Surrogate, x0: ArrayLike, *,
                           threshold: Optional[float] = None, look_ahead: Optional[float] = None,
                           check_step: Optional[float] = None,
                           near_obstacle_level: Optional[float] = None,
                           deviation: Optional[float] = None, max_replans: Optional[int] = None,
                           warm_start: Optional[bool] = None,
                           disturbance: Optional[Callable[[float], ArrayLike]] = None
                           ) -> ReplannedLoop: ...

def data(config: Config = None, out: str = "results/data", *, force: bool = False,
         allow_failures: bool = False, keep_parts: bool = False,
         progress: Optional[Progress] = None) -> dict: ...
def train(config: Config = None, data_dir: str = "results/data",
          out: str = "results/surrogate.kfbs", *, allow_failures: bool = False,
          progress: Optional[Progress] = None) -> dict: ...
def reproduce(config: Config = None, out: str = "results", *, force: bool = False,
              allow_failures: bool = False, progress: Optional[Progress] = None) -> dict: ...
