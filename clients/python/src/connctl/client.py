"""``Client``: every endpoint of connctl's ``openapi.yaml`` as a method.

Arrays go in and come out as NumPy arrays in connctl's layout: one row per
robot (n x d), the layout ``np.asarray`` gives JSON's ``[[x, y], ...]``.
The Robotarium's d x n arrays are the transpose; :mod:`connctl.robotarium`
converts them, and a d x n array passed here by mistake is refused with a
message naming the layout whenever its shape can tell (a 2 x 2 or 3 x 3
array cannot: mind those).

Keyword arguments are the request's fields; one left out (None) is left
out of the request, so the spec's default applies exactly as documented
there. Solve outcomes are data (``result.status``); ``strict=True`` (on the
client or per call) raises :class:`~connctl.errors.SolveError` on anything
but a clean solve.
"""

from __future__ import annotations

from types import TracebackType
from typing import Any, Optional, Sequence, TypeVar, Union

import numpy as np

from . import results as res
from ._http import Transport
from .errors import SolveError
from .session import Session

ArrayLike = Union[np.ndarray, Sequence[Sequence[float]]]
T = TypeVar("T")


def layout(name: str, a: Any, widths: tuple[int, ...]) -> np.ndarray:
    """``a`` as an n x d float array, d in ``widths``; a transposed layout is named."""
    arr = np.ascontiguousarray(a, dtype=np.float64)
    if arr.ndim != 2 or arr.shape[1] not in widths:
        hint = ""
        if arr.ndim == 2 and arr.shape[0] in widths:
            hint = (
                f"; it looks like the {arr.shape[0]} x n layout (one column per robot, as the "
                "Robotarium's): pass its transpose, or use connctl.robotarium"
            )
        want = " or ".join(f"n x {w}" for w in widths)
        raise ValueError(f"{name} must be {want} (one row per robot), got shape {arr.shape}{hint}")
    return arr


def _clean(fields: dict[str, Any]) -> dict[str, Any]:
    return {k: v for k, v in fields.items() if v is not None}


