"""Sensor models: the ideal distance order, and the noisy sensors of a real robot.

The paper's sensor is ideal: the exact order of Euclidean distances (:class:`ExactSensor`).
Its motivating robot orders radio beacons by received signal strength (Section I), which is
noisy, and Section V asks whether the sensor can be more general. Two noisy models:

- :class:`RSSISensor`: the log-distance path-loss model
  ``RSS_i(x) = P_i - 10 gamma log10(|x - l_i| / d0) + S_i(x) + eps``, read in descending
  RSS (the strongest beacon first: the nearest, if there were no noise). ``P_i`` are static
  per-beacon transmit offsets (given, or drawn ``N(0, offset_sigma^2)`` dB), ``S_i`` an
  optional static shadowing field (Gaussian, correlation ``exp(-|dx| / d_c)``, drawn as
  random Fourier features with Cauchy frequencies, the spectrum of that correlation),
  ``eps ~ N(0, sigma^2)`` dB drawn afresh at every poll. With ``polls = K > 1`` the sensor
  is filtered: ``K`` polls at the point, ordered by their median RSS.
- :class:`FlipSensor`: the exact order with each adjacent pair swapped with probability
  ``p`` at every poll (one pass, left to right: the noise model of the ordinal-embedding
  literature), a model-free comparison; filtered, ``K`` polls ordered by mean rank.

A sensor is an immutable value (its parameters). :meth:`bind` turns it, for one set of
landmarks, into a :class:`BoundSensor` holding the static draws and the one numpy
``Generator`` (seeded by ``seed``) that every later poll draws from: identical inputs give
identical runs. Bound sensors live inside the world's polling engine, never on the robot's
side: the robot sees only the :class:`~distorder.robot.sensor.Reading` built from them.

While moving, the polling engine filters readings by a moving window: the median, per
landmark, of the last ``window`` readings (default ``polls``: the unfiltered sensor, K = 1,
has none, nor has a sensor without noise), :class:`MovingMedian`. ``VERTEX``, ``SLOW_DB``,
``FINE``, ``CONFIRM`` and ``STANDING`` are the engine's constants for noisy stops (see
:mod:`distorder.world.engine.polling`).

Scores: a bound sensor returns one float per landmark, higher meaning "nearer" (RSS in dB
for :class:`RSSISensor`, minus the mean rank for :class:`FlipSensor`). Two scores within
``tie_db`` are a tie; ``hysteresis`` (same units) is the margin past which a stop
condition "until A and B switch" counts the switch (so chatter near a bisector does not end
a primitive early).

Examples
--------
>>> s = RSSISensor(sigma=4.0, polls=9, seed=7)
>>> s.noisy, s.params()["sigma"], s.params()["polls"]
(True, 4.0, 9)
>>> b = s.bind([(0.0, 0.0), (4.0, 0.0), (1.0, 3.0)])
>>> len(b.scores(1.0, 0.5, [0, 1, 2]))
3
>>> ExactSensor().noisy
False
"""

from __future__ import annotations

import math
import numbers
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import NDArray

__all__ = [
    "BoundSensor",
    "ExactSensor",
    "FlipSensor",
    "MAX_POLLS",
    "MovingMedian",
    "RSSISensor",
    "Sensor",
    "make_sensor",
    "sensor_words",
]

_FEATURES = 64  # random Fourier features per beacon for the shadowing field
VERTEX = 0.7  # the spread, in margins, of labels equidistant at a vertex (moving)
SLOW_DB = 3.0  # the spread in dB of a stop's labels within which the robot slows down
FINE = 4  # how many times as often it polls there
CONFIRM = 25  # a stop at a vertex is confirmed standing, on CONFIRM times the polls,
STANDING = 0.5  # where the labels' spread must be within STANDING margins


@dataclass(frozen=True)
class ExactSensor:
    """The paper's ideal sensor: the exact order of Euclidean distances (the default).

    Examples
    --------
    >>> ExactSensor().params()
    {'model': 'exact'}
    """

    noisy: bool = field(default=False, init=False)

    def params(self) -> dict[str, Any]:
        """The model and its parameters, for the JSON document."""
        return {"model": "exact"}


