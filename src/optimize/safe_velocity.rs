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

use clarabel::solver::{DefaultSolver, IPSolver, SupportedConeT};
use nalgebra::Vector2;

use super::csc::Triplets;
use super::{RunInfo, Settings, SolveStatus};
use crate::deadline::Deadline;
use crate::graph::builders::{grid_pairs, proximity, ProximityWeight};
use crate::spectral::{fiedler, gradient};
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

impl Obstacle {
    /// Checks the obstacle (pointer `at`): a finite centre and a finite
    /// radius >= 0 (0 is a point obstacle), the same rule on every endpoint.
    pub fn validate(&self, at: &str, errs: &mut crate::validate::Invalids) {
        crate::validate::points(errs, &format!("{at}/center"), &[self.center]);
        let p = format!("{at}/radius");
        crate::validate::check_finite(errs, || p.clone(), self.radius, crate::validate::MAX_COORD);
        if self.radius < 0.0 {
            errs.push(p, format!("must be nonnegative, got {}", self.radius));
        }
    }
}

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
    /// Wall 0..4: x_min, x_max, y_min, y_max.
    Workspace {
        /// The agent.
        agent: usize,
        /// 0..4: x_min, x_max, y_min, y_max.
        wall: usize,
    },
    /// A kept edge (i, j) within range.
    KeepEdge(usize, usize),
    /// The lambda_2 barrier.
    Lambda2,
    /// Agent i's speed limit.
    Speed(usize),
}

/// Penalties of the relaxed problem (module docs).
pub const RHO_L1: f64 = 1e4;
/// Penalty weight of the lambda_2 row's slack in the relaxation.
pub const RHO_L2: f64 = 1e2;
/// A row is reported active when its slack is below this (scaled by 1 + |b|).
pub const ACTIVE_TOL: f64 = 1e-6;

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

struct Rows {
    rows: Vec<Row>,
    a: Vec<Vec<(usize, f64)>>,
    b: Vec<f64>,
}

impl Rows {
    fn push(&mut self, row: Row, a: Vec<(usize, f64)>, b: f64) {
        self.rows.push(row);
        self.a.push(a);
        self.b.push(b);
    }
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

fn v(p: [f64; 2]) -> Vector2<f64> {
    Vector2::new(p[0], p[1])
}

/// Builds the barrier rows (everything but the speed limit).
fn barrier_rows(p: &Problem, deadline: &Deadline, prune: bool) -> (Rows, usize, Option<f64>) {
    let n = p.positions.len();
    let mut rows = Rows {
        rows: Vec::new(),
        a: Vec::new(),
        b: Vec::new(),
    };
    let alpha = |h: f64| p.gamma * p.barrier.alpha(h);
    let pts: Vec<Vec<f64>> = p.positions.iter().map(|x| x.to_vec()).collect();
    let cutoff = match p.u_max {
        Some(u) if prune => pruning_radius(p, u),
        _ => f64::INFINITY,
    };
    let pairs = if cutoff.is_finite() {
        grid_pairs(&pts, cutoff, usize::MAX).expect("finite positions and radius")
    } else {
        let mut all = Vec::with_capacity(n * n.saturating_sub(1) / 2);
        for i in 0..n {
            for j in i + 1..n {
                all.push((i, j, (v(p.positions[i]) - v(p.positions[j])).norm_squared()));
            }
        }
        all
    };
    let considered = pairs.len();
    let d2 = p.safety_distance * p.safety_distance;
    for (i, j, dist2) in pairs {
        let x = v(p.positions[i]) - v(p.positions[j]);
        rows.push(
            Row::Pair(i, j),
            vec![
                (2 * i, -2.0 * x.x),
                (2 * i + 1, -2.0 * x.y),
                (2 * j, 2.0 * x.x),
                (2 * j + 1, 2.0 * x.y),
            ],
            alpha(dist2 - d2),
        );
    }
    let vmax = p.u_max.filter(|_| prune).map(|u| match p.speed_norm {
        SpeedNorm::Euclidean => u,
        SpeedNorm::Box => std::f64::consts::SQRT_2 * u,
    });
    for (k, o) in p.obstacles.iter().enumerate() {
        let margin = o.radius + p.safety_distance / 2.0;
        for i in 0..n {
            let x = v(p.positions[i]) - v(o.center);
            let b = alpha(x.norm_squared() - margin * margin);
            if vmax.is_some_and(|vm| b >= 2.0 * x.norm() * vm) {
                continue;
            }
            rows.push(
                Row::Obstacle {
                    agent: i,
                    obstacle: k,
                },
                vec![(2 * i, -2.0 * x.x), (2 * i + 1, -2.0 * x.y)],
                b,
            );
        }
    }
    if let Some(w) = p.workspace {
        let r = p.safety_distance / 2.0;
        for i in 0..n {
            let x = p.positions[i];
            // Wall distances h >= 0 with dh/dt = +-u: -dh/dt <= gamma alpha(h).
            let walls = [
                (2 * i, 1.0, x[0] - r - w.min[0]),
                (2 * i, -1.0, w.max[0] - r - x[0]),
                (2 * i + 1, 1.0, x[1] - r - w.min[1]),
                (2 * i + 1, -1.0, w.max[1] - r - x[1]),
            ];
            for (wall, (col, sign, h)) in walls.into_iter().enumerate() {
                let b = alpha(h);
                if vmax.is_some_and(|vm| b >= vm) {
                    continue;
                }
                rows.push(Row::Workspace { agent: i, wall }, vec![(col, -sign)], b);
            }
        }
    }
    if let Some(range) = p.range {
        for &[i, j] in &p.keep_edges {
            let x = v(p.positions[i]) - v(p.positions[j]);
            rows.push(
                Row::KeepEdge(i, j),
                vec![
                    (2 * i, 2.0 * x.x),
                    (2 * i + 1, 2.0 * x.y),
                    (2 * j, -2.0 * x.x),
                    (2 * j + 1, -2.0 * x.y),
                ],
                alpha(range * range - x.norm_squared()),
            );
        }
    }
    let mut lambda2 = None;
    if let (Some(eps), Some(range)) = (p.min_lambda2, p.range) {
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
                .flat_map(|(i, gi)| [(2 * i, -gi[0]), (2 * i + 1, -gi[1])])
                .collect();
            rows.push(Row::Lambda2, a, alpha(f.lambda2 - eps));
            lambda2 = Some(f.lambda2);
        }
    }
    (rows, considered, lambda2)
}

