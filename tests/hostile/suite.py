#!/usr/bin/env python3
"""The hostile-input suite: plausible requests for a large team, two at a time.

Starts one connctl server with the default configuration on a free loopback
port and sends each class of request twice concurrently. For each class it
records the statuses, the slowest answer, the server's peak RSS (VmHWM,
reset before each class through /proc/PID/clear_refs), whether the server's
CPU time stops growing once the answers are in (no work left running after
a 504), and how long a small request sent right after takes; /healthz is
probed every 100 ms throughout. Then each class runs once more beside the
next one in the list while a busy loop holds every core: every class in two
different pairs, on a machine slower than the one its rates were written on.

It fails when the server dies, answers a 5xx other than 503/504, answers
later than the request timeout plus 1 s, stays busy after answering, peaks
above 1 GiB, or keeps a small request waiting more than 1 s. Then it checks
that SIGTERM ends the server within its drain time while heavy work runs.

Usage: suite.py BINARY [--markdown FILE]
"""

import http.client
import json
import os
import random
import signal
import socket
import subprocess
import sys
import threading
import time

GIB = 1 << 30
TIMEOUT_S = 10.0  # the default request timeout
HEALTHZ_S = 0.1  # the slowest /healthz answer allowed while a class runs
# With a busy loop on every core the scheduler shares each core between the
# loop and the server: the deadline still holds; /healthz gets this long.
BUSY_HEALTHZ_S = 0.5
DRAIN_S = 20.0  # the default drain time
CLK = os.sysconf("SC_CLK_TCK")


def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def proc_status(pid, key):
    with open(f"/proc/{pid}/status") as f:
        for line in f:
            if line.startswith(key + ":"):
                return int(line.split()[1]) * 1024
    raise KeyError(key)


def cpu_seconds(pid):
    with open(f"/proc/{pid}/stat") as f:
        fields = f.read().rsplit(")", 1)[1].split()
    return (int(fields[11]) + int(fields[12])) / CLK


def request(port, method, path, body=None, headers=None, timeout=10.0):
    """(status or an error name, seconds, body bytes) of one request."""
    conn = http.client.HTTPConnection("127.0.0.1", port, timeout=timeout)
    t0 = time.monotonic()
    try:
        conn.request(method, path, body, headers or {})
        r = conn.getresponse()
        data = r.read()
        return r.status, time.monotonic() - t0, data
    except (OSError, http.client.HTTPException) as e:
        return f"error: {e.__class__.__name__}", time.monotonic() - t0, b""
    finally:
        conn.close()


def post(port, path, body, timeout):
    return request(port, "POST", path, body, {"content-type": "application/json"}, timeout)


def uniform(rng, n, side, dim=2):
    return [[rng.uniform(0, side) for _ in range(dim)] for _ in range(n)]


def complete_edges(n):
    return [[i, j] for i in range(n) for j in range(i + 1, n)]


