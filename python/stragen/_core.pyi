"""Type stubs of the native module ``stragen._core`` (built from crates/stragen-py)."""

from collections.abc import Callable, Sequence
from typing import Any, Literal, TypeAlias, TypedDict, TypeVar, final, overload

import numpy as np
import numpy.typing as npt

__all__ = [
    "__version__",
    "min_dist_filter",
    "nearest_two",
    "param_schema",
    "check_layout",
    "Model",
    "Chain",
    "UrdfChain",
    "RobotBody",
    "Scene",
    "MotionPlanner",
    "collides",
    "clearance",
    "ik",
    "jacobian",
]

__version__: str

_Groups: TypeAlias = list[tuple[str, list[int]]]
_P = TypeVar("_P")  # stragen.plan.Path
_Target: TypeAlias = int | list[float] | npt.NDArray[np.float64] | dict[str, list[float]]

# <generated stub="stragen"> parameters from the core's schema: python -m stragen._codegen
class _StragenParams(TypedDict, total=False):
    neighborhood: str | None
    activity: Sequence[str] | str | None
    p: float | None
    q: int | None
    eps_b: float | None
    alpha_f: float | None
    sigma_f: float | None
    online: bool | None
    prune_iterations: int | None
    max_nodes: int | None
    history_every: int | None
    history_samples: int | None
    history_spacing: str | None
    omega: float | None
    seed: int | None
# </generated>
# <generated stub="gng">
class _GngParams(TypedDict, total=False):
    features: Sequence[str] | str | None
    eps_b: float | None
    eps_n: float | None
    max_age: int | None
    lam: int | None
    alpha: float | None
    beta: float | None
    max_nodes: int | None
    utility: float | None
    normalize: bool | None
    validation_group: str | None
    history_every: int | None
    history_samples: int | None
    history_spacing: str | None
    seed: int | None
# </generated>
# <generated stub="gwr">
class _GwrParams(TypedDict, total=False):
    features: Sequence[str] | str | None
    eps_b: float | None
    eps_n: float | None
    max_age: int | None
    a_T: float | None
    h_T: float | None
    h0: float | None
    s: float | None
    alpha_b: float | None
    alpha_n: float | None
    tau_b: float | None
    tau_n: float | None
    max_nodes: int | None
    normalize: bool | None
    validation_group: str | None
    history_every: int | None
    history_samples: int | None
    history_spacing: str | None
    seed: int | None
# </generated>
# <generated stub="neural_gas">
class _NeuralGasParams(TypedDict, total=False):
    n_units: int | None
    eps_i: float | None
    eps_f: float | None
    lambda_i: float | None
    lambda_f: float | None
    t_max: int | None
    features: Sequence[str] | str | None
    normalize: bool | None
    validation_group: str | None
    history_every: int | None
    history_samples: int | None
    history_spacing: str | None
    seed: int | None
# </generated>
# <generated stub="chl">
class _ChlParams(TypedDict, total=False):
    n_units: int | None
    features: Sequence[str] | str | None
    normalize: bool | None
    validation_group: str | None
    history_every: int | None
    history_samples: int | None
    history_spacing: str | None
    seed: int | None
# </generated>
# <generated stub="trn">
class _TrnParams(TypedDict, total=False):
    n_units: int | None
    eps_i: float | None
    eps_f: float | None
    lambda_i: float | None
    lambda_f: float | None
    T_i: float | None
    T_f: float | None
    t_max: int | None
    features: Sequence[str] | str | None
    normalize: bool | None
    validation_group: str | None
    history_every: int | None
    history_samples: int | None
    history_spacing: str | None
    seed: int | None
# </generated>
# <generated stub="gcs">
class _GcsParams(TypedDict, total=False):
    k: int | None
    eps_b: float | None
    eps_n: float | None
    lam: int | None
    alpha: float | None
    beta: float | None
    eta: float | None
    max_nodes: int | None
    features: Sequence[str] | str | None
    normalize: bool | None
    validation_group: str | None
    history_every: int | None
    history_samples: int | None
    history_spacing: str | None
    seed: int | None
# </generated>
# <generated stub="som">
class _SomParams(TypedDict, total=False):
    width: int | None
    height: int | None
    eps_i: float | None
    eps_f: float | None
    sigma_i: float | None
    sigma_f: float | None
    t_max: int | None
    features: Sequence[str] | str | None
    normalize: bool | None
    validation_group: str | None
    history_every: int | None
    history_samples: int | None
    history_spacing: str | None
    seed: int | None
# </generated>

def param_schema() -> str: ...
def check_layout(n_columns: int, groups: list[tuple[str, list[int]]]) -> None: ...
def min_dist_filter(points: npt.NDArray[np.float64], min_dist: float) -> npt.NDArray[np.int64]: ...
def nearest_two(
    points: npt.NDArray[np.float64], queries: npt.NDArray[np.float64]
) -> npt.NDArray[np.int64]: ...

