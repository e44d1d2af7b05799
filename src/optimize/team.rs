//! The single-integrator safety filter in the plane or in space
//! (`docs/dynamics.md` §2.1): the rows of a team of discs (balls in 3-D) with
//! radii, moving obstacles, an axis-aligned box, kept edges and the lambda_2
//! barrier, over the stacked velocities u (`dim` columns per agent).
//!
//! - pair: -2 p_ij^T S (u_i - u_j) <= gamma alpha(p_ij^T S p_ij - D_ij^2),
//!   S = diag(1, 1, 1/c_z^2) in 3-D, D_ij = r_i + r_j;
//! - obstacle (c, rho, w): -2 (p_i - c)^T u_i <= gamma alpha(||p_i - c||^2 -
//!   (rho + r_i)^2) - 2 (p_i - c)^T w (h loses grad h . w while w is held);
//! - walls, axis k: u_ik <= f gamma alpha(max_k - r_i - p_ik) and the mirror;
//! - kept edges: 2 p_ij^T (u_i - u_j) <= gamma alpha(R^2 - ||p_ij||^2);
//! - lambda_2: -grad lambda_2^T u <= gamma alpha(lambda_2 - eps);
//! - speed: ||u_i|| <= u_max (a cone) or |u_ik| <= u_max (a box), and the
//!   rows a_k . u_i <= b_k of a speed polygon, never relaxed.
//!
//! Pairs that cannot bind under the speed limit are pruned on a grid in the
//! scaled coordinates (z / c_z), where the S-distance is Euclidean: a row
//! binds only if gamma alpha(d^2 - D^2) < 2 d v_rel (||S p|| <= ||p~||).
//! The unicycle filter reuses these rows at its projection points.

use super::barrier_qp::{self as qp, Ball, Constraint, Key, Program};
use super::decentralized::{self, Mode};
use super::rows::{cutoff, Barrier, Row, SpeedNorm};
use super::speed_polygon::SpeedPolygon;
use super::{RunInfo, Settings, SolveStatus};
use crate::deadline::Deadline;
use crate::graph::builders::{grid_pairs, proximity, ProximityWeight};
use crate::spectral::{fiedler, gradient};

/// A point or vector; planar teams leave the third entry 0.
pub type P3 = [f64; 3];

/// An obstacle with a known constant velocity (zero when static).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MovingObstacle {
    /// Centre (m).
    pub center: P3,
    /// Radius (m); 0 for a point.
    pub radius: f64,
    /// Velocity (m/s).
    pub velocity: P3,
}

/// A single-integrator team and its filter's parameters.
#[derive(Debug, Clone, PartialEq)]
pub struct Team {
    /// 2 or 3.
    pub dim: usize,
    /// Positions (m).
    pub positions: Vec<P3>,
    /// Desired velocities (m/s).
    pub nominal: Vec<P3>,
    /// Radius of each agent's disc (m): pairs keep r_i + r_j apart.
    pub radii: Vec<f64>,
    /// Barrier gain.
    pub gamma: f64,
    /// alpha(h).
    pub barrier: Barrier,
    /// Obstacles.
    pub obstacles: Vec<MovingObstacle>,
    /// Box the agents stay in: (min, max).
    pub workspace: Option<(P3, P3)>,
    /// f: wall rows use f gamma.
    pub wall_gain_factor: f64,
    /// c_z >= 1: the keep-out is c_z times taller (3-D only).
    pub vertical_scale: f64,
    /// Speed limit (m/s).
    pub u_max: Option<f64>,
    /// Its norm.
    pub speed_norm: SpeedNorm,
    /// A planar speed polygon every agent's velocity stays in (besides
    /// `u_max`, when both are given).
    pub speed_polygon: Option<SpeedPolygon>,
    /// A bound on every ||u_i|| that other rows impose (a unicycle's
    /// actuators): used only to prune rows that cannot bind.
    pub speed_bound: Option<f64>,
    /// Edges kept within `range`.
    pub keep_edges: Vec<[usize; 2]>,
    /// Range R (m) of kept edges and the lambda_2 barrier.
    pub range: Option<f64>,
    /// Keep lambda_2 of the smooth proximity graph above this.
    pub min_lambda2: Option<f64>,
    /// One QP for the team, or one per agent.
    pub mode: Mode,
    /// The rows believed active, e.g. at the last tick's answer
    /// (`TeamOutcome::warm`): the active set's start. A stale or foreign
    /// list costs time, never correctness.
    pub warm: Vec<Key<Row>>,
}