class Client:
    """A connection to one connctl server.

    ``timeout`` (s) bounds each request. Every endpoint is idempotent, so a
    503 (the solve budget is full) is retried after its ``Retry-After``, and
    a failed connection or a balancer's 502 (a replica died) after a short
    backoff, up to ``retries`` times and ``max_retry_wait`` seconds in all;
    ``client.retried`` counts them.
    """

    def __init__(
        self,
        base_url: str = "http://127.0.0.1:8080",
        *,
        timeout: float = 30.0,
        retries: int = 5,
        max_retry_wait: float = 10.0,
        strict: bool = False,
    ) -> None:
        self._t = Transport(base_url, timeout, retries, max_retry_wait)
        self.strict = strict

    @property
    def retried(self) -> int:
        """Retries made so far (503s, failed connections, balancer 502s)."""
        return self._t.retried

    @property
    def last_server_ms(self) -> Optional[float]:
        """The server's own handling time of the last request (ms), from its
        ``Server-Timing`` header: wall time minus this is the client's cost."""
        for part in self._t.last_headers.get("server-timing", "").split(";"):
            if part.strip().startswith("dur="):
                return float(part.strip()[4:])
        return None

    def close(self) -> None:
        """Closes the connection (a later call opens a new one)."""
        self._t.close()

    def __enter__(self) -> "Client":
        return self

    def __exit__(self, kind: Optional[type[BaseException]], err: Optional[BaseException], tb: Optional[TracebackType]) -> None:
        self.close()

    def _post(self, path: str, body: dict[str, Any]) -> dict[str, Any]:
        out: dict[str, Any] = self._t.call("POST", path, _clean(body))
        return out

    def _get(self, path: str) -> Any:
        return self._t.call("GET", path)

    def _check(self, result: T, ok: bool, status: str, strict: Optional[bool]) -> T:
        if (self.strict if strict is None else strict) and not ok:
            raise SolveError(status, result)
        return result

    # -- operations ----------------------------------------------------------

    def health(self) -> bool:
        """``GET /healthz``: the process is alive."""
        self._get("/healthz")
        return True

    def ready(self) -> bool:
        """``GET /readyz``: the server takes work (False while it drains)."""
        try:
            self._get("/readyz")
            return True
        except Exception:
            return False

    def version(self) -> dict[str, Any]:
        """``GET /version``: the build and the limits in force."""
        out: dict[str, Any] = self._get("/version")
        return out

    def metrics(self) -> str:
        """``GET /metrics``: Prometheus text."""
        return str(self._get("/metrics"))

    def openapi(self) -> str:
        """``GET /openapi.yaml``: the contract."""
        return str(self._get("/openapi.yaml"))

    def scenarios(self) -> list[dict[str, Any]]:
        """``GET /v1/scenarios``: the shipped scenarios."""
        out: list[dict[str, Any]] = self._get("/v1/scenarios")["scenarios"]
        return out

    def scenario(self, key: str) -> dict[str, Any]:
        """``GET /v1/scenarios/{key}``: one shipped scenario document."""
        from urllib.parse import quote

        out: dict[str, Any] = self._get("/v1/scenarios/" + quote(key, safe=""))
        return out

    def laws(self) -> list[dict[str, Any]]:
        """``GET /v1/laws``: every law with its defaults."""
        out: list[dict[str, Any]] = self._get("/v1/laws")["laws"]
        return out

    # -- graphs --------------------------------------------------------------

    def laplacian(
        self, *, n: Optional[int] = None, edges: Optional[ArrayLike] = None, weights: Optional[Sequence[float]] = None,
        directed: Optional[bool] = None, proximity: Optional[dict[str, Any]] = None,
    ) -> res.Laplacian:
        """``POST /v1/graph/laplacian``: incidence, adjacency, degree and Laplacian."""
        return res.Laplacian.of(self._post("/v1/graph/laplacian", dict(
            n=n, edges=None if edges is None else np.asarray(edges, dtype=np.int64), weights=weights,
            directed=directed, proximity=proximity)))

    def spectrum(
        self, *, n: Optional[int] = None, edges: Optional[ArrayLike] = None, weights: Optional[Sequence[float]] = None,
        directed: Optional[bool] = None, proximity: Optional[dict[str, Any]] = None, eigenvectors: Optional[bool] = None,
        method: Optional[str] = None, gradient: Optional[str] = None,
    ) -> res.Spectrum:
        """``POST /v1/graph/spectrum``: eigenvalues, lambda_2, the Fiedler vector, components."""
        return res.Spectrum.of(self._post("/v1/graph/spectrum", dict(
            n=n, edges=None if edges is None else np.asarray(edges, dtype=np.int64), weights=weights,
            directed=directed, proximity=proximity, eigenvectors=eigenvectors, method=method, gradient=gradient)))

    def rigidity(
        self, *, n: int, edges: Optional[ArrayLike] = None, dim: Optional[int] = None,
        positions: Optional[ArrayLike] = None, candidate_edges: Optional[ArrayLike] = None,
        max_length: Optional[float] = None,
    ) -> res.Rigidity:
        """``POST /v1/graph/rigidity``: generic and infinitesimal rigidity, edges to add."""
        return res.Rigidity.of(self._post("/v1/graph/rigidity", dict(
            n=n, edges=None if edges is None else np.asarray(edges, dtype=np.int64), dim=dim,
            positions=None if positions is None else layout("positions", positions, (2, 3)),
            candidate_edges=None if candidate_edges is None else np.asarray(candidate_edges, dtype=np.int64),
            max_length=max_length)))

    # -- control -------------------------------------------------------------

    def safe_velocity(
        self, *, nominal: ArrayLike, positions: Optional[ArrayLike] = None, poses: Optional[ArrayLike] = None,
        velocities: Optional[ArrayLike] = None, model: Optional[dict[str, Any]] = None, strict: Optional[bool] = None,
        **fields: Any,
    ) -> res.SafeVelocity:
        """``POST /v1/control/safe-velocity``: the model's safety filter on ``nominal``.

        Other fields (``safety_distance``, ``gamma``, ``barrier``, ``obstacles``,
        ``u_max``, ``workspace``, ``wall_gain_factor``, ``radii``, ``keep_edges``,
        ``range``, ``min_lambda2``, ``mode``, ``settings``, ...) pass as keywords.
        """
        body = dict(
            model=model,
            positions=None if positions is None else layout("positions", positions, (2, 3)),
            poses=None if poses is None else layout("poses", poses, (3,)),
            velocities=None if velocities is None else layout("velocities", velocities, (2, 3)),
            nominal=layout("nominal", nominal, (2, 3)),
            **fields,
        )
        r = res.SafeVelocity.of(self._post("/v1/control/safe-velocity", body))
        return self._check(r, r.ok, r.status, strict)

    def step(
        self, *, law: Any, positions: Optional[ArrayLike] = None, poses: Optional[ArrayLike] = None,
        velocities: Optional[ArrayLike] = None, state: Optional[dict[str, Any]] = None,
        strict: Optional[bool] = None, **fields: Any,
    ) -> res.Step:
        """``POST /v1/control/step``: one step of any law (``goal``, ``formation``,
        ``obstacles``, ``graph``, ``u_max``, ``filter``, ``model``, ``dt`` as keywords)."""
        body = dict(
            law=law, state=state,
            positions=None if positions is None else layout("positions", positions, (2, 3)),
            poses=None if poses is None else layout("poses", poses, (3,)),
            velocities=None if velocities is None else layout("velocities", velocities, (2, 3)),
            **fields,
        )
        r = res.Step.of(self._post("/v1/control/step", body))
        status = r.status if r.status != "ok" else (r.qp.status if r.qp else "ok")
        return self._check(r, r.ok, status, strict)

    def stepper(self, law: Any, **scene: Any) -> "Stepper":
        """A :class:`Stepper` for ``law`` in ``scene`` (goal, graph, filter, model, ...)."""
        return Stepper(self, law, **scene)

    def session(self, law: Any, **scene: Any) -> Session:
        """A :class:`~connctl.session.Session` for ``law`` in ``scene``: the
        same steps as :meth:`stepper`, over one WebSocket, with the scene sent
        once and the law's state kept on the server (use it with ``with``)."""
        return Session(self._t.base_url, law, timeout=self._t.timeout, **scene)

    # -- runs and optimization ----------------------------------------------

    def simulate(
        self, scenario: dict[str, Any], *, law: Any = None, sample_every: Optional[int] = None, plot: Optional[bool] = None,
    ) -> res.Simulation:
        """``POST /v1/simulate``: a scenario run on the server."""
        return res.Simulation.of(self._post("/v1/simulate", dict(
            scenario=scenario, law=law, sample_every=sample_every, plot=plot)))

    def compare(
        self, scenario: dict[str, Any], laws: Sequence[Any], *, plot: Optional[bool] = None,
        sample_every: Optional[int] = None, trajectories: Optional[bool] = None,
    ) -> res.Comparison:
        """``POST /v1/compare``: several laws on one scenario."""
        return res.Comparison.of(self._post("/v1/compare", dict(
            scenario=scenario, laws=list(laws), plot=plot, sample_every=sample_every, trajectories=trajectories)))

    def edge_weights(
        self, *, n: int, edges: ArrayLike, budget: Optional[float] = None, costs: Optional[Sequence[float]] = None,
        max_weight: Optional[float] = None, method: Optional[str] = None, settings: Optional[dict[str, Any]] = None,
        strict: Optional[bool] = None,
    ) -> res.EdgeWeights:
        """``POST /v1/optimize/edge-weights``: lambda_2-maximizing weights (SDP)."""
        r = res.EdgeWeights.of(self._post("/v1/optimize/edge-weights", dict(
            n=n, edges=np.asarray(edges, dtype=np.int64), budget=budget, costs=costs, max_weight=max_weight,
            method=method, settings=settings)))
        return self._check(r, r.status == "solved", r.status, strict)

    def add_edges(
        self, *, n: int, edges: ArrayLike, candidate_edges: ArrayLike, k: int,
        weights: Optional[Sequence[float]] = None, settings: Optional[dict[str, Any]] = None,
    ) -> res.AddEdges:
        """``POST /v1/optimize/add-edges``: the k candidate edges that raise lambda_2 most."""
        return res.AddEdges.of(self._post("/v1/optimize/add-edges", dict(
            n=n, edges=np.asarray(edges, dtype=np.int64), candidate_edges=np.asarray(candidate_edges, dtype=np.int64),
            k=k, weights=weights, settings=settings)))


class Stepper:
    """Keeps a stateful law's ``state`` between steps, so a simulator loop is
    one line per step: ``u = stepper(positions=x).controls``."""

    def __init__(self, client: Client, law: Any, **scene: Any) -> None:
        self.client = client
        self.law = law
        self.scene = scene
        self.state: Optional[dict[str, Any]] = None
        self.last: Optional[res.Step] = None

    def __call__(self, **now: Any) -> res.Step:
        """One step at the robots' current state (``positions``, ``poses``,
        ``velocities``; any scene field may be overridden for this step)."""
        fields = {**self.scene, **now}
        r = self.client.step(law=self.law, state=self.state, **fields)
        self.state = r.state
        self.last = r
        return r

    def reset(self) -> None:
        """Forgets the law's state (the next step starts it afresh)."""
        self.state = None
