"""Drop-in barrier certificates for the Robotarium's Python simulator.

Swap one import line::

    # from rps.utilities.barrier_certificates import create_uni_barrier_certificate_with_boundary
    from connctl.robotarium import create_uni_barrier_certificate_with_boundary

The factories have the Robotarium's names, signatures, defaults and array
layouts (2 x N velocities and positions, 3 x N poses, boundaries
``[x_min, x_max, y_min, y_max]``), and return ``f(dx, x)`` as it does. The
older spellings (``create_single_integrator_barrier_certificate...``,
``create_unicycle_barrier_certificate...``) are the same functions. Each
certificate is connctl's safe-velocity QP, solved on the server.

The formulation is the Robotarium's (rps ``barrier_certificates.py``):

- pair rows -2 (x_i - x_j)^T (u_i - u_j) <= gamma h^3, h = ||x_i - x_j||^2 - D^2
  (connctl's cubic barrier);
- walls at ``0.4 * barrier_gain`` (connctl's ``wall_gain_factor`` 0.4) on the
  distance to the wall minus D/2, as the Robotarium writes them;
- unicycles: the single-integrator certificate at the projection points
  p = (x, y) + l (cos theta, sin theta) with D + 2l, inputs lifted with
  u = v e + l omega e_perp and lowered with v = e . u, omega = e_perp . u / l;
- speed limit: the Robotarium's octagon, row for row (facets
  (cos k pi/4, sin k pi/4) at ``magnitude_limit * cos(pi/8)``, the wall-less
  certificate's +x facet at ``magnitude_limit``), as connctl's
  ``speed_polygon``. ``speed_limit="disc"`` bounds each speed by the disc of
  radius ``magnitude_limit`` instead, the norm the octagon approximates.

Where connctl differs, and why:

- Solver: cvxopt at tolerances 1e-2 and 50 iterations there, clarabel at
  1e-8 here: answers agree to the Robotarium's own tolerance.
- Failure: where the Robotarium's QP fails it warns and commands zeros; so
  does this module by default when connctl had to relax a row (the hard
  program was infeasible). ``relaxed=True`` returns connctl's relaxed answer
  instead; either way ``f.last`` holds the solve (``status``, ``slacks``).
- Obstacles (``..._with_boundary`` unicycles): the Robotarium appends each
  obstacle point as an agent that the QP may move, so the robot does only
  part of the avoidance; connctl keeps the obstacle fixed at the same margin
  (an obstacle of radius D'/2) and the robot does all of it.
- Fewer than two robots: returned unfiltered, as the Robotarium does,
  unless there are obstacle points to keep off.
- Checks: parameters must be positive numbers when the certificate is
  created, arrays must have the Robotarium's layouts (obstacle points
  2 x M) and finite entries when it is called; each failure is a
  ``ValueError`` naming the function and the argument.

connctl's additions are keyword-only: ``speed_limit`` (``"octagon"``, the
Robotarium's, by default), and, off by default, ``relaxed``,
``min_lambda2`` and ``range`` (the lambda_2 connectivity barrier),
``client`` (a :class:`connctl.Client`; default one on
``http://127.0.0.1:8080``, or ``CONNCTL_URL``).
"""

from __future__ import annotations

__all__ = [
    "Certificate",
    "WALL_GAIN_FACTOR",
    "create_si_barrier_certificate",
    "create_si_barrier_certificate_with_boundary",
    "create_single_integrator_barrier_certificate",
    "create_single_integrator_barrier_certificate_with_boundary",
    "create_uni_barrier_certificate",
    "create_uni_barrier_certificate_with_boundary",
    "create_unicycle_barrier_certificate",
    "create_unicycle_barrier_certificate_with_boundary",
]

import math
import os
import warnings
from typing import Any, Callable, Optional

import numpy as np
from numpy.typing import NDArray

from .client import Client
from .results import SafeVelocity

Array = NDArray[np.float64]

WALL_GAIN_FACTOR = 0.4
"""The Robotarium's wall rows use 0.4 times the barrier gain."""

_default: Optional[Client] = None


def _client(c: Optional[Client]) -> Client:
    global _default
    if c is not None:
        return c
    if _default is None:
        _default = Client(os.environ.get("CONNCTL_URL", "http://127.0.0.1:8080"))
    return _default


