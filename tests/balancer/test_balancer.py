"""connctl behind HAProxy: any replica answers the next step of a stateful
law, a killed or drained replica loses no step, overload passes through as
503 + Retry-After, and tokens hold over TLS. Bounded: a few thousand
requests on loopback."""

from __future__ import annotations

import json
import os
import signal
import ssl
import subprocess
import threading
import time
import urllib.error
import urllib.request
from typing import Any

import numpy as np

from connctl import Client, Stepper
from conftest import ROOT, Replicas

REPORT = ROOT / "target" / "balancer" / "report.md"


def team(seed: int, n: int = 8) -> np.ndarray:
    rng = np.random.default_rng(seed)
    return np.c_[np.arange(n) * 0.45, rng.uniform(-0.1, 0.1, size=n)]


def run(stepper: Stepper, x: np.ndarray, steps: int, dt: float = 0.05, latencies: list[float] | None = None) -> np.ndarray:
    out = [x]
    for _ in range(steps):
        t0 = time.perf_counter()
        r = stepper(positions=x)
        if latencies is not None:
            latencies.append(time.perf_counter() - t0)
        assert r.controls is not None
        x = x + dt * r.controls
        out.append(x)
    return np.array(out)


LAWS: dict[str, dict[str, Any]] = {
    "hybrid_links": {"law": "hybrid_links", "graph": {"communication_radius": 0.6}},
    "lambda2_ascent": {"law": {"kind": "lambda2_ascent", "range": 0.8,
                               "nominal": {"kind": "goal", "mode": "leader", "leader": 0, "gain": 0.5}},
                       "goal": [4.0, 1.0]},
}


def assert_not_served_in_plain_http(port: int) -> None:
    """Plain http to a TLS port gets no HTTP answer at all: an error status
    (HTTPError, itself a URLError) is an answer, and fails as one."""
    try:
        urllib.request.urlopen(f"http://127.0.0.1:{port}/readyz", timeout=5)
    except urllib.error.HTTPError as e:
        raise AssertionError(f"plain http got HTTP {e.code} on the TLS port") from e
    except (urllib.error.URLError, ConnectionError, OSError):
        return
    raise AssertionError("plain http answered on the TLS port")


def requests_served(port: int) -> float:
    text = urllib.request.urlopen(f"http://127.0.0.1:{port}/metrics", timeout=5).read().decode()
    return sum(float(line.rsplit(" ", 1)[1]) for line in text.splitlines()
               if line.startswith("connctl_http_requests_total") and "/v1/control/step" in line)


def kill_and_drain_during(three: Replicas, loop: Any, loops: int, progress: list[int], steps: int) -> None:
    """Runs `loop(k)` for every k in threads; SIGKILLs replica 1 once every
    loop is a third through, SIGTERMs replica 2 at two thirds, and joins."""
    threads = [threading.Thread(target=loop, args=(k,)) for k in range(loops)]
    for t in threads:
        t.start()
    while min(progress) < steps // 3:
        time.sleep(0.01)
    os.kill(three.pid(1), signal.SIGKILL)
    while min(progress) < 2 * steps // 3:
        time.sleep(0.01)
    os.kill(three.pid(2), signal.SIGTERM)
    for t in threads:
        t.join(timeout=120)


def test_a_stateful_law_gives_the_same_trajectory_through_three_replicas(three: Replicas) -> None:
    for name, spec in LAWS.items():
        law = spec.pop("law") if "law" in spec else None
        spec = {**spec, "dt": 0.05}
        with Client(three.url) as lb, Client(f"http://127.0.0.1:{three.ports[0]}") as one:
            a = run(lb.stepper(law, **spec), team(1), 500)
            b = run(one.stepper(law, **spec), team(1), 500)
        assert np.array_equal(a, b), f"{name}: trajectories differ by {np.max(np.abs(a - b))}"
        LAWS[name]["law"] = law
    # Round robin: every replica served at least a fifth of the balanced steps.
    served = [requests_served(p) for p in three.ports]
    balanced = sum(served) - 1000  # the direct runs all went to replica 1
    assert min(served[1:]) >= 0.2 * balanced, served


