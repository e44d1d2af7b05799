//! [`Controller`]: a validated law in its scene, evaluated at positions.

use super::estimator::{self, EstimatorState};
use super::laws::{EstimatorLaw, LinkLaw};
use super::{saturate, ControlError, Event, GraphRule, Law, LawState, Scene, P3};
use crate::deadline::Deadline;
use crate::optimize::lambda2_subspace::Method;
use crate::optimize::team::TeamOutcome;
use crate::optimize::RunInfo;
use crate::validate::Invalids;

/// A law that passed validation against its scene and team size.
#[derive(Debug, Clone, PartialEq)]
pub struct Controller {
    law: Law,
    scene: Scene,
    n: usize,
}

/// What one evaluation of the law reports besides the controls.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Diagnostics {
    /// The last safe-velocity QP solved (lambda2_barrier or a filter).
    pub qp: Option<TeamOutcome>,
    /// The Kim & Mesbahi SDP: how it ended, its t, which program answered.
    pub sdp: Option<(RunInfo, Option<f64>, Method)>,
    /// Per-agent lambda_2 estimates (lambda2_ascent).
    pub lambda2_estimates: Option<Vec<f64>>,
    /// The connectivity potential's value (connectivity_potential).
    pub potential: Option<f64>,
    /// Agents whose control the tangent cone projected.
    pub projected: usize,
    /// Agents whose control the speed limit scaled.
    pub saturated: usize,
    /// Warnings for the caller (a disconnected potential, a non-rigid formation).
    pub warnings: Vec<String>,
    /// Edges that would make a distance formation's graph rigid.
    pub suggested_edges: Vec<[usize; 2]>,
}

/// Controls at one instant.
#[derive(Debug, Clone, PartialEq)]
pub struct Eval {
    /// None when a solver found no usable control: `failure` says which.
    pub u: Option<Vec<P3>>,
    /// d/dt of the estimator state (lambda2_ascent), integrated with x.
    pub d_estimator: Option<EstimatorState>,
    /// What the evaluation reports besides the controls.
    pub diagnostics: Diagnostics,
    /// (law kind, solver status) of the solve that failed.
    pub failure: Option<(&'static str, &'static str)>,
}

/// One control step: events, controls, and the state to send back.
#[derive(Debug, Clone, PartialEq)]
pub struct Step {
    /// The controls and diagnostics.
    pub eval: Eval,
    /// The discrete update's link events.
    pub events: Vec<Event>,
    /// The state to send back with the next step.
    pub state: LawState,
    /// The graph the law used (its links, or the scene graph).
    pub edges: Vec<[usize; 2]>,
    /// True when `edges` are directed (the pursuit cycle, a directed graph).
    pub directed: bool,
}

impl Controller {
    /// Checks that the scene has what the law needs (pointers are relative
    /// to the request body: `/law/...`, `/formation`, `/goal`).
    pub fn new(law: Law, scene: Scene, n: usize) -> Result<Self, Invalids> {
        let mut errs = Invalids::default();
        let (mut links_laws, mut ascents) = (0, 0);
        let radius = match scene.graph {
            GraphRule::Radius(r) => Some(r),
            _ => None,
        };
        law.visit(&mut |l| {
            let b = l.behaviour();
            if let Some(r) = b.range() {
                let kind = l.kind();
                if r.or(radius).is_none() {
                    errs.push(
                        "/law",
                        format!("{kind} needs a range: set its `range` or use a `communication_radius` graph"),
                    );
                }
                if n < 2 {
                    errs.push("/positions", format!("{kind} needs at least two agents"));
                }
            }
            b.require(&scene, n, &mut errs);
            links_laws += usize::from(b.links().is_some());
            ascents += usize::from(b.estimator().is_some());
        });
        if links_laws > 1 {
            errs.push(
                "/law",
                "at most one of edge_tension and hybrid_links per law (they own the link state)",
            );
        }
        if ascents > 1 {
            errs.push(
                "/law",
                "at most one lambda2_ascent per law (it owns the estimator state)",
            );
        }
        if let Some(f) = &scene.formation {
            if f.len() != n {
                errs.push(
                    "/formation",
                    format!("has {} points, expected one per agent ({n})", f.len()),
                );
            }
        }
        if let GraphRule::Edges(g) = &scene.graph {
            if g.n() != n {
                errs.push(
                    "/graph",
                    format!("is on {} nodes, expected one per agent ({n})", g.n()),
                );
            }
        }
        errs.into_result()?;
        Ok(Self { law, scene, n })
    }

    /// The validated law.
    pub fn law(&self) -> &Law {
        &self.law
    }

    /// The scene the law runs in.
    pub fn scene(&self) -> &Scene {
        &self.scene
    }

    /// Moves the scene's obstacles `dt` seconds along their velocities.
    pub fn advance_scene(&mut self, dt: f64) {
        self.scene.advance(dt);
    }

    /// The team size.
    pub fn n(&self) -> usize {
        self.n
    }