class Certificate:
    """A barrier certificate: call it as ``f(dx, x)``; ``last`` is the last solve."""

    def __init__(self, name: str, solve: Callable[..., Array]) -> None:
        self.__name__ = name
        self._solve = solve
        self.last: Optional[SafeVelocity] = None

    def __call__(self, dx: Array, x: Array, *args: Any, **kwargs: Any) -> Array:
        return self._solve(self, np.asarray(dx, dtype=np.float64), np.asarray(x, dtype=np.float64), *args, **kwargs)


def _check(name: str, a: Array, rows: int, what: str) -> None:
    if a.ndim != 2 or a.shape[0] != rows:
        raise ValueError(f"{name}: {what} must be {rows} x N (one column per robot), got {a.shape}")
    if not np.all(np.isfinite(a)):
        raise ValueError(f"{name}: {what} must be finite, got a NaN or an infinity")


def _positive(name: str, **params: float) -> None:
    """Refuses, when the certificate is created, a parameter that is not a
    positive number (a zero projection distance divides omega by zero)."""
    for key, value in params.items():
        if not (isinstance(value, (int, float)) and np.isfinite(value) and value > 0):
            raise ValueError(f"{name}: {key} must be a positive number, got {value!r}")


def _obstacle_points(name: str, obstacles: Optional[Array]) -> Optional[Array]:
    """The obstacle points as 2 x M, or None for none. Any other layout is
    refused as the Robotarium refuses it (its ``np.hstack`` with the 2 x N
    states raises): read row-major, an M x 2 array would put every obstacle
    somewhere else."""
    if obstacles is None:
        return None
    obs = np.asarray(obstacles, dtype=np.float64)
    if obs.size == 0:
        return None
    if obs.ndim != 2 or obs.shape[0] != 2:
        raise ValueError(f"{name}: obstacles must be 2 x M (one column per obstacle point), got {obs.shape}")
    if not np.all(np.isfinite(obs)):
        raise ValueError(f"{name}: obstacles must be finite")
    return obs


def _workspace(bp: Any) -> dict[str, list[float]]:
    b = np.asarray(bp, dtype=np.float64).ravel()
    if b.shape != (4,):
        raise ValueError(f"boundary_points must be [x_min, x_max, y_min, y_max], got {bp!r}")
    return {"min": [float(b[0]), float(b[2])], "max": [float(b[1]), float(b[3])]}


_SPEED_LIMITS = ("octagon", "disc")


def _speed_limit(fn: str, speed_limit: str) -> None:
    if speed_limit not in _SPEED_LIMITS:
        raise ValueError(f"{fn}: speed_limit must be one of {_SPEED_LIMITS}, got {speed_limit!r}")


def _octagon(magnitude_limit: float, boundary: bool) -> list[list[float]]:
    """The Robotarium's speed rows [a_x, a_y, b] (rps ``barrier_certificates.py``):
    eight facets at ``magnitude_limit * cos(pi/8)``; the wall-less certificate
    writes its +x facet at ``magnitude_limit``."""
    c8 = magnitude_limit * math.cos(math.pi / 8)
    rows: list[list[float]] = []
    for k in range(8):
        t = k * math.pi / 4
        rows.append([math.cos(t), math.sin(t), magnitude_limit if k == 0 and not boundary else c8])
    return rows


def _filter_si(
    cert: Certificate, fn: str, dxi: Array, xi: Array, *, safety_radius: float, barrier_gain: float,
    magnitude_limit: float, speed_limit: str, boundary: Optional[dict[str, list[float]]],
    obstacles: Optional[Array], relaxed: bool, min_lambda2: Optional[float], range_: Optional[float],
    client: Optional[Client],
) -> Optional[Array]:
    """The single-integrator certificate on 2 x N arrays; None where the Robotarium would fail."""
    fields: dict[str, Any] = dict(
        positions=xi.T, nominal=dxi.T, safety_distance=safety_radius, gamma=barrier_gain, barrier="cubic",
    )
    if speed_limit == "octagon":
        fields["speed_polygon"] = _octagon(magnitude_limit, boundary is not None)
    else:
        fields["u_max"] = magnitude_limit
    if boundary is not None:
        fields.update(workspace=boundary, wall_gain_factor=WALL_GAIN_FACTOR)
    if obstacles is not None and obstacles.size:
        fields["obstacles"] = [{"center": [float(c[0]), float(c[1])], "radius": safety_radius / 2.0} for c in obstacles.T]
    if min_lambda2 is not None:
        fields.update(min_lambda2=min_lambda2, range=range_)
    r = _client(client).safe_velocity(**fields)
    cert.last = r
    if r.controls is None or (r.status != "solved" and not relaxed):
        warnings.warn(f"{fn}: QP failed. Commanding zero velocities.")
        return None
    out: Array = r.controls.T.copy()
    return out


