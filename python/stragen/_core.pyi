"""Type stubs of the native module ``stragen._core`` (built from crates/stragen-py)."""

from collections.abc import Callable
from typing import Any, TypeAlias, final

import numpy as np
import numpy.typing as npt

__all__ = ["__version__", "min_dist_filter", "nearest_two", "Model"]

__version__: str

_Groups: TypeAlias = list[tuple[str, list[int]]]
_Target: TypeAlias = int | list[float] | npt.NDArray[np.float64] | dict[str, list[float]]

def min_dist_filter(points: npt.NDArray[np.float64], min_dist: float) -> npt.NDArray[np.int64]: ...
def nearest_two(
    points: npt.NDArray[np.float64], queries: npt.NDArray[np.float64]
) -> npt.NDArray[np.int64]: ...

@final
class Model:
    @staticmethod
    def stragen(
        *,
        neighborhood: str | None = None,
        activity: list[str] | None = None,
        p: float | None = None,
        q: int | None = None,
        eps_b: float | None = None,
        alpha_f: float | None = None,
        sigma_f: float | None = None,
        online: bool | None = None,
        prune_iterations: int | None = None,
        max_nodes: int | None = None,
        history_every: int | None = None,
        history_samples: int | None = None,
        omega: float | None = None,
        seed: int | None = None,
    ) -> Model: ...
    @staticmethod
    def gng(
        *,
        features: list[str] | None = None,
        eps_b: float | None = None,
        eps_n: float | None = None,
        max_age: int | None = None,
        lam: int | None = None,
        alpha: float | None = None,
        beta: float | None = None,
        max_nodes: int | None = None,
        normalize: bool | None = None,
        validation_group: str | None = None,
        history_every: int | None = None,
        history_samples: int | None = None,
        seed: int | None = None,
    ) -> Model: ...
    @staticmethod
    def gwr(
        *,
        features: list[str] | None = None,
        eps_b: float | None = None,
        eps_n: float | None = None,
        max_age: int | None = None,
        a_t: float | None = None,
        h_t: float | None = None,
        h0: float | None = None,
        s: float | None = None,
        alpha_b: float | None = None,
        alpha_n: float | None = None,
        tau_b: float | None = None,
        tau_n: float | None = None,
        max_nodes: int | None = None,
        normalize: bool | None = None,
        validation_group: str | None = None,
        history_every: int | None = None,
        history_samples: int | None = None,
        seed: int | None = None,
    ) -> Model: ...
    @staticmethod
    def from_json(text: str) -> Model: ...
    def to_json(self) -> str: ...
    def params_json(self) -> str: ...
    @property
    def kind(self) -> str: ...
    def fit(
        self,
        points: npt.NDArray[np.float64],
        groups: _Groups,
        t_max: int,
        progress: Callable[[int, int], Any] | None = None,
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
        start: _Target,
        goal: _Target,
        via: list[_Target] = ...,
        method: str = "diffusion",
        criterion: str = "hops",
    ) -> dict[str, Any]: ...
    def plan_many(
        self,
        starts: list[_Target],
        goals: list[_Target],
        method: str = "diffusion",
        criterion: str = "hops",
    ) -> list[dict[str, Any] | str]: ...
    def resolve(self, target_obj: _Target) -> int: ...
