"""The client's own cost per call, two ways in the same run: the wall time
of a call minus the server's handling time (its Server-Timing header; this
also holds the loopback and the server's socket work outside the handler),
and the CPU time of the calling thread (the client's own work alone).

    python bench/latency.py [BASE_URL] [--calls K] [--markdown]

Starts nothing: point it at a running server (``make run``). Prints p50 and
p99 of the server's time, the wall time and the client's overhead for
``control/step`` (a filtered consensus), the same step as a session tick
(the server's time from the tick's ``server_us``) and ``safe-velocity`` at
N = 10, 20 and 50.
"""

from __future__ import annotations

import argparse
import time

import numpy as np

from connctl import Client


def team(n: int, seed: int) -> tuple[np.ndarray, np.ndarray]:
    rng = np.random.default_rng(seed)
    side = 0.35 * np.sqrt(n)
    x = np.array([[0.35 * (i % int(np.sqrt(n) + 1)), 0.35 * (i // int(np.sqrt(n) + 1))] for i in range(n)])
    x += rng.uniform(-0.05, 0.05, size=x.shape)
    u = rng.uniform(-0.2, 0.2, size=(n, 2))
    del side
    return x, u


def measure(call, k: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Wall time, the server's time (what ``call`` returns) and the client
    thread's CPU time per call (ms)."""
    for _ in range(50):
        call()
    wall, server, cpu = np.empty(k), np.empty(k), np.empty(k)
    for i in range(k):
        c0 = time.thread_time_ns()
        t0 = time.perf_counter_ns()
        server[i] = call()
        wall[i] = (time.perf_counter_ns() - t0) / 1e6
        cpu[i] = (time.thread_time_ns() - c0) / 1e6
    return wall, server, cpu


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("base_url", nargs="?", default="http://127.0.0.1:8080")
    ap.add_argument("--calls", type=int, default=2000)
    ap.add_argument("--markdown", action="store_true")
    a = ap.parse_args()
    rows = []
    with Client(a.base_url) as c:
        for n in (10, 20, 50):
            x, u = team(n, n)
            scene = dict(graph={"communication_radius": 0.6}, filter={"safety_distance": 0.15}, u_max=0.2)
            session = c.session("consensus", **scene)

            def timed(call):
                def run() -> float:
                    call()
                    return c.last_server_ms or 0.0
                return run

            cases = {
                "control/step": timed(lambda: c.step(law="consensus", positions=x, **scene)),
                "session tick": lambda: session.tick(positions=x).raw["server_us"] / 1e3,
                "safe-velocity": timed(lambda: c.safe_velocity(positions=x, nominal=u, u_max=0.2)),
            }
            for name, call in cases.items():
                wall, server, cpu = measure(call, a.calls)
                over = wall - server
                rows.append((name, n, np.percentile(server, 50), np.percentile(wall, 50),
                             np.percentile(over, 50), np.percentile(over, 99),
                             np.percentile(cpu, 50), np.percentile(cpu, 99)))
            session.close()
    if a.markdown:
        print("| call | N | server p50 (ms) | wall p50 (ms) | wall - server p50 / p99 (ms) | client CPU p50 / p99 (ms) |")
        print("| --- | --- | --- | --- | --- | --- |")
        for r in rows:
            print(f"| {r[0]} | {r[1]} | {r[2]:.3f} | {r[3]:.3f} | {r[4]:.3f} / {r[5]:.3f} | {r[6]:.3f} / {r[7]:.3f} |")
    else:
        for r in rows:
            print(f"{r[0]:14s} N={r[1]:3d} server {r[2]:.3f} ms  wall {r[3]:.3f} ms  "
                  f"wall-server p50 {r[4]:.3f} p99 {r[5]:.3f}  client cpu p50 {r[6]:.3f} p99 {r[7]:.3f} ms")


if __name__ == "__main__":
    main()
