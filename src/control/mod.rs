//! Control laws for single-integrator teams (`dx_i/dt = u_i`, positions in m,
//! velocities in m/s), behind one [`Law`] type: each law is one module of
//! [`laws`] (its parameters, defaults, validation, wire form and behaviour),
//! and the algorithms they share live beside it.
//!
//! A law maps positions (and, for the stateful ones, a [`LawState`]) to
//! controls. Stateful laws split in two parts, as a hybrid system does:
//! - a discrete update at each control step ([`Controller::update`]): link
//!   additions and deletions (Zavlanos & Pappas 2008), edges joining the
//!   Ji & Egerstedt tension graph; it returns the [`Event`]s;
//! - a continuous flow ([`Controller::evaluate`]): the controls, and the time
//!   derivative of the continuous state (the Yang et al. estimator), which the
//!   simulation core integrates together with the positions.
//!
//! [`Controller::step`] is what one `/v1/control/step` call does: the update,
//! the controls, and the estimator advanced over `dt` with positions held.
//!
//! Families (section 4 of the design notes): task laws in [`task`],
//! continuous-feedback connectivity in [`tension`] and [`potential`], hybrid
//! in [`hybrid`], optimization-based in [`filter`] (the safe-velocity QP with
//! the lambda_2 barrier), [`kim_mesbahi`] (SDP on the step) and [`ascent`]
//! (supergradient ascent on the distributed estimate of [`estimator`]).

pub mod deadlock;
pub mod filter;
mod law;
pub mod laws;
// The law-only algorithms live in their laws; these paths stay public.
pub use laws::{ascent, estimator, hybrid, kim_mesbahi, tension};
pub use potential::PotentialVariant;
pub use task::Falloff;
pub mod model;
pub mod period;
pub mod potential;
pub mod task;

use crate::deadline::Deadline;
use crate::graph::builders::{proximity, ProximityWeight};
use crate::graph::Graph;
pub use crate::optimize::team::MovingObstacle as Obstacle;
use crate::validate::Invalids;

pub use law::{
    advance_estimator, Controller, Diagnostics, Eval, Step, StepError, MAX_ESTIMATOR_SUBSTEPS,
};
pub use laws::{GoalMode, Law, KINDS};

/// A position or velocity. The laws are written once for the plane and for
/// space: a planar team has every third entry 0, which every law keeps 0
/// (each is built from differences of positions and the scene's points, so
/// a zero third entry stays exactly zero).
pub use crate::optimize::team::P3;

/// Which graph the graph-based task laws use.
#[derive(Debug, Clone, PartialEq)]
pub enum GraphRule {
    /// Fixed edges; directed edge (i, j) means i uses j's state.
    Edges(Graph),
    /// The disk graph of radius R (unit weights), rebuilt from positions.
    Radius(f64),
    /// Everyone sees everyone.
    Complete,
}

/// What the laws may refer to besides positions: the fixed data of a scenario.
#[derive(Debug, Clone, PartialEq)]
pub struct Scene {
    /// 2 (a planar team, third entries 0) or 3.
    pub dim: usize,
    /// The graph the task laws use.
    pub graph: GraphRule,
    /// The goal point of the goal laws (with per-agent goals, their centroid).
    pub goal: Option<P3>,
    /// One goal per agent, when the scene gives them.
    pub goals: Option<Vec<P3>>,
    /// Target shape: one point per agent; offsets z*_ij = f_i - f_j.
    pub formation: Option<Vec<P3>>,
    /// Discs or balls (radius 0: points), each with a constant velocity;
    /// their centres are where they are at the scene's time.
    pub obstacles: Vec<Obstacle>,
    /// Speed limit (m/s): every law's output is scaled into it, agent by agent.
    pub u_max: Option<f64>,
}

impl Default for Scene {
    fn default() -> Self {
        Self {
            dim: 2,
            graph: GraphRule::Complete,
            goal: None,
            goals: None,
            formation: None,
            obstacles: Vec::new(),
            u_max: None,
        }
    }
}

impl Scene {
    /// The scene `dt` seconds later: each obstacle moved along its velocity.
    pub fn advance(&mut self, dt: f64) {
        for o in &mut self.obstacles {
            axpy(&mut o.center, dt, o.velocity);
        }
    }

    /// The graph the task laws use at these positions.
    pub fn graph_at(&self, x: &[P3]) -> Graph {
        let n = x.len();
        match &self.graph {
            GraphRule::Edges(g) => g.clone(),
            GraphRule::Radius(r) => disk_graph(x, *r, ProximityWeight::Constant),
            GraphRule::Complete => crate::graph::builders::complete(n),
        }
    }
}

/// The proximity graph at `x` (no edge limit: laws run on validated sizes).
pub fn disk_graph(x: &[P3], radius: f64, weight: ProximityWeight) -> Graph {
    let pts: Vec<Vec<f64>> = x.iter().map(|p| p.to_vec()).collect();
    proximity(&pts, radius, weight, usize::MAX)
        .unwrap_or_else(|_| Graph::from_parts_unchecked(x.len(), Vec::new(), Vec::new(), false))
}

