//! Scenarios: a team, its world (goal, formation, obstacles, graph rule) and
//! a law, run on the simulation core with the metrics of section 5 of the
//! design notes, sampled into a trajectory small enough to send back.

pub mod builtin;
pub mod metrics;

use crate::control::{Controller, GraphRule, Law, LawState, Scene, P2};
use crate::deadline::Deadline;
use crate::sim::{simulate, Ending, Integrator, SimOptions};
use crate::validate::Invalids;

pub use metrics::Metrics;

/// How the initial positions are given or generated.
#[derive(Debug, Clone, PartialEq)]
pub enum Initial {
    /// These positions.
    Explicit(Vec<P2>),
    /// n points uniform in the box [min, max], seeded (ChaCha8), at least
    /// `min_separation` apart (rejection sampling, at most 1000 n draws).
    Random {
        /// Agents.
        n: usize,
        /// Lower corner of the box.
        min: P2,
        /// Upper corner of the box.
        max: P2,
        /// Seed of the ChaCha8 generator.
        seed: u64,
        /// Smallest distance between two agents.
        min_separation: f64,
    },
    /// Four agents on the corners of a square, counter-clockwise from the
    /// lower left (the problem set's square).
    Square {
        /// The square's centre.
        center: P2,
        /// Its side.
        side: f64,
    },
    /// n agents evenly spaced from `start` to `end`.
    Line {
        /// Agents.
        n: usize,
        /// First agent.
        start: P2,
        /// Last agent.
        end: P2,
    },
}

impl Initial {
    /// The positions; `Err` when a random draw cannot place the agents.
    pub fn positions(&self) -> Result<Vec<P2>, Invalids> {
        match self {
            Self::Explicit(p) => Ok(p.clone()),
            Self::Random {
                n,
                min,
                max,
                seed,
                min_separation,
            } => {
                use rand::{Rng, SeedableRng};
                let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(*seed);
                let mut pts: Vec<P2> = Vec::with_capacity(*n);
                let mut draws = 0usize;
                while pts.len() < *n {
                    draws += 1;
                    if draws > 1000 * n.max(&1) {
                        return Err(Invalids::one(
                            "/initial/min_separation",
                            format!(
                                "could not place {n} agents {min_separation} m apart in the box"
                            ),
                        ));
                    }
                    let p = [
                        rng.random_range(min[0]..=max[0]),
                        rng.random_range(min[1]..=max[1]),
                    ];
                    if pts
                        .iter()
                        .all(|q| (p[0] - q[0]).hypot(p[1] - q[1]) >= *min_separation)
                    {
                        pts.push(p);
                    }
                }
                Ok(pts)
            }
            Self::Square { center, side } => {
                let h = side / 2.0;
                Ok(vec![
                    [center[0] - h, center[1] - h],
                    [center[0] + h, center[1] - h],
                    [center[0] + h, center[1] + h],
                    [center[0] - h, center[1] + h],
                ])
            }
            Self::Line { n, start, end } => Ok((0..*n)
                .map(|i| {
                    let s = if *n > 1 {
                        i as f64 / (*n - 1) as f64
                    } else {
                        0.0
                    };
                    [
                        start[0] + s * (end[0] - start[0]),
                        start[1] + s * (end[1] - start[1]),
                    ]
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
    /// Initial positions.
    pub x0: Vec<P2>,
    /// Goal, formation, obstacles, graph and speed limit.
    pub scene: Scene,
    /// The scenario's own law, before the filter.
    pub law: Law,
    /// A safety / connectivity filter every law of the scenario runs through.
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
    /// `law` through the scenario's filter, when it has one.
    pub fn wrap(&self, law: Law) -> Law {
        law.filtered(self.filter.as_ref())
    }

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
    pub positions: Vec<Vec<P2>>,
    /// Controls applied from each sample on (the last sample has none: empty).
    pub controls: Vec<Vec<P2>>,
    /// lambda_2 at each sample.
    pub lambda2: Vec<f64>,
    /// Smallest pairwise distance at each sample.
    pub min_distance: Vec<f64>,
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
/// `sample_every`-th period and the last; `progress(k)` after each period.
pub fn run(
    sc: &Scenario,
    law: Option<&Law>,
    sample_every: usize,
    deadline: &Deadline,
    mut progress: impl FnMut(usize),
) -> Result<Outcome, Invalids> {
    let unfiltered = law.unwrap_or(&sc.law).clone();
    // Invasiveness is measured against the law before the filter, or
    // against the nominal inside a filtering law.
    let nominal = match sc.filter {
        Some(_) => Some(unfiltered.clone()),
        None => metrics::nominal_of(&unfiltered),
    };
    let law = sc.wrap(unfiltered);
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
    let run = simulate(&ctrl, &sc.x0, LawState::default(), &opts, deadline, |r| {
        let sample = acc.observe(r, deadline);
        if r.step % every == 0 || r.eval.is_none() {
            traj.t.push(r.t);
            traj.positions.push(r.x.to_vec());
            traj.controls
                .push(r.eval.and_then(|e| e.u.clone()).unwrap_or_default());
            traj.lambda2.push(sample.lambda2);
            traj.min_distance.push(sample.min_distance);
        }
        progress(r.step);
        true
    });
    // A truncated run still ends on its last configuration.
    if run.ending != Ending::Completed && traj.positions.last() != Some(&run.x) {
        let sample = acc.sample(&run.x, deadline);
        traj.t.push(run.steps as f64 * sc.dt);
        traj.positions.push(run.x.clone());
        traj.controls.push(Vec::new());
        traj.lambda2.push(sample.lambda2);
        traj.min_distance.push(sample.min_distance);
    }
    Ok(Outcome {
        metrics: acc.finish(&run.x),
        trajectory: traj,
        ending: run.ending,
        steps: run.steps,
    })
}