@final
class Model:
    @overload
    @staticmethod
    def new(kind: Literal["stragen"], params: _StragenParams) -> Model: ...
    @overload
    @staticmethod
    def new(kind: Literal["gng"], params: _GngParams) -> Model: ...
    @overload
    @staticmethod
    def new(kind: Literal["gwr"], params: _GwrParams) -> Model: ...
    @overload
    @staticmethod
    def new(kind: Literal["som"], params: _SomParams) -> Model: ...
    @overload
    @staticmethod
    def new(kind: Literal["neural_gas"], params: _NeuralGasParams) -> Model: ...
    @overload
    @staticmethod
    def new(kind: Literal["chl"], params: _ChlParams) -> Model: ...
    @overload
    @staticmethod
    def new(kind: Literal["trn"], params: _TrnParams) -> Model: ...
    @overload
    @staticmethod
    def new(kind: Literal["gcs"], params: _GcsParams) -> Model: ...
    @staticmethod
    def from_json(text: str) -> Model: ...
    def to_json(self) -> str: ...
    def copy(self) -> Model: ...
    def __reduce__(self) -> tuple[Any, tuple[str]]: ...
    def params_json(self) -> str: ...
    @property
    def kind(self) -> str: ...
    def fit(
        self,
        points: npt.NDArray[np.float64],
        groups: _Groups,
        t_max: int,
        progress: Callable[[int, int], Any] | None = None,
        units: list[str] | None = None,
        periods: list[float | None] | None = None,
    ) -> None: ...
    def partial_fit(
        self,
        points: npt.NDArray[np.float64],
        groups: _Groups,
        t: int,
        progress: Callable[[int, int], Any] | None = None,
        units: list[str] | None = None,
        periods: list[float | None] | None = None,
    ) -> None: ...
    @property
    def trained(self) -> bool: ...
    @property
    def n_nodes(self) -> int: ...
    @property
    def n_edges(self) -> int: ...
    @property
    def nodes(self) -> npt.NDArray[np.float64]: ...
    @property
    def nodes_internal(self) -> npt.NDArray[np.float64]: ...
    @property
    def edges(self) -> npt.NDArray[np.int64]: ...
    @property
    def wins(self) -> npt.NDArray[np.int64]: ...
    @property
    def origins(self) -> npt.NDArray[np.int64]: ...
    @property
    def moves(self) -> npt.NDArray[np.int64]: ...
    @property
    def history(self) -> dict[str, Any]: ...
    @property
    def prune_report(self) -> dict[str, int] | None: ...
    @property
    def groups(self) -> list[tuple[str, list[int]]]: ...
    @property
    def periods(self) -> list[float | None]: ...
    @property
    def units(self) -> list[str]: ...
    def validation_error(
        self,
        points: npt.NDArray[np.float64],
        groups: _Groups,
        iterations: int,
        group: str | None = None,
        q: int | None = None,
        seed: int | None = None,
        model_winner: bool = False,
    ) -> tuple[float, float]: ...
    def plan(
        self,
        parts: tuple[type[_P], dict[str, list[int]], list[float | None]],
        start: _Target,
        goal: _Target,
        via: Sequence[_Target] | None = None,
        method: str | None = None,
        criterion: str | None = None,
    ) -> _P: ...
    def plan_batch(
        self,
        starts: list[_Target],
        goals: list[_Target],
        method: str | None = None,
        criterion: str | None = None,
    ) -> dict[str, Any]: ...
    def edge_costs(self, criterion: str | None = None) -> npt.NDArray[np.float64]: ...
    def set_node_columns(self, cols: Sequence[int], values: npt.NDArray[np.float64]) -> None: ...
    def resolve(self, target_obj: _Target) -> int: ...

@final
class Chain:
    def __new__(
        cls,
        rows: Sequence[tuple[float, float, float, float, str]],
        convention: str,
        base: npt.NDArray[np.float64],
        tool: npt.NDArray[np.float64],
        qlim: Sequence[tuple[float, float]],
    ) -> Chain: ...
    @property
    def dof(self) -> int: ...
    def frames(self, q: npt.NDArray[np.float64]) -> npt.NDArray[np.float64]: ...
    def fk(self, q: npt.NDArray[np.float64]) -> npt.NDArray[np.float64]: ...

@final
class UrdfChain:
    def __new__(
        cls,
        text: str,
        folder: str,
        source: str,
        base: str | None = None,
        tip: str | None = None,
        frozen: Sequence[tuple[str, float]] = ...,
    ) -> UrdfChain: ...
    @property
    def name(self) -> str: ...
    @property
    def dof(self) -> int: ...
    @property
    def joint_names(self) -> list[str]: ...
    @property
    def joint_types(self) -> list[str]: ...
    @property
    def qlim(self) -> list[tuple[float, float]]: ...
    @property
    def vmax(self) -> list[float | None]: ...
    @property
    def effort(self) -> list[float | None]: ...
    @property
    def link_names(self) -> list[str]: ...
    @property
    def parents(self) -> list[int | None]: ...
    @property
    def path(self) -> list[int]: ...
    @property
    def frozen(self) -> list[tuple[str, float]]: ...
    @property
    def meshes(self) -> list[list[tuple[str, str, bool, list[float]]]]: ...
    def frames(self, q: npt.NDArray[np.float64]) -> npt.NDArray[np.float64]: ...
    def fk(self, q: npt.NDArray[np.float64]) -> npt.NDArray[np.float64]: ...

