//! Kim & Mesbahi (2006): centralized lambda_2 maximization over positions,
//! one semidefinite program per control step.
//!
//! With smooth proximity weights a(d^2) (range R), L(x + dx) is linearized:
//! a_ij(x + dx) ~ a_ij + 2 a'(d_ij^2) x_ij^T (dx_i - dx_j), and the step solves
//!
//! maximise t - (mu/2) ||dx||^2
//! s.t. Q^T (L_lin(dx) - t I) Q PSD            (lambda_2 of the linearization)
//!      ||dx_i|| <= rho                         (trust region, a second-order cone)
//!      ||x_ij||^2 + 2 x_ij^T (dx_i - dx_j) >= s^2   (minimum separation)
//!
//! for pairs within s + 2 rho. The separation row is conservative: by
//! convexity ||x_ij + dx_ij||^2 >= ||x_ij||^2 + 2 x_ij^T dx_ij, so the true
//! distance after the step is at least s. The tiny proximal term mu picks the
//! shortest of the many maximising steps (translations do not change
//! lambda_2). The control is u = dx / tau.

use clarabel::solver::SupportedConeT;

use super::Lambda2Max;
use crate::control::{disk_graph, norm2, sub, P3};
use crate::deadline::Deadline;
use crate::graph::builders::ProximityWeight;
use crate::graph::ordering;
use crate::optimize::csc::Triplets;
use crate::optimize::lambda2_subspace::{self, Lambda2Program, Method, Strategy};
use crate::optimize::{laplacian_sdp, RunInfo};

/// Proximal weight mu (module docs), small against lambda_2 changes.
pub const PROXIMAL: f64 = 1e-4;

/// The solved step.
#[derive(Debug, Clone, PartialEq)]
pub struct StepSdp {
    /// None when the solver found no usable step (see `info.status`).
    pub dx: Option<Vec<P3>>,
    /// lambda_2 of the linearized Laplacian after the step (the SDP's t).
    pub lambda2_linearized: Option<f64>,
    /// How the SDP ended.
    pub info: RunInfo,
    /// Which program answered.
    pub method: Method,
}

/// What one period's SDP costs at positions x (see [`crate::cost`]): the
/// PSD block of order n - 1 at the bandwidth of the smooth proximity graph.
pub fn cost(x: &[P3], dim: usize, range: f64) -> crate::cost::Cost {
    let n = x.len();
    if n < 2 {
        return crate::cost::Cost::default();
    }
    let g = disk_graph(x, range, ProximityWeight::Smooth);
    let pos = ordering::reverse_cuthill_mckee(&g);
    laplacian_sdp::cost(n - 1, ordering::bandwidth(&g, &pos), dim * n + 1)
}

/// Solves one period's SDP at positions x of a `dim`-D team (2 or 3: the
/// program has `dim` variables per agent) on a subspace, certified
/// ([`lambda2_subspace`]).
pub fn solve(p: &Lambda2Max, x: &[P3], dim: usize, range: f64, deadline: &Deadline) -> StepSdp {
    solve_by(p, x, dim, range, Strategy::Subspace, deadline)
}

