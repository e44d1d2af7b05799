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

use super::feasible::Feasible;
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

/// A first-order answer with its certified bracket.
#[derive(Debug, Clone, PartialEq)]
pub struct Outcome {
    /// How the method ended (solved: gap within tolerance).
    pub status: SolveStatus,
    /// The best weights found; `lower_bound` is their lambda_2.
    pub weights: Vec<f64>,
    /// lambda_2 of the weights.
    pub lower_bound: f64,
    /// No feasible weighting has a larger lambda_2.
    pub upper_bound: f64,
    /// Iterations run.
    pub iterations: usize,
}

/// Projected supergradient ascent on lambda_2, with the same bracket.
pub fn solve(
    p: &edge_weights::Problem,
    opts: &Options,
    deadline: &Deadline,
) -> Result<Outcome, SpectralError> {
    let g: &Graph = &p.graph;
    let m = g.m();
    let set = Feasible::of(p);
    let mut nu = f64::NAN;
    let mut w = set.uniform(m);
    let (mut best_w, mut lower, mut upper) = (w.clone(), 0.0f64, f64::INFINITY);
    let mut iterations = 0;
    while iterations < opts.max_iter {
        iterations += 1;
        let gw = g
            .with_weights(w.iter().map(|x| x.max(1e-300)).collect())
            .map_err(|e| SpectralError::NoConvergence(e.to_string()))?;
        let f = match spectral::fiedler(&gw, deadline) {
            Ok(f) => f,
            // Out of time after a certified iterate: answer the best one.
            Err(SpectralError::TimedOut) if lower > 0.0 => {
                return Ok(Outcome {
                    status: SolveStatus::MaxTime,
                    weights: best_w,
                    lower_bound: lower,
                    upper_bound: upper,
                    iterations,
                });
            }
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
        upper = upper.min(set.linear_max(&sg));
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
        set.project(&y, &mut nu, &mut w);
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
