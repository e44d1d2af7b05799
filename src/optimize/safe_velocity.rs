//! The safe-velocity QP (barrier certificates; Wang, Ames & Egerstedt 2017).
//!
//! minimise ||u - u_nom||^2 over the agents' velocities u (single
//! integrators), subject to control barrier function rows
//! `a^T u <= gamma alpha(h)` with alpha(h) = h (linear) or h^3 (cubic):
//! - pairs: h_ij = ||x_ij||^2 - D_s^2, a = -2 x_ij at i, +2 x_ij at j;
//! - circular obstacles (c, r): h = ||x_i - c||^2 - (r + D_s/2)^2 (agents are
//!   discs of radius D_s/2, the Robotarium's rule for walls; its point
//!   obstacles use a margin of D_s instead), a = -2 (x_i - c) at i;
//! - workspace walls: h = distance of the agent's disc to the wall;
//! - kept edges (Wang, Ames & Egerstedt 2016): h = R^2 - ||x_ij||^2;
//! - the global lambda_2 barrier (Capelli & Sabattini 2020) on the smooth
//!   proximity weights with range R: -grad lambda_2(x)^T u <= gamma alpha(lambda_2 - eps);
//!
//! and the speed limit ||u_i|| <= u_max as a second-order cone (exact) or
//! |u_ik| <= u_max (box).
//!
//! Scale: a pair row can only bind when gamma alpha(h) < 2 ||x_ij|| v_rel,
//! v_rel = max ||u_i - u_j|| under the speed limit (2 u_max euclidean,
//! 2 sqrt(2) u_max box), so pairs farther apart than the root of
//! gamma alpha(d^2 - D_s^2) = 2 d v_rel are dropped (found with the spatial
//! grid, never all pairs); the optimum is unchanged.
//!
//! When the hard problem is infeasible, every barrier row gets a slack
//! delta >= 0 penalised by RHO_L1 delta + RHO_L2 delta^2 / 2 (an exact
//! penalty: only rows that must be violated are), and the answer says which
//! rows were relaxed and by how much. The speed limit is never relaxed
//! (u = 0 always satisfies it).

use super::barrier_qp;
pub use super::barrier_qp::{ACTIVE_TOL, RHO_L1, RHO_L2};
use super::team::{MovingObstacle, Team, TeamOutcome};
use super::{RunInfo, Settings};
use crate::deadline::Deadline;
use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

/// alpha in the barrier condition dh/dt >= -gamma alpha(h).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum Barrier {
    /// alpha(h) = h.
    Linear,
    /// alpha(h) = h^3 (the Robotarium's default).
    #[default]
    Cubic,
}

impl Barrier {
    /// alpha(h).
    pub fn alpha(self, h: f64) -> f64 {
        match self {
            Self::Linear => h,
            Self::Cubic => h * h * h,
        }
    }
}

/// The norm of the speed limit.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum SpeedNorm {
    /// ||u_i||_2 <= u_max, a second-order cone.
    #[default]
    Euclidean,
    /// |u_ix|, |u_iy| <= u_max.
    Box,
}

/// A circular obstacle (radius 0: a point).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct Obstacle {
    /// Centre (m).
    pub center: [f64; 2],
    /// Radius (m); 0 for a point obstacle.
    pub radius: f64,
}

/// Axis-aligned rectangle the agents' discs must stay in.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct Workspace {
    /// Lower-left corner (m).
    pub min: [f64; 2],
    /// Upper-right corner (m).
    pub max: [f64; 2],
}

/// The Robotarium's centre-to-centre safety distance D_s (m).
pub const DEFAULT_SAFETY_DISTANCE: f64 = 0.15;
/// The Robotarium's barrier gain gamma.
pub const DEFAULT_GAMMA: f64 = 100.0;

/// Checks a workspace (pointer `at`): finite corners, and wider than the
/// safety distance on both axes so every disc fits.
pub fn check_workspace(
    errs: &mut crate::validate::Invalids,
    at: &str,
    w: &Workspace,
    safety_distance: f64,
) {
    crate::validate::points(errs, &format!("{at}/min"), &[w.min]);
    crate::validate::points(errs, &format!("{at}/max"), &[w.max]);
    for k in 0..2 {
        if w.max[k] - w.min[k] <= safety_distance {
            errs.push(
                format!("{at}/max/{k}"),
                "the workspace must be wider than the safety distance",
            );
        }
    }
}

