//! Task laws of the problem set: consensus and cyclic pursuit, displacement-
//! and distance-based formation, goal terms, obstacle repulsion and the
//! tangent-cone projection around obstacles (discs, or balls in space).
//!
//! Gains are in 1/s (consensus, formation, goal), 1/(s m^2) for the distance
//! formation and the reach-distance goal (their error terms are squared
//! lengths), and m/s for obstacle repulsion (1/d falloff: a push of `gain`
//! m/s; 1/d^2: `gain / d` m/s at distance d).

use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

use super::laws::GoalMode;
use super::{axpy, norm2, sub, Obstacle, P3};
use crate::graph::Graph;

/// Obstacle repulsion strength profile.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum Falloff {
    #[default]
    /// (x - q) / ||x - q||: unit push.
    Inverse,
    /// (x - q) / ||x - q||^2: push growing as 1/d near the obstacle.
    InverseSquare,
}

/// u_i -= k sum_{(i,j)} w_ij (x_i - x_j); undirected edges act both ways,
/// directed (i, j) only on i (i uses j).
pub fn consensus(g: &Graph, x: &[P3], gain: f64, u: &mut [P3]) {
    for (&[i, j], &w) in g.edges().iter().zip(g.weights()) {
        let d = sub(x[i], x[j]);
        axpy(&mut u[i], -gain * w, d);
        if !g.is_directed() {
            axpy(&mut u[j], gain * w, d);
        }
    }
}

/// u_i -= k sum_j ((x_i - x_j) - (f_i - f_j)) over the graph's edges.
pub fn formation_displacement(g: &Graph, x: &[P3], f: &[P3], gain: f64, u: &mut [P3]) {
    for &[i, j] in g.edges() {
        let e = sub(sub(x[i], x[j]), sub(f[i], f[j]));
        axpy(&mut u[i], -gain, e);
        if !g.is_directed() {
            axpy(&mut u[j], gain, e);
        }
    }
}

/// u_i -= k sum_j (||x_ij||^2 - d_ij^2) x_ij with d_ij = ||f_i - f_j||: the
/// gradient flow of k/4 sum_edges (||x_ij||^2 - d_ij^2)^2.
pub fn formation_distance(g: &Graph, x: &[P3], f: &[P3], gain: f64, u: &mut [P3]) {
    for &[i, j] in g.edges() {
        let xij = sub(x[i], x[j]);
        let e = norm2(xij) - norm2(sub(f[i], f[j]));
        axpy(&mut u[i], -gain * e, xij);
        if !g.is_directed() {
            axpy(&mut u[j], gain * e, xij);
        }
    }
}

/// The goal terms of the problem set (eqs. 15-18), scaled by the gain.
pub fn goal(x: &[P3], g: P3, k: f64, mode: GoalMode, u: &mut [P3]) {
    goal_each(x, |_| g, g, k, mode, u);
}

/// [`goal`] with agent i's own goal `at(i)`; the centroid mode drives the
/// team's centroid to `team` (the goals' centroid).
pub fn goal_each(
    x: &[P3],
    at: impl Fn(usize) -> P3,
    team: P3,
    k: f64,
    mode: GoalMode,
    u: &mut [P3],
) {
    match mode {
        GoalMode::Leader(l) => axpy(&mut u[l], k, sub(at(l), x[l])),
        GoalMode::All => {
            for (i, (ui, &xi)) in u.iter_mut().zip(x).enumerate() {
                axpy(ui, k, sub(at(i), xi));
            }
        }
        GoalMode::Centroid => {
            let n = x.len() as f64;
            let c = x
                .iter()
                .fold([0.0; 3], |a, p| crate::control::mean_step(a, *p, n));
            for ui in u.iter_mut() {
                axpy(ui, k, sub(team, c));
            }
        }
        GoalMode::Reach(dstar) => {
            for (i, (ui, &xi)) in u.iter_mut().zip(x).enumerate() {
                let g = at(i);
                let e = norm2(sub(xi, g)) - dstar * dstar;
                axpy(ui, k * e, sub(g, xi));
            }
        }
    }
}

/// Repulsion (x_i - q)/||x_i - q|| or /||x_i - q||^2 from each obstacle
/// within reach (problem set eqs. 19-20).
pub fn repulsion(
    x: &[P3],
    obstacles: &[Obstacle],
    (gain, influence, falloff): (f64, f64, Falloff),
    u: &mut [P3],
) {
    for (ui, &xi) in u.iter_mut().zip(x) {
        for o in obstacles {
            let d = sub(xi, o.center);
            let r = norm2(d).sqrt();
            if r == 0.0 || r > o.radius + influence {
                continue;
            }
            let denom = match falloff {
                Falloff::Inverse => r,
                Falloff::InverseSquare => r * r,
            };
            axpy(ui, gain / denom, d);
        }
    }
}

/// Removes the inward normal component of u_i for agents within `band` of
/// an obstacle's boundary: u is projected on the tangent cone
/// {v : v^T n >= 0}, n the outward normal. Returns how many were projected.
pub fn tangent_cone(x: &[P3], obstacles: &[Obstacle], band: f64, u: &mut [P3]) -> usize {
    let mut count = 0;
    for (ui, &xi) in u.iter_mut().zip(x) {
        for o in obstacles {
            let d = sub(xi, o.center);
            let r = norm2(d).sqrt();
            if r == 0.0 || r > o.radius + band {
                continue;
            }
            let nrm = super::scale(d, 1.0 / r);
            let radial = super::dot(*ui, nrm);
            if radial < 0.0 {
                axpy(ui, -radial, nrm);
                count += 1;
            }
        }
    }
    count
}
