//! The safe-velocity QP's size and cost before it is built (see
//! [`crate::cost`]): pair rows from the crowding at the pruning radius, the
//! other rows by count, and the dense front of the KKT factorisation from
//! the fullest strip of agents (agents coupled by pair rows across a strip
//! of the pruning width form a separator that the elimination cannot avoid;
//! without a speed limit every pair couples and the front is the whole team).

use super::rows::{cutoff, Barrier, SpeedNorm};
use crate::cost::{self, Cost};
use crate::graph::crowding::Crowding;

/// Bytes per constraint row across the row list, the triplets, the CSC
/// matrix, clarabel's copies, its KKT system and iterate vectors, for the
/// hard solve and its slack relaxation (calibrated on the hostile suite).
pub const ROW_BYTES: f64 = 1500.0;

/// Bytes per row of a decentralized filter: the row in the team's program,
/// its grid pair, the index entry and its restriction to a part
/// (calibrated by `tests/admission_conformance.rs`).
pub const PART_ROW_BYTES: f64 = 400.0;

/// Bytes per agent of a decentralized filter: its answer, status and active
/// rows, and its share of the encoded response.
pub const PART_AGENT_BYTES: f64 = 1200.0;

/// The QP's shape.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct QpSize {
    /// Agents.
    pub agents: usize,
    /// Pair rows after pruning (an upper estimate).
    pub pair_rows: f64,
    /// Every barrier row plus the speed limits.
    pub rows: f64,
    /// Variables in the dense front of the factorisation.
    pub front: f64,
    /// The pruning radius (infinite without a speed limit).
    pub cutoff: f64,
}

/// The parameters that shape the QP.
#[derive(Debug, Clone, Copy)]
pub struct QpShape {
    /// Safety distance D_s.
    pub safety_distance: f64,
    /// Barrier gain.
    pub gamma: f64,
    /// Barrier function.
    pub barrier: Barrier,
    /// Speed limit, if any.
    pub u_max: Option<f64>,
    /// Its norm.
    pub speed_norm: SpeedNorm,
    /// Rows of a speed polygon, per agent.
    pub polygon_rows: usize,
    /// Obstacles.
    pub obstacles: usize,
    /// Whether walls bound the agents.
    pub workspace: bool,
    /// Kept edges.
    pub keep_edges: usize,
    /// How much less a vertical gap counts than a horizontal one (1 in the
    /// plane; infinite counts the top view).
    pub vertical_scale: f64,
}

impl QpSize {
    /// The size of the QP over `positions` shaped by `shape`.
    pub fn of<P: AsRef<[f64]>>(positions: &[P], shape: &QpShape) -> Self {
        let n = positions.len();
        let radius = shape.u_max.map_or(f64::INFINITY, |u| {
            cutoff(
                shape.safety_distance,
                shape.gamma,
                shape.barrier,
                u,
                shape.speed_norm,
            )
        });
        let crowd = Crowding::of_scaled(positions, radius, shape.vertical_scale);
        let nf = n as f64;
        let others = nf * (shape.obstacles as f64 + if shape.workspace { 4.0 } else { 0.0 })
            + shape.keep_edges as f64
            + if shape.u_max.is_some() { nf } else { 0.0 }
            + nf * shape.polygon_rows as f64
            + 1.0;
        Self {
            agents: n,
            pair_rows: crowd.pairs,
            rows: crowd.pairs + others,
            front: 2.0 * crowd.strip,
            cutoff: radius,
        }
    }

    /// Memory and the longest factorisation of the solve.
    pub fn cost(&self) -> Cost {
        let f = self.front;
        let vectors = 64.0 * 8.0 * (2.0 * self.agents as f64);
        Cost::sparse(
            self.rows * ROW_BYTES + 8.0 * f * f + vectors,
            f * f * f / 3.0 + 50.0 * self.rows,
        )
    }

    /// Memory and the longest part of the decentralized filter (one small
    /// program per agent, `super::decentralized`): every row held once in
    /// the team's program and once more in its parts, an answer per agent,
    /// and no coupled factorisation, so the cost is linear in the team. A
    /// part holds the agent's pair rows (its neighbours lie in the three
    /// strips around it, at most 1.5 fronts) and its own rows whole.
    pub fn decentralized_cost(&self) -> Cost {
        let n = self.agents.max(1) as f64;
        let part_rows = 1.5 * self.front + (self.rows - self.pair_rows) / n;
        Cost::sparse(
            self.rows * PART_ROW_BYTES + n * PART_AGENT_BYTES,
            50.0 * part_rows,
        )
    }

    /// "5000 agents with no u_max means 12.5M pair rows" (for messages).
    pub fn describe(&self) -> String {
        let limit = if self.cutoff.is_finite() {
            format!("pruned at {:.3} m", self.cutoff)
        } else {
            "with no u_max".to_string()
        };
        format!(
            "{} agents {limit} means {} pair rows and a {} variable dense front",
            self.agents,
            cost::human_count(self.pair_rows),
            cost::human_count(self.front)
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn shape(u_max: Option<f64>) -> QpShape {
        QpShape {
            safety_distance: 0.1,
            gamma: 1.0,
            barrier: Barrier::Linear,
            u_max,
            speed_norm: SpeedNorm::Euclidean,
            polygon_rows: 0,
            obstacles: 2,
            workspace: true,
            keep_edges: 3,
            vertical_scale: 1.0,
        }
    }

    #[test]
    fn without_a_speed_limit_every_pair_is_a_row_and_the_front_is_the_team() {
        let pts: Vec<[f64; 2]> = (0..100).map(|i| [i as f64, 0.0]).collect();
        let s = QpSize::of(&pts, &shape(None));
        assert_eq!(s.pair_rows, 4950.0);
        // pairs + 2 obstacle rows and 4 walls per agent + 3 kept edges + the lambda_2 row
        assert_eq!(s.rows, 4950.0 + 600.0 + 3.0 + 1.0);
        assert_eq!(s.front, 200.0);
    }

    #[test]
    fn a_speed_limit_prunes_distant_pairs() {
        // Linear barrier: gamma (d^2 - D^2) = 2 d (2 u) has root
        // d = 2u + sqrt(4u^2 + D^2) for gamma = 1.
        let (u, d0) = (0.2f64, 0.1f64);
        let root = 2.0 * u + (4.0 * u * u + d0 * d0).sqrt();
        let pts: Vec<[f64; 2]> = (0..100).map(|i| [10.0 * i as f64, 0.0]).collect();
        let s = QpSize::of(&pts, &shape(Some(u)));
        assert!((s.cutoff - root).abs() < 1e-9 * root, "{}", s.cutoff);
        assert_eq!(s.pair_rows, 0.0);
        assert_eq!(s.front, 2.0);
    }
}
