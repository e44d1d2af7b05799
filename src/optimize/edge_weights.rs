//! lambda_2-maximising edge weights (Boyd 2006, "Convex optimization of
//! graph Laplacian eigenvalues"):
//!
//! maximise t  s.t.  Q^T (L(w) - t I) Q PSD,  1^T w = budget (or c^T w <= budget),
//! 0 <= w <= w_max,
//!
//! with the banded basis Q of [`super::laplacian_sdp`].

use clarabel::solver::SupportedConeT;

use super::csc::Triplets;
use super::{laplacian_sdp, RunInfo, Settings};
use crate::deadline::Deadline;
use crate::graph::{ordering, Graph};
use crate::spectral;

/// An edge-weight problem: maximise lambda_2 of L(w) under a budget.
#[derive(Debug, Clone, PartialEq)]
pub struct Problem {
    /// Candidate edges (undirected, validated); weights are chosen for these.
    pub graph: Graph,
    /// Total weight (or total cost, with `costs`). Default 1.
    pub budget: f64,
    /// Per-edge costs c: then c^T w <= budget instead of 1^T w = budget.
    pub costs: Option<Vec<f64>>,
    /// Upper bound on each weight (none by default).
    pub max_weight: Option<f64>,
}

/// The interior-point answer.
#[derive(Debug, Clone, PartialEq)]
pub struct Outcome {
    /// The weights, one per candidate edge, when the SDP solved.
    pub weights: Option<Vec<f64>>,
    /// The SDP's t (lambda_2 certified by the solver).
    pub lambda2: Option<f64>,
    /// lambda_2 of L(w) from the spectral module.
    pub lambda2_check: Option<f64>,
    /// How the SDP ended.
    pub info: RunInfo,
    /// |primal - dual objective|.
    pub duality_gap: Option<f64>,
    /// Bandwidth of the PSD block after ordering.
    pub bandwidth: usize,
}

/// Solves the SDP on clarabel.
pub fn solve(p: &Problem, settings: &Settings, deadline: &Deadline) -> Outcome {
    let g = &p.graph;
    let m = g.m();
    let pos = ordering::reverse_cuthill_mckee(g);
    let bandwidth = ordering::bandwidth(g, &pos);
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
    let variable: Vec<(usize, [usize; 2], f64)> = g
        .edges()
        .iter()
        .enumerate()
        .map(|(k, &e)| (k, e, 1.0))
        .collect();
    laplacian_sdp::push_block(&mut a, &mut b, &mut cones, &pos, &variable, &[], tvar);
    let (info, x) = laplacian_sdp::maximize_t(a, &b, &cones, tvar, settings, deadline);
    let fail = Outcome {
        weights: None,
        lambda2: None,
        lambda2_check: None,
        info,
        duality_gap: None,
        bandwidth,
    };
    if !info.status.has_solution() || x.iter().any(|v| !v.is_finite()) {
        return fail;
    }
    let weights: Vec<f64> = x[..m].iter().map(|w| w.max(0.0)).collect();
    let check = g
        .with_weights(weights.iter().map(|w| w.max(f64::MIN_POSITIVE)).collect())
        .ok()
        .and_then(|gw| spectral::fiedler(&gw, deadline).ok())
        .map(|f| f.lambda2);
    Outcome {
        lambda2: Some(x[tvar]),
        lambda2_check: check,
        duality_gap: Some((info.objective - info.objective_dual).abs()),
        weights: Some(weights),
        info,
        bandwidth,
    }
}
