"""Type stubs for liegraph (the C++ module _liegraph and its Python layer)."""
import os
from typing import Any, Callable, Dict, Optional, Sequence, Tuple, Union, overload

import numpy as np
from numpy.typing import ArrayLike, NDArray

from . import se2 as se2
from . import se3 as se3
from . import so2 as so2
from . import so3 as so3

class InvalidInputError(ValueError): ...
class InvalidArgumentError(ValueError): ...
class IoError(OSError): ...
class NumericalFailureError(ArithmeticError): ...

class SE3:
    @overload
    def __init__(self) -> None: ...
    @overload
    def __init__(self, x: ArrayLike) -> None: ...
    @staticmethod
    def exp(xi: ArrayLike) -> SE3: ...
    def log(self) -> NDArray[np.float64]: ...
    def inverse(self) -> SE3: ...
    def __mul__(self, other: SE3) -> SE3: ...
    def act(self, points: ArrayLike) -> NDArray[np.float64]: ...
    def matrix(self) -> NDArray[np.float64]: ...
    def pose(self) -> NDArray[np.float64]: ...
    def rotation(self) -> NDArray[np.float64]: ...
    def translation(self) -> NDArray[np.float64]: ...
    def quaternion(self) -> NDArray[np.float64]: ...
    def adjoint(self) -> NDArray[np.float64]: ...

class _Graph:
    def __init__(
        self,
        poses: ArrayLike,
        edges: ArrayLike,
        measurements: ArrayLike,
        information: Optional[ArrayLike] = None,
        ids: Optional[ArrayLike] = None,
        fixed: Optional[ArrayLike] = None,
        source: str = "",
    ) -> None: ...
    @property
    def dimension(self) -> int: ...
    @property
    def source(self) -> str: ...
    @property
    def num_vertices(self) -> int: ...
    @property
    def num_edges(self) -> int: ...
    @property
    def implied_vertices(self) -> int: ...
    @property
    def ids(self) -> NDArray[np.int64]: ...
    @property
    def poses(self) -> NDArray[np.float64]: ...
    @property
    def edges(self) -> NDArray[np.int64]: ...
    @property
    def edge_indices(self) -> NDArray[np.int64]: ...
    @property
    def measurements(self) -> NDArray[np.float64]: ...
    @property
    def information(self) -> NDArray[np.float64]: ...
    @property
    def edge_lines(self) -> NDArray[np.int64]: ...
    @property
    def fixed(self) -> NDArray[np.int64]: ...

class PoseGraph(_Graph):
    def with_poses(self, poses: ArrayLike) -> PoseGraph: ...

class PoseGraph2D(_Graph):
    def with_poses(self, poses: ArrayLike) -> PoseGraph2D: ...

Graph = Union[PoseGraph, PoseGraph2D]

def set_num_threads(threads: int) -> None: ...
def get_num_threads() -> int: ...
def read_g2o(path: Union[str, "os.PathLike[str]"],
             dimension: Optional[int] = None) -> Graph: ...
def parse_g2o(text: str, name: str = "<string>",
              dimension: Optional[int] = None) -> Graph: ...
def write_g2o(graph: Graph, path: Union[str, "os.PathLike[str]"]) -> None: ...
def write_tum(graph: Graph, path: Union[str, "os.PathLike[str]"]) -> None: ...
def format_g2o(graph: Graph) -> str: ...
def generate(
    shape: str = "sphere",
    poses: int = 0,
    dimension: int = 0,
    rings: int = 0,
    per_ring: int = 0,
    seed: int = 1,
    rotation_sigma: float = 0.01,
    translation_sigma: float = 0.05,
    outlier_ratio: float = 0.0,
    labels: bool = False,
) -> Tuple[Any, ...]: ...
def add_outliers(graph: Graph, count: int, seed: int = 1, *,
                 policy: str = "random", group_size: int = 10,
                 neighborhood: int = 20, offset_translation: float = 3.0,
                 offset_rotation: float = 0.35,
                 reference: Optional[ArrayLike] = None,
                 ) -> Tuple[Graph, NDArray[np.bool_]]: ...
