"""Times the tools connctl's users would otherwise reach for on the instances
`examples/peers.rs` wrote (with connctl's own times, measured in the same
`make bench` run), and prints markdown tables: both times, the ratio, and
how far each answer is from the other.

    python benches/peers/compare.py target/peers/instances.json
"""

import json
import multiprocessing
import sys
import time

import clarabel
import cvxopt
import cvxpy as cp
import networkx as nx
import numpy as np
import pyrigi
import scipy.sparse as sp
import scipy.sparse.linalg as spla


def best(reps, f):
    """Best wall time of `reps` runs (s) and the last result."""
    t_best, out = float("inf"), None
    for _ in range(reps):
        t = time.perf_counter()
        out = f()
        t_best = min(t_best, time.perf_counter() - t)
    return t_best, out


def laplacian(n, edges, dense):
    e = np.asarray(edges, dtype=np.int64).reshape(-1, 2)
    a = sp.coo_matrix((np.ones(len(e)), (e[:, 0], e[:, 1])), shape=(n, n))
    a = (a + a.T).tocsr()
    lap = sp.diags(np.asarray(a.sum(axis=1)).ravel()) - a
    return lap.toarray() if dense else lap.tocsc()


def row(*cells):
    return "| " + " | ".join(str(c) for c in cells) + " |"


def ms(t):
    return f"{t * 1e3:.3g} ms" if t < 1 else f"{t:.3g} s"


def capped(seconds, f, *args):
    """Runs f(*args) in a forked child: (wall time, result), or (None, None)
    when it has not finished within `seconds` (reported as "> cap")."""
    ctx = multiprocessing.get_context("fork")
    with ctx.Pool(1) as pool:
        t = time.perf_counter()
        job = pool.apply_async(f, args)
        try:
            out = job.get(timeout=seconds)
        except multiprocessing.TimeoutError:
            pool.terminate()
            return None, None
        return time.perf_counter() - t, out


def nx_graph(g):
    G = nx.Graph()
    G.add_nodes_from(range(g["n"]))
    G.add_edges_from(map(tuple, g["edges"]))
    return G


def nx_lambda2(G, method):
    return float(nx.algebraic_connectivity(G, method=method, seed=1))


def nx_fiedler(G, method):
    return np.asarray(nx.fiedler_vector(G, method=method, seed=1))


NX_METHODS = ["tracemin_pcg", "tracemin_lu", "lanczos", "lobpcg"]
NX_CAP = 30.0


def spectra(items):
    print("## Laplacian spectra\n")
    print("connctl's dense rows run LAPACK single-threaded (the server's default: it runs one solve per")
    print("core) and with both cores (`CONNCTL_LAPACK_THREADS=2`); numpy uses both cores. The default")
    print("answer is every eigenvalue plus the Fiedler vector; numpy's `eigvalsh` gives the eigenvalues only.\n")
    print(row("instance", "connctl 1 thread", "connctl 2 threads", "peer", "peer time",
              "peer / connctl (1 thread)", "peer / connctl (2 threads)", "max difference"))
    print(row(*["---"] * 8))
    http_rows = []
    for it in items:
        g = it["graph"]
        if it["kind"] in ("dense_spectrum", "default_spectrum"):
            lap = laplacian(g["n"], g["edges"], True)
            vectors = it["kind"] == "dense_spectrum"
            solve = (lambda: np.linalg.eigh(lap)[0]) if vectors else (lambda: np.linalg.eigvalsh(lap))
            t, vals = best(3 if g["n"] > 500 else 7, solve)
            diff = np.max(np.abs(np.sort(vals) - np.asarray(it["eigenvalues"])))
            what = "all eigenpairs" if vectors else "eigenvalues + Fiedler vector"
            peer = "numpy eigh" if vectors else "numpy eigvalsh (values only)"
            print(row(f"{what}, n = {g['n']}", ms(it["seconds"]), ms(it["seconds_threads"]), peer, ms(t),
                      f"{t / it['seconds']:.2f}", f"{t / it['seconds_threads']:.2f}", f"{diff:.1e} (eigenvalues)"))
            if not vectors:
                http_rows.append((g["n"], it["seconds_http"], t))
        else:
            lap = laplacian(g["n"], g["edges"], False)
            # Shift-invert about a small negative sigma: L - sigma I is positive definite.
            t, (vals, _) = best(1, lambda: spla.eigsh(lap, k=2, sigma=-1e-3, which="LM"))
            l2 = float(np.sort(vals)[1])
            rel = abs(l2 - it["lambda2"]) / it["lambda2"]
            print(row(f"lambda_2 only, n = {g['n']}", ms(it["seconds"]), "", "scipy eigsh shift-invert (SuperLU)",
                      ms(t), f"{t / it['seconds']:.2f}", "", f"{rel:.1e} (relative lambda_2)"))
    print()
    print("The default answer over loopback HTTP (JSON both ways, the server in its default configuration)")
    print("against numpy's `eigvalsh` alone in process:\n")
    print(row("instance", "connctl over HTTP", "numpy eigvalsh in process", "numpy / connctl"))
    print(row(*["---"] * 4))
    for n, http, t in http_rows:
        print(row(f"n = {n}", ms(http), ms(t), f"{t / http:.2f}"))
    print()
    networkx_rows(items)


