//! Scenarios: a team, its world (goal, formation, obstacles, graph rule) and
//! a law, run on the simulation core with the metrics of section 5 of the
//! design notes, sampled into a trajectory small enough to send back.

pub mod builtin;
pub mod metrics;
pub mod placement;

use crate::control::model::{Body, Model, State};
use crate::control::period::{filter_wraps_law, team_law, Drive};
use crate::control::{Controller, GraphRule, Law, LawState, Scene, P3};
use crate::deadline::Deadline;
use crate::sim::{simulate, simulate_model, Ending, Integrator, SimOptions};
use crate::validate::Invalids;

pub use metrics::Metrics;

/// How the initial positions are given or generated.
#[derive(Debug, Clone, PartialEq)]
pub enum Initial {
    /// These positions.
    Explicit(Vec<P3>),
    /// n points uniform in the box [min, max], seeded (ChaCha8), at least
    /// `min_separation` apart ([`placement`]: bounded draws on a grid).
    Random {
        /// Agents.
        n: usize,
        /// Lower corner of the box.
        min: P3,
        /// Upper corner of the box.
        max: P3,
        /// 2 (third entries 0) or 3.
        dim: usize,
        /// Seed of the ChaCha8 generator.
        seed: u64,
        /// Smallest distance between two agents.
        min_separation: f64,
    },
    /// Four agents on the corners of a square, counter-clockwise from the
    /// lower left (the problem set's square), level with its centre.
    Square {
        /// The square's centre.
        center: P3,
        /// Its side.
        side: f64,
    },
    /// n agents evenly spaced from `start` to `end`.
    Line {
        /// Agents.
        n: usize,
        /// First agent.
        start: P3,
        /// Last agent.
        end: P3,
    },
}

impl Initial {
    /// The positions; `Err` when a random draw cannot place the agents.
    pub fn positions(&self) -> Result<Vec<P3>, Invalids> {
        match self {
            Self::Explicit(p) => Ok(p.clone()),
            Self::Random {
                n,
                min,
                max,
                dim,
                seed,
                min_separation,
            } => {
                use rand::{Rng, SeedableRng};
                let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(*seed);
                // A planar draw takes two numbers, so planar scenarios
                // keep the positions their seeds always gave.
                let draw = || -> P3 {
                    std::array::from_fn(|k| {
                        if k < *dim {
                            rng.random_range(min[k]..=max[k])
                        } else {
                            0.0
                        }
                    })
                };
                placement::place(*n, *min, *max, *dim, *min_separation, draw).map_err(|e| {
                    let why = match e {
                        placement::Unplaceable::TooDense { coverage, limit } => format!(
                            "agents {min_separation} m apart would cover {:.0} % of the box, and random placement fills at most {:.0} %",
                            coverage.min(9.99) * 100.0,
                            limit * 100.0
                        ),
                        placement::Unplaceable::DrawsExhausted => format!(
                            "{} random draws did not find room",
                            placement::DRAWS_PER_AGENT * n.max(&1)
                        ),
                    };
                    Invalids::one(
                        "/initial/min_separation",
                        format!("could not place {n} agents {min_separation} m apart in the box: {why}; give a larger box, fewer agents or a smaller min_separation"),
                    )
                })
            }
            Self::Square { center, side } => {
                let h = side / 2.0;
                Ok(vec![
                    [center[0] - h, center[1] - h, center[2]],
                    [center[0] + h, center[1] - h, center[2]],
                    [center[0] + h, center[1] + h, center[2]],
                    [center[0] - h, center[1] + h, center[2]],
                ])
            }
            Self::Line { n, start, end } => Ok((0..*n)
                .map(|i| {
                    let s = if *n > 1 {
                        i as f64 / (*n - 1) as f64
                    } else {
                        0.0
                    };
                    std::array::from_fn(|k| start[k] + s * (end[k] - start[k]))
                })
                .collect()),
        }
    }
}

/// A validated scenario.
#[derive(Debug, Clone, PartialEq)]
pub struct Scenario {
    /// The scenario's name.
    pub name: String,
    /// Initial positions (unicycles: centres).
    pub x0: Vec<P3>,
    /// The robot model.
    pub model: Model,
    /// Its initial state (poses for unicycles, velocities for double
    /// integrators).
    pub body: Body,
    /// Goal, formation, obstacles, graph and speed limit.
    pub scene: Scene,
    /// The scenario's own law, before the filter.
    pub law: Law,
    /// A safety / connectivity filter every law of the scenario runs
    /// through: around the law for single integrators, on the model's
    /// inputs for the other models.
    pub filter: Option<crate::control::filter::Filter>,
    /// Control period (s) and number of periods.
    pub dt: f64,
    /// Number of control periods.
    pub steps: usize,
    /// How positions flow within a period.
    pub integrator: Integrator,
    /// Range R (m) of the communication graph the metrics watch: the
    /// scenario's communication radius, else 1 m.
    pub range: f64,
    /// Centre distance (m) under which two agents count as colliding.
    pub safety_distance: f64,
    /// Distance (m) at which the centroid counts as at the goal.
    pub goal_tolerance: f64,
}

impl Scenario {
    /// The range the metrics watch: the communication radius, else 1 m.
    pub fn communication_range(scene: &Scene) -> f64 {
        match scene.graph {
            GraphRule::Radius(r) => r,
            _ => 1.0,
        }
    }
}