/// The rows of a team, before solving.
#[derive(Debug, Clone, PartialEq)]
pub struct Rows {
    /// The program (rows, speed limits, objective).
    pub program: Program<Row>,
    /// Pair rows kept after pruning.
    pub pairs_considered: usize,
    /// lambda_2 at the positions, when the barrier is on.
    pub lambda2: Option<f64>,
}

/// What the filter returns.
#[derive(Debug, Clone, PartialEq)]
pub struct TeamOutcome {
    /// Velocities, or none (see `info`).
    pub controls: Option<Vec<P3>>,
    /// How the solve ended.
    pub info: RunInfo,
    /// ||u - u_nom||^2.
    pub objective: Option<f64>,
    /// Active rows.
    pub active: Vec<Row>,
    /// Relaxed rows with their slacks.
    pub slacks: Vec<(Row, f64)>,
    /// Pair rows kept after pruning.
    pub pairs_considered: usize,
    /// lambda_2 at the positions, when the barrier is on.
    pub lambda2: Option<f64>,
    /// Each agent's status (decentralized).
    pub statuses: Option<Vec<SolveStatus>>,
    /// The rows with a positive multiplier: the next tick's warm start.
    pub warm: Vec<Key<Row>>,
}

/// a - b.
pub(crate) fn sub(a: P3, b: P3) -> P3 {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

/// a . b.
pub(crate) fn dot(a: P3, b: P3) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

impl Team {
    fn scale(&self) -> P3 {
        let cz = if self.dim == 3 {
            self.vertical_scale
        } else {
            1.0
        };
        [1.0, 1.0, 1.0 / (cz * cz)]
    }

    /// The largest speed an agent can have under the limit.
    fn top_speed(&self) -> Option<f64> {
        let limit = self.u_max.map(|u| match self.speed_norm {
            SpeedNorm::Euclidean => u,
            SpeedNorm::Box => (self.dim as f64).sqrt() * u,
        });
        let polygon = self.speed_polygon.as_ref().map(SpeedPolygon::radius);
        match (limit, polygon) {
            (Some(a), Some(b)) => Some(a.min(b)),
            (a, b) => a.or(b).or(self.speed_bound),
        }
    }

    fn pairs(&self, prune: bool) -> Vec<(usize, usize)> {
        let n = self.positions.len();
        let s = self.scale();
        let scaled: Vec<Vec<f64>> = self
            .positions
            .iter()
            .map(|p| (0..self.dim).map(|k| p[k] * s[k].sqrt()).collect())
            .collect();
        let widest = 2.0 * self.radii.iter().copied().fold(0.0, f64::max);
        let radius = match self.top_speed() {
            Some(v) if prune => {
                // cutoff() takes u_max and doubles it for the relative speed.
                cutoff(widest, self.gamma, self.barrier, v, SpeedNorm::Euclidean)
            }
            _ => f64::INFINITY,
        };
        if radius.is_finite() {
            grid_pairs(&scaled, radius, usize::MAX)
                .expect("finite positions and radius")
                .into_iter()
                .map(|(i, j, _)| (i, j))
                .collect()
        } else {
            (0..n)
                .flat_map(|i| (i + 1..n).map(move |j| (i, j)))
                .collect()
        }
    }

    /// Every barrier row (pruned when `prune`) and the speed limits.
    pub fn rows(&self, deadline: &Deadline, prune: bool) -> Rows {
        let (n, d) = (self.positions.len(), self.dim);
        let target = self
            .nominal
            .iter()
            .flat_map(|u| u[..d].iter().copied())
            .collect();
        let mut p = Program::new(target);
        let alpha = |h: f64| self.gamma * self.barrier.alpha(h);
        let col = |i: usize, k: usize| d * i + k;
        let s = self.scale();
        let pairs = self.pairs(prune);
        let pairs_considered = pairs.len();
        for (i, j) in pairs {
            let x = sub(self.positions[i], self.positions[j]);
            let sx: P3 = [s[0] * x[0], s[1] * x[1], s[2] * x[2]];
            let dij = self.radii[i] + self.radii[j];
            let a = (0..d)
                .flat_map(|k| [(col(i, k), -2.0 * sx[k]), (col(j, k), 2.0 * sx[k])])
                .collect();
            p.barriers.push(Constraint {
                label: Row::Pair(i, j),
                a,
                b: alpha(dot(x, sx) - dij * dij),
            });
        }
        let vmax = self.top_speed().filter(|_| prune);
        for (o_idx, o) in self.obstacles.iter().enumerate() {
            for i in 0..n {
                let x = sub(self.positions[i], o.center);
                let margin = o.radius + self.radii[i];
                let b = alpha(dot(x, x) - margin * margin) - 2.0 * dot(x, o.velocity);
                if vmax.is_some_and(|vm| b >= 2.0 * dot(x, x).sqrt() * vm) {
                    continue;
                }
                p.barriers.push(Constraint {
                    label: Row::Obstacle {
                        agent: i,
                        obstacle: o_idx,
                    },
                    a: (0..d).map(|k| (col(i, k), -2.0 * x[k])).collect(),
                    b,
                });
            }
        }
        if let Some((lo, hi)) = self.workspace {
            let wall = |h: f64| self.wall_gain_factor * alpha(h);
            for i in 0..n {
                let (x, r) = (self.positions[i], self.radii[i]);
                for k in 0..d {
                    // Wall 2k is min_k (-u_ik <= ...), wall 2k + 1 is max_k.
                    for (w, sign, h) in [
                        (2 * k, -1.0, x[k] - r - lo[k]),
                        (2 * k + 1, 1.0, hi[k] - r - x[k]),
                    ] {
                        let b = wall(h);
                        if vmax.is_some_and(|vm| b >= vm) {
                            continue;
                        }
                        p.barriers.push(Constraint {
                            label: Row::Workspace { agent: i, wall: w },
                            a: vec![(col(i, k), sign)],
                            b,
                        });
                    }
                }
            }
        }
        if let Some(range) = self.range {
            for &[i, j] in &self.keep_edges {
                let x = sub(self.positions[i], self.positions[j]);
                p.barriers.push(Constraint {
                    label: Row::KeepEdge(i, j),
                    a: (0..d)
                        .flat_map(|k| [(col(i, k), 2.0 * x[k]), (col(j, k), -2.0 * x[k])])
                        .collect(),
                    b: alpha(range * range - dot(x, x)),
                });
            }
        }
        let mut lambda2 = None;
        if let (Some(eps), Some(range)) = (self.min_lambda2, self.range) {
            let pts: Vec<Vec<f64>> = self.positions.iter().map(|x| x[..d].to_vec()).collect();
            let g = proximity(&pts, range, ProximityWeight::Smooth, usize::MAX)
                .expect("validated positions");
            if let Ok(f) = fiedler(&g, deadline) {
                let grad = gradient::lambda2_position_gradient(
                    &g,
                    &pts,
                    range,
                    ProximityWeight::Smooth,
                    &f.vector,
                );
                let a = grad
                    .iter()
                    .enumerate()
                    .flat_map(|(i, gi)| (0..d).map(move |k| (col(i, k), -gi[k])))
                    .collect();
                p.barriers.push(Constraint {
                    label: Row::Lambda2,
                    a,
                    b: alpha(f.lambda2 - eps),
                });
                lambda2 = Some(f.lambda2);
            }
        }
        if let Some(u_max) = self.u_max {
            for i in 0..n {
                match self.speed_norm {
                    SpeedNorm::Euclidean => p.balls.push(Ball {
                        label: Row::Speed(i),
                        first: col(i, 0),
                        len: d,
                        radius: u_max,
                    }),
                    SpeedNorm::Box => {
                        for k in 0..d {
                            for sign in [1.0, -1.0] {
                                p.limits.push(Constraint {
                                    label: Row::Speed(i),
                                    a: vec![(col(i, k), sign)],
                                    b: u_max,
                                });
                            }
                        }
                    }
                }
            }
        }
        if let Some(poly) = &self.speed_polygon {
            for i in 0..n {
                for r in poly.rows() {
                    p.limits.push(Constraint {
                        label: Row::Speed(i),
                        a: vec![(col(i, 0), r[0]), (col(i, 1), r[1])],
                        b: r[2],
                    });
                }
            }
        }
        Rows {
            program: p,
            pairs_considered,
            lambda2,
        }
    }

    /// Solves the filter (pruned rows).
    pub fn solve(&self, settings: &Settings, deadline: &Deadline) -> TeamOutcome {
        self.solve_rows(self.rows(deadline, true), &self.warm, settings, deadline)
    }

    /// Solves given rows; the speed limit holds exactly in the answer.
    pub fn solve_rows(
        &self,
        rows: Rows,
        warm: &[Key<Row>],
        settings: &Settings,
        deadline: &Deadline,
    ) -> TeamOutcome {
        let d = self.dim;
        let n = self.positions.len();
        let (ans, statuses) = decentralized::solve_as(
            &rows.program,
            warm,
            self.mode,
            d,
            &vec![1.0; n],
            settings,
            deadline,
        );
        let Some(x) = ans.x else {
            return TeamOutcome {
                controls: None,
                info: ans.info,
                objective: None,
                active: Vec::new(),
                slacks: Vec::new(),
                pairs_considered: rows.pairs_considered,
                lambda2: rows.lambda2,
                statuses,
                warm: Vec::new(),
            };
        };
        let warm = ans.multipliers.iter().map(|&(k, _)| k).collect();
        let mut controls: Vec<P3> = x
            .chunks(d)
            .map(|c| {
                let mut u = [0.0; 3];
                u[..d].copy_from_slice(c);
                u
            })
            .collect();
        // The interior-point answer meets the limit only to its tolerance;
        // the contract never relaxes it, so it is made exact here.
        if let Some(m) = self.u_max {
            for u in &mut controls {
                match self.speed_norm {
                    SpeedNorm::Euclidean => limit_norm(u, m),
                    SpeedNorm::Box => u.iter_mut().for_each(|v| *v = v.clamp(-m, m)),
                }
            }
        }
        // Scaling toward 0 keeps the disc or box limit met.
        if let Some(poly) = &self.speed_polygon {
            controls.iter_mut().for_each(|u| poly.limit(u));
        }
        let objective = controls
            .iter()
            .zip(&self.nominal)
            .map(|(u, w)| dot(sub(*u, *w), sub(*u, *w)))
            .sum();
        let mut active: Vec<Row> = ans
            .active
            .into_iter()
            .filter(|r| !matches!(r, Row::Speed(_)))
            .collect();
        if let Some(u_max) = self.u_max {
            for (i, u) in controls.iter().enumerate() {
                let speed = match self.speed_norm {
                    SpeedNorm::Euclidean => dot(*u, *u).sqrt(),
                    SpeedNorm::Box => u.iter().fold(0.0f64, |m, v| m.max(v.abs())),
                };
                if speed >= u_max * (1.0 - qp::ACTIVE_TOL) {
                    active.push(Row::Speed(i));
                }
            }
        }
        if let Some(poly) = &self.speed_polygon {
            for (i, u) in controls.iter().enumerate() {
                if poly.binds(*u, qp::ACTIVE_TOL) && !active.contains(&Row::Speed(i)) {
                    active.push(Row::Speed(i));
                }
            }
        }
        TeamOutcome {
            controls: Some(controls),
            info: ans.info,
            objective: Some(objective),
            active,
            slacks: ans.slacks,
            pairs_considered: rows.pairs_considered,
            lambda2: rows.lambda2,
            statuses,
            warm,
        }
    }
}

/// Scales `u` into the ball of radius `m`, exactly after rounding.
pub fn limit_norm(u: &mut P3, m: f64) {
    let s = dot(*u, *u).sqrt();
    if s > m {
        let mut f = m / s;
        loop {
            let w = u.map(|v| v * f);
            if dot(w, w).sqrt() <= m {
                *u = w;
                return;
            }
            f *= 1.0 - f64::EPSILON;
        }
    }
}
