"""Small typed answers: the fields a user reads as NumPy arrays and plain
values, the whole decoded document in ``raw``."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any, Optional

import numpy as np
from numpy.typing import NDArray

Array = NDArray[np.float64]
Json = dict[str, Any]


def rows(v: Any) -> Optional[Array]:
    """An n x k float array (None stays None; an empty list is 0 x 0)."""
    if v is None:
        return None
    return np.asarray(v, dtype=np.float64)


def _edges(v: Any) -> NDArray[np.int64]:
    return np.asarray(v if v else np.zeros((0, 2)), dtype=np.int64).reshape(-1, 2)


@dataclass
class SafeVelocity:
    """``POST /v1/control/safe-velocity``: how the solve ended and its inputs."""

    status: str
    controls: Optional[Array]
    model: str
    dim: int
    objective: Optional[float]
    iterations: int
    method: str
    solve_time_us: int
    active_constraints: list[Json]
    slacks: list[Json]
    pairs_considered: int
    lambda2: Optional[float]
    mode: str
    statuses: Optional[list[str]]
    raw: Json = field(repr=False)

    @classmethod
    def of(cls, r: Json) -> "SafeVelocity":
        return cls(
            status=r["status"], controls=rows(r["controls"]), model=r["model"], dim=r["dim"],
            objective=r["objective"], iterations=r["iterations"], method=r["method"],
            solve_time_us=r["solve_time_us"], active_constraints=r["active_constraints"], slacks=r["slacks"],
            pairs_considered=r["pairs_considered"], lambda2=r["lambda2"], mode=r["mode"],
            statuses=r["statuses"], raw=r,
        )

    @property
    def ok(self) -> bool:
        """True when the hard program was solved (no row relaxed)."""
        return self.status == "solved"


@dataclass
class Step:
    """``POST /v1/control/step``: the model's inputs, the graph, the state to send back."""

    status: str
    controls: Optional[Array]
    velocities: Optional[Array]
    model: str
    mapping: Optional[Json]
    edges: NDArray[np.int64]
    directed: bool
    lambda2: Optional[float]
    diagnostics: Json
    events: list[Json]
    state: Optional[Json]
    raw: Json = field(repr=False)

    @classmethod
    def of(cls, r: Json) -> "Step":
        return cls(
            status=r["status"], controls=rows(r["controls"]), velocities=rows(r["velocities"]),
            model=r["model"], mapping=r["mapping"], edges=_edges(r["edges"]), directed=r["directed"],
            lambda2=r["lambda2"], diagnostics=r["diagnostics"], events=r["events"],
            # A session sends the state only when its client asked for it.
            state=r.get("state"), raw=r,
        )

    @property
    def qp(self) -> Optional[SafeVelocity]:
        """The filter's solve, when one ran."""
        q = self.diagnostics.get("qp")
        return None if q is None else SafeVelocity.of(q)

    @property
    def ok(self) -> bool:
        """True when the step produced controls and no filter row was relaxed."""
        q = self.diagnostics.get("qp")
        return self.status == "ok" and (q is None or q["status"] == "solved")


@dataclass
class Laplacian:
    """``POST /v1/graph/laplacian``: the graph's matrices."""

    n: int
    incidence: Array
    adjacency: Array
    degree: Array
    laplacian: Array
    raw: Json = field(repr=False)

    @classmethod
    def of(cls, r: Json) -> "Laplacian":
        def m(k: str) -> Array:
            return np.asarray(r[k], dtype=np.float64)

        return cls(n=r["n"], incidence=m("incidence"), adjacency=m("adjacency"), degree=m("degree"), laplacian=m("laplacian"), raw=r)