def scale_information(graph: Graph, factor: float) -> Graph: ...
def g2o_chi2(graph: Graph, poses: Optional[ArrayLike] = None) -> float: ...
def chordal_objective(graph: Graph,
                      poses: Optional[ArrayLike] = None) -> float: ...
def trajectory_errors(estimate: Graph, truth: Graph) -> Dict[str, Any]: ...
def edge_errors(graph: Graph,
                poses: Optional[ArrayLike] = None) -> NDArray[np.float64]: ...
def edge_chi2(graph: Graph,
              poses: Optional[ArrayLike] = None) -> NDArray[np.float64]: ...

class SolveReport:
    summary: Dict[str, Any]
    graph: Graph
    poses: NDArray[np.float64]
    initial_poses: NDArray[np.float64]
    edge_weights: NDArray[np.float64]
    outlier_edge_indices: NDArray[np.int64]
    trace: NDArray[np.float64]
    message: str
    solve_call_seconds: float
    termination: str
    usable: bool
    interrupted: bool
    iterations: int
    initial_cost: float
    final_cost: float
    g2o_chi2_initial: float
    g2o_chi2_final: float
    chordal_initial: float
    chordal_final: float
    def __getattr__(self, name: str) -> Any: ...

def solve_option_defaults() -> Dict[str, Any]: ...
def solve(
    graph: Graph,
    *,
    ground_truth: Union[None, Graph, str, "os.PathLike[str]"] = None,
    objective: str = "se3log",
    parametrization: str = "se3",
    jacobians: str = "analytic",
    init: str = "chordal",
    loss: str = "none",
    loss_scale: float = 1.0,
    robust: str = "none",
    inlier_threshold: float = 0.9999,
    trusted_edges: str = "odometry",
    inlier_scale: str = "estimated",
    inlier_scale_margin: float = 1.0,
    trusted_edge_indices: Sequence[int] = (),
    gnc_start: str = "auto",
    gnc_mu_step: float = 1.4,
    gnc_max_iterations: int = 100,
    chordal_solver: str = "auto",
    certify: bool = False,
    certify_tolerance: float = 1e-06,
    staircase: bool = True,
    staircase_max_rank: int = 10,
    information_fix: str = "refuse",
    fix_each_component: bool = False,
    max_iterations: int = 100,
    num_threads: int = 0,
    openmp_threads: int = 1,
    trust_region: str = "levenberg_marquardt",
    linear_solver: str = "auto",
    sparse_library: str = "auto",
    cg_tolerance: float = 0.3,
    max_cg_iterations: int = 500,
    preconditioner: str = "auto",
    function_tolerance: Optional[float] = None,
    gradient_tolerance: float = 1e-12,
    parameter_tolerance: float = 1e-10,
    initial_trust_region_radius: float = 100000000.0,
    max_trust_region_radius: float = 1e16,
    on_iteration: Optional[Callable[[Dict[str, Any]], None]] = None,
    on_phase: Optional[Callable[[Dict[str, Any]], None]] = None,
    on_gnc_step: Optional[Callable[[Dict[str, Any]], None]] = None,
    on_init_stage: Optional[Callable[[Dict[str, Any]], None]] = None,
) -> SolveReport: ...

_GraphOrPath = Union[Graph, str, "os.PathLike[str]"]

def view(
    graph: _GraphOrPath,
    solved: Union[None, SolveReport, _GraphOrPath] = None,
    *,
    ground_truth: Optional[_GraphOrPath] = None,
    outliers: Union[None, ArrayLike, Dict[str, Any], str, "os.PathLike[str]"] = None,
    weights: Optional[ArrayLike] = None,
    color_by: str = "kind",
    axes_every: int = 0,
    max_edges: int = 20000,
    title: Optional[str] = None,
    colors: Optional[Dict[str, str]] = None,
    output: Union[None, str, "os.PathLike[str]"] = None,
) -> str: ...
