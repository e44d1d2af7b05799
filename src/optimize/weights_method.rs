//! Which edge-weight method answers a problem, and one certified answer
//! whatever the method: the weights, lambda_2 of them (a lower bound on the
//! optimum) and an upper bound no feasible weighting exceeds.
//!
//! `auto` is the interior-point SDP up to `sdp_max_nodes` nodes (its PSD
//! block's KKT system grows like n^4) and the dual embedding above it.

use std::time::Instant;

use serde::Deserialize;

use super::{edge_weights, embedding, supergradient, SolveStatus};
use crate::deadline::Deadline;
use crate::spectral::SpectralError;

/// The method a request asks for.
#[derive(Debug, Clone, Copy, Deserialize, Default, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum Method {
    /// Interior point on clarabel (the SDP itself).
    InteriorPoint,
    /// Low-rank descent on the smoothed dual, with a certified bracket.
    DualEmbedding,
    /// Projected supergradient ascent (a baseline), same bracket.
    Supergradient,
    /// Interior point up to the node limit, the dual embedding above.
    #[default]
    Auto,
}

impl Method {
    /// The method that runs for `n` nodes: `Auto` resolved.
    pub fn resolve(self, n: usize, sdp_max_nodes: usize) -> Self {
        match self {
            Self::Auto if n <= sdp_max_nodes => Self::InteriorPoint,
            Self::Auto => Self::DualEmbedding,
            m => m,
        }
    }

    /// The API name of a resolved method.
    pub fn name(self) -> &'static str {
        match self {
            Self::InteriorPoint => "interior_point",
            Self::DualEmbedding => "dual_embedding",
            Self::Supergradient => "supergradient",
            Self::Auto => "auto",
        }
    }
}

/// One answer, by any method; non-finite values are already `None`.
#[derive(Debug, Clone, PartialEq)]
pub struct Certified {
    /// How the solve ended.
    pub status: SolveStatus,
    /// The weights, one per candidate edge.
    pub weights: Option<Vec<f64>>,
    /// The method's own lambda_2 value (the SDP's t; lambda_2 of the
    /// weights for the first-order methods).
    pub lambda2: Option<f64>,
    /// lambda_2 of L(w) from the spectral module: a certified lower bound.
    pub lower_bound: Option<f64>,
    /// No feasible weighting has a larger lambda_2.
    pub upper_bound: Option<f64>,
    /// upper − lower (|primal − dual| for the interior point).
    pub duality_gap: Option<f64>,
    /// Iterations of the method.
    pub iterations: u32,
    /// Wall-clock time (ms).
    pub solve_time_ms: f64,
    /// Bandwidth of the PSD block (interior point only).
    pub bandwidth: Option<usize>,
    /// The method that ran.
    pub method: Method,
}

fn finite(x: Option<f64>) -> Option<f64> {
    x.filter(|v| v.is_finite())
}

/// The answer of an interior-point solve that ran out of time without a
/// usable iterate: the uniform weights (projected onto the feasible set),
/// feasible by construction, with their lambda_2 as the certified lower
/// bound and no upper bound. The graph is small (the interior point's node
/// limit), so certifying them takes no budget worth counting.
fn uniform_answer(p: &edge_weights::Problem, out: &edge_weights::Outcome) -> Certified {
    let w = super::feasible::Feasible::of(p).uniform(p.graph.m());
    let lower = p
        .graph
        .with_weights(w.iter().map(|x| x.max(f64::MIN_POSITIVE)).collect())
        .ok()
        .and_then(|g| crate::spectral::lambda2(&g, &Deadline::never()).ok())
        .filter(|l| l.is_finite());
    Certified {
        status: SolveStatus::MaxTime,
        weights: Some(w),
        lambda2: lower,
        lower_bound: lower,
        upper_bound: None,
        duality_gap: None,
        iterations: out.info.iterations,
        solve_time_ms: out.info.solve_time.as_secs_f64() * 1e3,
        bandwidth: Some(out.bandwidth),
        method: Method::InteriorPoint,
    }
}

/// Solves `p` by the resolved `method`.
pub fn solve(
    method: Method,
    p: &edge_weights::Problem,
    settings: &super::Settings,
    deadline: &Deadline,
) -> Result<Certified, SpectralError> {
    if method == Method::InteriorPoint || method == Method::Auto {
        let out = edge_weights::solve(p, settings, deadline);
        if out.info.status == SolveStatus::MaxTime && out.weights.is_none() {
            return Ok(uniform_answer(p, &out));
        }
        let lambda2 = finite(out.lambda2);
        return Ok(Certified {
            status: out.info.status,
            weights: out.weights,
            lambda2,
            lower_bound: finite(out.lambda2_check),
            // The SDP's value bounds every weighting from above.
            upper_bound: lambda2,
            duality_gap: finite(out.duality_gap),
            iterations: out.info.iterations,
            solve_time_ms: out.info.solve_time.as_secs_f64() * 1e3,
            bandwidth: Some(out.bandwidth),
            method: Method::InteriorPoint,
        });
    }
    let start = Instant::now();
    let out = if method == Method::Supergradient {
        supergradient::solve(p, &Default::default(), deadline)
    } else {
        embedding::solve(p, &Default::default(), deadline)
    }?;
    Ok(Certified {
        status: out.status,
        weights: Some(out.weights),
        lambda2: Some(out.lower_bound),
        lower_bound: Some(out.lower_bound),
        upper_bound: finite(Some(out.upper_bound)),
        duality_gap: finite(Some((out.upper_bound - out.lower_bound).max(0.0))),
        iterations: out.iterations as u32,
        solve_time_ms: start.elapsed().as_secs_f64() * 1e3,
        bandwidth: None,
        method,
    })
}