/// State that travels with the request and response (the service keeps none).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct LawState {
    /// The link set of `edge_tension` or `hybrid_links` (i < j).
    pub links: Option<Vec<[usize; 2]>>,
    /// The Yang et al. estimator of `lambda2_ascent`.
    pub estimator: Option<estimator::EstimatorState>,
    /// The rows active at the last filter's answer: the next tick's warm
    /// start (it changes the work, never the answer).
    pub filter: Option<Vec<crate::optimize::barrier_qp::Key<crate::optimize::rows::Row>>>,
}

impl LawState {
    /// FNV-1a 64 of the contents, as 16 hex digits: the state protocol's
    /// check that a state comes back as it went out. It catches edits and
    /// corruption; it is no security boundary (any replica must be able to
    /// compute it, so it holds no secret).
    pub fn digest(&self) -> String {
        let mut h: u64 = 0xcbf2_9ce4_8422_2325;
        let mut eat = |bytes: &[u8]| {
            for &b in bytes {
                h ^= u64::from(b);
                h = h.wrapping_mul(0x0100_0000_01b3);
            }
        };
        if let Some(l) = &self.links {
            eat(b"links");
            for &[i, j] in l {
                eat(&(i as u64).to_le_bytes());
                eat(&(j as u64).to_le_bytes());
            }
        }
        if let Some(e) = &self.estimator {
            eat(b"estimator");
            for v in e.to_vec() {
                eat(&v.to_bits().to_le_bytes());
            }
        }
        if let Some(f) = &self.filter {
            eat(b"filter");
            for k in f {
                eat(format!("{k:?}").as_bytes());
            }
        }
        format!("{h:016x}")
    }
}

/// What a hybrid or hysteresis law did to its links this step.
#[derive(Debug, Clone, PartialEq)]
pub enum Event {
    /// A link joined.
    Added([usize; 2]),
    /// A link was deleted (its removal keeps the graph connected).
    Deleted([usize; 2]),
    /// A deletion request refused, and why.
    Denied([usize; 2], &'static str),
    /// A kept link found longer than its range: only a discrete-time step
    /// too coarse for the law can do this; reported, never hidden.
    Lost([usize; 2]),
}

/// Why a law could not produce controls.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ControlError {
    /// The input does not fit the law (pointers relative to the request).
    #[error("{0}")]
    Invalid(Invalids),
    /// A numerical method failed on this input.
    #[error("{0}")]
    Numerical(String),
    /// The time budget ran out.
    #[error("the time budget ran out")]
    OutOfTime,
}

impl From<Invalids> for ControlError {
    fn from(e: Invalids) -> Self {
        Self::Invalid(e)
    }
}

/// Scales each agent's control into the speed limit; returns how many were
/// scaled. The limit holds exactly: a scaled vector whose rounded norm still
/// exceeds it is shrunk by one ulp-sized step more.
pub fn saturate(u: &mut [P3], u_max: Option<f64>) -> usize {
    let Some(umax) = u_max else { return 0 };
    let mut count = 0;
    for ui in u.iter_mut() {
        let s = norm(*ui);
        if s > umax {
            let mut f = umax / s;
            while norm(scale(*ui, f)) > umax {
                f *= 1.0 - f64::EPSILON;
            }
            *ui = scale(*ui, f);
            count += 1;
        }
    }
    count
}

/// Adds v to u, agent by agent.
pub(crate) fn add(u: &mut [P3], v: &[P3]) {
    for (a, b) in u.iter_mut().zip(v) {
        axpy(a, 1.0, *b);
    }
}

/// Canonical undirected pair.
pub(crate) fn pair(i: usize, j: usize) -> [usize; 2] {
    [i.min(j), i.max(j)]
}

pub(crate) use crate::optimize::team::{dot, sub};

pub(crate) fn norm2(a: P3) -> f64 {
    dot(a, a)
}

/// ||a||, as hypot so a planar vector's norm is the 2-D hypot exactly.
pub(crate) fn norm(a: P3) -> f64 {
    a[0].hypot(a[1]).hypot(a[2])
}

pub(crate) fn scale(a: P3, k: f64) -> P3 {
    [k * a[0], k * a[1], k * a[2]]
}

/// u += k v.
pub fn axpy(u: &mut P3, k: f64, v: P3) {
    u[0] += k * v[0];
    u[1] += k * v[1];
    u[2] += k * v[2];
}

/// A deadline-aware lambda_2 of an undirected graph.
pub fn lambda2_of(g: &Graph, deadline: &Deadline) -> Result<f64, ControlError> {
    match crate::spectral::lambda2(g, deadline) {
        Ok(v) => Ok(v),
        Err(crate::spectral::SpectralError::TimedOut) => Err(ControlError::OutOfTime),
        Err(e) => Err(ControlError::Numerical(e.to_string())),
    }
}

/// a + b / n: one term of a mean.
pub(crate) fn mean_step(a: P3, b: P3, n: f64) -> P3 {
    [a[0] + b[0] / n, a[1] + b[1] / n, a[2] + b[2] / n]
}

/// What a law's or the filter's cost depends on besides positions (kept
/// here, below both, so neither imports the other for it).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct CostScene {
    /// 2 or 3.
    pub dim: usize,
    /// The communication range the law would use.
    pub range: Option<f64>,
    /// The scene's speed limit.
    pub u_max: Option<f64>,
    /// The scene's obstacles.
    pub obstacles: usize,
}