@dataclass
class Spectrum:
    """``POST /v1/graph/spectrum``: eigenvalues (ascending real parts) and the connectivity facts."""

    status: str
    eigenvalues: Array
    eigenvalues_imag: Array
    eigenvectors: Optional[Array]
    algebraic_connectivity: Optional[float]
    fiedler_vector: Optional[Array]
    connected: bool
    components: int
    raw: Json = field(repr=False)

    @classmethod
    def of(cls, r: Json) -> "Spectrum":
        fv = r.get("fiedler_vector")
        return cls(
            status=r["status"], eigenvalues=np.asarray(r["eigenvalues"], dtype=np.float64),
            eigenvalues_imag=np.asarray(r["eigenvalues_imag"], dtype=np.float64),
            eigenvectors=rows(r.get("eigenvectors")), algebraic_connectivity=r.get("algebraic_connectivity"),
            fiedler_vector=None if fv is None else np.asarray(fv, dtype=np.float64),
            connected=r["connected"], components=r["components"], raw=r,
        )


@dataclass
class Rigidity:
    """``POST /v1/graph/rigidity``: rank, rigidity and the edges that would make it rigid."""

    rank: int
    max_rank: int
    rigid: bool
    minimally_rigid: bool
    independent: bool
    suggested_edges: NDArray[np.int64]
    raw: Json = field(repr=False)

    @classmethod
    def of(cls, r: Json) -> "Rigidity":
        return cls(
            rank=r["rank"], max_rank=r["max_rank"], rigid=r["rigid"], minimally_rigid=r["minimally_rigid"],
            independent=r["independent"], suggested_edges=_edges(r["suggested_edges"]), raw=r,
        )


@dataclass
class EdgeWeights:
    """``POST /v1/optimize/edge-weights``: lambda_2-maximizing weights and their certificate."""

    status: str
    weights: Optional[Array]
    lambda2: Optional[float]
    lower_bound: Optional[float]
    upper_bound: Optional[float]
    raw: Json = field(repr=False)

    @classmethod
    def of(cls, r: Json) -> "EdgeWeights":
        w = r.get("weights")
        return cls(
            status=r["status"], weights=None if w is None else np.asarray(w, dtype=np.float64),
            lambda2=r.get("lambda2"), lower_bound=r.get("lower_bound"), upper_bound=r.get("upper_bound"), raw=r,
        )


@dataclass
class AddEdges:
    """``POST /v1/optimize/add-edges``: the chosen edges and lambda_2 before and after."""

    status: str
    edges: NDArray[np.int64]
    lambda2_before: Optional[float]
    lambda2_after: Optional[float]
    raw: Json = field(repr=False)

    @classmethod
    def of(cls, r: Json) -> "AddEdges":
        return cls(status=r["status"], edges=_edges(r["edges"]), lambda2_before=r.get("lambda2_before"),
                   lambda2_after=r.get("lambda2_after"), raw=r)


@dataclass
class Simulation:
    """``POST /v1/simulate``: how the run ended, its metrics and its sampled trajectory."""

    name: str
    law: str
    ending: str
    truncated: bool
    metrics: Json
    t: Array
    positions: Array
    lambda2: list[Optional[float]]
    plot: Optional[str]
    raw: Json = field(repr=False)

    @classmethod
    def of(cls, r: Json) -> "Simulation":
        tr = r["trajectory"]
        return cls(
            name=r["name"], law=r["law"], ending=r["ending"], truncated=r["truncated"], metrics=r["metrics"],
            t=np.asarray(tr["t"], dtype=np.float64), positions=np.asarray(tr["positions"], dtype=np.float64),
            lambda2=tr["lambda2"], plot=r["plot"], raw=r,
        )


@dataclass
class Comparison:
    """``POST /v1/compare``: one row per law."""

    name: str
    table: list[Json]
    raw: Json = field(repr=False)

    @classmethod
    def of(cls, r: Json) -> "Comparison":
        return cls(name=r["name"], table=r["table"], raw=r)

    def metric(self, key: str) -> dict[str, Any]:
        """One metric of every law, by law name."""
        return {row["law"]: row["metrics"][key] for row in self.table}
