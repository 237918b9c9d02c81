"""distorder: a robot that senses only the order of distances to labelled landmarks learns
their Delaunay triangulation, convex hull and patrolling sets (Katsev & LaValle, IROS 2011)."""

from .engine.base import Budget
from .landmarks import LandmarkError, Landmarks, default_landmarks, generate, load, validate
from .robot import AWAY, TOWARD, Equidistant, Robot
from .sensor import Reading
from .world import World

__version__ = "0.1.0"

__all__ = [
    "AWAY",
    "Budget",
    "TOWARD",
    "Equidistant",
    "LandmarkError",
    "Landmarks",
    "Reading",
    "Robot",
    "World",
    "default_landmarks",
    "generate",
    "load",
    "validate",
]
