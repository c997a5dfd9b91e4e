"""Type stubs of the native module ``stragen._core`` (built from crates/stragen-py)."""

import numpy as np
import numpy.typing as npt

__version__: str

def min_dist_filter(points: npt.NDArray[np.float64], min_dist: float) -> npt.NDArray[np.int64]: ...
def nearest_two(
    points: npt.NDArray[np.float64], queries: npt.NDArray[np.float64]
) -> npt.NDArray[np.int64]: ...