/// A sampled trajectory: steps x n x 2 positions and controls.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Trajectory {
    /// Sample times (s).
    pub t: Vec<f64>,
    /// Positions at each sample.
    pub positions: Vec<Vec<P3>>,
    /// Unicycles' headings theta (rad) at each sample; empty for other models.
    pub headings: Vec<Vec<f64>>,
    /// Double integrators' velocities at each sample; empty for other models.
    pub velocities: Vec<Vec<P3>>,
    /// Controls applied from each sample on (the last sample has none: empty).
    pub controls: Vec<Vec<P3>>,
    /// lambda_2 at each sample.
    pub lambda2: Vec<f64>,
    /// Smallest pairwise distance at each sample.
    pub min_distance: Vec<f64>,
}

impl Trajectory {
    /// Records the part of a sample's state that positions do not hold.
    fn push_state(&mut self, model: &Model, body: &Body) {
        match model.state() {
            State::Poses => self.headings.push(body.x.iter().map(|p| p[2]).collect()),
            State::PositionsAndVelocities => self.velocities.push(body.v.clone()),
            State::Positions => {}
        }
    }
}

/// A finished (or truncated) run.
#[derive(Debug, Clone, PartialEq)]
pub struct Outcome {
    /// The sampled trajectory.
    pub trajectory: Trajectory,
    /// The run's metrics.
    pub metrics: Metrics,
    /// How the run ended.
    pub ending: Ending,
    /// Periods run.
    pub steps: usize,
}

/// Runs `law` (or the scenario's own) on the scenario, recording every
/// `sample_every`-th period and the last; `progress(k)` after each period;
/// each period first passes `admits`.
pub fn run(
    sc: &Scenario,
    law: Option<&Law>,
    sample_every: usize,
    deadline: &Deadline,
    admits: crate::sim::Admits,
    mut progress: impl FnMut(usize),
) -> Result<Outcome, Invalids> {
    run_watched(sc, law, sample_every, deadline, admits, |r| {
        progress(r.step)
    })
}

/// [`run`], handing `watch` every period's record (and the final one)
/// after the metrics have seen it.
pub fn run_watched(
    sc: &Scenario,
    law: Option<&Law>,
    sample_every: usize,
    deadline: &Deadline,
    admits: crate::sim::Admits,
    mut watch: impl FnMut(&crate::sim::Record),
) -> Result<Outcome, Invalids> {
    let unfiltered = law.unwrap_or(&sc.law).clone();
    // Invasiveness is measured against the law before the filter, or
    // against the nominal inside a filtering law.
    let nominal = match &sc.filter {
        Some(_) if filter_wraps_law(&sc.model) => Some(unfiltered.clone()),
        _ => metrics::nominal_of(&unfiltered),
    };
    let law = team_law(&sc.model, unfiltered, sc.filter.as_ref());
    let ctrl = Controller::new(law, sc.scene.clone(), sc.x0.len())?;
    let nominal = match nominal {
        Some(l) => Some(Controller::new(l, sc.scene.clone(), sc.x0.len())?),
        None => None,
    };
    let opts = SimOptions {
        dt: sc.dt,
        steps: sc.steps,
        integrator: sc.integrator,
    };
    let mut acc = metrics::Accumulator::new(sc, &ctrl, nominal);
    let mut traj = Trajectory::default();
    let every = sample_every.max(1);
    let observe = |r: &crate::sim::Record| {
        let sample = acc.observe(r, deadline);
        if r.step % every == 0 || r.eval.is_none() {
            traj.t.push(r.t);
            traj.positions.push(r.x.to_vec());
            if let Some(body) = r.body {
                traj.push_state(&sc.model, body);
            }
            // The model's inputs when it has its own ([v, omega, 0] or
            // accelerations), else the law's velocities.
            let applied = match r.driven {
                Some(d) => Some(d.inputs.clone()),
                None => r.eval.and_then(|e| e.u.clone()),
            };
            traj.controls.push(applied.unwrap_or_default());
            traj.lambda2.push(sample.lambda2);
            traj.min_distance.push(sample.min_distance);
        }
        watch(r);
        true
    };
    // Single integrators flow with the law inside each period; the other
    // models hold their inputs over it (`crate::sim`).
    let run = if sc.model.filter_wraps_law() {
        simulate(
            &ctrl,
            &sc.x0,
            LawState::default(),
            &opts,
            deadline,
            admits,
            observe,
        )
    } else {
        simulate_model(
            &ctrl,
            &Drive::new(sc.model.clone(), sc.filter.clone(), &ctrl),
            sc.body.clone(),
            LawState::default(),
            &opts,
            deadline,
            admits,
            observe,
        )
    };
    // Where the run ended (unicycles: the centres of the final poses).
    let last = Body { x: run.x, v: run.v };
    let end = sc.model.centres(&last);
    // A truncated run still ends on its last configuration.
    if run.ending != Ending::Completed && traj.positions.last() != Some(&end) {
        let sample = acc.sample(&end, deadline);
        traj.t.push(run.steps as f64 * sc.dt);
        traj.positions.push(end.clone());
        traj.push_state(&sc.model, &last);
        traj.controls.push(Vec::new());
        traj.lambda2.push(sample.lambda2);
        traj.min_distance.push(sample.min_distance);
    }
    Ok(Outcome {
        metrics: acc.finish(&end),
        trajectory: traj,
        ending: run.ending,
        steps: run.steps,
    })
}