MAX_POLLS = 1000
"""The most polls a filtered reading takes: each costs a draw of the noise per landmark, and
past a thousand the filtered noise is below 4% of one poll's (the median's spread falls as
``1 / sqrt(K)``) while a run slows a thousandfold."""


def _check_polls(polls: int, name: str = "polls") -> None:
    if isinstance(polls, bool) or not (isinstance(polls, int) and 1 <= polls <= MAX_POLLS):
        raise ValueError(f"{name} must be an integer from 1 to {MAX_POLLS:,}, got {polls!r}")


def _check_seed(seed: int) -> None:
    """A seed numpy's generators take: an integer, at least 0 (a negative one failed at the
    first reading, ``expected non-negative integer``, deep inside a run)."""
    if isinstance(seed, bool) or not isinstance(seed, numbers.Integral) or seed < 0:
        raise ValueError(f"seed must be an integer, at least 0, got {seed!r}")


def _check_nonneg(name: str, v: float) -> None:
    if not (math.isfinite(v) and v >= 0):
        raise ValueError(f"{name} must be finite and at least 0, got {v!r}")


@dataclass(frozen=True)
class RSSISensor:
    """Received signal strength with log-distance path loss, shadowing and noise (module
    docstring). ``offsets`` (dB, one per landmark) override ``offset_sigma``; ``shadowing``
    is ``(sigma_S, d_c)`` in dB and world units, or ``None``. ``hysteresis=None`` means
    one standard deviation of the filtered noise, ``1.25 sigma / sqrt(polls)`` (the median's).

    Examples
    --------
    >>> RSSISensor(sigma=-1.0)
    Traceback (most recent call last):
    ...
    ValueError: sigma must be finite and at least 0, got -1.0
    >>> RSSISensor(sigma=2.0, polls=4).margin
    1.25
    """

    gamma: float = 2.5
    sigma: float = 0.0
    offset_sigma: float = 0.0
    offsets: tuple[float, ...] | None = None
    shadowing: tuple[float, float] | None = None
    tie_db: float = 0.0
    polls: int = 1
    hysteresis: float | None = None
    seed: int = 0
    d0: float = 1.0
    window: int | None = None
    noisy: bool = field(default=True, init=False)

    def __post_init__(self) -> None:
        if self.window is not None:
            _check_polls(self.window, "window")
        if not (math.isfinite(self.gamma) and self.gamma > 0):
            raise ValueError(f"gamma must be positive and finite, got {self.gamma!r}")
        _check_nonneg("sigma", self.sigma)
        _check_nonneg("offset_sigma", self.offset_sigma)
        _check_nonneg("tie_db", self.tie_db)
        _check_polls(self.polls)
        _check_seed(self.seed)
        if self.hysteresis is not None:
            _check_nonneg("hysteresis", self.hysteresis)
        if self.shadowing is not None:
            s, dc = self.shadowing
            _check_nonneg("shadowing sigma", s)
            if not (math.isfinite(dc) and dc > 0):
                raise ValueError(f"shadowing distance d_c must be positive and finite, got {dc!r}")
        if not (math.isfinite(self.d0) and self.d0 > 0):
            raise ValueError(f"d0 must be positive and finite, got {self.d0!r}")

    @property
    def margin(self) -> float:
        """The hysteresis margin in dB (given, or the filtered noise's standard deviation)."""
        if self.hysteresis is not None:
            return self.hysteresis
        return 1.25 * self.sigma / math.sqrt(self.polls) if self.polls > 1 else self.sigma

    def params(self) -> dict[str, Any]:
        """The model and its parameters, for the JSON document."""
        return {
            "model": "rssi",
            "gamma": self.gamma,
            "sigma": self.sigma,
            "offset_sigma": self.offset_sigma,
            "offsets": None if self.offsets is None else list(self.offsets),
            "shadowing": None if self.shadowing is None else list(self.shadowing),
            "tie_db": self.tie_db,
            "polls": self.polls,
            "hysteresis": self.margin,
            "window": self.width,
            "seed": self.seed,
            "d0": self.d0,
        }

    @property
    def width(self) -> int:
        """The moving window while moving, in readings: given, or ``polls`` when there is
        temporal noise to filter (without it a window would only lag)."""
        if self.window is not None:
            return self.window
        return self.polls if self.sigma > 0 else 1

    def bind(self, points: Sequence[tuple[float, float]]) -> BoundSensor:
        """This sensor for the landmarks at ``points``: the static offsets and shadowing
        drawn (in that order) from the sensor's one generator, which later polls continue."""
        n = len(points)
        rng = np.random.default_rng(self.seed)
        if self.offsets is not None:
            if len(self.offsets) != n:
                raise ValueError(f"{len(self.offsets)} offsets given for {n} landmarks")
            P = np.array(self.offsets, dtype=float)
        elif self.offset_sigma > 0:
            P = rng.normal(0.0, self.offset_sigma, n)
        else:
            P = np.zeros(n)
        shadow = None
        if self.shadowing is not None and self.shadowing[0] > 0:
            s, dc = self.shadowing
            # exp(-r/d_c) in 2-D has a bivariate Cauchy spectrum: normal / sqrt(chi^2_1)
            w = rng.normal(size=(n, _FEATURES, 2)) / np.abs(rng.normal(size=(n, _FEATURES, 1)))
            shadow = (w / dc, rng.uniform(0, 2 * math.pi, (n, _FEATURES)), s)
        return BoundSensor(self, np.asarray(points, dtype=float), P, rng, shadow=shadow)