def classes():
    rng = random.Random(20261216)
    k2000 = complete_edges(2000)
    yield "crowd QP: 5000 agents in 3 m x 3 m, no u_max", "/v1/control/safe-velocity", {
        "positions": uniform(rng, 5000, 3.0),
        "nominal": [[0.1, 0.0]] * 5000,
    }
    yield "crowd QP at the admission edge: 560 agents, no u_max", "/v1/control/safe-velocity", {
        "positions": uniform(rng, 560, 3.0),
        "nominal": [[0.1, 0.0]] * 560,
    }
    yield "lambda2_max: 200 agents, radius 1 m in 5 m", "/v1/control/step", {
        "positions": uniform(rng, 200, 5.0),
        "law": "lambda2_max",
        "graph": {"communication_radius": 1.0},
    }
    # The benchmark's density: six neighbours on average within 1 m.
    side = (200 * 3.141592653589793 / 6) ** 0.5
    sparse200 = []
    while len(sparse200) < 200:
        p = [rng.uniform(0, side), rng.uniform(0, side)]
        if all((p[0] - q[0]) ** 2 + (p[1] - q[1]) ** 2 > 0.04 for q in sparse200):
            sparse200.append(p)
    yield "lambda2_max: 200 agents at six neighbours each", "/v1/control/step", {
        "positions": sparse200,
        "law": "lambda2_max",
        "graph": {"communication_radius": 1.0},
    }
    yield "edge weights of K2000 (2M edges)", "/v1/optimize/edge-weights", {
        "n": 2000,
        "edges": k2000,
    }
    yield "eigenvectors of K2000 (largest dense graph)", "/v1/graph/spectrum", {
        "n": 2000,
        "edges": k2000,
        "eigenvectors": True,
    }
    yield "Laplacian matrices of K1000", "/v1/graph/laplacian", {
        "n": 1000,
        "edges": complete_edges(1000),
    }
    pos3 = uniform(rng, 1000, 10.0, 3)
    yield "3-D rigidity at the dense cap (1000 nodes, positions)", "/v1/graph/rigidity", {
        "n": 1000,
        "dim": 3,
        "positions": pos3,
        "edges": [[i, i + 1] for i in range(999)],
        "max_length": 2.0,
    }
    # A random graph: a sparse Cholesky factor of it fills in almost densely.
    er = {(i, i + 1) for i in range(49_999)}
    while len(er) < 150_000:
        i, j = rng.randrange(50_000), rng.randrange(50_000)
        if i != j:
            er.add((min(i, j), max(i, j)))
    yield "sparse spectrum of a 50k-node random graph", "/v1/graph/spectrum", {
        "n": 50_000,
        "edges": sorted(er),
    }
    yield "3-D generic rigidity at its cap (5000 nodes, 60k edges)", "/v1/graph/rigidity", {
        "n": 5000,
        "dim": 3,
        "edges": [[i, (i + k) % 5000] for i in range(5000) for k in range(1, 13)],
    }
    yield "3-D rigidity of K1000 at positions (500k edges)", "/v1/graph/rigidity", {
        "n": 1000,
        "dim": 3,
        "positions": pos3,
        "edges": complete_edges(1000),
    }
    yield "generic rigidity, 2000-node path (all-pairs cap)", "/v1/graph/rigidity", {
        "n": 2000,
        "edges": [[i, i + 1] for i in range(1999)],
    }
    yield "heaviest law at the agent limit (lambda2_barrier, 5000)", "/v1/control/step", {
        "positions": uniform(rng, 5000, 50.0),
        "law": "lambda2_barrier",
        "goal": [60.0, 60.0],
        "graph": {"communication_radius": 2.0},
    }
    yield "connectivity_potential at its cap (2000 agents)", "/v1/control/step", {
        "positions": uniform(rng, 2000, 20.0),
        "law": "connectivity_potential",
        "graph": {"communication_radius": 1.5},
    }
    yield "simulation: 5000 agents, 100000 periods", "/v1/simulate", {
        "scenario": {
            "initial": {"kind": "random", "n": 5000, "min": [0, 0], "max": [50, 50]},
            "law": "consensus",
            "graph": {"communication_radius": 2.0},
            "horizon": 5000.0,
            "dt": 0.05,
        }
    }
    yield "compare: 1000 agents, 4 laws, long horizon", "/v1/compare", {
        "scenario": {
            "initial": {"kind": "random", "n": 1000, "min": [0, 0], "max": [30, 30]},
            "graph": {"communication_radius": 2.0},
            "goal": [40, 40],
            "horizon": 500.0,
            "dt": 0.05,
        },
        "laws": ["consensus", "goal", "hybrid_links", "lambda2_barrier"],
    }
    # Issue 28: the paths no price covered.
    path300 = [[i, i + 1] for i in range(299)]
    yield "add-edges: 300-node path, every non-edge a candidate", "/v1/optimize/add-edges", {
        "n": 300,
        "edges": path300,
        "candidate_edges": [[i, j] for i in range(300) for j in range(i + 2, 300)],
        "k": 10,
    }
    yield "add-edges: 120-node path, every non-edge a candidate", "/v1/optimize/add-edges", {
        "n": 120,
        "edges": path300[:119],
        "candidate_edges": [[i, j] for i in range(120) for j in range(i + 2, 120)],
        "k": 10,
    }
    yield "edge weights of a 50k-node random graph, dual_embedding", "/v1/optimize/edge-weights", {
        "n": 50_000,
        "edges": sorted(er),
        "method": "dual_embedding",
    }
    yield "simulate: 5000 agents placed 0.0125 m apart in a unit square", "/v1/simulate", {
        "scenario": {
            "initial": {"kind": "random", "n": 5000, "min": [0, 0], "max": [1, 1], "min_separation": 0.0125},
            "law": "consensus",
            "horizon": 1.0,
            "dt": 0.05,
        }
    }
    yield "obstacle_repulsion: 5000 agents, 800k obstacles", "/v1/control/step", {
        "positions": uniform(rng, 5000, 50.0),
        "law": "obstacle_repulsion",
        "obstacles": [{"center": [round(rng.uniform(0, 50), 1), round(rng.uniform(0, 50), 1)], "radius": 0} for _ in range(800_000)],
    }
    yield "formation_distance: 5000 agents (the rigidity warning)", "/v1/control/step", {
        "positions": uniform(rng, 5000, 50.0),
        "law": "formation_distance",
        "formation": uniform(rng, 5000, 50.0),
        "graph": {"communication_radius": 2.0},
    }
    yield "simulate: 5000 agents, safety_distance 1000", "/v1/simulate", {
        "scenario": {
            "initial": {"kind": "random", "n": 5000, "min": [0, 0], "max": [50, 50]},
            "law": "consensus",
            "graph": {"communication_radius": 2.0},
            "safety_distance": 1000.0,
            "horizon": 10.0,
            "dt": 0.05,
        }
    }
    # Admitted at the pairs of its start; gathered, 12.5M pairs a period
    # (before the per-period price: 1.0 GB peak for one request, a 504 and
    # two more CPU-s after it).
    yield "simulate: 5000 agents gathering to one goal", "/v1/simulate", {
        "scenario": {
            "initial": {"kind": "random", "n": 5000, "min": [0, 0], "max": [40, 40]},
            "law": "goal",
            "goal": [20, 20],
            "graph": {"communication_radius": 1.0},
            "horizon": 30.0,
            "dt": 1.0,
        }
    }
    yield "connectivity_potential: 2000 agents, range 20 (complete graph)", "/v1/control/step", {
        "positions": uniform(rng, 2000, 20.0),
        "law": {"kind": "connectivity_potential", "range": 20.0},
    }
    big = {(i, i + 1) for i in range(99_999)}
    while len(big) < 2_000_000:
        i, j = rng.randrange(100_000), rng.randrange(100_000)
        if i != j:
            big.add((min(i, j), max(i, j)))
    big = sorted(big)
    yield "generic rigidity: 100k nodes, 2M edges", "/v1/graph/rigidity", {
        "n": 100_000,
        "edges": big,
    }
    yield "sparse spectrum: 100k nodes, 2M edges, 8 at once", "/v1/graph/spectrum", {
        "n": 100_000,
        "edges": big,
        "method": "sparse",
    }, 8
    pad = " " * (31 << 20)
    yield "safe-velocity: a 31 MiB body holding null, 4 at once", "/v1/control/safe-velocity", (
        '{"positions":[[0,0],[1,0]],"nominal":[[0.1,0],[-0.1,0]],"u_max":null,"x":"' + pad + '"}'
    ), 4
    terms = ",".join(['"consensus"'] * 1_500_000)
    yield "sum of 1.5M consensus terms (32 MiB)", "/v1/control/step", (
        '{"positions":[[0,0],[1,0]],"law":{"kind":"sum","terms":[' + terms + "]}}"
    )
    yield "simulate: horizon 1e9, dt 1e-300", "/v1/simulate", {
        "scenario": {
            "initial": {"kind": "random", "n": 10, "min": [0, 0], "max": [5, 5]},
            "law": "consensus",
            "horizon": 1e9,
            "dt": 1e-300,
        }
    }


