//! The safety / connectivity filter: the single-integrator safety QP of
//! [`crate::optimize::team`] (discs in the plane, balls in space) run on a
//! nominal law's output. With
//! `min_lambda2` it is the centralized lambda_2 barrier law (Capelli &
//! Sabattini 2020); without it, a collision and obstacle certificate.

use std::borrow::Cow;

use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

use super::deadlock::Deadlock;
use super::{Scene, P3};
use crate::deadline::Deadline;
use crate::optimize::barrier_qp::Key;
use crate::optimize::decentralized::Mode;
use crate::optimize::qp_cost::{QpShape, QpSize};
use crate::optimize::rows::{self as sv, Barrier, Row, SpeedNorm};
use crate::optimize::speed_polygon::SpeedPolygon;
use crate::optimize::team::{Team, TeamOutcome};
use crate::optimize::{Settings, SolveStatus};
use crate::validate::{check_finite, Invalids, MAX_COORD};

/// An axis-aligned box the agents' discs (balls) stay in: one entry per
/// axis of the team (2 or 3).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct Workspace {
    /// Lower corner (m).
    pub min: Vec<f64>,
    /// Upper corner (m).
    pub max: Vec<f64>,
}

impl Workspace {
    /// Checks the box for agents `width` across (pointers below `at`): 2
    /// or 3 finite entries per corner, and wider than an agent on each axis.
    pub fn validate(&self, at: &str, width: f64, errs: &mut Invalids) {
        for (name, v) in [("min", &self.min), ("max", &self.max)] {
            if v.len() != self.min.len() || !(2..=3).contains(&v.len()) {
                errs.push(
                    format!("{at}/{name}"),
                    format!(
                        "has {} entries; a workspace is 2-D or 3-D, min and max alike",
                        v.len()
                    ),
                );
            }
            for (k, &c) in v.iter().enumerate() {
                check_finite(errs, || format!("{at}/{name}/{k}"), c, MAX_COORD);
            }
        }
        for (k, (lo, hi)) in self.min.iter().zip(&self.max).enumerate() {
            if hi - lo <= width {
                errs.push(
                    format!("{at}/max/{k}"),
                    "the workspace must be wider than the agents",
                );
            }
        }
    }

    /// The corners, third entries 0 in the plane.
    pub fn corners(&self) -> (P3, P3) {
        (lift(&self.min), lift(&self.max))
    }
}

/// A 2- or 3-entry vector as a point (absent entries 0).
pub fn lift(v: &[f64]) -> P3 {
    std::array::from_fn(|k| v.get(k).copied().unwrap_or(0.0))
}

