//! Zavlanos & Pappas (2007) connectivity potentials on the smooth proximity
//! graph (range R, weights a(d^2) of [`ProximityWeight::Smooth`]):
//! phi = 1 / det(P^T L(x) P) (the product of the nonzero eigenvalues) or
//! phi = 1 / lambda_2(L(x)); both blow up as the graph disconnects, and the
//! law is u = u_nom - k grad phi.
//!
//! With L = V Lambda V^T (dense, faer) and L^+ its pseudo-inverse,
//! d log det / d x_k = sum_{j ~ k} 2 a'(d_kj^2) R_kj x_kj, where
//! R_kj = (e_k - e_j)^T L^+ (e_k - e_j) is the effective resistance; and
//! grad lambda_2 comes from [`crate::spectral::gradient`].
//!
//! 1/det scales like the n-1 nonzero eigenvalues multiplied: the default
//! gain suits the problem set's 4-6 agents; larger teams need a gain sized
//! to their typical det (or the lambda_2 variant).

use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

use super::{axpy, disk_graph, norm2, sub, ControlError, P3};
use crate::deadline::Deadline;
use crate::graph::builders::ProximityWeight;
use crate::graph::matrices::laplacian;
use crate::spectral::gradient::lambda2_position_gradient;
use crate::spectral::zero_tolerance;

/// Which potential Zavlanos & Pappas (2007) put on connectivity.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum PotentialVariant {
    #[default]
    /// 1 / det(P^T L P): the product of the nonzero eigenvalues.
    Determinant,
    /// 1 / lambda_2.
    Lambda2,
}

/// phi and grad phi at x; `Err` when the graph is disconnected (phi = inf).
pub fn value_and_gradient(
    variant: PotentialVariant,
    x: &[P3],
    range: f64,
) -> Result<(f64, Vec<P3>), ControlError> {
    value_and_gradient_by(variant, x, range, &Deadline::never())
}

/// [`value_and_gradient`] within `deadline`: the dense eigensolve starts
/// only when its estimated time fits what is left, and the determinant's
/// gradient (every link against every eigenvector) polls between links.
pub fn value_and_gradient_by(
    variant: PotentialVariant,
    x: &[P3],
    range: f64,
    deadline: &Deadline,
) -> Result<(f64, Vec<P3>), ControlError> {
    let n = x.len();
    let g = disk_graph(x, range, ProximityWeight::Smooth);
    // The lambda_2 variant needs the Fiedler vector only (the price of the
    // eigenvalues); the determinant's gradient needs every eigenvector.
    let vectors = variant == PotentialVariant::Determinant;
    if !deadline.allows(crate::cost::dense_eigen_seconds(n, vectors, false)) {
        return Err(ControlError::OutOfTime);
    }
    let l = laplacian(&g);
    let (vals, all, second) =
        crate::cost::observed_dense(crate::cost::dense_eigen_flops(n, vectors, false), || {
            crate::spectral::dense::symmetric(&l, vectors)
        })
        .map_err(|e| ControlError::Numerical(format!("eigensolver failed: {e}")))?;
    let tol = zero_tolerance(&g);
    if n < 2 || vals[1] <= tol {
        return Err(ControlError::Numerical(
            "the communication graph is disconnected: the potential is infinite".into(),
        ));
    }
    match variant {
        PotentialVariant::Lambda2 => {
            let fiedler = second.ok_or_else(|| missing("the Fiedler vector"))?;
            let pts: Vec<Vec<f64>> = x.iter().map(|p| p.to_vec()).collect();
            let gl = lambda2_position_gradient(&g, &pts, range, ProximityWeight::Smooth, &fiedler);
            let l2 = vals[1];
            let phi = 1.0 / l2;
            let grad = gl
                .iter()
                .map(|r| [-r[0] / (l2 * l2), -r[1] / (l2 * l2), -r[2] / (l2 * l2)])
                .collect();
            Ok((phi, grad))
        }
        PotentialVariant::Determinant => {
            let logdet: f64 = vals[1..].iter().map(|l| l.ln()).sum();
            let phi = (-logdet).exp();
            // Effective resistance of each link from L^+ = sum_{k>=1} v_k v_k^T / lambda_k.
            let v = all.ok_or_else(|| missing("the eigenvectors"))?;
            // Column-major: v[k n + i] is entry i of eigenvector k.
            let mut grad = vec![[0.0; 3]; n];
            for (k, &[i, j]) in g.edges().iter().enumerate() {
                if k % 256 == 0 && deadline.expired() {
                    return Err(ControlError::OutOfTime);
                }
                let rij: f64 = (1..n)
                    .map(|k| (v[k * n + i] - v[k * n + j]).powi(2) / vals[k])
                    .sum();
                let xij = sub(x[i], x[j]);
                let da = ProximityWeight::Smooth.dweight_dd2(norm2(xij), range);
                // d phi = -phi d log det.
                let c = -phi * 2.0 * da * rij;
                axpy(&mut grad[i], c, xij);
                axpy(&mut grad[j], -c, xij);
            }
            Ok((phi, grad))
        }
    }
}

fn missing(what: &str) -> ControlError {
    ControlError::Numerical(format!("the eigensolver returned no {what}"))
}

/// u += -k grad phi; returns phi.
pub fn velocity(
    variant: PotentialVariant,
    gain: f64,
    x: &[P3],
    range: f64,
    u: &mut [P3],
    deadline: &Deadline,
) -> Result<f64, ControlError> {
    let (phi, grad) = value_and_gradient_by(variant, x, range, deadline)?;
    for (ui, gi) in u.iter_mut().zip(&grad) {
        axpy(ui, -gain, *gi);
    }
    Ok(phi)
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::time::Duration;

    /// A 50 x 40 lattice 0.5 m apart in range 1 m: connected, 2000 agents.
    fn lattice() -> Vec<P3> {
        (0..2000)
            .map(|k| [(k % 50) as f64 * 0.5, (k / 50) as f64 * 0.5, 0.0])
            .collect()
    }

    #[test]
    fn an_eigensolve_that_cannot_fit_in_the_time_left_does_not_start() {
        // At least 0.18 s of dense work at n = 2000 (1.1e10 flops at the
        // fastest rate the checks learn) against 50 ms, still alive when
        // the graph is built: the check, not an expired deadline, refuses.
        for variant in [PotentialVariant::Lambda2, PotentialVariant::Determinant] {
            let d = Deadline::after(Duration::from_millis(50));
            let r = value_and_gradient_by(variant, &lattice(), 1.0, &d);
            assert!(matches!(r, Err(ControlError::OutOfTime)), "{variant:?}");
        }
    }
}