/// [`solve`] by the given strategy (the full program is the reference).
pub fn solve_by(
    p: &Lambda2Max,
    x: &[P3],
    dim: usize,
    range: f64,
    strategy: Strategy,
    deadline: &Deadline,
) -> StepSdp {
    let n = x.len();
    let d = dim;
    let g = disk_graph(x, range, ProximityWeight::Smooth);
    let pos = ordering::reverse_cuthill_mckee(&g);
    let tvar = d * n;
    let mut a = Triplets::new(0, tvar + 1);
    let mut b = Vec::new();
    let mut cones = Vec::new();
    // Trust regions: (rho, dx_i) in the second-order cone.
    for i in 0..n {
        let base = a.rows();
        a.set_rows(base + 1 + d);
        b.push(p.trust_region);
        b.extend(std::iter::repeat_n(0.0, d));
        for c in 0..d {
            a.push(base + 1 + c, d * i + c, -1.0);
        }
        cones.push(SupportedConeT::SecondOrderConeT(1 + d));
    }
    // Separation rows: -2 x_ij^T (dx_i - dx_j) <= ||x_ij||^2 - s^2.
    let near = disk_graph(
        x,
        p.min_separation + 2.0 * p.trust_region,
        ProximityWeight::Constant,
    );
    if near.m() > 0 {
        let base = a.rows();
        a.set_rows(base + near.m());
        for (k, &[i, j]) in near.edges().iter().enumerate() {
            let xij = sub(x[i], x[j]);
            for (c, xc) in xij.iter().take(d).enumerate() {
                a.push(base + k, d * i + c, -2.0 * xc);
                a.push(base + k, d * j + c, 2.0 * xc);
            }
            b.push(norm2(xij) - p.min_separation * p.min_separation);
        }
        cones.push(SupportedConeT::NonnegativeConeT(near.m()));
    }
    let mut fixed = Vec::with_capacity(g.m());
    let mut variable = Vec::with_capacity(4 * g.m());
    for (&e, &w) in g.edges().iter().zip(g.weights()) {
        let [i, j] = e;
        let xij = sub(x[i], x[j]);
        let da = ProximityWeight::Smooth.dweight_dd2(norm2(xij), range);
        fixed.push((e, w));
        for (c, xc) in xij.iter().take(d).enumerate() {
            variable.push((d * i + c, e, 2.0 * da * xc));
            variable.push((d * j + c, e, -2.0 * da * xc));
        }
    }
    let quadratic: Vec<(usize, f64)> = (0..d * n).map(|k| (k, PROXIMAL)).collect();
    let program = Lambda2Program {
        a: &a,
        b: &b,
        cones: &cones,
        n,
        tvar,
        variable: &variable,
        fixed: &fixed,
        quadratic: &quadratic,
        reach: &TrustRegions {
            rho: p.trust_region,
            n,
            d,
        },
    };
    let out = lambda2_subspace::maximize(&program, &pos, strategy, &p.settings, deadline);
    let (info, sol, method) = (out.info, out.x, out.method);
    if !info.status.has_solution() || sol.iter().any(|v| !v.is_finite()) {
        return StepSdp {
            dx: None,
            lambda2_linearized: None,
            info,
            method,
        };
    }
    StepSdp {
        dx: Some(
            (0..n)
                .map(|i| std::array::from_fn(|c| if c < d { sol[d * i + c] } else { 0.0 }))
                .collect(),
        ),
        lambda2_linearized: Some(sol[tvar]),
        info,
        method,
    }
}

/// The trust regions ||dx_i|| <= rho: an outer bound of the step's
/// feasible set (the separation rows only shrink it).
struct TrustRegions {
    rho: f64,
    n: usize,
    d: usize,
}

impl lambda2_subspace::Reach for TrustRegions {
    fn support(&self, g: &[f64]) -> f64 {
        let norm = |v: &[f64]| v.iter().map(|z| z * z).sum::<f64>().sqrt();
        let per_agent = g[..self.n * self.d].chunks_exact(self.d).map(norm);
        self.rho * per_agent.sum::<f64>()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::optimize::lambda2_subspace::Reach;
    use rand::{Rng, SeedableRng};

    /// The support of g over a product of balls of radius rho is
    /// rho sum_i ||g_i||, attained at rho g_i / ||g_i||: no point of the
    /// balls does better, and that one does as well.
    #[test]
    fn trust_region_support_is_rho_times_the_sum_of_norms() {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(3);
        for d in [2, 3] {
            let (n, rho) = (5, 0.07);
            let tr = TrustRegions { rho, n, d };
            // One column more: the program's t, which the balls leave free of cost.
            let g: Vec<f64> = (0..n * d + 1)
                .map(|_| rng.random_range(-1.0..1.0))
                .collect();
            let at = |x: &[f64]| -> f64 { g[..n * d].iter().zip(x).map(|(a, b)| a * b).sum() };
            let best: Vec<f64> = g[..n * d]
                .chunks_exact(d)
                .flat_map(|gi| {
                    let r = gi.iter().map(|z| z * z).sum::<f64>().sqrt();
                    gi.iter().map(move |z| rho * z / r).collect::<Vec<_>>()
                })
                .collect();
            let s = tr.support(&g);
            assert!((s - at(&best)).abs() <= 1e-12 * s.abs(), "d = {d}");
            for _ in 0..200 {
                let x: Vec<f64> = (0..n)
                    .flat_map(|_| {
                        let v: Vec<f64> = (0..d).map(|_| rng.random_range(-1.0..1.0)).collect();
                        let r = v.iter().map(|z| z * z).sum::<f64>().sqrt();
                        let scale = rho * rng.random::<f64>() / r;
                        v.into_iter().map(move |z| z * scale)
                    })
                    .collect();
                assert!(at(&x) <= s + 1e-12);
            }
        }
    }
}
