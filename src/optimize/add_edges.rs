//! Growing well-connected graphs (Ghosh & Boyd 2006): choose k of the
//! candidate edges to add to a base graph so lambda_2 is as large as possible.
//!
//! The exact problem is combinatorial. Its SDP relaxation (0 <= x <= 1,
//! 1^T x = k) bounds every choice from above; rounding its top-k entries
//! gives one choice, and the greedy heuristic (repeatedly add the candidate
//! with the largest (v_i - v_j)^2, v the current Fiedler vector: the
//! largest first-order gain) gives another. The better of the two is
//! returned, with the bound, so the gap is known.

use clarabel::solver::SupportedConeT;

use super::csc::Triplets;
use super::{laplacian_sdp, RunInfo, Settings};
use crate::deadline::Deadline;
use crate::graph::{ordering, Graph};
use crate::spectral::{self, SpectralError};

/// Choose `k` of the candidate edges to add to a graph.
#[derive(Debug, Clone, PartialEq)]
pub struct Problem {
    /// The base graph (undirected, weighted).
    pub base: Graph,
    /// Candidate edges, none already in the base, each with weight 1.
    pub candidates: Vec<[usize; 2]>,
    /// How many edges to add.
    pub k: usize,
}

/// A set of added edges and the lambda_2 they give.
#[derive(Debug, Clone, PartialEq)]
pub struct Choice {
    /// The added edges.
    pub edges: Vec<[usize; 2]>,
    /// lambda_2 of the graph with them.
    pub lambda2: f64,
}

/// Both choices, the relaxation's bound, and how the SDP ended.
#[derive(Debug, Clone, PartialEq)]
pub struct Outcome {
    /// lambda_2 of the graph before adding.
    pub lambda2_before: f64,
    /// The better of `rounded` and `greedy`.
    pub chosen: Choice,
    /// "sdp_rounding" or "greedy".
    pub chosen_by: &'static str,
    /// The Fiedler-vector greedy's choice.
    pub greedy: Choice,
    /// The SDP relaxation's top-k rounding, when the SDP solved.
    pub rounded: Option<Choice>,
    /// SDP relaxation value: no choice of k candidates exceeds it.
    pub upper_bound: Option<f64>,
    /// The relaxation's x per candidate.
    pub relaxation: Option<Vec<f64>>,
    /// How the SDP ended.
    pub info: RunInfo,
}

fn with_edges(base: &Graph, add: &[[usize; 2]]) -> Graph {
    let mut e = base.edges().to_vec();
    let mut w = base.weights().to_vec();
    e.extend_from_slice(add);
    w.extend(std::iter::repeat_n(1.0, add.len()));
    Graph::new(
        base.n(),
        e,
        Some(w),
        false,
        &crate::graph::GraphLimits::UNLIMITED,
    )
    .expect("candidates are validated distinct non-edges")
}

fn lambda2(g: &Graph, deadline: &Deadline) -> Result<spectral::Fiedler, SpectralError> {
    spectral::fiedler(g, deadline)
}

/// Solves the relaxation, rounds it, runs the greedy, and keeps both.
pub fn solve(
    p: &Problem,
    settings: &Settings,
    deadline: &Deadline,
) -> Result<Outcome, SpectralError> {
    let before = lambda2(&p.base, deadline)?.lambda2;
    // Greedy on the Fiedler vector.
    let mut picked: Vec<[usize; 2]> = Vec::new();
    let mut left: Vec<[usize; 2]> = p.candidates.clone();
    let mut current = lambda2(&p.base, deadline)?;
    for _ in 0..p.k.min(p.candidates.len()) {
        let v = &current.vector;
        let (best, _) = left
            .iter()
            .enumerate()
            .map(|(k, &[i, j])| (k, (v[i] - v[j]).powi(2)))
            .fold((0, f64::NEG_INFINITY), |a, b| if b.1 > a.1 { b } else { a });
        picked.push(left.swap_remove(best));
        current = lambda2(&with_edges(&p.base, &picked), deadline)?;
    }
    let greedy = Choice {
        edges: picked,
        lambda2: current.lambda2,
    };

    // SDP relaxation: maximise t s.t. Q^T (L0 + sum x_k L_k - t I) Q PSD, 1^T x = k, 0 <= x <= 1.
    let c = p.candidates.len();
    let union = with_edges(&p.base, &p.candidates);
    let pos = ordering::reverse_cuthill_mckee(&union);
    let tvar = c;
    let mut a = Triplets::new(1 + 2 * c, c + 1);
    let mut b = Vec::with_capacity(1 + 2 * c);
    for k in 0..c {
        a.push(0, k, 1.0);
    }
    b.push(p.k.min(c) as f64);
    for k in 0..c {
        a.push(1 + k, k, -1.0);
        a.push(1 + c + k, k, 1.0);
    }
    b.extend(std::iter::repeat_n(0.0, c));
    b.extend(std::iter::repeat_n(1.0, c));
    let mut cones = vec![
        SupportedConeT::ZeroConeT(1),
        SupportedConeT::NonnegativeConeT(2 * c),
    ];
    let fixed: Vec<([usize; 2], f64)> = p
        .base
        .edges()
        .iter()
        .copied()
        .zip(p.base.weights().iter().copied())
        .collect();
    let variable: Vec<(usize, [usize; 2], f64)> = p
        .candidates
        .iter()
        .enumerate()
        .map(|(k, &e)| (k, e, 1.0))
        .collect();
    laplacian_sdp::push_block(&mut a, &mut b, &mut cones, &pos, &variable, &fixed, tvar);
    let (info, x) = laplacian_sdp::maximize_t(a, &b, &cones, tvar, settings, deadline);
    let solved = info.status.has_solution() && x.iter().all(|v| v.is_finite());
    let (upper_bound, relaxation, rounded) = if solved {
        let mut order: Vec<usize> = (0..c).collect();
        order.sort_by(|&i, &j| x[j].total_cmp(&x[i]).then(i.cmp(&j)));
        let edges: Vec<[usize; 2]> = order[..p.k.min(c)]
            .iter()
            .map(|&k| p.candidates[k])
            .collect();
        let l2 = lambda2(&with_edges(&p.base, &edges), deadline)?.lambda2;
        (
            Some(x[tvar]),
            Some(x[..c].to_vec()),
            Some(Choice { edges, lambda2: l2 }),
        )
    } else {
        (None, None, None)
    };
    let (chosen, chosen_by) = match &rounded {
        Some(r) if r.lambda2 > greedy.lambda2 => (r.clone(), "sdp_rounding"),
        _ => (greedy.clone(), "greedy"),
    };
    Ok(Outcome {
        lambda2_before: before,
        chosen,
        chosen_by,
        greedy,
        rounded,
        upper_bound,
        relaxation,
        info,
    })
}