// The one description of the safety filter: every endpoint and the
// simulator build their rows from it. `safe-velocity`'s flat form converts
// into it and also sets the three fields the step's `filter` does not spell
// (`vertical_scale`, `speed_polygon`, `keep_edges`).
/// QP parameters; the speed limit and obstacles come from the scene.
/// Defaults: the Robotarium's D_s = 0.15 m, gamma = 100, cubic barrier;
/// euclidean speed norm; no workspace; no connectivity rows. A request's
/// `filter` spells it as it is here.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(default, deny_unknown_fields)]
pub struct Filter {
    /// Centre-to-centre safety distance D_s (m).
    pub safety_distance: f64,
    /// Barrier gain gamma.
    pub gamma: f64,
    /// alpha(h) in dh/dt >= -gamma alpha(h).
    pub barrier: Barrier,
    /// The norm of the speed limit.
    pub speed_norm: SpeedNorm,
    /// Rectangle the agents' discs stay in.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub workspace: Option<Workspace>,
    /// Keep lambda_2 of the smooth proximity graph above this.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub min_lambda2: Option<f64>,
    /// Range R (m) of the lambda_2 barrier and kept edges; default the
    /// scene's communication radius.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub range: Option<f64>,
    /// Keep every scene-graph edge within the range.
    pub keep_graph_edges: bool,
    /// f: wall rows use f gamma (0.4 is the Robotarium's).
    pub wall_gain_factor: f64,
    /// One radius per agent (m), for a team of different sizes: pair (i, j)
    /// keeps r_i + r_j apart and agent i keeps r_i from obstacles and walls,
    /// in place of `safety_distance` / 2 for everyone.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub radii: Option<Vec<f64>>,
    /// One QP for the team, or one per agent with its share of each pair
    /// row (`docs/dynamics.md` §3: kept edges and the lambda_2 row stay whole).
    pub mode: Mode,
    /// A deadlock-resolution rule on the nominal ([`super::deadlock`]);
    /// none by default.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub deadlock: Option<Deadlock>,
    /// Solver settings.
    pub settings: Settings,
    /// c_z >= 1: the pair keep-out is c_z times taller (3-D).
    #[serde(skip)]
    pub vertical_scale: f64,
    /// Per-agent planar speed polygon (single integrators in the plane).
    #[serde(skip)]
    pub speed_polygon: Option<SpeedPolygon>,
    /// Links kept within the range, besides the scene graph's.
    #[serde(skip)]
    pub keep_edges: Vec<[usize; 2]>,
    /// What the filter commands when its program does not end solved.
    #[serde(skip)]
    pub fallback: Fallback,
}

/// What a filter commands when its program does not end solved.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub enum Fallback {
    /// The relaxed program's answer (`infeasible_relaxed`), or none: the
    /// status says which.
    #[default]
    Relaxed,
    /// Zero velocities unless the program ended solved: the Robotarium's
    /// convention (rps commands zeros unless cvxopt ends `optimal`), for
    /// the benchmark's peer row. The status still says how the solve ended.
    Stop,
}

impl Fallback {
    /// Leaves `controls` (of `n` agents) as this fallback commands them
    /// after a solve that ended `status`.
    pub fn command(self, controls: &mut Option<Vec<P3>>, status: SolveStatus, n: usize) {
        if self == Self::Stop && status != SolveStatus::Solved {
            *controls = Some(vec![[0.0; 3]; n]);
        }
    }
}

impl Default for Filter {
    fn default() -> Self {
        Self {
            safety_distance: sv::DEFAULT_SAFETY_DISTANCE,
            gamma: sv::DEFAULT_GAMMA,
            barrier: Barrier::Cubic,
            speed_norm: SpeedNorm::Euclidean,
            workspace: None,
            min_lambda2: None,
            range: None,
            keep_graph_edges: false,
            wall_gain_factor: 1.0,
            radii: None,
            mode: Mode::Centralized,
            deadlock: None,
            settings: Settings::default(),
            vertical_scale: 1.0,
            speed_polygon: None,
            keep_edges: Vec::new(),
            fallback: Fallback::Relaxed,
        }
    }
}

impl Filter {
    /// Checks the values (pointers below `at`, e.g. `/filter`).
    pub fn validate(&self, at: &str, errs: &mut Invalids) {
        let positive = |errs: &mut Invalids, name: &str, x: f64| {
            crate::validate::positive(errs, &format!("{at}/{name}"), x)
        };
        positive(errs, "wall_gain_factor", self.wall_gain_factor);
        if let Some(e) = self.min_lambda2 {
            check_finite(errs, || format!("{at}/min_lambda2"), e, MAX_COORD);
            if e < 0.0 {
                errs.push(
                    format!("{at}/min_lambda2"),
                    format!("must be nonnegative, got {e}"),
                );
            }
        }
        positive(errs, "safety_distance", self.safety_distance);
        positive(errs, "gamma", self.gamma);
        if let Some(r) = self.range {
            positive(errs, "range", r);
        }
        if let Some(r) = &self.radii {
            for (i, &x) in r.iter().enumerate() {
                positive(errs, &format!("radii/{i}"), x);
            }
        }
        if let Some(w) = &self.workspace {
            w.validate(&format!("{at}/workspace"), self.widest(), errs);
        }
        check_finite(
            errs,
            || format!("{at}/vertical_scale"),
            self.vertical_scale,
            MAX_COORD,
        );
        if self.vertical_scale < 1.0 {
            errs.push(
                format!("{at}/vertical_scale"),
                format!("must be at least 1, got {}", self.vertical_scale),
            );
        }
        if let Some(d) = &self.deadlock {
            d.validate(&format!("{at}/deadlock"), errs);
        }
        self.settings.validate(&format!("{at}/settings"), errs);
    }

