"""connctl: the Python client of the connctl connectivity-control service.

>>> from connctl import Client
>>> with Client("http://127.0.0.1:8080") as c:          # doctest: +SKIP
...     r = c.safe_velocity(positions=x, nominal=u, u_max=0.2)
...     u_safe = r.controls

:mod:`connctl.robotarium` has drop-in barrier certificates for the
Robotarium simulator.
"""

from .client import Client, Stepper, layout
from .session import Session, SessionClosed
from .errors import ConnctlError, ConnctlTimeout, FieldError, OverloadedError, ProblemError, SolveError, Unreachable
from .results import (
    AddEdges,
    Comparison,
    EdgeWeights,
    Laplacian,
    Rigidity,
    SafeVelocity,
    Simulation,
    Spectrum,
    Step,
)

__all__ = [
    "AddEdges", "Client", "Comparison", "ConnctlError", "ConnctlTimeout", "EdgeWeights", "FieldError",
    "Laplacian", "OverloadedError", "ProblemError", "Rigidity", "SafeVelocity", "Session", "SessionClosed",
    "Simulation", "SolveError", "Spectrum", "Step", "Stepper", "Unreachable", "layout",
]
