//! Gradients of lambda_2 (valid where lambda_2 is simple).
//!
//! With v the unit Fiedler vector, lambda_2 = sum_edges w_ij (v_i - v_j)^2,
//! so d lambda_2 / d w_ij = (v_i - v_j)^2 (Hellmann-Feynman). For a proximity
//! graph with weights a(||x_ij||^2), the chain rule gives
//! d lambda_2 / d x_k = sum over edges {k, j} of a'(d^2) 2 (x_k - x_j) (v_k - v_j)^2,
//! each undirected edge counted once.

use crate::graph::builders::ProximityWeight;
use crate::graph::Graph;

/// d lambda_2 / d w for each edge, in edge order.
pub fn lambda2_weight_gradient(g: &Graph, fiedler: &[f64]) -> Vec<f64> {
    g.edges()
        .iter()
        .map(|&[i, j]| (fiedler[i] - fiedler[j]).powi(2))
        .collect()
}

/// d lambda_2 / d x_k (n x d) for a proximity graph built from `positions`
/// with `radius` and `weight` (constant weights give zero: lambda_2 is
/// piecewise constant in the positions).
pub fn lambda2_position_gradient(
    g: &Graph,
    positions: &[Vec<f64>],
    radius: f64,
    weight: ProximityWeight,
    fiedler: &[f64],
) -> Vec<Vec<f64>> {
    let d = positions.first().map_or(0, Vec::len);
    let mut grad = vec![vec![0.0; d]; g.n()];
    for &[i, j] in g.edges() {
        let diff: Vec<f64> = positions[i]
            .iter()
            .zip(&positions[j])
            .map(|(a, b)| a - b)
            .collect();
        let d2: f64 = diff.iter().map(|x| x * x).sum();
        let c = weight.dweight_dd2(d2, radius) * 2.0 * (fiedler[i] - fiedler[j]).powi(2);
        for (k, dk) in diff.iter().enumerate() {
            grad[i][k] += c * dk;
            grad[j][k] -= c * dk;
        }
    }
    grad
}
