"""stragen: growing self-organizing networks that learn a robot's state space
(GNG, GWR, STRAGEN) and plan trajectories over what they learned."""

from __future__ import annotations

from stragen import exceptions, models
from stragen.models import GNG, GWR, Stragen
from stragen._core import __version__
from stragen.exceptions import StragenError

__all__ = ["__version__", "exceptions", "models", "GNG", "GWR", "Stragen", "StragenError"]