    /// A law's range: its own, or the scene's communication radius
    /// (validated to exist in [`Controller::new`]).
    pub fn range(&self, own: Option<f64>) -> f64 {
        own.or(match self.scene.graph {
            GraphRule::Radius(r) => Some(r),
            _ => None,
        })
        .expect("validated in Controller::new")
    }

    /// The link-state law, if any.
    fn links_law(&self) -> Option<&dyn LinkLaw> {
        let mut found = None;
        self.law.visit(&mut |l| {
            if let Some(k) = l.behaviour().links() {
                found = Some(k);
            }
        });
        found
    }

    fn estimator_law(&self) -> Option<&dyn EstimatorLaw> {
        let mut found = None;
        self.law.visit(&mut |l| {
            if let Some(a) = l.behaviour().estimator() {
                found = Some(a);
            }
        });
        found
    }

    /// The target shape, when the scene has one.
    pub fn formation(&self) -> Option<&[P3]> {
        self.scene.formation.as_deref()
    }

    /// The documented initial state at x, completed where `state` lacks parts;
    /// checks the sizes of what it has.
    pub fn complete_state(&self, x: &[P3], mut state: LawState) -> Result<LawState, Invalids> {
        let mut errs = Invalids::default();
        match self.links_law() {
            Some(law) => match &state.links {
                Some(links) => {
                    for (k, &[i, j]) in links.iter().enumerate() {
                        if i >= j || j >= self.n {
                            errs.push(
                                format!("/state/links/{k}"),
                                format!(
                                    "[{i}, {j}] is not a pair i < j of agents in 0..{}",
                                    self.n
                                ),
                            );
                        }
                    }
                    if links.windows(2).any(|w| w[0] >= w[1]) {
                        errs.push("/state/links", "must be sorted and without duplicates");
                    }
                }
                None => state.links = Some(law.initial_links(self, x)),
            },
            None => state.links = None,
        }
        match self.estimator_law() {
            Some(_) => match &state.estimator {
                Some(e)
                    if [&e.y, &e.z1, &e.w1, &e.z2, &e.w2]
                        .iter()
                        .any(|v| v.len() != self.n) =>
                {
                    errs.push(
                        "/state/estimator",
                        format!("every estimator variable needs {} entries", self.n),
                    );
                }
                Some(_) => {}
                None => state.estimator = Some(EstimatorState::initial(self.n)),
            },
            None => state.estimator = None,
        }
        errs.into_result()?;
        Ok(state)
    }

    /// The discrete update of the link-state laws at x.
    pub fn update(&self, x: &[P3], state: &mut LawState) -> Vec<Event> {
        match (state.links.as_mut(), self.links_law()) {
            (Some(links), Some(law)) => law.update_links(self, x, links),
            _ => Vec::new(),
        }
    }

    /// The controls (and estimator derivative) at x in state `state`.
    pub fn evaluate(
        &self,
        x: &[P3],
        state: &LawState,
        deadline: &Deadline,
    ) -> Result<Eval, ControlError> {
        let mut eval = Eval {
            u: None,
            d_estimator: None,
            diagnostics: Diagnostics::default(),
            failure: None,
        };
        let mut u = vec![[0.0; 3]; x.len()];
        let filtered = self.accumulate(&self.law, x, state, &mut u, &mut eval, deadline)?;
        if eval.failure.is_none() {
            if !filtered {
                eval.diagnostics.saturated = saturate(&mut u, self.scene.u_max);
            }
            eval.u = Some(u);
        }
        Ok(eval)
    }

    /// Adds `law`'s controls to u; true when a QP (which enforces the speed
    /// limit itself) produced them. Laws call it for the laws nested in them.
    pub fn accumulate(
        &self,
        law: &Law,
        x: &[P3],
        state: &LawState,
        u: &mut [P3],
        eval: &mut Eval,
        deadline: &Deadline,
    ) -> Result<bool, ControlError> {
        if deadline.expired() {
            return Err(ControlError::OutOfTime);
        }
        law.behaviour()
            .accumulate(self, x, state, u, eval, deadline)
    }

    /// A bound on the estimator's fastest rate (1/s) at x, so integrators
    /// can pick a stable explicit step; None without an estimator.
    pub fn estimator_rate(&self, x: &[P3], state: &LawState) -> Option<f64> {
        let (a, est) = (self.estimator_law()?, state.estimator.as_ref()?);
        let g = a.estimator_graph(self, x);
        Some(estimator::stiffness(&g, &a.gains(), est))
    }

    /// lambda_2 of the graph the estimator runs on (lambda2_ascent), to
    /// compare with the agents' estimates.
    pub fn estimator_truth(&self, x: &[P3], deadline: &Deadline) -> Option<f64> {
        let g = self.estimator_law()?.estimator_graph(self, x);
        super::lambda2_of(&g, deadline).ok()
    }

    /// The graph the law acts on at x: its links, the pursuit cycle, or the scene graph.
    pub fn edges(&self, x: &[P3], state: &LawState) -> (Vec<[usize; 2]>, bool) {
        if let Some(l) = &state.links {
            return (l.clone(), false);
        }
        let mut own = None;
        self.law.visit(&mut |l| {
            own = own.take().or_else(|| l.behaviour().own_graph(x.len()));
        });
        let g = own.unwrap_or_else(|| self.scene.graph_at(x));
        (g.edges().to_vec(), g.is_directed())
    }