def _si_certificate(
    fn: str, box: Optional[dict[str, list[float]]], safety_radius: float, barrier_gain: float,
    magnitude_limit: float, speed_limit: str, relaxed: bool, min_lambda2: Optional[float],
    range_: Optional[float], client: Optional[Client],
) -> Certificate:
    _positive(fn, safety_radius=safety_radius, barrier_gain=barrier_gain, magnitude_limit=magnitude_limit)
    _speed_limit(fn, speed_limit)

    def solve(cert: Certificate, dxi: Array, x: Array) -> Array:
        _check(fn, dxi, 2, "dxi")
        n = dxi.shape[1]
        # Positions are 2 x N, or poses whose first two rows are used.
        if x.ndim != 2 or x.shape[0] not in (2, 3) or x.shape[1] != n:
            raise ValueError(f"{fn}: x must be 2 x N or 3 x N with N = {n}, got {x.shape}")
        _check(fn, x[:2, :], 2, "x")
        if n < 2:
            return dxi
        out = _filter_si(cert, fn, dxi, x[:2, :], safety_radius=safety_radius, barrier_gain=barrier_gain,
                         magnitude_limit=magnitude_limit, speed_limit=speed_limit, boundary=box, obstacles=None,
                         relaxed=relaxed,
                         min_lambda2=min_lambda2, range_=range_, client=client)
        return np.zeros((2, n)) if out is None else out

    return Certificate(fn, solve)


def create_si_barrier_certificate(
    safety_radius: float = 0.15, barrier_gain: float = 100.0, magnitude_limit: float = 0.2, *,
    speed_limit: str = "octagon", relaxed: bool = False, min_lambda2: Optional[float] = None,
    range: Optional[float] = None, client: Optional[Client] = None,
) -> Certificate:
    """Inter-robot collision avoidance for 2 x N single-integrator velocities."""
    return _si_certificate("create_si_barrier_certificate", None, safety_radius, barrier_gain, magnitude_limit,
                           speed_limit, relaxed, min_lambda2, range, client)


def create_si_barrier_certificate_with_boundary(
    safety_radius: float = 0.15, barrier_gain: float = 100.0, magnitude_limit: float = 0.2,
    boundary_points: Any = None, *, speed_limit: str = "octagon", relaxed: bool = False,
    min_lambda2: Optional[float] = None, range: Optional[float] = None, client: Optional[Client] = None,
) -> Certificate:
    """Collision avoidance and a rectangular boundary (default the Robotarium's
    ``[-1.7, 1.7, -1.1, 1.1]``) for 2 x N single-integrator velocities."""
    box = _workspace(boundary_points if boundary_points is not None else [-1.7, 1.7, -1.1, 1.1])
    return _si_certificate("create_si_barrier_certificate_with_boundary", box, safety_radius, barrier_gain,
                           magnitude_limit, speed_limit, relaxed, min_lambda2, range, client)


def _points(x: Array, l: float) -> Array:
    """The projection points (rps ``uni_to_si_states``), 2 x N."""
    out: Array = x[:2, :] + l * np.vstack((np.cos(x[2, :]), np.sin(x[2, :])))
    return out


def _lift(dxu: Array, x: Array, l: float) -> Array:
    """u = v e + l omega e_perp (rps ``uni_to_si_dyn``)."""
    c, s = np.cos(x[2, :]), np.sin(x[2, :])
    out: Array = np.vstack((dxu[0] * c - l * dxu[1] * s, dxu[0] * s + l * dxu[1] * c))
    return out