SMALL = json.dumps({"positions": [[0, 0], [1, 0]], "nominal": [[0.1, 0], [-0.1, 0]]})


def small_request(port):
    status, dt, _ = post(port, "/v1/control/safe-velocity", SMALL, 5.0)
    return status, dt


def wait_ready(port, proc):
    for _ in range(200):
        if proc.poll() is not None:
            sys.exit("the server exited at start-up")
        try:
            c = http.client.HTTPConnection("127.0.0.1", port, timeout=1)
            c.request("GET", "/readyz")
            if c.getresponse().status == 200:
                return
        except OSError:
            time.sleep(0.05)
    sys.exit("the server did not become ready")


def start(binary, extra=None):
    port = free_port()
    env = {k: v for k, v in os.environ.items() if not k.startswith("CONNCTL_")}
    env.update(extra or {})
    env["RUST_LOG"] = env.get("RUST_LOG", "warn")
    proc = subprocess.Popen(
        [binary, "serve", "--bind", f"127.0.0.1:{port}"],
        env=env,
        stdout=subprocess.DEVNULL,
        stderr=subprocess.PIPE,
        text=True,
    )
    wait_ready(port, proc)
    return proc, port


def settled_cpu(pid):
    """CPU seconds the server burns over 0.5 s, sampled 1 s after the answers."""
    time.sleep(1.0)
    c0 = cpu_seconds(pid)
    time.sleep(0.5)
    return cpu_seconds(pid) - c0


