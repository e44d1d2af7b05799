//! Distributed supergradient ascent of lambda_2 (DeGennaro & Jadbabaie 2006)
//! on the estimate of [`crate::control::estimator`], as in the Sabattini et al. line
//! of work built on Yang et al. (2010).
//!
//! Links weigh a_ij = exp(-||x_ij||^2 / (2 sigma^2)) within the range R (0
//! beyond; the truncation jump is a(R), 0.011 with the default sigma = R/3).
//! Agent i uses only its neighbours' y_j and its own estimates:
//! u_i = u_nom,i + k csch^2(lambda2_hat_i - eps) sum_j (d a_ij / d x_i) (v_i - v_j)^2,
//! d a_ij / d x_i = -a_ij x_ij / sigma^2, with v = y / sqrt(n z2_i) the unit
//! Fiedler vector estimate. csch^2 is the derivative of -coth(lambda_2 - eps),
//! the potential that grows without bound as lambda_2 falls to eps; a margin
//! below 1e-3 is clamped to 1e-3 (csch^2 = 1e6) so an estimate at or under eps
//! gives the strongest push, not a NaN.

use super::Lambda2Ascent;
use crate::control::estimator::EstimatorState;
use crate::control::{axpy, disk_graph, norm2, sub, P3};
use crate::graph::builders::ProximityWeight;
use crate::graph::Graph;

/// Smallest lambda_2 margin the csch^2 factor sees (module docs).
pub const MIN_MARGIN: f64 = 1e-3;

/// The Gaussian-weighted proximity graph.
pub fn gaussian_graph(x: &[P3], range: f64, sigma: f64) -> Graph {
    let g = disk_graph(x, range, ProximityWeight::Constant);
    let w: Vec<f64> = g
        .edges()
        .iter()
        .map(|&[i, j]| {
            (-norm2(sub(x[i], x[j])) / (2.0 * sigma * sigma))
                .exp()
                .max(f64::MIN_POSITIVE)
        })
        .collect();
    g.with_weights(w).expect("positive weights")
}

/// sum_j (d a_ij / d x_i)(v_i - v_j)^2 for every i: grad lambda_2 when v is
/// the unit Fiedler vector.
pub fn lambda2_gradient(g: &Graph, x: &[P3], sigma: f64, v: &[f64]) -> Vec<P3> {
    let mut grad = vec![[0.0; 3]; x.len()];
    for (&[i, j], &a) in g.edges().iter().zip(g.weights()) {
        let xij = sub(x[i], x[j]);
        let c = -a / (sigma * sigma) * (v[i] - v[j]).powi(2);
        axpy(&mut grad[i], c, xij);
        axpy(&mut grad[j], -c, xij);
    }
    grad
}

/// csch^2(m) with the margin clamp.
pub fn csch2(margin: f64) -> f64 {
    let s = margin.max(MIN_MARGIN).sinh();
    1.0 / (s * s)
}

/// u += the ascent term (module docs) computed from the estimator state.
pub fn velocity(
    p: &Lambda2Ascent,
    g: &Graph,
    x: &[P3],
    sigma: f64,
    s: &EstimatorState,
    u: &mut [P3],
) {
    let n = x.len() as f64;
    let est = s.lambda2_estimates(&p.gains());
    // Each agent normalises with its own estimate of ||y||^2 = n Ave(y^2);
    // the pairwise term uses agent i's scale for both ends, as i computes it.
    for (&[i, j], &a) in g.edges().iter().zip(g.weights()) {
        let xij = sub(x[i], x[j]);
        for (me, other, sign) in [(i, j, 1.0), (j, i, -1.0)] {
            let scale = (n * s.z2[me]).max(f64::MIN_POSITIVE);
            let dv2 = (s.y[me] - s.y[other]).powi(2) / scale;
            let c = p.gain * csch2(est[me] - p.epsilon) * (-a / (sigma * sigma)) * dv2 * sign;
            axpy(&mut u[me], c, xij);
        }
    }
}