@dataclass(frozen=True)
class FlipSensor:
    """The exact order with each adjacent pair swapped with probability ``p`` per poll.

    Examples
    --------
    >>> FlipSensor(p=0.7)
    Traceback (most recent call last):
    ...
    ValueError: p must be in [0, 0.5], got 0.7
    """

    p: float = 0.05
    polls: int = 1
    tie_db: float = 0.0
    hysteresis: float | None = None
    seed: int = 0
    window: int | None = None
    noisy: bool = field(default=True, init=False)

    def __post_init__(self) -> None:
        if self.window is not None:
            _check_polls(self.window, "window")
        if not (0 <= self.p <= 0.5):
            raise ValueError(f"p must be in [0, 0.5], got {self.p!r}")
        _check_polls(self.polls)
        _check_seed(self.seed)
        _check_nonneg("tie_db", self.tie_db)
        if self.hysteresis is not None:
            _check_nonneg("hysteresis", self.hysteresis)

    @property
    def margin(self) -> float:
        """The hysteresis margin in ranks (given, or 0: any switch of mean ranks counts)."""
        return 0.0 if self.hysteresis is None else self.hysteresis

    def params(self) -> dict[str, Any]:
        """The model and its parameters, for the JSON document."""
        return {
            "model": "flip",
            "p": self.p,
            "polls": self.polls,
            "tie_db": self.tie_db,
            "hysteresis": self.margin,
            "window": self.width,
            "seed": self.seed,
        }

    @property
    def width(self) -> int:
        """The moving window while moving, in readings: given, or ``polls`` when there are
        flips to filter (with ``p = 0`` a window would only lag).

        Examples
        --------
        >>> FlipSensor(p=0.0, polls=9).width, FlipSensor(p=0.1, polls=9).width
        (1, 9)
        """
        if self.window is not None:
            return self.window
        return self.polls if self.p > 0 else 1

    def bind(self, points: Sequence[tuple[float, float]]) -> BoundSensor:
        """This sensor for the landmarks at ``points``, with its seeded generator."""
        return BoundSensor(
            self, np.asarray(points, dtype=float), None, np.random.default_rng(self.seed)
        )


Sensor = ExactSensor | RSSISensor | FlipSensor


