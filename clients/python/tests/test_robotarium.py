"""The drop-in certificates against the Robotarium's formulation, rebuilt
here row by row from rps ``barrier_certificates.py`` (its package is not
needed) and solved to 1e-12 by SciPy: on random states, the octagon
speed limit binding on about half of them, the answers agree; the layouts
and the failure convention are the Robotarium's."""

from __future__ import annotations

import math
import os
import warnings
from typing import Any, Optional

import numpy as np
import pytest
from scipy.optimize import nnls  # type: ignore[import-untyped]

from connctl import Client, robotarium


def rps_rows(x: np.ndarray, ds: float, gamma: float, limit: float, bp: Optional[list[float]]) -> tuple[np.ndarray, np.ndarray]:
    """A v <= b of rps's single-integrator certificate (with_boundary when bp)."""
    n = x.shape[1]
    A, b = [], []
    for i in range(n - 1):
        for j in range(i + 1, n):
            diff = x[:, i] - x[:, j]
            h = diff @ diff - ds ** 2
            row = np.zeros(2 * n)
            row[2 * i:2 * i + 2] = -2 * diff
            row[2 * j:2 * j + 2] = 2 * diff
            A.append(row); b.append(gamma * h ** 3)
    if bp is not None:
        for k in range(n):
            for axis, sign, gap in [(1, 1, bp[3] - ds / 2 - x[1, k]), (1, -1, x[1, k] - bp[2] - ds / 2),
                                    (0, 1, bp[1] - ds / 2 - x[0, k]), (0, -1, x[0, k] - bp[0] - ds / 2)]:
                row = np.zeros(2 * n)
                row[2 * k + axis] = sign
                A.append(row); b.append(0.4 * gamma * gap ** 3)
    c8 = limit * math.cos(math.pi / 8)
    for k in range(n):
        for a, lim in [((1, 0), limit if bp is None else c8), ((1 / math.sqrt(2), 1 / math.sqrt(2)), c8), ((0, 1), c8),
                       ((-1 / math.sqrt(2), 1 / math.sqrt(2)), c8), ((-1, 0), c8), ((-1 / math.sqrt(2), -1 / math.sqrt(2)), c8),
                       ((0, -1), c8), ((1 / math.sqrt(2), -1 / math.sqrt(2)), c8)]:
            row = np.zeros(2 * n)
            row[2 * k:2 * k + 2] = a
            A.append(row); b.append(lim)
    return np.array(A), np.array(b)


def rps_solve(dxi: np.ndarray, x: np.ndarray, ds: float, gamma: float, limit: float, bp: Optional[list[float]]) -> np.ndarray:
    """min ||v - v0||^2 s.t. A v <= b, exactly: the least-distance program
    min ||z|| s.t. G z >= h (z = v - v0, G = -A, h = A v0 - b) by Lawson and
    Hanson's reduction to non-negative least squares."""
    A, b = rps_rows(x, ds, gamma, limit, bp)
    v0 = dxi.reshape(-1, order="F")
    G, h = -A, A @ v0 - b
    E = np.vstack((G.T, h[None, :]))
    f = np.zeros(E.shape[0])
    f[-1] = 1.0
    u, _ = nnls(E, f, maxiter=50 * E.shape[1])
    r = E @ u - f
    assert abs(r[-1]) > 1e-12, "the Robotarium's program is infeasible here"
    z = -r[:-1] / r[-1]
    assert np.all(A @ (v0 + z) <= b + 1e-9)
    return np.asarray(v0 + z).reshape((2, -1), order="F")


def random_state(rng: np.random.Generator, n: int, sep: float, box: float, ybox: Optional[float] = None) -> np.ndarray:
    pts: list[np.ndarray] = []
    while len(pts) < n:
        p = rng.uniform([-box, -(ybox or box)], [box, ybox or box])
        if all(np.linalg.norm(p - q) > sep for q in pts):
            pts.append(p)
    return np.array(pts).T


# 0.1 mm/s: clarabel's interior point meets 1e-8 in gap, which leaves
# velocities about 1e-5 off at a degenerate vertex of the octagon with a
# pair or wall row; the Robotarium's cvxopt stops at 1e-2.
def agree(ours: np.ndarray, theirs: np.ndarray, tol: float = 1e-4) -> None:
    assert ours.shape == theirs.shape
    assert np.max(np.abs(ours - theirs)) < tol, (ours, theirs)