def get(port, path, timeout):
    status, took, _ = request(port, "GET", path, timeout=timeout)
    return status, took


class Prober:
    """GET /healthz every 100 ms while a class runs; the slowest answer.

    The probes run in a process of their own: in a thread here they would
    wait for the GIL while the senders encode and decode bodies of tens of
    MiB, and time the client, not the server."""

    def __init__(self, port):
        self.proc = subprocess.Popen(
            [sys.executable, __file__, "--probe", str(port)],
            stdin=subprocess.PIPE,
            stdout=subprocess.PIPE,
            text=True,
        )
        # The first probe has answered before any request is sent.
        assert self.proc.stdout.readline().strip() == "probing"

    def done(self):
        out, _ = self.proc.communicate("", timeout=30)
        slowest, failed = json.loads(out)
        return slowest, failed


def probe(port):
    """The prober process: probes until stdin closes, then prints the
    slowest answer and the first failure as JSON."""
    stop = threading.Event()
    threading.Thread(target=lambda: (sys.stdin.read(), stop.set()), daemon=True).start()
    slowest, failed, first = 0.0, None, True
    while True:
        status, took = get(port, "/healthz", 5.0)
        slowest = max(slowest, took)
        if status != 200 and failed is None:
            failed = status
        if first:
            print("probing", flush=True)
            first = False
        if stop.wait(0.1):
            break
    print(json.dumps([slowest, failed]), flush=True)


def encoded(body):
    """The body as bytes, encoded once before any request is sent."""
    text = body if isinstance(body, str) else json.dumps(body, separators=(",", ":"))
    return text.encode()


def run_class(proc, port, name, path, body, copies=2):
    """`copies` of one class at once."""
    return run_requests(proc, port, name, [(path, encoded(body))] * copies)


def run_requests(proc, port, name, requests, healthz_limit=HEALTHZ_S, settle=True):
    """The requests at once, each a (path, encoded body): the row and its
    failures; `settle` holds the server to no CPU 1 s after the answers."""
    with open(f"/proc/{proc.pid}/clear_refs", "w") as f:
        f.write("5")
    results = [None] * len(requests)

    def one(i):
        results[i] = post(port, requests[i][0], requests[i][1], TIMEOUT_S + 30)

    threads = [threading.Thread(target=one, args=(i,)) for i in range(len(requests))]
    prober = Prober(port)
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    healthz_s, healthz_failed = prober.done()
    alive = proc.poll() is None
    peak = proc_status(proc.pid, "VmHWM") if alive else None
    busy = settled_cpu(proc.pid) if alive else None
    nxt = small_request(port) if alive else ("dead", None)
    detail = ""
    for status, _, payload in results:
        if status != 200 and payload:
            try:
                detail = json.loads(payload).get("detail", "")[:140]
            except ValueError:
                detail = payload[:140].decode(errors="replace")
    row = {
        "class": name,
        "status": [r[0] for r in results],
        "time_s": max(r[1] for r in results),
        "peak_mib": None if peak is None else peak / (1 << 20),
        "cpu_after_s": busy,
        "next_status": nxt[0],
        "next_s": nxt[1],
        "request_mib": sum(len(d) for _, d in requests) / (1 << 20),
        "healthz_s": healthz_s,
        "detail": detail,
    }
    failures = []
    if not alive:
        failures.append("the server died")
    for status, t, _ in results:
        if isinstance(status, str) or (status >= 500 and status not in (503, 504)):
            failures.append(f"status {status}")
        if t > TIMEOUT_S + 1.0:
            failures.append(f"answered after {t:.1f} s")
    if peak is not None and peak > GIB:
        failures.append(f"peak RSS {peak / (1 << 20):.0f} MiB")
    if settle and busy is not None and busy > 0.25:
        failures.append(f"still busy: {busy:.2f} CPU s in 0.5 s")
    if nxt[0] != 200 or nxt[1] is None or nxt[1] > 1.0:
        failures.append(f"next small request: {nxt}")
    if healthz_failed is not None or healthz_s > healthz_limit:
        failures.append(f"/healthz: slowest {healthz_s:.3f} s, failure {healthz_failed}")
    for (path, _), (status, _, payload) in zip(requests, results):
        if status == 200 and path == "/v1/optimize/edge-weights":
            doc = json.loads(payload)
            if not (doc.get("weights") and max(doc["weights"]) > 0 and (doc.get("lower_bound") or 0) > 0):
                failures.append(f"edge weights {doc.get('status')} without certified weights")
            row["detail"] = f"status {doc.get('status')}, lower bound {doc.get('lower_bound')}"
    row["failures"] = failures
    return row