def _lower(dxi: Array, x: Array, l: float) -> Array:
    """v = e . u, omega = e_perp . u / l (rps ``si_to_uni_dyn``)."""
    c, s = np.cos(x[2, :]), np.sin(x[2, :])
    out: Array = np.vstack((c * dxi[0] + s * dxi[1], (-s * dxi[0] + c * dxi[1]) / l))
    return out


def create_uni_barrier_certificate(
    barrier_gain: float = 100.0, safety_radius: float = 0.15, projection_distance: float = 0.05,
    velocity_magnitude_limit: float = 0.2, *, speed_limit: str = "octagon", relaxed: bool = False,
    min_lambda2: Optional[float] = None, range: Optional[float] = None, client: Optional[Client] = None,
) -> Certificate:
    """Collision avoidance for 2 x N unicycle inputs [v; omega] at 3 x N poses."""
    fn = "create_uni_barrier_certificate"
    l = projection_distance
    _positive(fn, safety_radius=safety_radius, barrier_gain=barrier_gain, projection_distance=l,
              velocity_magnitude_limit=velocity_magnitude_limit)
    _speed_limit(fn, speed_limit)

    def solve(cert: Certificate, dxu: Array, x: Array) -> Array:
        _check(fn, dxu, 2, "dxu")
        _check(fn, x, 3, "poses")
        n = dxu.shape[1]
        if n < 2:
            return dxu
        out = _filter_si(cert, fn, _lift(dxu, x, l), _points(x, l), safety_radius=safety_radius + 2 * l,
                         barrier_gain=barrier_gain, magnitude_limit=velocity_magnitude_limit,
                         speed_limit=speed_limit, boundary=None, obstacles=None, relaxed=relaxed, min_lambda2=min_lambda2, range_=range, client=client)
        return np.zeros((2, n)) if out is None else _lower(out, x, l)

    return Certificate(fn, solve)


def create_uni_barrier_certificate_with_boundary(
    safety_radius: float = 0.12, barrier_gain: float = 150.0, projection_distance: float = 0.03,
    velocity_magnitude_limit: float = 0.2, boundary_points: Any = None, *, speed_limit: str = "octagon",
    relaxed: bool = False, min_lambda2: Optional[float] = None, range: Optional[float] = None,
    client: Optional[Client] = None,
) -> Certificate:
    """Collision avoidance, a boundary (default ``[-1.6, 1.6, -1.0, 1.0]``) and
    static obstacle points (``f(dxu, x, obstacles)``, 2 x M) for unicycles."""
    fn = "create_uni_barrier_certificate_with_boundary"
    l = projection_distance
    _positive(fn, safety_radius=safety_radius, barrier_gain=barrier_gain, projection_distance=l,
              velocity_magnitude_limit=velocity_magnitude_limit)
    _speed_limit(fn, speed_limit)
    box = _workspace(boundary_points if boundary_points is not None else [-1.6, 1.6, -1.0, 1.0])

    def solve(cert: Certificate, dxu: Array, x: Array, obstacles: Optional[Array] = None) -> Array:
        _check(fn, dxu, 2, "dxu")
        _check(fn, x, 3, "poses")
        n = dxu.shape[1]
        obs = _obstacle_points(fn, obstacles)
        # A lone robot still keeps off the obstacles.
        if n < 2 and obs is None:
            return dxu
        out = _filter_si(cert, fn, _lift(dxu, x, l), _points(x, l), safety_radius=safety_radius + 2 * l,
                         barrier_gain=barrier_gain, magnitude_limit=velocity_magnitude_limit,
                         speed_limit=speed_limit, boundary=box, obstacles=obs, relaxed=relaxed, min_lambda2=min_lambda2, range_=range, client=client)
        return np.zeros((2, n)) if out is None else _lower(out, x, l)

    return Certificate(fn, solve)


# The older releases' names.
create_single_integrator_barrier_certificate = create_si_barrier_certificate
create_single_integrator_barrier_certificate_with_boundary = create_si_barrier_certificate_with_boundary
create_unicycle_barrier_certificate = create_uni_barrier_certificate
create_unicycle_barrier_certificate_with_boundary = create_uni_barrier_certificate_with_boundary