@pytest.mark.parametrize("boundary", [False, True])
def test_si_certificates_reproduce_the_robotarium_rows(client: Client, boundary: bool) -> None:
    rng = np.random.default_rng(7)
    make: Any = robotarium.create_si_barrier_certificate_with_boundary if boundary else robotarium.create_si_barrier_certificate
    cert = make(client=client)
    bp = [-1.7, 1.7, -1.1, 1.1] if boundary else None
    disc = make(client=client, speed_limit="disc")
    bound = 0
    for _ in range(40):
        n = int(rng.integers(2, 7))
        # Close pairs and (with the boundary) robots near the walls; nominals
        # fast enough that the octagon binds on about half the robots.
        x = random_state(rng, n, 0.17, 1.55, 0.98) if boundary else random_state(rng, n, 0.17, 0.45)
        dxi = rng.uniform(-0.3, 0.3, size=(2, n))
        theirs = rps_solve(dxi, x, 0.15, 100.0, 0.2, bp)
        ours = cert(dxi, x)
        agree(ours, theirs)
        assert cert.last is not None and cert.last.status == "solved"
        if np.max(np.linalg.norm(theirs, axis=0)) > 0.18:
            bound += 1
            # The disc is another limit: it answers otherwise where the octagon binds.
            assert np.all(np.linalg.norm(disc(dxi, x), axis=0) <= 0.2 + 1e-12)
        else:
            agree(disc(dxi, x), theirs)
    assert bound >= 10


def test_walls_use_the_robotariums_gain(client: Client) -> None:
    # One robot's wall row binds alone: v_x = 0.4 gamma (x_max - D/2 - x)^3 exactly.
    cert = robotarium.create_si_barrier_certificate_with_boundary(client=client, barrier_gain=50.0)
    x = np.array([[1.45, -1.0], [0.0, 0.0]])
    dxi = np.array([[0.15, 0.0], [0.0, 0.0]])
    out = cert(dxi, x)
    assert out[0, 0] == pytest.approx(0.4 * 50.0 * (1.7 - 0.075 - 1.45) ** 3, abs=1e-7)


@pytest.mark.parametrize("boundary", [False, True])
def test_uni_certificates_reproduce_the_robotarium_mapping(client: Client, boundary: bool) -> None:
    rng = np.random.default_rng(11)
    if boundary:
        cert: Any = robotarium.create_uni_barrier_certificate_with_boundary(client=client)
        ds, gamma, l, bp = 0.12, 150.0, 0.03, [-1.6, 1.6, -1.0, 1.0]
    else:
        cert = robotarium.create_uni_barrier_certificate(client=client)
        ds, gamma, l, bp = 0.15, 100.0, 0.05, None
    bound = 0
    for _ in range(40):
        n = int(rng.integers(2, 7))
        pos = random_state(rng, n, ds + 2 * l + 0.06, 1.45, 0.85) if boundary else random_state(rng, n, ds + 2 * l + 0.06, 0.5)
        x = np.vstack((pos, rng.uniform(-math.pi, math.pi, size=n)))
        dxu = np.vstack((rng.uniform(-0.25, 0.25, size=n), rng.uniform(-3.0, 3.0, size=n)))
        c, s = np.cos(x[2]), np.sin(x[2])
        xi = x[:2] + l * np.vstack((c, s))
        dxi = np.vstack((dxu[0] * c - l * dxu[1] * s, dxu[0] * s + l * dxu[1] * c))
        theirs_si = rps_solve(dxi, xi, ds + 2 * l, gamma, 0.2, bp)
        bound += int(np.max(np.linalg.norm(theirs_si, axis=0)) > 0.18)
        theirs = np.vstack((c * theirs_si[0] + s * theirs_si[1], (-s * theirs_si[0] + c * theirs_si[1]) / l))
        agree(cert(dxu, x), theirs, tol=1e-4 / l)
    assert bound >= 10


def test_the_failure_convention_is_the_robotariums_unless_asked(client: Client) -> None:
    # Two robots already inside each other's keep-out: the hard QP is infeasible.
    # Two robots 1 cm apart that may move 1 cm/s: they cannot part fast enough.
    x = np.array([[0.0, 0.01], [0.0, 0.0]])
    dxi = np.array([[0.01, -0.01], [0.0, 0.0]])
    cert = robotarium.create_si_barrier_certificate(client=client, magnitude_limit=0.01)
    with warnings.catch_warnings(record=True) as w:
        warnings.simplefilter("always")
        out = cert(dxi, x)
    assert np.array_equal(out, np.zeros((2, 2))) and any("QP failed" in str(m.message) for m in w)
    assert cert.last is not None and cert.last.status == "infeasible_relaxed" and cert.last.slacks
    relaxed = robotarium.create_si_barrier_certificate(client=client, magnitude_limit=0.01, relaxed=True)(dxi, x)
    assert relaxed[0, 0] < 0 < relaxed[0, 1], "the relaxed answer pushes them apart"


def test_layouts_and_the_single_robot_case(client: Client) -> None:
    cert = robotarium.create_si_barrier_certificate(client=client)
    with pytest.raises(ValueError, match="2 x N"):
        cert(np.zeros((5, 2)), np.zeros((5, 2)))
    one = np.array([[0.3], [0.1]])
    assert np.array_equal(cert(one, np.zeros((2, 1))), one)
    assert robotarium.create_unicycle_barrier_certificate is robotarium.create_uni_barrier_certificate