/// Solves the safe-velocity QP; falls back to the slack relaxation when the
/// hard problem is infeasible.
pub fn solve(p: &Problem, settings: &Settings, deadline: &Deadline) -> Outcome {
    let (rows, considered, lambda2) = barrier_rows(p, deadline, true);
    solve_rows(p, rows, considered, lambda2, settings, deadline)
}

/// The same QP with every pair, obstacle and wall row (no pruning): the
/// baseline that [`solve`] must match, for tests and benchmarks.
pub fn solve_all_pairs(p: &Problem, settings: &Settings) -> Outcome {
    let (rows, considered, lambda2) = barrier_rows(p, &Deadline::never(), false);
    solve_rows(p, rows, considered, lambda2, settings, &Deadline::never())
}

fn solve_rows(
    p: &Problem,
    rows: Rows,
    considered: usize,
    lambda2: Option<f64>,
    settings: &Settings,
    deadline: &Deadline,
) -> Outcome {
    let budget = |s: &Settings| s.capped(deadline.remaining());
    let hard = run(p, &rows, false, &budget(settings));
    if hard.0.status != SolveStatus::Infeasible {
        return finish(p, &rows, hard, considered, lambda2, false);
    }
    let relaxed = run(p, &rows, true, &budget(settings));
    let mut out = finish(p, &rows, relaxed, considered, lambda2, true);
    if out.info.status.has_solution() {
        out.info.status = SolveStatus::InfeasibleRelaxed;
    } else {
        out.info.status = SolveStatus::Infeasible;
    }
    out
}

type Run = (RunInfo, Vec<f64>, Vec<f64>);

