//! The simulation core: a team under a [`Controller`], as a sampled hybrid
//! system. Single integrators (dx_i/dt = u_i) flow with the law inside each
//! period ([`simulate`]); unicycles and double integrators take the law's
//! step at the period's start, their model's mapping and filter, and move
//! exactly under the held inputs ([`simulate_model`]). Obstacles move along
//! their velocities from period to period.
//!
//! Each control period of length `dt` starts with the law's discrete update
//! (links added or deleted) and a record handed to the caller's callback;
//! then positions and the continuous law state (the estimator) flow over the
//! period with the discrete state held, integrated by fixed-step RK4 or by
//! adaptive Dormand-Prince 5(4). Everything is sequential and seeded by the
//! input alone, so the same input gives byte-identical output.

pub use crate::ode::{dopri5, rk4_step, DopriExhausted, DopriOptions, DopriStats};

use crate::control::model::Body;
use crate::control::period::period;
pub use crate::control::period::{Drive, Driven};
use crate::control::{ControlError, Controller, Eval, Event, LawState, Obstacle, StepError, P3};
use crate::deadline::Deadline;

/// How positions flow between control updates.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Integrator {
    /// `substeps` RK4 steps per control period.
    Rk4 {
        /// RK4 steps per control period.
        substeps: usize,
    },
    /// Adaptive Dormand-Prince 5(4) over each period.
    DormandPrince(DopriOptions),
}

impl Default for Integrator {
    fn default() -> Self {
        Self::Rk4 { substeps: 1 }
    }
}

/// Run options: control period `dt` (s), number of periods, integrator
/// (RK4 adds substeps when the estimator's rate needs them).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SimOptions {
    /// Control period (s).
    pub dt: f64,
    /// Number of periods.
    pub steps: usize,
    /// How positions flow within a period.
    pub integrator: Integrator,
}

/// What the callback sees at the start of each period (and once at the end,
/// with `eval = None`).
pub struct Record<'a> {
    /// Period index.
    pub step: usize,
    /// Time (s).
    pub t: f64,
    /// Where the robots are at the period's start (unicycles: centres).
    pub x: &'a [P3],
    /// Where the law ran (unicycles: the projection points; else `x`).
    pub points: &'a [P3],
    /// The model's whole state (poses with headings, velocities) when it
    /// has more than positions; none for single integrators.
    pub body: Option<&'a Body>,
    /// The obstacles at the period's start.
    pub obstacles: &'a [Obstacle],
    /// A unicycle or double-integrator team's inputs.
    pub driven: Option<&'a Driven>,
    /// The law's evaluation (none before the first).
    pub eval: Option<&'a Eval>,
    /// The discrete update's events.
    pub events: &'a [Event],
    /// The law state after the update.
    pub state: &'a LawState,
}

impl<'a> Record<'a> {
    /// The record after the last period: the final configuration, no law
    /// evaluation.
    fn last(
        opts: &SimOptions,
        x: &'a [P3],
        points: &'a [P3],
        body: Option<&'a Body>,
        ctrl: &'a Controller,
        state: &'a LawState,
    ) -> Self {
        Self {
            step: opts.steps,
            t: opts.steps as f64 * opts.dt,
            x,
            points,
            body,
            obstacles: &ctrl.scene().obstacles,
            driven: None,
            eval: None,
            events: &[],
            state,
        }
    }
}

/// Whether a period whose law runs at these points fits what the run was
/// admitted for: `Err` carries why not. A team that gathers (a rendezvous,
/// one goal for all) crowds its pair rows, graphs and metrics far past
/// what its start was priced at; the run stops before such a period.
pub type Admits<'a> = &'a dyn Fn(&[P3]) -> Result<(), String>;

/// Every period fits: runs on the caller's own machine, with no budget.
pub fn admit_every_period(_: &[P3]) -> Result<(), String> {
    Ok(())
}

/// How a run ended.
#[derive(Debug, Clone, PartialEq)]
pub enum Ending {
    /// Every period ran.
    Completed,
    /// The callback asked to stop.
    Stopped,
    /// A solver returned no control: (law kind, status).
    SolverFailed(&'static str, &'static str),
    /// The law refused (bad state, or diverging estimator).
    Failed(ControlError),
    /// The deadline passed.
    OutOfTime,
    /// Positions left the finite range.
    Diverged,
    /// The adaptive integrator hit its step limit within one period.
    StepLimit,
    /// The next period would cost more than the run was admitted for
    /// (why, from [`Admits`]).
    Crowded(String),
}