    /// The widest agent (m); non-finite radii, which validation refuses,
    /// are left out so a price taken before validation stays finite.
    fn widest(&self) -> f64 {
        match &self.radii {
            Some(r) => {
                2.0 * r
                    .iter()
                    .copied()
                    .filter(|x| x.is_finite())
                    .fold(0.0, f64::max)
            }
            None => self.safety_distance,
        }
    }

    /// Checks what depends on the team of `n`: one radius per agent, a
    /// workspace with one entry per axis of the scene (the pointer is where
    /// the filter sits).
    pub fn require(&self, at: &str, scene: &Scene, n: usize, errs: &mut Invalids) {
        if let Some(r) = &self.radii {
            if r.len() != n {
                errs.push(
                    format!("{at}/radii"),
                    format!("has {} entries, expected one per agent ({n})", r.len()),
                );
            }
        }
        if let Some(w) = &self.workspace {
            if w.min.len() != scene.dim {
                errs.push(
                    format!("{at}/workspace/min"),
                    format!("has {} entries; the team is {}-D", w.min.len(), scene.dim),
                );
            }
        }
        for (k, &[i, j]) in self.keep_edges.iter().enumerate() {
            if i >= n || j >= n || i == j {
                errs.push(
                    format!("{at}/keep_edges/{k}"),
                    format!("[{i}, {j}] is not a pair of distinct agents in 0..{n}"),
                );
            }
        }
    }

    /// Has rows on velocities that only a first-order model can keep (kept
    /// edges, the lambda_2 barrier)?
    pub fn first_order_rows(&self) -> bool {
        self.needs_range()
    }

    /// Needs a range (kept edges or the lambda_2 barrier)?
    pub fn needs_range(&self) -> bool {
        self.min_lambda2.is_some() || self.keep_graph_edges || !self.keep_edges.is_empty()
    }

    /// What one filtered step costs at `x` (see [`crate::cost`]): the QP,
    /// and the Fiedler vector of the proximity graph for the lambda_2 row.
    /// A speed polygon without a `u_max` prunes at its farthest vertex, as
    /// a disc of that radius.
    pub fn cost<P: AsRef<[f64]>>(
        &self,
        x: &[P],
        scene: &super::CostScene,
        dense_max_nodes: usize,
    ) -> crate::cost::Cost {
        self.cost_and_size(x, scene, dense_max_nodes).0
    }