/// One clarabel solve; with `relaxed`, a slack per barrier row.
fn run(p: &Problem, rows: &Rows, relaxed: bool, settings: &Settings) -> Run {
    let n = p.positions.len();
    let k = rows.rows.len();
    let nvar = 2 * n + if relaxed { k } else { 0 };
    let mut pm = Triplets::new(nvar, nvar);
    let mut q = vec![0.0; nvar];
    for i in 0..n {
        for c in 0..2 {
            pm.push(2 * i + c, 2 * i + c, 1.0);
            q[2 * i + c] = -p.nominal[i][c];
        }
    }
    if relaxed {
        for j in 0..k {
            pm.push(2 * n + j, 2 * n + j, RHO_L2);
            q[2 * n + j] = RHO_L1;
        }
    }
    let mut a = Triplets::new(0, nvar);
    let mut b = Vec::new();
    let mut r = 0;
    let mut grow = |a: &mut Triplets, extra: usize| {
        a.set_rows(r + extra);
        let first = r;
        r += extra;
        first
    };
    for (j, (coeffs, &bj)) in rows.a.iter().zip(&rows.b).enumerate() {
        let row = grow(&mut a, 1);
        for &(col, val) in coeffs {
            a.push(row, col, val);
        }
        if relaxed {
            a.push(row, 2 * n + j, -1.0);
        }
        b.push(bj);
    }
    if relaxed {
        for j in 0..k {
            let row = grow(&mut a, 1);
            a.push(row, 2 * n + j, -1.0);
            b.push(0.0);
        }
    }
    let mut cones = vec![SupportedConeT::NonnegativeConeT(b.len())];
    if let Some(u_max) = p.u_max {
        match p.speed_norm {
            SpeedNorm::Box => {
                for col in 0..2 * n {
                    for sign in [1.0, -1.0] {
                        let row = grow(&mut a, 1);
                        a.push(row, col, sign);
                        b.push(u_max);
                    }
                }
                cones[0] = SupportedConeT::NonnegativeConeT(b.len());
            }
            SpeedNorm::Euclidean => {
                for i in 0..n {
                    let row = grow(&mut a, 3);
                    b.extend([u_max, 0.0, 0.0]);
                    a.push(row + 1, 2 * i, -1.0);
                    a.push(row + 2, 2 * i + 1, -1.0);
                    cones.push(SupportedConeT::SecondOrderConeT(3));
                }
            }
        }
    }
    // P is diagonal, so it is its own upper triangle, as clarabel wants.
    let (pm, am) = (pm.into_csc(), a.into_csc());
    let mut solver = match DefaultSolver::new(&pm, &q, &am, &b, &cones, settings.clarabel()) {
        Ok(s) => s,
        Err(_) => {
            return (RunInfo::not_started(), Vec::new(), Vec::new());
        }
    };
    solver.solve();
    let s = &solver.solution;
    (RunInfo::from_solution(s), s.x.clone(), s.s.clone())
}

fn finish(
    p: &Problem,
    rows: &Rows,
    run: Run,
    considered: usize,
    lambda2: Option<f64>,
    relaxed: bool,
) -> Outcome {
    let (info, x, slack) = run;
    let n = p.positions.len();
    if !info.status.has_solution() || x.len() < 2 * n || x.iter().any(|v| !v.is_finite()) {
        return Outcome {
            controls: None,
            info,
            objective: None,
            active: Vec::new(),
            slacks: Vec::new(),
            pairs_considered: considered,
            lambda2,
        };
    }
    let mut controls: Vec<[f64; 2]> = (0..n).map(|i| [x[2 * i], x[2 * i + 1]]).collect();
    // The interior-point answer meets the speed cone only to its tolerance;
    // the contract never relaxes the limit, so it holds exactly here.
    match p.speed_norm {
        SpeedNorm::Euclidean => {
            crate::control::saturate(&mut controls, p.u_max);
        }
        SpeedNorm::Box => {
            if let Some(m) = p.u_max {
                controls
                    .iter_mut()
                    .flatten()
                    .for_each(|v| *v = v.clamp(-m, m));
            }
        }
    }
    let objective = controls
        .iter()
        .zip(&p.nominal)
        .map(|(u, w)| (u[0] - w[0]).powi(2) + (u[1] - w[1]).powi(2))
        .sum();
    let mut active: Vec<Row> = rows
        .rows
        .iter()
        .zip(&rows.b)
        .zip(&slack)
        .filter(|((_, b), s)| **s <= ACTIVE_TOL * (1.0 + b.abs()))
        .map(|((r, _), _)| *r)
        .collect();
    if let Some(u_max) = p.u_max {
        for (i, u) in controls.iter().enumerate() {
            let speed = match p.speed_norm {
                SpeedNorm::Euclidean => u[0].hypot(u[1]),
                SpeedNorm::Box => u[0].abs().max(u[1].abs()),
            };
            if speed >= u_max * (1.0 - ACTIVE_TOL) {
                active.push(Row::Speed(i));
            }
        }
    }
    let slacks = if relaxed {
        rows.rows
            .iter()
            .enumerate()
            .map(|(j, r)| (*r, x[2 * n + j].max(0.0)))
            .filter(|(_, d)| *d > ACTIVE_TOL)
            .collect()
    } else {
        Vec::new()
    };
    Outcome {
        controls: Some(controls),
        info,
        objective: Some(objective),
        active,
        slacks,
        pairs_considered: considered,
        lambda2,
    }
}

/// Largest violation by `u` of every barrier row, unpruned (<= 0 when all hold).
pub fn max_violation(p: &Problem, u: &[[f64; 2]]) -> f64 {
    let (rows, _, _) = barrier_rows(p, &Deadline::never(), false);
    rows.a
        .iter()
        .zip(&rows.b)
        .map(|(a, b)| {
            a.iter()
                .map(|&(col, val)| val * u[col / 2][col % 2])
                .sum::<f64>()
                - b
        })
        .fold(f64::NEG_INFINITY, f64::max)
}
