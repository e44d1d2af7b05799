"""The client against a real server: closed forms through every array path,
errors as exceptions with pointers, solve outcomes as data, the stepper."""

from __future__ import annotations

from typing import Any

import numpy as np
import pytest

import connctl
from connctl import Client, ProblemError, SolveError

FIG1 = np.array([[0, 1], [1, 2], [2, 3], [1, 3], [3, 4], [0, 4]])


def laplacian(n: int, edges: np.ndarray) -> np.ndarray:
    L = np.zeros((n, n))
    for i, j in edges:
        L[i, i] += 1; L[j, j] += 1; L[i, j] -= 1; L[j, i] -= 1
    return L


def test_graph_endpoints_answer_in_arrays(client: Client) -> None:
    lap = client.laplacian(n=5, edges=FIG1)
    assert np.array_equal(lap.laplacian, laplacian(5, FIG1))
    # L = D^T D (D is m x n, row-edge, column-vertex) for any orientation.
    assert lap.incidence.shape == (6, 5)
    assert np.allclose(lap.incidence.T @ lap.incidence, lap.laplacian)
    s = client.spectrum(n=5, edges=FIG1, eigenvectors=True)
    want = np.linalg.eigvalsh(laplacian(5, FIG1))
    assert np.allclose(s.eigenvalues, want, atol=1e-12)
    assert s.algebraic_connectivity == pytest.approx(want[1], abs=1e-12)
    assert s.connected and s.components == 1
    r = client.rigidity(n=5, edges=FIG1)
    assert r.max_rank == 2 * 5 - 3 and r.rank == 6 and not r.rigid
    assert len(r.suggested_edges) == r.max_rank - r.rank


def test_head_on_pair_meets_the_closed_form(client: Client) -> None:
    # u_1 = -u_2 = gamma (d^2 - D^2) / (4 d) along the axis (linear barrier).
    x0, gamma, ds = 0.5, 2.0, 0.3
    r = client.safe_velocity(positions=np.array([[-x0, 0.0], [x0, 0.0]]), nominal=np.array([[1.0, 0.0], [-1.0, 0.0]]),
                             safety_distance=ds, gamma=gamma, barrier="linear")
    d = 2 * x0
    want = gamma * (d * d - ds * ds) / (4 * d)
    assert r.status == "solved" and r.ok
    assert r.controls is not None and r.controls.shape == (2, 2)
    assert r.controls[0, 0] == pytest.approx(want, abs=1e-7)
    assert r.controls[1, 0] == pytest.approx(-want, abs=1e-7)


def test_a_robotarium_layout_is_refused_with_the_reason(client: Client) -> None:
    x = np.zeros((2, 5))
    with pytest.raises(ValueError, match="one column per robot"):
        client.safe_velocity(positions=x, nominal=x)


def test_a_problem_is_an_exception_with_field_pointers(client: Client) -> None:
    with pytest.raises(ProblemError) as e:
        client.safe_velocity(positions=np.array([[0.0, 0.0], [1.0, 0.0]]), nominal=np.zeros((2, 2)), gamma=-1.0)
    assert e.value.status == 422
    assert "/gamma" in e.value.pointers


def test_a_relaxed_solve_is_data_or_raises_when_strict(client: Client) -> None:
    # Two robots inside each other's keep-out: the hard program is infeasible.
    body: dict[str, Any] = dict(positions=np.array([[0.0, 0.0], [0.05, 0.0]]), nominal=np.zeros((2, 2)), safety_distance=0.3,
                u_max=0.01)
    r = client.safe_velocity(**body)
    assert r.status == "infeasible_relaxed" and not r.ok and r.slacks
    with pytest.raises(SolveError) as e:
        client.safe_velocity(strict=True, **body)
    assert e.value.status == "infeasible_relaxed"