def test_obstacles_are_two_by_m_or_refused_and_keep_a_lone_robot_off(client: Client) -> None:
    cert = robotarium.create_uni_barrier_certificate_with_boundary(client=client)
    # One robot at the origin heading +x at full speed, an obstacle point
    # 0.25 m ahead: inside the reach of one period, so the certificate brakes.
    x = np.array([[0.0], [0.0], [0.0]])
    dxu = np.array([[0.2], [0.0]])
    ahead = np.array([[0.25], [0.0]])
    braked = cert(dxu, x, ahead)
    assert 0.0 <= braked[0, 0] < 0.02, braked
    # Two robots side by side and three obstacle points as 3 x 2 (rows, not
    # columns): refused, as the Robotarium refuses it, never read row-major.
    x2 = np.array([[0.0, 0.0], [0.0, 0.5], [0.0, 0.0]])
    three = np.array([[0.25, 0.0], [1.0, 0.8], [-1.0, 0.8]])
    with pytest.raises(ValueError, match="2 x M"):
        cert(np.array([[0.2, 0.2], [0.0, 0.0]]), x2, three)
    # The same points as 2 x 3 brake the robot they are ahead of.
    out = cert(np.array([[0.2, 0.2], [0.0, 0.0]]), x2, three.T)
    assert out[0, 0] < 0.02 and out[0, 1] > 0.1, out


def test_parameters_are_checked_when_the_certificate_is_created() -> None:
    for bad in [dict(projection_distance=0.0), dict(projection_distance=-0.05), dict(barrier_gain=0.0),
                dict(velocity_magnitude_limit=0.0), dict(safety_radius=-0.1)]:
        with pytest.raises(ValueError, match=next(iter(bad))):
            robotarium.create_uni_barrier_certificate(**bad)  # type: ignore[arg-type]
    with pytest.raises(ValueError, match="magnitude_limit"):
        robotarium.create_si_barrier_certificate(magnitude_limit=float("nan"))
    with pytest.raises(ValueError, match="speed_limit"):
        robotarium.create_si_barrier_certificate_with_boundary(speed_limit="square")


def test_a_nan_in_the_state_is_refused_before_it_is_sent(client: Client) -> None:
    cert = robotarium.create_si_barrier_certificate(client=client)
    x = np.array([[0.0, float("nan")], [0.0, 0.0]])
    with pytest.raises(ValueError, match="finite"):
        cert(np.zeros((2, 2)), x)
    with pytest.raises(ValueError, match="2 x N or 3 x N"):
        cert(np.zeros((2, 2)), np.zeros((2, 3)))


def test_an_unreachable_server_is_named_with_how_to_set_it() -> None:
    import socket

    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        port = s.getsockname()[1]
    # Nothing listens on the port now.
    url = f"http://127.0.0.1:{port}"
    from connctl import ConnctlError, Unreachable

    cert = robotarium.create_si_barrier_certificate(client=Client(url, retries=1))
    with pytest.raises(Unreachable, match="CONNCTL_URL") as e:
        cert(np.zeros((2, 2)), np.array([[0.0, 1.0], [0.0, 0.0]]))
    assert url in str(e.value) and isinstance(e.value, ConnctlError)


def test_a_star_import_brings_only_the_certificates() -> None:
    names: dict[str, Any] = {}
    exec("from connctl.robotarium import *", names)
    assert "os" not in names and "Client" not in names and "np" not in names
    assert "create_uni_barrier_certificate_with_boundary" in names


def test_a_robotarium_script_runs_in_the_robotariums_simulator_with_only_the_import_changed(base_url: str) -> None:
    # examples/python/robotarium_crossing.py: ten robots cross to their
    # antipodes in rps's own simulator (PyPI's robotarium-python-simulator,
    # headless), the certificate imported from connctl.robotarium. The
    # simulator's own checks count collisions and boundary exits.
    import json
    import pathlib
    import subprocess
    import sys

    script = pathlib.Path(__file__).resolve().parents[3] / "examples" / "python" / "robotarium_crossing.py"

    def run(certificate: str) -> dict[str, Any]:
        out = subprocess.run([sys.executable, str(script), "--certificate", certificate], check=True,
                             capture_output=True, text=True, timeout=300,
                             env={**os.environ, "CONNCTL_URL": base_url, "MPLBACKEND": "Agg"})
        doc: dict[str, Any] = json.loads(out.stdout.strip().splitlines()[-1])
        return doc

    filtered = run("connctl")
    assert "collision" not in filtered["errors"] and "boundary" not in filtered["errors"], filtered
    assert filtered["farthest_from_goal"] < 0.05, filtered
    # The whole controller through one control session: the same checks.
    session = run("session")
    assert "collision" not in session["errors"] and "boundary" not in session["errors"], session
    assert session["farthest_from_goal"] < 0.05, session
    # The same crossing unfiltered collides: the check can fail.
    assert run("none")["errors"].get("collision", 0) > 0
