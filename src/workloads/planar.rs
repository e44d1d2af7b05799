//! Planar safe-velocity instances, as the benchmarks, the peer comparison
//! and the filter's tests write them: one [`Problem`] is one
//! [`crate::optimize::team::Team`] of discs in the plane (radius D_s / 2),
//! solved by the team's QP. It adds no rows of its own.

use crate::deadline::Deadline;
use crate::optimize::barrier_qp;
use crate::optimize::rows::{cutoff, Barrier, Row, SpeedNorm};
use crate::optimize::team::{MovingObstacle, Team, TeamOutcome};
use crate::optimize::{RunInfo, Settings};

/// A circular obstacle (radius 0: a point).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Obstacle {
    /// Centre (m).
    pub center: [f64; 2],
    /// Radius (m); 0 for a point obstacle.
    pub radius: f64,
}

/// Axis-aligned rectangle the agents' discs must stay in.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Workspace {
    /// Lower-left corner (m).
    pub min: [f64; 2],
    /// Upper-right corner (m).
    pub max: [f64; 2],
}

/// One planar instance. Defaults are the Robotarium's: cubic barrier,
/// gamma = 100, D_s = 0.15 m.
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

/// Distance beyond which a pair row cannot bind: the root d > D of
/// gamma alpha(d^2 - D^2) = 2 d v (the left side is convex, the right linear).
pub fn pruning_radius(p: &Problem, u_max: f64) -> f64 {
    cutoff(p.safety_distance, p.gamma, p.barrier, u_max, p.speed_norm)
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
            warm: Vec::new(),
            keep_edges: self.keep_edges.clone(),
            range: self.range,
            min_lambda2: self.min_lambda2,
            mode: crate::optimize::decentralized::Mode::Centralized,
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
    planar(team.solve_rows(rows, &[], settings, &Deadline::never()))
}

/// Largest violation by `u` of every barrier row, unpruned (<= 0 when all hold).
pub fn max_violation(p: &Problem, u: &[[f64; 2]]) -> f64 {
    let rows = p.team().rows(&Deadline::never(), false);
    let x: Vec<f64> = u.iter().flatten().copied().collect();
    barrier_qp::max_violation(&rows.program.barriers, &x)
}