def test_a_killed_and_a_drained_replica_lose_no_step(three: Replicas) -> None:
    loops, steps = 4, 240
    results: dict[int, np.ndarray] = {}
    latencies: list[list[float]] = [[] for _ in range(loops)]
    retries = [0] * loops
    progress = [0] * loops

    def loop(k: int) -> None:
        with Client(three.url, retries=20, max_retry_wait=30.0) as c:
            st = c.stepper("hybrid_links", graph={"communication_radius": 0.6}, dt=0.05)
            x, out = team(10 + k), []
            out.append(x)
            for i in range(steps):
                t0 = time.perf_counter()
                r = st(positions=x)
                latencies[k].append(time.perf_counter() - t0)
                assert r.controls is not None
                x = x + 0.05 * r.controls
                out.append(x)
                progress[k] = i
            results[k] = np.array(out)
            retries[k] = c.retried

    kill_and_drain_during(three, loop, loops, progress, steps)
    assert len(results) == loops, "a simulator loop did not finish"
    # Nothing lost or duplicated: each run equals the same run against the
    # surviving replica alone.
    with Client(f"http://127.0.0.1:{three.ports[2]}") as one:
        for k in range(loops):
            ref = run(one.stepper("hybrid_links", graph={"communication_radius": 0.6}, dt=0.05), team(10 + k), steps)
            assert np.array_equal(results[k], ref), k
    worst = max(max(lat) for lat in latencies)
    p50 = float(np.median(np.concatenate([np.array(lat) for lat in latencies])))
    REPORT.parent.mkdir(parents=True, exist_ok=True)
    with open(REPORT, "a") as f:
        f.write(f"failover: {loops} loops x {steps} steps, replica 1 SIGKILLed at 1/3, replica 2 SIGTERMed at 2/3: "
                f"0 steps lost, {sum(retries)} retries, step p50 {p50 * 1e3:.2f} ms, worst {worst * 1e3:.1f} ms\n")
    print(REPORT.read_text())


def test_overload_passes_through_as_503_with_retry_after_and_the_client_backs_off() -> None:
    r = Replicas("busy", 1, env={"CONNCTL_SOLVE_WORKERS": "1", "CONNCTL_MAX_PENDING": "1"})
    try:
        heavy = json.dumps({"n": 1200, "proximity": None, "edges": [[i, (i + 1) % 1200] for i in range(1200)],
                            "eigenvectors": True, "method": "dense"}).encode()
        statuses: list[int] = []
        retry_after: list[str] = []

        def flood() -> None:
            req = urllib.request.Request(r.url + "/v1/graph/spectrum", data=heavy, headers={"content-type": "application/json"})
            try:
                urllib.request.urlopen(req, timeout=60).read()
                statuses.append(200)
            except urllib.error.HTTPError as e:
                statuses.append(e.code)
                retry_after.append(e.headers.get("retry-after", ""))

        threads = [threading.Thread(target=flood) for _ in range(6)]
        for t in threads:
            t.start()
        time.sleep(0.05)
        # The client, meanwhile, backs off and gets its answer.
        with Client(r.url, retries=30, max_retry_wait=60.0) as c:
            s = c.spectrum(n=1200, edges=[[i, (i + 1) % 1200] for i in range(1200)], eigenvectors=True, method="dense")
            assert s.connected
            backed_off = c.retried
        for t in threads:
            t.join()
        assert 503 in statuses, statuses
        assert all(v == "1" for v in retry_after), retry_after
        assert backed_off > 0, "the client met the full budget and retried"
    finally:
        r.stop()


def test_tokens_hold_over_tls_at_the_balancer() -> None:
    cert = ROOT / "target" / "balancer" / "tls.pem"
    cert.parent.mkdir(parents=True, exist_ok=True)
    key = cert.with_suffix(".key")
    crt = cert.with_suffix(".crt")
    subprocess.run(["openssl", "req", "-x509", "-newkey", "rsa:2048", "-nodes", "-days", "1", "-subj", "/CN=127.0.0.1",
                    "-addext", "subjectAltName=IP:127.0.0.1", "-keyout", str(key), "-out", str(crt)],
                   check=True, capture_output=True)
    cert.write_text(crt.read_text() + key.read_text())
    token = "balancer-token-0123456789"
    r = Replicas("tls", 2, env={"CONNCTL_TOKENS": token}, tls=str(cert))
    try:
        ctx = ssl.create_default_context(cafile=str(crt))
        url = f"https://127.0.0.1:{r.port}/v1/graph/spectrum"
        body = json.dumps({"n": 2, "edges": [[0, 1]]}).encode()

        def post(auth: str | None, path: str = url) -> int:
            headers = {"content-type": "application/json", **({"authorization": auth} if auth else {})}
            try:
                return int(urllib.request.urlopen(urllib.request.Request(path, data=body, headers=headers), context=ctx, timeout=10).status)
            except urllib.error.HTTPError as e:
                assert e.headers.get_content_type() == "application/problem+json"
                return e.code

        assert post(None) == 401
        assert post("Bearer wrong-token-0000000000") == 403
        assert post(f"Bearer {token}") == 200
        assert post(f"Bearer {token}", url + f"?access_token={token}") == 401
        probe = urllib.request.urlopen(f"https://127.0.0.1:{r.port}/readyz", context=ctx, timeout=10)
        assert probe.status == 200
        assert_not_served_in_plain_http(r.port)
    finally:
        r.stop()