LONG_RUN = json.dumps({
    "scenario": {
        "initial": {"kind": "random", "n": 2000, "min": [0, 0], "max": [40, 40]},
        "law": "hybrid_links",
        "graph": {"communication_radius": 2.0},
        "horizon": 2000.0,
    }
})


def sigterm_check(binary, env=None, path="/v1/simulate", body=LONG_RUN, copies=1):
    """SIGTERM 1 s into `copies` requests (a long simulation unless told
    otherwise): seconds to exit (None: it did not), and the log."""
    proc, port = start(binary, env)
    data = encoded(body)
    for _ in range(copies):
        threading.Thread(target=post, args=(port, path, data, 60), daemon=True).start()
    time.sleep(1.0)
    t0 = time.monotonic()
    proc.send_signal(signal.SIGTERM)
    try:
        proc.wait(timeout=DRAIN_S + 5)
        took = time.monotonic() - t0
    except subprocess.TimeoutExpired:
        proc.kill()
        proc.wait()
        took = None
    err = proc.stderr.read() if proc.stderr else ""
    return took, err


def raw(port, method, path, body=None, headers=None, timeout=10.0):
    status, _, data = request(port, method, path, body, headers, timeout)
    return status, data


def edge_checks(port):
    """The edges of the service: each a failure message, or nothing."""
    failures = []
    dup = '{"n":5,"edges":[[0,1]],"n":100000,"method":null}'
    status, _ = raw(port, "POST", "/v1/graph/spectrum", dup, {"content-type": "application/json"})
    if status != 422:
        failures.append(f"duplicate keys with a null answered {status}, not 422")
    status, _ = raw(port, "GET", "/healthz", headers={"Host": "rebound.example"})
    if status != 421:
        failures.append(f"a foreign Host answered {status}, not 421")
    before = len(raw(port, "GET", "/metrics")[1])
    for k in range(300):
        raw(port, f"X{k:04d}" + "M" * 4000, "/healthz")
    after = len(raw(port, "GET", "/metrics")[1])
    if after - before > 20_000:
        failures.append(f"/metrics grew {after - before} bytes for 300 invented methods")
    return failures


def sigterm_during(binary, name, path, body, copies=2):
    """SIGTERM 1 s into a class, with a 1 s drain timeout: seconds to exit."""
    took, _ = sigterm_check(binary, {"CONNCTL_DRAIN_TIMEOUT_MS": "1000"}, path, body, copies)
    return took


class Burners:
    """A busy loop per core, for the phase where every core is busy: the
    pre-checks must follow the machine's rate, not the one written down."""

    def __enter__(self):
        loop = "while True: pass"
        self.procs = [subprocess.Popen([sys.executable, "-c", loop]) for _ in range(os.cpu_count() or 1)]
        return self

    def __exit__(self, *_):
        for p in self.procs:
            p.kill()
            p.wait()


def mixed_pairs(proc, port, listed, only):
    """Each class with the next one (the last with the first), every core
    busy with a burner: every class runs in two different pairs."""
    rows = []
    with Burners():
        for k, (name, path, body, *_) in enumerate(listed):
            if only is not None and k != only:
                continue
            other, opath, obody, *_ = listed[(k + 1) % len(listed)]
            reqs = [(path, encoded(body)), (opath, encoded(obody))]
            # Every core busy: the answer by its deadline + 1 s, the next
            # request and the CPU stopping within 1 s of the answer are
            # held, /healthz within 0.5 s. The kernels that cannot poll
            # start only when they fit the time left at the rate this
            # machine shows under its present load (docs/bounded-work.md:
            # they once ran on 0.26 CPU-s past a 504 here).
            row = run_requests(proc, port, f"{name} + {other}", reqs, BUSY_HEALTHZ_S)
            rows.append(row)
            print(json.dumps(row), flush=True)
            if proc.poll() is not None:
                break
    return rows


