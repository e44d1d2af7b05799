//! The PSD block shared by lambda_2 programs: svec(Q^T (L(x) - t I) Q) >= 0.
//!
//! Q's columns q_l = e_{v_l} - e_{v_{l+1}}, along a reverse Cuthill-McKee
//! order v, span the complement of 1, so Q^T (L - tI) Q PSD <=> lambda_2(L) >= t.
//! Each edge (i, j) contributes u u^T with u = Q^T (e_i - e_j), which has at
//! most four nonzeros (at pos(i) - 1, pos(i), pos(j) - 1, pos(j)), and Q^T Q
//! is tridiagonal: the block is banded with the graph's RCM bandwidth, which
//! clarabel's chordal decomposition exploits, and it has interior points
//! (unlike `L(w) - t (I - 11^T/n) PSD`, on which interior-point solvers stall).

use clarabel::solver::{DefaultSolver, SupportedConeT};

use super::csc::Triplets;
use super::{RunInfo, Settings};
use crate::deadline::Deadline;

/// Position of (r, c) in clarabel's svec (upper triangle, by columns).
pub(crate) fn svec_index(r: usize, c: usize) -> usize {
    let (r, c) = if r <= c { (r, c) } else { (c, r) };
    c * (c + 1) / 2 + r
}

/// svec's scale: sqrt 2 off the diagonal keeps the inner product.
pub(crate) fn scale(r: usize, c: usize) -> f64 {
    if r == c {
        1.0
    } else {
        std::f64::consts::SQRT_2
    }
}

/// u = Q^T (e_i - e_j) as (row, value) pairs.
fn edge_vector(pos: &[usize], d: usize, [i, j]: [usize; 2]) -> Vec<(usize, f64)> {
    let mut u: Vec<(usize, f64)> = Vec::with_capacity(4);
    let mut add = |l: Option<usize>, x: f64| {
        if let Some(l) = l.filter(|&l| l < d) {
            match u.iter_mut().find(|(ll, _)| *ll == l) {
                Some(e) => e.1 += x,
                None => u.push((l, x)),
            }
        }
    };
    add(Some(pos[i]), 1.0);
    add(pos[i].checked_sub(1), -1.0);
    add(Some(pos[j]), -1.0);
    add(pos[j].checked_sub(1), 1.0);
    u
}

/// Appends the PSD block rows for
/// M = sum_fixed w e e^T + sum_k x_{col_k} s_k e_k e_k^T - t Q^T Q
/// (as s = b - A x with s in the PSD triangle cone) and its cone.
pub fn push_block(
    a: &mut Triplets,
    b: &mut Vec<f64>,
    cones: &mut Vec<SupportedConeT<f64>>,
    pos: &[usize],
    variable: &[(usize, [usize; 2], f64)],
    fixed: &[([usize; 2], f64)],
    tvar: usize,
) {
    let d = pos.len() - 1;
    let base = a.rows();
    let len = d * (d + 1) / 2;
    a.set_rows(base + len);
    let start = b.len();
    b.extend(std::iter::repeat_n(0.0, len));
    for &(e, w) in fixed {
        let u = edge_vector(pos, d, e);
        for &(r, x) in &u {
            for &(c, y) in &u {
                if r <= c {
                    b[start + svec_index(r, c)] += w * x * y * scale(r, c);
                }
            }
        }
    }
    for &(col, e, s) in variable {
        let u = edge_vector(pos, d, e);
        for &(r, x) in &u {
            for &(c, y) in &u {
                if r <= c {
                    a.push(base + svec_index(r, c), col, -s * x * y * scale(r, c));
                }
            }
        }
    }
    for l in 0..d {
        a.push(base + svec_index(l, l), tvar, 2.0);
        if l + 1 < d {
            a.push(base + svec_index(l, l + 1), tvar, -std::f64::consts::SQRT_2);
        }
    }
    cones.push(SupportedConeT::PSDTriangleConeT(d));
}

/// Maximises x[tvar] subject to the assembled rows; returns the run and x.
pub fn maximize_t(
    a: Triplets,
    b: &[f64],
    cones: &[SupportedConeT<f64>],
    tvar: usize,
    settings: &Settings,
    deadline: &Deadline,
) -> (RunInfo, Vec<f64>) {
    maximize_t_regularized(a, b, cones, tvar, &[], settings, deadline)
}

