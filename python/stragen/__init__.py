"""stragen: growing self-organizing networks that learn a robot's state space
(GNG, GWR, STRAGEN) and plan trajectories over what they learned."""

from __future__ import annotations

from stragen import datasets, exceptions, export, models, obstacles, plan, robots, timing
from stragen._core import __version__
from stragen.datasets import Dataset
from stragen.exceptions import StragenError
from stragen.models import CHL, GCS, GNG, GWR, SOM, TRN, NeuralGas, Stragen, load
from stragen.plan import Path, PathBatch, plan_many

__all__ = [
    "__version__",
    "datasets",
    "exceptions",
    "export",
    "models",
    "obstacles",
    "plan",
    "plan_many",
    "Path",
    "PathBatch",
    "robots",
    "timing",
    "Dataset",
    "GNG",
    "GWR",
    "SOM",
    "NeuralGas",
    "CHL",
    "TRN",
    "GCS",
    "Stragen",
    "StragenError",
    "load",
]