/// One problem instance; see the module docs for each term. Defaults are
/// the Robotarium's: cubic barrier, gamma = 100, D_s = 0.15 m.
#[derive(Debug, Clone, PartialEq)]
pub struct Problem {
    /// Agent positions (m), one row per agent.
    pub positions: Vec<[f64; 2]>,
    /// Desired velocities (m/s), one row per agent.
    pub nominal: Vec<[f64; 2]>,
    /// Centre-to-centre safety distance D_s (m).
    pub safety_distance: f64,
    /// Barrier gain (1/s for linear; 1/(s m^4) for cubic).
    pub gamma: f64,
    /// alpha(h) in the barrier condition.
    pub barrier: Barrier,
    /// Circular obstacles.
    pub obstacles: Vec<Obstacle>,
    /// Speed limit (m/s); `None` leaves speeds free (and disables pruning).
    pub u_max: Option<f64>,
    /// The norm of the speed limit.
    pub speed_norm: SpeedNorm,
    /// Rectangle the agents' discs stay in.
    pub workspace: Option<Workspace>,
    /// Edges whose length must stay within `range`.
    pub keep_edges: Vec<[usize; 2]>,
    /// Communication range R (m) for kept edges and the lambda_2 barrier.
    pub range: Option<f64>,
    /// Keep lambda_2 of the smooth proximity graph (range R) above this.
    pub min_lambda2: Option<f64>,
    /// f: wall rows use f gamma.
    pub wall_gain_factor: f64,
}

impl Default for Problem {
    fn default() -> Self {
        Self {
            positions: Vec::new(),
            nominal: Vec::new(),
            safety_distance: 0.15,
            gamma: 100.0,
            barrier: Barrier::Cubic,
            obstacles: Vec::new(),
            u_max: None,
            speed_norm: SpeedNorm::Euclidean,
            workspace: None,
            keep_edges: Vec::new(),
            range: None,
            min_lambda2: None,
            wall_gain_factor: 1.0,
        }
    }
}

/// What a constraint row protects.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Row {
    /// Collision avoidance between agents i and j.
    Pair(usize, usize),
    /// An agent kept off an obstacle.
    Obstacle {
        /// The agent.
        agent: usize,
        /// The obstacle's index.
        obstacle: usize,
    },
    /// Wall 2k is axis k's minimum, 2k + 1 its maximum (x_min, x_max,
    /// y_min, y_max, z_min, z_max).
    Workspace {
        /// The agent.
        agent: usize,
        /// 0..2 dim.
        wall: usize,
    },
    /// A kept edge (i, j) within range.
    KeepEdge(usize, usize),
    /// The lambda_2 barrier.
    Lambda2,
    /// Agent i's speed limit.
    Speed(usize),
    /// An actuator limit of a unicycle or double integrator (never relaxed).
    Actuator {
        /// The agent.
        agent: usize,
        /// Which limit.
        limit: Limit,
    },
}

/// The actuator limits of the robot models (`docs/dynamics.md` §1).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Limit {
    /// |v| <= v_max (unicycle; a double integrator's v_max is a relaxable
    /// `Row::Speed` barrier).
    LinearSpeed,
    /// |omega| <= omega_max.
    AngularSpeed,
    /// A wheel at its speed limit.
    Wheel,
    /// ||a|| <= a_max.
    Acceleration,
}

/// The solve: controls (or none), status, active rows and relaxed rows.
#[derive(Debug, Clone, PartialEq)]
pub struct Outcome {
    /// None when no usable solution was found (see `info.status`).
    pub controls: Option<Vec<[f64; 2]>>,
    /// How the solve ended.
    pub info: RunInfo,
    /// ||u - u_nom||^2 of the returned controls.
    pub objective: Option<f64>,
    /// Rows that hold with equality at the answer.
    pub active: Vec<Row>,
    /// Relaxed rows with their slack (only for `InfeasibleRelaxed`).
    pub slacks: Vec<(Row, f64)>,
    /// Pair rows kept after pruning.
    pub pairs_considered: usize,
    /// lambda_2 of the smooth proximity graph, when the barrier is on.
    pub lambda2: Option<f64>,
}

