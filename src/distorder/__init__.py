"""distorder: a robot that senses only the order of distances to labelled landmarks learns
their Delaunay triangulation, convex hull and patrolling sets (Katsev & LaValle, IROS 2011)."""

from .learning import attach, learn
from .robot import AWAY, TOWARD, Equidistant, Reading, Robot
from .world import (
    Budget,
    LandmarkError,
    Landmarks,
    World,
    default_landmarks,
    generate,
    load,
    validate,
)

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
    "attach",
    "default_landmarks",
    "generate",
    "learn",
    "load",
    "validate",
]