def swap_poses(k: int) -> np.ndarray:
    """examples/scenarios/unicycle_swap.json's start, each heading turned by k mrad."""
    doc = json.loads((ROOT / "examples" / "scenarios" / "unicycle_swap.json").read_text())
    x = np.array(doc["initial"]["poses"])
    x[:, 2] += 1e-3 * k
    return x


def drive(p: np.ndarray, u: np.ndarray, dt: float) -> np.ndarray:
    """One Euler step of unicycles under [v, omega]."""
    out = p.copy()
    out[:, 0] += dt * u[:, 0] * np.cos(p[:, 2])
    out[:, 1] += dt * u[:, 0] * np.sin(p[:, 2])
    out[:, 2] += dt * u[:, 1]
    return out


def test_sessions_through_the_balancer_survive_a_killed_and_a_drained_replica(three: Replicas) -> None:
    # Control sessions over WebSockets through HAProxy: replica 1 is
    # SIGKILLed at a third of the run, replica 2 SIGTERMed (its sessions
    # closed with 1001 after the drain) at two thirds. Each session opens
    # again through the balancer from its last state; its trajectory equals
    # the stateless steps' against the surviving replica alone. The scene is
    # the Robotarium crossing under hybrid_links, whose kept links change the
    # controls: a session resumed without its state, or a tick lost or run
    # twice, would drive a different crossing.
    loops, steps = 6, 240
    doc = json.loads((ROOT / "examples" / "scenarios" / "unicycle_swap.json").read_text())
    law = {"kind": "hybrid_links", "nominal": {"kind": "goal", "mode": "all"}}
    scene = {k: doc[k] for k in ("model", "goal", "filter", "graph", "dt")}
    dt = doc["dt"]
    results: dict[int, np.ndarray] = {}
    reopened = [0] * loops
    progress = [0] * loops
    errors: list[BaseException] = []

    def loop(k: int) -> None:
        try:
            with Client(three.url) as c, c.session(law, **scene) as s:
                s.retries = 20
                x = swap_poses(k)
                out = [x]
                for i in range(steps):
                    r = s.tick(poses=x)
                    assert r.controls is not None
                    x = drive(x, r.controls, dt)
                    out.append(x)
                    progress[k] = i
                    # A simulator ticking at about 200 Hz: the last third
                    # outlasts the drained replica's 300 ms drain delay.
                    time.sleep(0.005)
                results[k] = np.array(out)
                reopened[k] = s.reopened
        except BaseException as e:  # reported by the main thread
            errors.append(e)
            progress[k] = steps

    kill_and_drain_during(three, loop, loops, progress, steps)
    assert not errors, errors
    assert len(results) == loops, "a session loop did not finish"
    with Client(f"http://127.0.0.1:{three.ports[2]}") as one:
        for k in range(loops):
            st = one.stepper(law, **scene)
            x = swap_poses(k)
            ref = [x]
            for _ in range(steps):
                u = st(poses=x).controls
                assert u is not None
                x = drive(x, u, dt)
                ref.append(x)
            assert np.array_equal(results[k], np.array(ref)), k
    # Round robin put sessions on both replicas that went away.
    assert sum(reopened) >= 3, reopened
    REPORT.parent.mkdir(parents=True, exist_ok=True)
    with open(REPORT, "a") as f:
        f.write(f"session failover: {loops} sessions x {steps} ticks, replica 1 SIGKILLed at 1/3, replica 2 "
                f"SIGTERMed at 2/3: 0 ticks lost or repeated, {sum(reopened)} sessions reopened\n")