def networkx_rows(items):
    print(f"### NetworkX {nx.__version__}\n")
    print(f"Same instances; a method that has not finished in {NX_CAP:.0f} s is reported as \"> cap\".")
    print("lambda_2 is compared with connctl's; a Fiedler vector by its residual ||L v - lambda_2 v||.\n")
    print(row("instance", "connctl", "NetworkX call", "NetworkX time", "NetworkX / connctl", "difference"))
    print(row(*["---"] * 6))
    for it in items:
        g = it["graph"]
        if it["kind"] == "default_spectrum" and it["networkx"]:
            l2_ref, t_ref = it["eigenvalues"][1], it["seconds"]
            G = nx_graph(g)
            t, vals = best(1, lambda: nx.laplacian_spectrum(G))
            diff = np.max(np.abs(np.sort(vals) - np.asarray(it["eigenvalues"])))
            print(row(f"n = {g['n']}", ms(t_ref), "laplacian_spectrum", ms(t), f"{t / t_ref:.2f}",
                      f"{diff:.1e} (eigenvalues)"))
        elif it["kind"] == "sparse_lambda2":
            l2_ref, t_ref = it["lambda2"], it["seconds"]
            G = nx_graph(g)
        else:
            continue
        lap = laplacian(g["n"], g["edges"], False)
        for method in NX_METHODS:
            for name, f in (("algebraic_connectivity", nx_lambda2), ("fiedler_vector", nx_fiedler)):
                t, out = capped(NX_CAP, f, G, method)
                if t is None:
                    print(row(f"n = {g['n']}", ms(t_ref), f"{name}({method})", f"> {NX_CAP:.0f} s", "", ""))
                    continue
                if name == "algebraic_connectivity":
                    diff = f"{abs(out - l2_ref) / l2_ref:.1e} (relative lambda_2)"
                else:
                    v = out / np.linalg.norm(out)
                    diff = f"{np.linalg.norm(lap @ v - l2_ref * v):.1e} (residual)"
                print(row(f"n = {g['n']}", ms(t_ref), f"{name}({method})", ms(t), f"{t / t_ref:.1f}", diff))
    print()


def rigidity(items):
    print("## Generic rigidity in the plane\n")
    print(row("instance", "connctl (pebble game)", "PyRigi is_rigid", "peer / connctl", "same answer"))
    print(row(*["---"] * 5))
    for it in items:
        g = it["graph"]
        graph = pyrigi.Graph([tuple(e) for e in g["edges"]])
        reps = 1 if g["n"] > 500 else 3
        t, rigid = best(reps, lambda: graph.is_rigid(dim=2))
        print(row(f"{it['family']}, n = {g['n']}, m = {len(g['edges'])}", ms(it["seconds"]), ms(t),
                  f"{t / it['seconds']:.0f}", "yes" if bool(rigid) == it["rigid"] else f"NO ({rigid} vs {it['rigid']})"))
    print()


def qp_data(it):
    """The safe-velocity QP of the instance with every pair and obstacle row
    (the Robotarium's formulation) and the exact second-order-cone speed limit."""
    x = np.asarray(it["positions"])
    u0 = np.asarray(it["nominal"]).ravel()
    n, ds, gamma, umax = len(x), it["safety_distance"], it["gamma"], it["u_max"]
    rows, rhs = [], []
    for i in range(n):
        for j in range(i + 1, n):
            d = x[i] - x[j]
            g = np.zeros(2 * n)
            g[2 * i:2 * i + 2], g[2 * j:2 * j + 2] = -2 * d, 2 * d
            rows.append(g)
            rhs.append(gamma * (d @ d - ds * ds) ** 3)
    for o in it["obstacles"]:
        c, r = np.asarray(o["center"]), o["radius"]
        for i in range(n):
            d = x[i] - c
            g = np.zeros(2 * n)
            g[2 * i:2 * i + 2] = -2 * d
            rows.append(g)
            rhs.append(gamma * (d @ d - (r + ds / 2) ** 2) ** 3)
    return n, u0, np.asarray(rows), np.asarray(rhs), umax