impl Ending {
    /// The ending's name on the wire and in tables.
    pub fn name(&self) -> &'static str {
        match self {
            Self::Completed => "completed",
            Self::Stopped => "stopped",
            Self::SolverFailed(..) => "solver_failed",
            Self::Failed(_) => "failed",
            Self::OutOfTime => "out_of_time",
            Self::Diverged => "diverged",
            Self::StepLimit => "step_limit",
            Self::Crowded(_) => "crowded",
        }
    }
}

impl From<DopriExhausted> for Ending {
    fn from(_: DopriExhausted) -> Self {
        Self::StepLimit
    }
}

/// Final positions, state, how the run ended, and the number of periods run.
#[derive(Debug, Clone, PartialEq)]
pub struct Run {
    /// Final positions (unicycles: poses).
    pub x: Vec<P3>,
    /// Final velocities of double integrators (else empty).
    pub v: Vec<P3>,
    /// Final law state.
    pub state: LawState,
    /// How the run ended.
    pub ending: Ending,
    /// Periods run.
    pub steps: usize,
}

/// A solve without a control: the deadline's doing when it has passed or
/// when a time limit stopped the solve (a kernel that would not fit in the
/// time left refuses to start before the deadline passes, so `max_time`
/// can come first), the solver's otherwise.
fn failed(deadline: &Deadline, kind: &'static str, status: &'static str) -> Ending {
    if deadline.expired() || status == crate::optimize::SolveStatus::MaxTime.name() {
        Ending::OutOfTime
    } else {
        Ending::SolverFailed(kind, status)
    }
}

/// The flowed vector: `dim` entries per agent (a planar team's zeros stay
/// out, so the adaptive integrator's error norm is the plane's), then the
/// estimator.
fn flatten(
    x: &[P3],
    dim: usize,
    est: Option<&crate::control::estimator::EstimatorState>,
) -> Vec<f64> {
    let mut y: Vec<f64> = x.iter().flat_map(|p| p[..dim].iter().copied()).collect();
    if let Some(e) = est {
        y.extend(e.to_vec());
    }
    y
}

fn unflatten(y: &[f64], n: usize, dim: usize) -> Vec<P3> {
    (0..n)
        .map(|i| std::array::from_fn(|k| if k < dim { y[dim * i + k] } else { 0.0 }))
        .collect()
}

/// Simulates `ctrl` from x0 (state completed as a step would); `record`
/// returns false to stop early.
pub fn simulate(
    ctrl: &Controller,
    x0: &[P3],
    state: LawState,
    opts: &SimOptions,
    deadline: &Deadline,
    admits: Admits,
    mut record: impl FnMut(&Record) -> bool,
) -> Run {
    let n = x0.len();
    let mut x = x0.to_vec();
    let mut ctrl = ctrl.clone();
    let dim = ctrl.scene().dim;
    let mut state = match ctrl.complete_state(&x, state) {
        Ok(s) => s,
        Err(e) => {
            return Run {
                x,
                v: Vec::new(),
                state: LawState::default(),
                ending: Ending::Failed(e.into()),
                steps: 0,
            }
        }
    };
    let finish = |x: Vec<P3>, state: LawState, ending: Ending, steps: usize| Run {
        x,
        v: Vec::new(),
        state,
        ending,
        steps,
    };
    for step in 0..opts.steps {
        if let Err(why) = admits(&x) {
            return finish(x, state, Ending::Crowded(why), step);
        }
        let events = ctrl.update(&x, &mut state);
        let eval = match ctrl.evaluate(&x, &state, deadline) {
            Ok(e) => e,
            Err(ControlError::OutOfTime) => return finish(x, state, Ending::OutOfTime, step),
            Err(e) => return finish(x, state, Ending::Failed(e), step),
        };
        let rec = Record {
            step,
            t: step as f64 * opts.dt,
            x: &x,
            points: &x,
            body: None,
            obstacles: &ctrl.scene().obstacles,
            driven: None,
            eval: Some(&eval),
            events: &events,
            state: &state,
        };
        if !record(&rec) {
            return finish(x, state, Ending::Stopped, step);
        }
        if let Some((kind, status)) = eval.failure {
            return finish(x, state, failed(deadline, kind, status), step);
        }
        let mut y = flatten(&x, dim, state.estimator.as_ref());
        // The discrete state is held over the period; only its estimator
        // part is refreshed from y at each stage (no per-stage clone of links).
        let held = std::cell::RefCell::new(state.clone());
        let ctrl_now = &ctrl;
        let rhs = |y: &[f64]| -> Result<Vec<f64>, Ending> {
            let mut s = held.borrow_mut();
            if let Some(est) = s.estimator.as_mut() {
                *est = crate::control::estimator::EstimatorState::from_slice(&y[dim * n..]);
            }
            let e = ctrl_now
                .evaluate(&unflatten(y, n, dim), &s, deadline)
                .map_err(|e| match e {
                    ControlError::OutOfTime => Ending::OutOfTime,
                    e => Ending::Failed(e),
                })?;
            if let Some((kind, status)) = e.failure {
                return Err(failed(deadline, kind, status));
            }
            let mut d = flatten(&e.u.expect("no failure"), dim, None);
            if let Some(de) = e.d_estimator {
                d.extend(de.to_vec());
            }
            Ok(d)
        };
        let flowed = match opts.integrator {
            Integrator::Rk4 { substeps } => {
                // The estimator is far faster than the motion: take as many
                // substeps as its rate needs for a stable explicit step.
                let needed = ctrl
                    .estimator_rate(&x, &state)
                    .map_or(1.0, |rate| (opts.dt * rate / 0.5).ceil());
                let k = substeps.max(1).max(needed.min(1e6) as usize);
                let h = opts.dt / k as f64;
                (0..k).try_for_each(|_| rk4_step(&rhs, &mut y, h))
            }
            Integrator::DormandPrince(o) => dopri5(&rhs, &mut y, opts.dt, &o).map(|_| ()),
        };
        if let Err(end) = flowed {
            return finish(x, state, end, step);
        }
        if y.iter().any(|v| !v.is_finite() || v.abs() > 1e12) {
            return finish(x, state, Ending::Diverged, step);
        }
        x = unflatten(&y, n, dim);
        ctrl.advance_scene(opts.dt);
        if state.estimator.is_some() {
            state.estimator = Some(crate::control::estimator::EstimatorState::from_slice(
                &y[dim * n..],
            ));
        }
    }
    record(&Record::last(opts, &x, &x, None, &ctrl, &state));
    finish(x, state, Ending::Completed, opts.steps)
}

