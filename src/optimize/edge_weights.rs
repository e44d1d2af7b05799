//! lambda_2-maximising edge weights (Boyd 2006, "Convex optimization of
//! graph Laplacian eigenvalues"):
//!
//! maximise t  s.t.  Q^T (L(w) - t I) Q PSD,  1^T w = budget (or c^T w <= budget),
//! 0 <= w <= w_max,
//!
//! where the columns of Q, q_l = e_{v_l} - e_{v_{l+1}} along a reverse
//! Cuthill-McKee order v, are a basis of the complement of 1. Any such basis
//! gives Q^T (L - tI) Q PSD <=> lambda_2(L) >= t; this one makes the block
//! banded (each edge touches 4 consecutive-ish rows, Q^T Q is tridiagonal),
//! so clarabel's chordal decomposition splits it into small cliques, and the
//! program has a strictly feasible point (uniform weights, t below their
//! lambda_2), unlike `L(w) - t (I - 11^T/n) PSD`, on which interior-point
//! solvers stall.

use std::time::Duration;

use clarabel::solver::{DefaultSolver, IPSolver, SupportedConeT};

use super::csc::Triplets;
use super::{RunInfo, Settings, SolveStatus};
use crate::deadline::Deadline;
use crate::graph::{ordering, Graph};
use crate::spectral;

#[derive(Debug, Clone, PartialEq)]
pub struct Problem {
    /// Candidate edges (undirected, validated); weights are chosen for these.
    pub graph: Graph,
    /// Total weight (or total cost, with `costs`). Default 1.
    pub budget: f64,
    /// Per-edge costs c: then c^T w <= budget instead of 1^T w = budget.
    pub costs: Option<Vec<f64>>,
    pub max_weight: Option<f64>,
}

#[derive(Debug, Clone, PartialEq)]
pub struct Outcome {
    pub weights: Option<Vec<f64>>,
    /// The SDP's t (lambda_2 certified by the solver).
    pub lambda2: Option<f64>,
    /// lambda_2 of L(w) from the spectral module.
    pub lambda2_check: Option<f64>,
    pub info: RunInfo,
    /// |primal - dual objective|.
    pub duality_gap: Option<f64>,
    /// Bandwidth of the PSD block after ordering.
    pub bandwidth: usize,
}

fn svec_index(r: usize, c: usize) -> usize {
    let (r, c) = if r <= c { (r, c) } else { (c, r) };
    c * (c + 1) / 2 + r
}

pub fn solve(p: &Problem, settings: &Settings, deadline: &Deadline) -> Outcome {
    let g = &p.graph;
    let (n, m) = (g.n(), g.m());
    let pos = ordering::reverse_cuthill_mckee(g);
    let bandwidth = ordering::bandwidth(g, &pos);
    let d = n - 1;
    let tvar = m;
    let nvar = m + 1;
    let mut a = Triplets::new(0, nvar);
    let mut b = Vec::new();
    let mut cones = Vec::new();
    // Budget.
    a.set_rows(1);
    match &p.costs {
        Some(c) => {
            for (k, &ck) in c.iter().enumerate() {
                a.push(0, k, ck);
            }
            cones.push(SupportedConeT::NonnegativeConeT(1));
        }
        None => {
            for k in 0..m {
                a.push(0, k, 1.0);
            }
            cones.push(SupportedConeT::ZeroConeT(1));
        }
    }
    b.push(p.budget);
    // Bounds: -w <= 0 and w <= w_max.
    let bounds = m * if p.max_weight.is_some() { 2 } else { 1 };
    let base = a.rows();
    a.set_rows(base + bounds);
    for k in 0..m {
        a.push(base + k, k, -1.0);
        b.push(0.0);
    }
    if let Some(wmax) = p.max_weight {
        for k in 0..m {
            a.push(base + m + k, k, 1.0);
            b.push(wmax);
        }
    }
    cones.push(SupportedConeT::NonnegativeConeT(bounds));
    // PSD block: s = svec(M), M = sum_k w_k u_k u_k^T - t Q^T Q, so A = -svec(coefficients).
    let base = a.rows();
    a.set_rows(base + d * (d + 1) / 2);
    let scale = |r: usize, c: usize| {
        if r == c {
            1.0
        } else {
            std::f64::consts::SQRT_2
        }
    };
    for (k, &[i, j]) in g.edges().iter().enumerate() {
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
        for &(r, x) in &u {
            for &(c, y) in &u {
                if r <= c {
                    a.push(base + svec_index(r, c), k, -x * y * scale(r, c));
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
    b.extend(std::iter::repeat_n(0.0, d * (d + 1) / 2));
    cones.push(SupportedConeT::PSDTriangleConeT(d));
    let mut q = vec![0.0; nvar];
    q[tvar] = -1.0;
    let pm = Triplets::new(nvar, nvar).into_csc();
    let am = a.into_csc();
    let mut s = settings.clarabel();
    if let Some(r) = deadline.remaining() {
        s.time_limit = s.time_limit.min(r.as_secs_f64().max(1e-6));
    }
    let fail = |status| Outcome {
        weights: None,
        lambda2: None,
        lambda2_check: None,
        info: RunInfo {
            status,
            iterations: 0,
            solve_time: Duration::ZERO,
            objective: f64::NAN,
            objective_dual: f64::NAN,
        },
        duality_gap: None,
        bandwidth,
    };
    let Ok(mut solver) = DefaultSolver::new(&pm, &q, &am, &b, &cones, s) else {
        return fail(SolveStatus::NumericalError);
    };
    solver.solve();
    let sol = &solver.solution;
    let info = RunInfo {
        status: SolveStatus::from_clarabel(sol.status),
        iterations: sol.iterations,
        solve_time: Duration::from_secs_f64(sol.solve_time.max(0.0)),
        objective: -sol.obj_val,
        objective_dual: -sol.obj_val_dual,
    };
    if !info.status.has_solution() || sol.x.iter().any(|x| !x.is_finite()) {
        return Outcome {
            info,
            ..fail(info.status)
        };
    }
    let weights: Vec<f64> = sol.x[..m].iter().map(|w| w.max(0.0)).collect();
    let check = g
        .with_weights(weights.iter().map(|w| w.max(f64::MIN_POSITIVE)).collect())
        .ok()
        .and_then(|gw| spectral::fiedler(&gw, deadline).ok())
        .map(|f| f.lambda2);
    Outcome {
        lambda2: Some(sol.x[tvar]),
        lambda2_check: check,
        duality_gap: Some((sol.obj_val - sol.obj_val_dual).abs()),
        weights: Some(weights),
        info,
        bandwidth,
    }
}