    /// Rigidity warnings for distance formations (the rigidity module's
    /// pebble game and greedy augmentation on the current graph).
    fn rigidity_warning(&self, x: &[P3], diagnostics: &mut Diagnostics) {
        let mut distance = false;
        self.law
            .visit(&mut |l| distance |= l.behaviour().needs_rigidity());
        if !distance {
            return;
        }
        if self.n > RIGIDITY_CHECK_MAX_AGENTS {
            diagnostics.warnings.push(format!(
                "the formation graph's rigidity was not checked: {} agents exceed the {RIGIDITY_CHECK_MAX_AGENTS} the check runs on (it weighs every non-edge)",
                self.n
            ));
            return;
        }
        let g = self.scene.graph_at(x);
        let edges: Vec<[usize; 2]> = g.edges().iter().map(|&[i, j]| super::pair(i, j)).collect();
        let report = crate::rigidity::analyze(self.n, 2, &edges, None);
        if !report.rigid {
            let pts: Vec<Vec<f64>> = x.iter().map(|p| p.to_vec()).collect();
            let cand = crate::rigidity::augment::Candidates {
                positions: Some(&pts),
                ..Default::default()
            };
            let aug = crate::rigidity::augment::augment(self.n, 2, &edges, &cand);
            diagnostics.warnings.push(format!(
                "the formation graph is not rigid (rank {} < {}): distance-based control may converge to a different shape; add {} edge(s)",
                report.rank,
                report.max_rank,
                aug.added.len()
            ));
            diagnostics.suggested_edges = aug.added;
        }
    }

    /// One `/v1/control/step`: complete the state, discrete update, controls,
    /// then advance the estimator over `dt` with positions held.
    pub fn step(
        &self,
        x: &[P3],
        state: LawState,
        dt: f64,
        deadline: &Deadline,
    ) -> Result<Step, StepError> {
        let mut state = self.complete_state(x, state).map_err(StepError::State)?;
        let events = self.update(x, &mut state);
        let mut eval = self
            .evaluate(x, &state, deadline)
            .map_err(StepError::Control)?;
        self.rigidity_warning(x, &mut eval.diagnostics);
        if let Some(o) = &eval.diagnostics.qp {
            state.filter = Some(o.warm.clone());
        }
        if let (Some(a), Some(est)) = (self.estimator_law(), state.estimator.as_mut()) {
            let g = a.estimator_graph(self, x);
            advance_estimator(&g, &a.gains(), est, dt).map_err(|e| StepError::Dt(e.to_string()))?;
        }
        let (edges, directed) = self.edges(x, &state);
        Ok(Step {
            eval,
            events,
            state,
            edges,
            directed,
        })
    }
}

/// Why a step was refused.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum StepError {
    /// The state sent back does not fit this law and team.
    #[error("the law state does not fit: {0}")]
    State(Invalids),
    /// dt is too long for the estimator to advance stably.
    #[error("dt: {0}")]
    Dt(String),
    /// The law itself failed.
    #[error(transparent)]
    Control(ControlError),
}

/// The most agents a step checks a distance formation's rigidity for: the
/// greedy augmentation weighs every non-edge (n^2 / 2 candidates, each a
/// pebble-game insertion), which at 5000 agents held 870 MiB for seconds
/// without a deadline; at 500 it is about a hundredth of that.
pub const RIGIDITY_CHECK_MAX_AGENTS: usize = 500;

/// Most RK4 substeps one estimator advance may take.
pub const MAX_ESTIMATOR_SUBSTEPS: usize = 100_000;

/// Integrates the estimator over dt (positions held) with RK4 substeps short
/// enough for its fastest rate.
pub fn advance_estimator(
    g: &crate::graph::Graph,
    gains: &estimator::Gains,
    s: &mut EstimatorState,
    dt: f64,
) -> Result<(), ControlError> {
    let rate = estimator::stiffness(g, gains, s);
    let steps = (dt * rate / 0.5).ceil().max(1.0);
    if steps > MAX_ESTIMATOR_SUBSTEPS as f64 {
        return Err(ControlError::Numerical(format!(
            "dt = {dt} s needs {steps} estimator substeps at these gains (limit {MAX_ESTIMATOR_SUBSTEPS}): use a shorter dt"
        )));
    }
    let h = dt / steps;
    let mut y = s.to_vec();
    let f = |v: &[f64]| {
        Ok::<_, std::convert::Infallible>(
            estimator::derivative(g, gains, &EstimatorState::from_slice(v)).to_vec(),
        )
    };
    for _ in 0..steps as usize {
        let Ok(()) = crate::ode::rk4_step(f, &mut y, h);
    }
    if y.iter().any(|v| !v.is_finite()) {
        return Err(ControlError::Numerical(
            "the estimator diverged: lower its gains or dt".into(),
        ));
    }
    *s = EstimatorState::from_slice(&y);
    Ok(())
}