fn step_ending(e: StepError) -> Ending {
    match e {
        StepError::Control(ControlError::OutOfTime) => Ending::OutOfTime,
        StepError::Control(e) => Ending::Failed(e),
        StepError::State(i) => Ending::Failed(ControlError::Invalid(i)),
        StepError::Dt(d) => Ending::Failed(ControlError::Numerical(d)),
    }
}

/// Simulates a unicycle or double-integrator team (`drive`) from `body`:
/// each period, the law's step at the model's points, the mapping to the
/// model's inputs, the model's filter, and the exact motion under the held
/// inputs. `Run::x` is the final state (poses for unicycles).
// The team, its drive, its state, the run and its two bounds (time and
// price) are each their own concern; bundling them would hide which a
// caller sets.
#[allow(clippy::too_many_arguments)]
pub fn simulate_model(
    ctrl: &Controller,
    drive: &Drive,
    body: Body,
    state: LawState,
    opts: &SimOptions,
    deadline: &Deadline,
    admits: Admits,
    mut record: impl FnMut(&Record) -> bool,
) -> Run {
    let model = &drive.model;
    let mut ctrl = ctrl.clone();
    let mut body = body;
    let mut state = state;
    let finish = |body: Body, state: LawState, ending: Ending, steps: usize| Run {
        x: body.x,
        v: body.v,
        state,
        ending,
        steps,
    };
    for step in 0..opts.steps {
        let points = model.points(&body);
        if let Err(why) = admits(&points) {
            return finish(body, state, Ending::Crowded(why), step);
        }
        let mut p = match period(&ctrl, drive, &body, state.clone(), opts.dt, deadline) {
            Ok(p) => p,
            Err(e) => return finish(body, state, step_ending(e), step),
        };
        state = std::mem::take(&mut p.step.state);
        let centres = model.centres(&body);
        let rec = Record {
            step,
            t: step as f64 * opts.dt,
            x: &centres,
            points: &p.points,
            body: Some(&body),
            obstacles: &ctrl.scene().obstacles,
            driven: p.driven.as_ref(),
            eval: Some(&p.step.eval),
            events: &p.step.events,
            state: &state,
        };
        if !record(&rec) {
            return finish(body, state, Ending::Stopped, step);
        }
        let Some(inputs) = p.inputs() else {
            let (kind, status) = p.failure.unwrap_or(("law", "numerical_error"));
            return finish(body, state, failed(deadline, kind, status), step);
        };
        model.advance(&mut body, inputs, opts.dt);
        ctrl.advance_scene(opts.dt);
        if body
            .x
            .iter()
            .chain(&body.v)
            .flatten()
            .any(|v| !v.is_finite() || v.abs() > 1e12)
        {
            return finish(body, state, Ending::Diverged, step);
        }
    }
    let centres = model.centres(&body);
    let points = model.points(&body);
    record(&Record::last(
        opts,
        &centres,
        &points,
        Some(&body),
        &ctrl,
        &state,
    ));
    finish(body, state, Ending::Completed, opts.steps)
}