def table_lines(rows):
    lines = [
        "| class | statuses | slowest (s) | peak RSS (MiB) | CPU after (s / 0.5 s) | next request | slowest /healthz (ms) |",
        "|---|---|---|---|---|---|---|",
    ]
    for r in rows:
        nxt = f"{r['next_status']} in {fmt(r['next_s'], '.3f')} s"
        lines.append(
            f"| {r['class']} | {' '.join(map(str, r['status']))} | {r['time_s']:.2f} | "
            f"{fmt(r['peak_mib'], '.0f')} | {fmt(r['cpu_after_s'], '.2f')} | {nxt} | {r['healthz_s'] * 1e3:.0f} |"
        )
    return lines


def fmt(v, spec):
    return "-" if v is None else format(v, spec)


def main():
    if sys.argv[1] == "--probe":
        probe(int(sys.argv[2]))
        return
    binary = sys.argv[1]
    md = sys.argv[sys.argv.index("--markdown") + 1] if "--markdown" in sys.argv else None
    only = int(sys.argv[sys.argv.index("--only") + 1]) if "--only" in sys.argv else None
    proc, port = start(binary)
    rows, pairs = [], []
    listed = list(classes())
    try:
        edges = edge_checks(port) if only is None else []
        for k, (name, path, body, *copies) in enumerate(listed):
            if only is not None and k != only:
                continue
            row = run_class(proc, port, name, path, body, *copies)
            # SIGTERM during the class too (a fresh server, 1 s drain timeout).
            took_k = sigterm_during(binary, name, path, body, *copies)
            row["sigterm_s"] = took_k
            if took_k is None or took_k > 3.0:
                row["failures"].append(f"SIGTERM during it: exit after {took_k}")
            rows.append(row)
            print(json.dumps(row), flush=True)
            if proc.poll() is not None:
                break
        if proc.poll() is None:
            pairs = mixed_pairs(proc, port, listed, only)
    finally:
        if proc.poll() is None:
            proc.kill()
        proc.wait()
    # The long-run SIGTERM checks run with --only too: a class iterated on
    # alone must still leave a server that drains.
    took, log = sigterm_check(binary)
    # A drain timeout shorter than the work: the process exits anyway and
    # names what it abandoned.
    short = {"CONNCTL_DRAIN_TIMEOUT_MS": "1000", "RUST_LOG": "connctl=info"}
    cut, cut_log = sigterm_check(binary, short)
    lines = table_lines(rows)
    lines += ["", f"Each class with the next one, a busy loop on each of the {os.cpu_count()} cores:", ""]
    lines += table_lines(pairs)
    rows = rows + pairs
    peak = max((r["peak_mib"] or 0) for r in rows)
    lines.append("")
    lines.append(f"Peak RSS across the suite: {peak:.0f} MiB (limit 1024).")
    lines.append(
        "SIGTERM during a long simulation: "
        + ("did not exit" if took is None else f"exited after {took:.2f} s")
        + f" (drain limit {DRAIN_S:.0f} s)."
    )
    lines.append(
        "SIGTERM with a 1 s drain timeout: "
        + ("did not exit" if cut is None else f"exited after {cut:.2f} s")
        + (", logging the abandoned request." if "abandoned" in cut_log else ", without naming what it abandoned.")
    )
    table = "\n".join(lines)
    print(table)
    for r in rows:
        if r["detail"]:
            print(f"  {r['class']}: {r['detail']}")
    abandoned = [l for l in cut_log.splitlines() if "abandon" in l]
    for l in abandoned:
        print("  log:", l[:200])
    if md:
        with open(md, "w") as f:
            f.write(table + "\n")
    failed = [(r["class"], r["failures"]) for r in rows if r["failures"]]
    if edges:
        failed.append(("the edges of the service", edges))
    if took is None or took > DRAIN_S + 2:
        failed.append(("SIGTERM", [f"exit after {took}"]))
    if cut is None or cut > 3.0 or "abandoned" not in cut_log:
        failed.append(("SIGTERM, 1 s drain timeout", [f"exit after {cut}", "log names the abandoned" if "abandoned" in cut_log else "no abandoned log line"]))
    if failed:
        for name, why in failed:
            print(f"FAIL {name}: {'; '.join(why)}")
        sys.exit(1)
    print("hostile suite: every class bounded")


if __name__ == "__main__":
    main()
