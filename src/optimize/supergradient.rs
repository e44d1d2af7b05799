//! Large-scale lambda_2-maximising edge weights: projected supergradient
//! ascent with certified bounds, for graphs beyond the interior-point SDP.
//!
//! f(w) = lambda_2(L(w)) is concave, and g_k = (v_i - v_j)^2 for a unit
//! Fiedler vector v is a supergradient. For any unit v orthogonal to 1,
//! f(u) <= v^T L(u) v = g^T u, so max over feasible u of g^T u (a fractional
//! knapsack over {u >= 0, c^T u <= B (or 1^T u = B), u <= w_max}) bounds the
//! optimum from above: every iterate yields a lower bound f(w) and an upper
//! bound, and the method stops when they meet to `rel_tol`. Steps are
//! Polyak's, aimed at the best upper bound; each iteration is one sparse
//! Lanczos solve, warm-started from the previous Fiedler vector's problem.

use super::{edge_weights, SolveStatus};
use crate::deadline::Deadline;
use crate::graph::Graph;
use crate::spectral::{self, SpectralError};

/// Options of [`solve`], with defaults for n in the thousands.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Options {
    /// Stop when (upper - lower) <= rel_tol * upper. Default 1e-3.
    pub rel_tol: f64,
    /// Default 2000.
    pub max_iter: usize,
}

impl Default for Options {
    fn default() -> Self {
        Self {
            rel_tol: 1e-3,
            max_iter: 2000,
        }
    }
}

#[derive(Debug, Clone, PartialEq)]
pub struct Outcome {
    pub status: SolveStatus,
    /// The best weights found; `lower_bound` is their lambda_2.
    pub weights: Vec<f64>,
    pub lower_bound: f64,
    pub upper_bound: f64,
    pub iterations: usize,
}

/// Euclidean projection onto {0 <= w <= cap, c^T w = B} (c = 1 without costs;
/// with costs the budget is an inequality, projected as equality only when
/// violated), by bisection on the multiplier.
fn project(y: &[f64], costs: Option<&[f64]>, budget: f64, cap: f64) -> Vec<f64> {
    let c = |k: usize| costs.map_or(1.0, |c| c[k]);
    let at = |mu: f64| -> Vec<f64> {
        y.iter()
            .enumerate()
            .map(|(k, &x)| (x - mu * c(k)).clamp(0.0, cap))
            .collect()
    };
    let spent = |w: &[f64]| w.iter().enumerate().map(|(k, x)| x * c(k)).sum::<f64>();
    if costs.is_some() && spent(&at(0.0)) <= budget {
        return at(0.0);
    }
    let (mut lo, mut hi) = (-1.0, 1.0);
    while spent(&at(lo)) < budget && lo > -1e12 {
        lo *= 2.0;
    }
    while spent(&at(hi)) > budget && hi < 1e12 {
        hi *= 2.0;
    }
    for _ in 0..100 {
        let mid = 0.5 * (lo + hi);
        if spent(&at(mid)) > budget {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    at(hi)
}

/// max g^T u over the feasible set (fractional knapsack by ratio g/c).
pub(crate) fn linear_max(g: &[f64], costs: Option<&[f64]>, budget: f64, cap: f64) -> f64 {
    let c = |k: usize| costs.map_or(1.0, |c| c[k]);
    let mut order: Vec<usize> = (0..g.len()).collect();
    order.sort_by(|&a, &b| (g[b] / c(b)).total_cmp(&(g[a] / c(a))));
    let (mut left, mut total) = (budget, 0.0);
    for k in order {
        if left <= 0.0 || g[k] <= 0.0 {
            break;
        }
        let take = cap.min(left / c(k));
        total += take * g[k];
        left -= take * c(k);
    }
    total
}

pub fn solve(
    p: &edge_weights::Problem,
    opts: &Options,
    deadline: &Deadline,
) -> Result<Outcome, SpectralError> {
    let g: &Graph = &p.graph;
    let m = g.m();
    let cap = p.max_weight.unwrap_or(f64::INFINITY);
    let costs = p.costs.as_deref();
    let mut w = project(&vec![p.budget / m as f64; m], costs, p.budget, cap);
    let (mut best_w, mut lower, mut upper) = (w.clone(), 0.0f64, f64::INFINITY);
    let mut iterations = 0;
    while iterations < opts.max_iter {
        iterations += 1;
        let gw = g
            .with_weights(w.iter().map(|x| x.max(1e-300)).collect())
            .map_err(|e| SpectralError::NoConvergence(e.to_string()))?;
        let f = match spectral::fiedler(&gw, deadline) {
            Ok(f) => f,
            Err(SpectralError::TimedOut) => return Err(SpectralError::TimedOut),
            // The eigensolver failed on these weights: say so, with the
            // bracket certified so far.
            Err(_) => {
                return Ok(Outcome {
                    status: SolveStatus::NumericalError,
                    weights: best_w,
                    lower_bound: lower,
                    upper_bound: upper,
                    iterations,
                })
            }
        };
        // For any unit v orthogonal to 1, lambda_2(L(u)) <= v^T L(u) v = g^T u for
        // every u, so max over feasible u of g^T u bounds the optimum from above
        // whether or not v is an exact eigenvector.
        let mut v = f.vector.clone();
        let mean = v.iter().sum::<f64>() / v.len() as f64;
        v.iter_mut().for_each(|x| *x -= mean);
        let norm = v.iter().map(|x| x * x).sum::<f64>().sqrt();
        v.iter_mut().for_each(|x| *x /= norm);
        let sg: Vec<f64> = g
            .edges()
            .iter()
            .map(|&[i, j]| (v[i] - v[j]).powi(2))
            .collect();
        upper = upper.min(linear_max(&sg, costs, p.budget, cap));
        if f.lambda2 > lower {
            lower = f.lambda2;
            best_w = w.clone();
        }
        if upper - lower <= opts.rel_tol * upper {
            return Ok(Outcome {
                status: SolveStatus::Solved,
                weights: best_w,
                lower_bound: lower,
                upper_bound: upper,
                iterations,
            });
        }
        let norm2: f64 = sg.iter().map(|x| x * x).sum();
        if norm2 == 0.0 {
            break;
        }
        let step = (upper - f.lambda2).max(opts.rel_tol * upper) / norm2;
        let y: Vec<f64> = w.iter().zip(&sg).map(|(a, b)| a + step * b).collect();
        w = project(&y, costs, p.budget, cap);
        if deadline.expired() {
            return Ok(Outcome {
                status: SolveStatus::MaxTime,
                weights: best_w,
                lower_bound: lower,
                upper_bound: upper,
                iterations,
            });
        }
    }
    Ok(Outcome {
        status: SolveStatus::MaxIterations,
        weights: best_w,
        lower_bound: lower,
        upper_bound: upper,
        iterations,
    })
}