def test_the_stepper_carries_the_state_of_a_stateful_law(client: Client) -> None:
    x = np.array([[0.0, 0.0], [0.6, 0.0], [1.2, 0.0], [1.8, 0.0]])
    stepper = client.stepper("hybrid_links", graph={"communication_radius": 1.0}, dt=0.05)
    for _ in range(20):
        r = stepper(positions=x)
        assert r.controls is not None
        x = x + 0.05 * r.controls
    assert stepper.state is not None and stepper.state["links"]
    # The state sent back is the one received: an edited one is refused.
    bad = dict(stepper.state)
    bad["digest"] = "0" * 16
    with pytest.raises(ProblemError):
        client.step(law="hybrid_links", positions=x, state=bad, graph={"communication_radius": 1.0})


def test_a_unicycle_step_through_the_projection_point(client: Client) -> None:
    l, k, g = 0.05, 0.8, np.array([1.0, 0.5])
    poses = np.array([[0.0, 0.0, 0.3], [0.4, -0.2, -2.0]])
    r = client.step(law={"kind": "goal", "gain": k}, poses=poses, goal=g,
                    model={"kind": "unicycle", "projection_distance": l})
    assert r.controls is not None
    for p, u in zip(poses, r.controls):
        e, n = np.array([np.cos(p[2]), np.sin(p[2])]), np.array([-np.sin(p[2]), np.cos(p[2])])
        w = k * (g - (p[:2] + l * e))
        assert u == pytest.approx([e @ w, (n @ w) / l], abs=1e-10)


def test_simulate_compare_and_catalog(client: Client) -> None:
    keys = [s["key"] for s in client.scenarios()]
    assert "unicycle_swap" in keys
    sc = client.scenario("cyclic_pursuit_square")
    sim = client.simulate(sc, sample_every=10)
    assert sim.ending == "completed" and sim.positions.ndim == 3
    # Cyclic pursuit keeps the centroid.
    assert np.allclose(sim.positions[-1].mean(axis=0), sim.positions[0].mean(axis=0), atol=1e-9)
    cmp = client.compare(sc, ["cyclic_pursuit", "consensus"])
    assert set(cmp.metric("collisions")) == {"cyclic_pursuit", "consensus"}
    with pytest.raises(ProblemError) as e:
        client.scenario("../Cargo.toml")
    assert e.value.status == 404
    assert any(law["kind"] == "lambda2_barrier" for law in client.laws())


def test_optimization_endpoints(client: Client) -> None:
    w = client.edge_weights(n=5, edges=FIG1, budget=6.0)
    assert w.status == "solved" and w.weights is not None
    assert w.weights.sum() == pytest.approx(6.0, rel=1e-6)
    # The certified lambda_2 is lambda_2 of the weighted Laplacian.
    L = np.zeros((5, 5))
    for (i, j), wij in zip(FIG1, w.weights):
        L[i, i] += wij; L[j, j] += wij; L[i, j] -= wij; L[j, i] -= wij
    assert w.lambda2 == pytest.approx(np.linalg.eigvalsh(L)[1], rel=1e-5)
    a = client.add_edges(n=4, edges=[[0, 1], [1, 2], [2, 3]], candidate_edges=[[0, 2], [0, 3], [1, 3]], k=1)
    assert a.edges.tolist() == [[0, 3]]  # closing the path into a cycle raises lambda_2 most


def test_a_dropped_connection_is_reopened(client: Client) -> None:
    assert client.health()
    client._t.close()
    assert client.version()["version"]


def test_the_package_is_typed_and_exports_its_names() -> None:
    import importlib.resources

    assert (importlib.resources.files("connctl") / "py.typed").is_file()
    assert {"Client", "Stepper", "ProblemError", "SolveError"} <= set(connctl.__all__)


def test_the_server_reports_its_own_time(client: Client) -> None:
    import time

    t0 = time.perf_counter()
    client.safe_velocity(positions=np.array([[0.0, 0.0], [1.0, 0.0]]), nominal=np.zeros((2, 2)))
    wall_ms = (time.perf_counter() - t0) * 1e3
    server = client.last_server_ms
    assert server is not None and 0 < server <= wall_ms