    /// [`Self::cost`] with the QP's size, for a refusal that describes it.
    pub fn cost_and_size<P: AsRef<[f64]>>(
        &self,
        x: &[P],
        scene: &super::CostScene,
        dense_max_nodes: usize,
    ) -> (crate::cost::Cost, QpSize) {
        let (u_max, speed_norm) = match (scene.u_max, &self.speed_polygon) {
            (None, Some(p)) => (Some(p.radius()), SpeedNorm::Euclidean),
            (u, _) => (u, self.speed_norm),
        };
        let shape = QpShape {
            safety_distance: self.widest(),
            gamma: self.gamma,
            barrier: self.barrier,
            u_max,
            speed_norm,
            polygon_rows: self.speed_polygon.as_ref().map_or(0, |p| p.rows().len()),
            obstacles: scene.obstacles,
            workspace: self.workspace.is_some(),
            keep_edges: self.keep_edges.len(),
            // The coupled program is priced on the top view (infinite
            // scale: every pair within reach in space is within reach
            // there), the upper count ROW_BYTES and the front were
            // calibrated with; counted exactly in space, a stacked crowd's
            // 3-D rows and fill came out 20 % over its price. A fleet's
            // parts are counted in the filter's own metric.
            vertical_scale: match (self.mode, scene.dim) {
                (Mode::Centralized, _) => f64::INFINITY,
                (Mode::Decentralized, 3) => self.vertical_scale,
                (Mode::Decentralized, _) => 1.0,
            },
        };
        let qp = QpSize::of(x, &shape);
        let mut cost = match self.mode {
            Mode::Centralized => qp.cost(),
            Mode::Decentralized => qp.decentralized_cost(),
        };
        if let (Some(_), Some(r)) = (self.min_lambda2, scene.range) {
            let edges = crate::graph::crowding::Crowding::of(x, r).pairs;
            cost = cost.and(crate::spectral::cost::fiedler(
                x.len(),
                edges,
                dense_max_nodes,
            ));
        }
        if let Some(d) = &self.deadlock {
            cost = cost.plus(d.cost(x, self.widest(), scene.obstacles));
        }
        (cost, qp)
    }

    /// The nominal the QP tracks: `u`, with the deadlock rule's term when
    /// the filter has one.
    pub fn nominal<'a>(&self, scene: &Scene, x: &[P3], u: &'a [P3]) -> Cow<'a, [P3]> {
        match &self.deadlock {
            Some(d) => Cow::Owned(d.nominal(x, u, &self.radii(x.len()), &scene.obstacles)),
            // Off by default: no copy of the nominal on every solve.
            None => Cow::Borrowed(u),
        }
    }

    /// Each agent's radius: its own, else half the safety distance.
    fn radii(&self, n: usize) -> Vec<f64> {
        self.radii
            .clone()
            .unwrap_or_else(|| vec![self.safety_distance / 2.0; n])
    }

    /// The QP instance for nominal `u` at `x`.
    pub fn team(&self, scene: &Scene, x: &[P3], u: &[P3], range: Option<f64>) -> Team {
        let mut keep_edges = self.keep_edges.clone();
        if let (true, Some(r)) = (self.keep_graph_edges, range) {
            keep_edges.extend(
                scene
                    .graph_at(x)
                    .edges()
                    .iter()
                    .copied()
                    .filter(|&[i, j]| super::norm2(super::sub(x[i], x[j])) <= r * r),
            );
        }
        Team {
            dim: scene.dim,
            positions: x.to_vec(),
            nominal: u.to_vec(),
            radii: self.radii(x.len()),
            gamma: self.gamma,
            barrier: self.barrier,
            obstacles: scene.obstacles.clone(),
            workspace: self.workspace.as_ref().map(Workspace::corners),
            wall_gain_factor: self.wall_gain_factor,
            vertical_scale: self.vertical_scale,
            u_max: scene.u_max,
            speed_norm: self.speed_norm,
            speed_polygon: self.speed_polygon.clone(),
            speed_bound: None,
            warm: Vec::new(),
            keep_edges,
            range,
            min_lambda2: self.min_lambda2,
            mode: self.mode,
        }
    }

    /// Solves the QP from the rows `warm` names (the last tick's active
    /// rows, or none); the outcome carries the status (never a silent zero).
    pub fn apply(
        &self,
        scene: &Scene,
        x: &[P3],
        u: &[P3],
        range: Option<f64>,
        warm: &[Key<Row>],
        deadline: &Deadline,
    ) -> TeamOutcome {
        let mut team = self.team(scene, x, &self.nominal(scene, x, u), range);
        team.warm = warm.to_vec();
        let mut out = team.solve(&self.settings, deadline);
        self.fallback
            .command(&mut out.controls, out.info.status, x.len());
        out
    }
}