@final
class Scene:
    def __new__(
        cls,
        shapes: Sequence[tuple[str, Sequence[float]] | tuple[str, Sequence[float], str]],
        padding: float = 0.0,
    ) -> Scene: ...
    def __len__(self) -> int: ...
    @property
    def padding(self) -> float: ...
    def segment_hits(
        self, p0: npt.NDArray[np.float64], p1: npt.NDArray[np.float64], radius: float = 0.0
    ) -> npt.NDArray[np.bool_]: ...
    def segment_distance(
        self, p0: npt.NDArray[np.float64], p1: npt.NDArray[np.float64], signed: bool = False
    ) -> npt.NDArray[np.float64]: ...

@final
class RobotBody:
    def __new__(cls, chain: UrdfChain, disabled: Sequence[tuple[str, str, str]] = ...) -> RobotBody: ...
    def with_disabled(self, disabled: Sequence[tuple[str, str, str]]) -> RobotBody: ...
    @property
    def disabled(self) -> list[tuple[str, str, str]]: ...
    @property
    def pairs(self) -> npt.NDArray[np.int64]: ...
    @property
    def all_pairs(self) -> npt.NDArray[np.int64]: ...
    @property
    def geometric(self) -> list[int]: ...
    @property
    def solid_counts(self) -> list[int]: ...
    def compute_disabled(
        self, samples: int = 10000, seed: int = 0, always_fraction: float = 0.95
    ) -> list[tuple[str, str, str]]: ...
    def srdf(self) -> str: ...
    @staticmethod
    def read_srdf(text: str, source: str) -> list[tuple[str, str, str]]: ...
    def clearance(
        self, q: npt.NDArray[np.float64], scene: Scene | None = None, signed: bool = True
    ) -> npt.NDArray[np.float64]: ...
    def collides(self, q: npt.NDArray[np.float64], scene: Scene | None = None) -> npt.NDArray[np.bool_]: ...
    def pair_distances(
        self, q: npt.NDArray[np.float64], pairs: Sequence[tuple[int, int]]
    ) -> npt.NDArray[np.float64]: ...
    def shape_distances(self, q: npt.NDArray[np.float64], scene: Scene) -> npt.NDArray[np.float64]: ...

class _MotionResult(TypedDict):
    waypoints: npt.NDArray[np.float64]
    nodes: list[int]
    length: float
    found_length: float
    searches: int
    states_checked: int
    motions_checked: int

@final
class MotionPlanner:
    def __new__(
        cls,
        chain: Chain,
        radii: Sequence[float],
        scene: Scene,
        nodes: npt.NDArray[np.float64],
        edges: Sequence[tuple[int, int]],
        resolution: Sequence[float],
        neighbors: int,
        simplify: bool,
        shortcuts: int,
        smoothing: int,
        seed: int,
    ) -> MotionPlanner: ...
    @staticmethod
    def for_body(
        body: RobotBody,
        scene: Scene,
        nodes: npt.NDArray[np.float64],
        edges: Sequence[tuple[int, int]],
        resolution: Sequence[float],
        neighbors: int,
        simplify: bool,
        shortcuts: int,
        smoothing: int,
        seed: int,
    ) -> MotionPlanner: ...
    def plan(self, start: npt.NDArray[np.float64], goal: npt.NDArray[np.float64]) -> _MotionResult: ...
    def set_scene(self, scene: Scene) -> None: ...
    def validate_all(self) -> tuple[int, int]: ...
    def solve_effector(
        self, target: npt.NDArray[np.float64], tries: int, tolerance: float
    ) -> npt.NDArray[np.float64]: ...
    def node_states(self) -> npt.NDArray[np.int8]: ...
    def edge_states(self) -> npt.NDArray[np.int8]: ...
    def edge_list(self) -> npt.NDArray[np.int64]: ...
    def checks(self) -> tuple[int, int]: ...

def collides(
    chain: Chain, radii: Sequence[float], scene: Scene, q: npt.NDArray[np.float64]
) -> npt.NDArray[np.bool_]: ...
def clearance(
    chain: Chain,
    radii: Sequence[float],
    scene: Scene,
    q: npt.NDArray[np.float64],
    signed: bool = True,
) -> npt.NDArray[np.float64]: ...

class _IkResult(TypedDict):
    q: npt.NDArray[np.float64]
    success: npt.NDArray[np.bool_]
    iterations: npt.NDArray[np.int64]
    starts: npt.NDArray[np.int64]
    position_error: npt.NDArray[np.float64]
    orientation_error: npt.NDArray[np.float64]

def ik(
    chain: Chain | UrdfChain,
    targets: npt.NDArray[np.float64],
    q0: npt.NDArray[np.float64] | None,
    rows: str,
    tol: float,
    orientation_tol: float,
    orientation_weight: float | None,
    max_iterations: int,
    restarts: int,
    seed: int,
) -> _IkResult: ...
def jacobian(chain: Chain | UrdfChain, q: npt.NDArray[np.float64]) -> npt.NDArray[np.float64]: ...