def speed_cones(n, umax):
    """Rows of the cones (u_max, u_i) in SOC(3), as s = h - G u."""
    blocks, h = [], []
    for i in range(n):
        g = np.zeros((3, 2 * n))
        g[1, 2 * i], g[2, 2 * i + 1] = -1.0, -1.0
        blocks.append(g)
        h.append(np.array([umax, 0.0, 0.0]))
    return blocks, h


def cvxopt_certificate(it):
    """A Robotarium-style certificate: cvxopt with the Robotarium's loose tolerances."""
    n, u0, g_lin, h_lin, umax = qp_data(it)
    g_soc, h_soc = speed_cones(n, umax)
    G = cvxopt.matrix(np.vstack([g_lin] + g_soc))
    h = cvxopt.matrix(np.concatenate([h_lin] + h_soc))
    dims = {"l": len(h_lin), "q": [3] * n, "s": []}
    opts = {"show_progress": False, "reltol": 1e-2, "feastol": 1e-2, "abstol": 1e-2, "maxiters": 50}
    sol = cvxopt.solvers.coneqp(cvxopt.matrix(2.0 * np.eye(2 * n)), cvxopt.matrix(-2.0 * u0), G, h, dims, options=opts)
    return np.asarray(sol["x"]).ravel()


def clarabel_python(it):
    n, u0, g_lin, h_lin, umax = qp_data(it)
    g_soc, h_soc = speed_cones(n, umax)
    A = sp.csc_matrix(np.vstack([g_lin] + g_soc))
    h = [h_lin] + h_soc
    P = sp.triu(sp.csc_matrix(2.0 * np.eye(2 * n))).tocsc()
    cones = [clarabel.NonnegativeConeT(len(h_lin))] + [clarabel.SecondOrderConeT(3)] * n
    settings = clarabel.DefaultSettings()
    settings.verbose = False
    solver = clarabel.DefaultSolver(P, -2.0 * u0, A, np.concatenate(h), cones, settings)
    return np.asarray(solver.solve().x)


def qps(items):
    print("## Safe-velocity QP (all pairs and obstacles, second-order-cone speed limit)\n")
    print(row("instance", "connctl", "peer", "peer time", "peer / connctl", "largest difference per agent (m/s)"))
    print(row(*["---"] * 6))
    for it in items:
        mine = np.asarray(it["controls"]).ravel()
        for name, f in [("cvxopt, Robotarium tolerances (1e-2)", cvxopt_certificate),
                        ("clarabel via Python", clarabel_python)]:
            t, u = best(5, lambda: f(it))
            err = np.max(np.linalg.norm((u - mine).reshape(-1, 2), axis=1))
            print(row(f"n = {it['n']}", ms(it["seconds"]), name, ms(t), f"{t / it['seconds']:.1f}", f"{err:.1e}"))
    print()


def sdps(items):
    print("## lambda_2-maximising edge weights (SDP)\n")
    print(row("instance", "connctl", "CVXPY + clarabel (total / solver)", "peer / connctl", "lambda_2 difference"))
    print(row(*["---"] * 5))
    for it in items:
        g = it["graph"]
        n, e = g["n"], np.asarray(g["edges"])
        B = np.zeros((len(e), n))
        B[np.arange(len(e)), e[:, 0]], B[np.arange(len(e)), e[:, 1]] = 1.0, -1.0
        P = np.linalg.qr(np.hstack([np.ones((n, 1)), np.eye(n)[:, : n - 1]]))[0][:, 1:]

        def solve():
            w = cp.Variable(len(e), nonneg=True)
            lap = B.T @ cp.diag(w) @ B
            prob = cp.Problem(cp.Maximize(cp.lambda_min(P.T @ lap @ P)), [cp.sum(w) == 1])
            prob.solve(solver=cp.CLARABEL)
            return prob

        t, prob = best(3, solve)
        solver_t = prob.solver_stats.solve_time or float("nan")
        diff = abs(prob.value - it["lambda2"])
        print(row(f"n = {n}, m = {len(e)}", ms(it["seconds"]), f"{ms(t)} / {ms(solver_t)}",
                  f"{t / it['seconds']:.1f}", f"{diff:.1e}"))
    print()


def main():
    items = json.load(open(sys.argv[1]))
    by = lambda *kinds: [it for it in items if it["kind"] in kinds]
    spectra(by("dense_spectrum", "default_spectrum", "sparse_lambda2"))
    rigidity(by("rigidity"))
    qps(by("safe_velocity"))
    sdps(by("edge_weights"))


if __name__ == "__main__":
    main()