/// Largest relative speed between two agents under the speed limit.
fn relative_speed(u_max: f64, norm: SpeedNorm) -> f64 {
    match norm {
        SpeedNorm::Euclidean => 2.0 * u_max,
        SpeedNorm::Box => 2.0 * std::f64::consts::SQRT_2 * u_max,
    }
}

/// Distance beyond which a pair row cannot bind: the root d > D of
/// gamma alpha(d^2 - D^2) = 2 d v (the left side is convex, the right linear).
pub fn pruning_radius(p: &Problem, u_max: f64) -> f64 {
    cutoff(p.safety_distance, p.gamma, p.barrier, u_max, p.speed_norm)
}

/// [`pruning_radius`] from the parameters alone (the cost model needs it
/// before a problem exists).
pub fn cutoff(d0: f64, gamma: f64, barrier: Barrier, u_max: f64, norm: SpeedNorm) -> f64 {
    let v = relative_speed(u_max, norm);
    let f = |d: f64| gamma * barrier.alpha(d * d - d0 * d0) - 2.0 * d * v;
    let (mut lo, mut hi) = (d0, d0.max(1e-9) * 2.0);
    while f(hi) < 0.0 && hi.is_finite() {
        lo = hi;
        hi *= 2.0;
    }
    for _ in 0..100 {
        let mid = 0.5 * (lo + hi);
        if f(mid) < 0.0 {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    hi
}

impl Problem {
    /// The same problem as a team of discs of radius D_s / 2 in the plane.
    pub fn team(&self) -> Team {
        let lift = |p: &[f64; 2]| [p[0], p[1], 0.0];
        Team {
            dim: 2,
            positions: self.positions.iter().map(lift).collect(),
            nominal: self.nominal.iter().map(lift).collect(),
            radii: vec![self.safety_distance / 2.0; self.positions.len()],
            gamma: self.gamma,
            barrier: self.barrier,
            obstacles: self
                .obstacles
                .iter()
                .map(|o| MovingObstacle {
                    center: lift(&o.center),
                    radius: o.radius,
                    velocity: [0.0; 3],
                })
                .collect(),
            workspace: self.workspace.map(|w| (lift(&w.min), lift(&w.max))),
            wall_gain_factor: self.wall_gain_factor,
            vertical_scale: 1.0,
            u_max: self.u_max,
            speed_norm: self.speed_norm,
            speed_polygon: None,
            speed_bound: None,
            keep_edges: self.keep_edges.clone(),
            range: self.range,
            min_lambda2: self.min_lambda2,
            mode: super::decentralized::Mode::Centralized,
        }
    }
}

fn planar(out: TeamOutcome) -> Outcome {
    Outcome {
        controls: out
            .controls
            .map(|c| c.into_iter().map(|u| [u[0], u[1]]).collect()),
        info: out.info,
        objective: out.objective,
        active: out.active,
        slacks: out.slacks,
        pairs_considered: out.pairs_considered,
        lambda2: out.lambda2,
    }
}

/// Solves the safe-velocity QP; falls back to the slack relaxation when the
/// hard problem is infeasible.
pub fn solve(p: &Problem, settings: &Settings, deadline: &Deadline) -> Outcome {
    planar(p.team().solve(settings, deadline))
}

/// The same QP with every pair, obstacle and wall row (no pruning): the
/// baseline that [`solve`] must match, for tests and benchmarks.
pub fn solve_all_pairs(p: &Problem, settings: &Settings) -> Outcome {
    let team = p.team();
    let rows = team.rows(&Deadline::never(), false);
    planar(team.solve_rows(rows, settings, &Deadline::never()))
}

/// Largest violation by `u` of every barrier row, unpruned (<= 0 when all hold).
pub fn max_violation(p: &Problem, u: &[[f64; 2]]) -> f64 {
    let rows = p.team().rows(&Deadline::never(), false);
    let x: Vec<f64> = u.iter().flatten().copied().collect();
    barrier_qp::max_violation(&rows.program.barriers, &x)
}