class BoundSensor:
    """A noisy sensor bound to landmarks: static draws and the generator of its polls.

    Lives inside the polling engine (the world side). Positions are floats in world units.

    Examples
    --------
    >>> b = FlipSensor(p=0.0).bind([(0.0, 0.0), (4.0, 0.0), (1.0, 3.0)])
    >>> [int(i) for i in np.argsort(-b.scores(3.5, 0.0, [0, 1, 2]))]
    [1, 0, 2]
    """

    def __init__(
        self,
        model: RSSISensor | FlipSensor,
        points: NDArray[np.float64],
        offsets: NDArray[np.float64] | None,
        rng: np.random.Generator,
        *,
        shadow: tuple[NDArray[np.float64], NDArray[np.float64], float] | None = None,
    ) -> None:
        self.model = model
        self.tie = model.tie_db
        self.margin = model.margin
        self.width = model.width
        self.polls = model.polls
        # three or more labels are equidistant within this spread of filtered scores
        self.vertex = VERTEX * model.margin
        self.standing_vertex = STANDING * model.margin  # read standing, on CONFIRM x polls
        # where the stop's labels are within this spread, the robot polls FINE times as often
        self.slow_within = SLOW_DB if isinstance(model, RSSISensor) else None
        # distances in units of the landmarks' extent about their middle, so that squares
        # neither overflow nor underflow at any magnitude a landmark file may hold (1e-300
        # to 1e300: they did beyond 1e154 and below 1e-160, and the sensor's order was
        # garbage); a uniform scale changes no order, and the path loss's log10 of it is
        # one constant for all landmarks (:attr:`_log_scale`)
        box = points.reshape(-1, 2) if len(points) else np.zeros((1, 2))
        self._mid: NDArray[np.float64] = 0.5 * (box.min(axis=0) + box.max(axis=0))
        self._unit = float(np.ptp(box, axis=0).max()) or 1.0
        self._pts = (points - self._mid) / self._unit
        self._log_scale = (
            2.0 * (math.log10(self._unit) - math.log10(model.d0))
            if isinstance(model, RSSISensor)
            else 0.0
        )
        self._P = offsets
        self._rng = rng
        self._shadow = shadow
        self._tiny = 1e-300  # at a landmark: its distance is 0, its log10 finite

    def _d2(self, x: float, y: float, T: Sequence[int]) -> NDArray[np.float64]:
        """Squared distances to ``T`` from ``(x, y)``, in squared units of the extent."""
        pts = self._pts[list(T)]
        u, v = (x - self._mid[0]) / self._unit, (y - self._mid[1]) / self._unit
        d2: NDArray[np.float64] = (pts[:, 0] - u) ** 2 + (pts[:, 1] - v) ** 2
        return np.maximum(d2, self._tiny)

    def scores(
        self, x: float, y: float, T: Sequence[int], polls: int | None = None
    ) -> NDArray[np.float64]:
        """One (filtered) reading's scores of the landmarks ``T`` at ``(x, y)``: higher is
        nearer. Draws ``polls`` (default the sensor's) fresh samples from the generator."""
        m = self.model
        k = m.polls if polls is None else polls
        if isinstance(m, RSSISensor):
            idx = list(T)
            assert self._P is not None
            base = self._P[idx] - 5.0 * m.gamma * (np.log10(self._d2(x, y, T)) + self._log_scale)
            if self._shadow is not None:
                w, b, s = self._shadow
                phase = w[idx, :, 0] * x + w[idx, :, 1] * y + b[idx]
                base = base + s * math.sqrt(2.0 / _FEATURES) * np.cos(phase).sum(axis=1)
            if m.sigma == 0:
                return base
            eps = self._rng.normal(0.0, m.sigma, (k, len(idx)))
            if k == 1:
                return np.asarray(base + eps[0], dtype=float)
            eps.sort(axis=0)
            med = eps[k // 2] if k % 2 else 0.5 * (eps[k // 2 - 1] + eps[k // 2])
            return np.asarray(base + med, dtype=float)
        true = np.argsort(self._d2(x, y, T), kind="stable")
        n = len(true)
        ranks = np.zeros(n)
        for _ in range(k):
            order = true.copy()
            flips = self._rng.random(max(n - 1, 0)) < m.p
            for i in np.flatnonzero(flips):
                order[i], order[i + 1] = order[i + 1], order[i]
            ranks[order] += np.arange(n)
        return -ranks / k


class MovingMedian:
    """The filter of a noisy sensor while it moves: the median, per landmark, of its last
    ``width`` readings (fewer at the start of a run). A reading's scores go in, the
    filtered scores come out; ``reset`` starts a run. Medians of an even count are the
    mean of the two middle values, as :func:`numpy.median`.

    Examples
    --------
    >>> f = MovingMedian(3, 2)
    >>> [f.push(np.array([v, -v])).tolist() for v in (1.0, 5.0, 2.0, 9.0)]
    [[1.0, -1.0], [3.0, -3.0], [2.0, -2.0], [5.0, -5.0]]
    """

    def __init__(self, width: int, k: int) -> None:
        _check_polls(width)
        self.width = width
        self._buf = np.zeros((width, k))
        self._n = 0  # readings pushed since the reset
        self._k = k

    def reset(self, k: int) -> None:
        """Forget the readings: a new run, tracking ``k`` landmarks."""
        self._n = 0
        if k != self._k:
            self._buf = np.zeros((self.width, k))
            self._k = k

    def push(self, scores: NDArray[np.float64]) -> NDArray[np.float64]:
        """Add one reading's scores; the medians of the window."""
        w = self.width
        if w == 1:
            return scores
        self._buf[self._n % w] = scores
        self._n += 1
        m = min(self._n, w)
        a: NDArray[np.float64] = np.sort(self._buf[:m], axis=0)
        if m % 2:
            return np.asarray(a[m // 2], dtype=float)
        return np.asarray(0.5 * (a[m // 2 - 1] + a[m // 2]), dtype=float)


def make_sensor(model: str, **params: Any) -> Sensor:
    """A sensor by name (``exact``, ``rssi``, ``flip``) with its parameters; parameters the
    model does not take are refused.

    Examples
    --------
    >>> make_sensor("flip", p=0.1, seed=3)
    FlipSensor(p=0.1, polls=1, tie_db=0.0, hysteresis=None, seed=3, window=None, noisy=True)
    >>> make_sensor("radar")
    Traceback (most recent call last):
    ...
    ValueError: unknown sensor 'radar'; choose exact, rssi or flip
    """
    if model == "exact":
        if params:
            raise ValueError(f"the exact sensor takes no parameters: {', '.join(params)}")
        return ExactSensor()
    if model == "rssi":
        return RSSISensor(**params)
    if model == "flip":
        return FlipSensor(**params)
    raise ValueError(f"unknown sensor {model!r}; choose exact, rssi or flip")


def sensor_words(params: dict[str, Any]) -> str:
    """A sensor's model and parameters in a few words (its set parameters, 3 digits; the
    path loss's reference distance only where it is not 1).

    Examples
    --------
    >>> sensor_words(RSSISensor(sigma=2.0, polls=9, seed=1).params())
    'rssi: gamma 2.5, sigma 2, polls 9, hysteresis 0.833, window 9, seed 1'
    >>> sensor_words(RSSISensor(d0=0.5).params())
    'rssi: gamma 2.5, polls 1, window 1, d0 0.5'
    """

    def value(v: Any) -> str:
        if isinstance(v, float):
            return f"{v:.3g}"
        if isinstance(v, list | tuple):  # shadowing's sigma and distance, offsets
            return ",".join(value(x) for x in v)
        return str(v)

    words = [
        f"{k.replace('_', ' ')} {value(v)}"
        for k, v in params.items()
        if k != "model" and v not in (None, 0, 0.0) and not (k == "d0" and v == 1.0)
    ]
    return f"{params['model']}: {', '.join(words)}"
