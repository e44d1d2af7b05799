//! One control period of a team, written once: the law's step at the
//! model's points, the mapping of its velocities to the model's inputs, the
//! model's own safety filter, and what failed first. `control/step` answers
//! it and the simulator applies it, so an external simulator that posts
//! every tick and a server-side run of the same team see the same inputs.
//!
//! Where the safety filter acts is decided here and nowhere else
//! ([`filter_wraps_law`]): a single integrator's inputs are the law's own
//! velocities, so its filter wraps the law and sees the law's state (kept
//! links, the lambda_2 barrier's graph); every other model filters its own
//! inputs after the mapping (`docs/dynamics.md` §2).

use super::filter::Filter;
use super::model::{Body, Model};
use super::{sub, Controller, Law, LawState, Scene, Step, StepError, P3};
use crate::deadline::Deadline;
use crate::optimize::barrier_qp::Key;
use crate::optimize::rows::Row;
use crate::optimize::team::TeamOutcome;

/// True when the team's filter wraps its law: single integrators, whose
/// inputs are the law's velocities.
pub fn filter_wraps_law(model: &Model) -> bool {
    model.filter_wraps_law()
}

/// The law a team runs: `law` inside `filter` when the filter wraps the
/// law, `law` itself when the model filters its own inputs.
pub fn team_law(model: &Model, law: Law, filter: Option<&Filter>) -> Law {
    if filter_wraps_law(model) {
        law.filtered(filter)
    } else {
        law
    }
}

/// A team's model and the filter on its own inputs (none when the filter
/// wraps the law), with the filter's range (kept edges, the lambda_2
/// barrier) resolved against the controller's scene.
#[derive(Debug, Clone, PartialEq)]
pub struct Drive {
    /// The model.
    pub model: Model,
    /// The filter on the model's inputs.
    pub filter: Option<Filter>,
    /// The filter's range, when its rows need one.
    pub range: Option<f64>,
}

impl Drive {
    /// The drive of a team whose request-level filter is `filter` and whose
    /// law runs in `ctrl` (built from [`team_law`]).
    pub fn new(model: Model, filter: Option<Filter>, ctrl: &Controller) -> Self {
        let filter = filter.filter(|_| !filter_wraps_law(&model));
        let range = filter
            .as_ref()
            .filter(|f| f.needs_range())
            .map(|f| ctrl.range(f.range));
        Self {
            model,
            filter,
            range,
        }
    }

    /// The model's inputs for the law's velocities `u` at `body`, through
    /// the model's filter when it has one.
    pub fn apply(
        &self,
        scene: &Scene,
        body: &Body,
        u: &[P3],
        warm: &[Key<Row>],
        deadline: &Deadline,
    ) -> Driven {
        let unfiltered = self.model.inputs(body, u);
        let Some(f) = &self.filter else {
            return Driven::new(&self.model, Some(unfiltered.clone()), unfiltered, None);
        };
        let points = self.model.points(body);
        // The deadlock rule turns the law's velocities, before the mapping;
        // the filter tracks them mapped but not clamped.
        let target = self.model.targets(body, &f.nominal(scene, &points, u));
        let mut team = f.team(scene, &points, &target, self.range);
        team.warm = warm.to_vec();
        let mut safe = self.model.safe(f, team, body, &target, deadline);
        f.fallback
            .command(&mut safe.inputs, safe.outcome.info.status, body.x.len());
        Driven::new(&self.model, safe.inputs, unfiltered, Some(safe.outcome))
    }
}

/// What a team applies over a period.
#[derive(Debug, Clone, PartialEq)]
pub struct Driven {
    /// The inputs applied ([v, omega, 0] for unicycles, accelerations for
    /// double integrators, the velocities for single integrators); empty
    /// when the model's filter found none (its outcome says why).
    pub inputs: Vec<P3>,
    /// The mapped inputs before the model's filter.
    pub unfiltered: Vec<P3>,
    /// The model's filter, when it ran.
    pub filter: Option<TeamOutcome>,
    /// sum_i |inputs_i|^2 in the model's metric ([`super::model::Dynamics::input_norm`]).
    pub effort: f64,
    /// sum_i |inputs_i - unfiltered_i| in that metric.
    pub moved: f64,
}

impl Driven {
    fn new(
        model: &Model,
        inputs: Option<Vec<P3>>,
        unfiltered: Vec<P3>,
        filter: Option<TeamOutcome>,
    ) -> Self {
        let inputs = inputs.unwrap_or_default();
        let effort = inputs.iter().map(|&u| model.input_norm(u).powi(2)).sum();
        let moved = inputs
            .iter()
            .zip(&unfiltered)
            .map(|(&a, &b)| model.input_norm(sub(a, b)))
            .sum();
        Self {
            inputs,
            unfiltered,
            filter,
            effort,
            moved,
        }
    }

    /// True when the model's filter ran and found no inputs.
    pub fn refused(&self) -> bool {
        self.inputs.is_empty() && !self.unfiltered.is_empty()
    }
}

/// One period's outcome.
#[derive(Debug, Clone, PartialEq)]
pub struct Period {
    /// Where the law ran (the model's points).
    pub points: Vec<P3>,
    /// The law's step: its evaluation, events, state and graph.
    pub step: Step,
    /// The law's velocities at the points, when every entry is finite.
    pub velocities: Option<Vec<P3>>,
    /// What the team applies, when the law gave velocities.
    pub driven: Option<Driven>,
    /// What failed first, as (law kind or `model_filter`, status): the
    /// law's solver, then the model's filter, then a law that gave no
    /// finite velocities.
    pub failure: Option<(&'static str, &'static str)>,
}

impl Period {
    /// The inputs to apply, when nothing failed.
    pub fn inputs(&self) -> Option<&[P3]> {
        match (&self.failure, &self.driven) {
            (None, Some(d)) => Some(&d.inputs),
            _ => None,
        }
    }
}

/// Runs one period of the team in `ctrl` driven by `drive` from `body`,
/// with the law state of the previous period and `dt` until the next.
pub fn period(
    ctrl: &Controller,
    drive: &Drive,
    body: &Body,
    state: LawState,
    dt: f64,
    deadline: &Deadline,
) -> Result<Period, StepError> {
    let points = drive.model.points(body);
    let warm = state.filter.clone().unwrap_or_default();
    let mut step = ctrl.step(&points, state, dt, deadline)?;
    let velocities = step
        .eval
        .u
        .clone()
        .filter(|u| u.iter().flatten().all(|v| v.is_finite()));
    let driven = velocities
        .as_deref()
        .map(|u| drive.apply(ctrl.scene(), body, u, &warm, deadline));
    if let Some(o) = driven.as_ref().and_then(|d| d.filter.as_ref()) {
        step.state.filter = Some(o.warm.clone());
    }
    let filter_failure = driven
        .as_ref()
        .filter(|d| d.refused())
        .and_then(|d| d.filter.as_ref())
        .map(|o| ("model_filter", o.info.status.name()));
    let failure = step
        .eval
        .failure
        .or(filter_failure)
        .or_else(|| velocities.is_none().then_some(("law", "numerical_error")));
    Ok(Period {
        points,
        step,
        velocities,
        driven,
        failure,
    })
}