/// [`maximize_t`] minus sum_k mu_k x_k^2 / 2 over `(k, mu_k)` pairs (a
/// proximal term that makes the maximiser unique).
pub fn maximize_t_regularized(
    a: Triplets,
    b: &[f64],
    cones: &[SupportedConeT<f64>],
    tvar: usize,
    quadratic: &[(usize, f64)],
    settings: &Settings,
    deadline: &Deadline,
) -> (RunInfo, Vec<f64>) {
    maximize_t_by(a, b, cones, tvar, quadratic, settings.clarabel(), deadline)
}

/// [`maximize_t_regularized`] with clarabel's settings given whole.
pub(crate) fn maximize_t_by(
    a: Triplets,
    b: &[f64],
    cones: &[SupportedConeT<f64>],
    tvar: usize,
    quadratic: &[(usize, f64)],
    mut s: clarabel::solver::DefaultSettings<f64>,
    deadline: &Deadline,
) -> (RunInfo, Vec<f64>) {
    let nvar = tvar + 1;
    let mut q = vec![0.0; nvar];
    q[tvar] = -1.0;
    let mut p = Triplets::new(nvar, nvar);
    for &(k, mu) in quadratic {
        p.push(k, k, mu);
    }
    let pm = p.into_csc();
    let am = a.into_csc();
    let began = std::time::Instant::now();
    if let Some(r) = deadline.remaining() {
        s.time_limit = s.time_limit.min(r.as_secs_f64().max(1e-6));
    }
    let end = super::pacing::end_of(began, s.time_limit);
    let Ok(mut solver) = DefaultSolver::new(&pm, &q, &am, b, cones, s) else {
        return (RunInfo::not_started(), Vec::new());
    };
    super::pacing::solve(&mut solver, end);
    let sol = &solver.solution;
    // The program minimises -t: report the objectives of the maximisation.
    let mut info = RunInfo::from_solution(sol);
    info.objective = -info.objective;
    info.objective_dual = -info.objective_dual;
    (info, sol.x.clone())
}

/// clarabel's own state beside the KKT system (settings, cone workspaces,
/// the equilibration and the iterates), measured as the floor of the
/// conformance suite's smallest SDPs.
const SOLVER_BASE: f64 = 4.0 * 1024.0 * 1024.0;

/// Bytes per (variable, svec row) pair: the factor's fill where each
/// variable's column meets the block (measured: without it, 741 candidate
/// edges on 40 nodes held 28 MiB against a 19 MiB estimate).
const COUPLING: f64 = 32.0;

/// What the PSD block of order `d` with RCM bandwidth `bandwidth` costs in
/// clarabel, with `vars` variables coupled through it (see
/// [`crate::cost`]). Chordal decomposition splits the banded block into
/// `d - b` cliques of order `b + 1` and merges overlapping ones; the
/// estimate is the cheaper of the split and the fully merged block (the
/// merge picks the cheaper too): KKT entries of svec(clique)^2 each, and a
/// factorisation of svec(clique)^3 / 3 flops per clique.
pub fn cost(d: usize, bandwidth: usize, vars: usize) -> crate::cost::Cost {
    let df = d as f64;
    let k = (bandwidth as f64 + 1.0).min(df);
    let sv = |m: f64| m * (m + 1.0) / 2.0;
    let cliques = (df - k + 1.0).max(1.0);
    // Merged overlapping cliques share their overlap: measured at n = 200,
    // the split model is 4.7x (b = 22: 213 MiB against 45 MiB) to 16x
    // (b = 35: 1.1 GiB against 71 MiB) above clarabel's peak, so it is
    // counted at a quarter; at b = 48 it then says 866 MiB where the solve
    // passed 1.1 GiB, still far over the per-request limit.
    const MERGE: f64 = 1.5;
    let split = (
        cliques * sv(k).powi(2) / MERGE,
        cliques * sv(k).powi(3) / 3.0 / MERGE,
    );
    let merged = (sv(df).powi(2), sv(df).powi(3) / 3.0);
    let (entries, flops) = if split.0 < merged.0 { split } else { merged };
    let v = vars as f64;
    // KKT block and its factor; every svec row of the block exists in A.
    // Dense PSD blocks factor at the dense rate: with it, the benchmark's
    // 200-agent step (b = 35, about 20 factorisations in 4.8 s) is
    // estimated at 0.27 s per factorisation.
    crate::cost::Cost::dense(
        SOLVER_BASE + 16.0 * entries + 256.0 * sv(df) + 16.0 * v * v + COUPLING * v * sv(df),
        flops,
    )
}
