//! What one run of a benchmark case scores, and the definitions behind
//! each score (`docs/benchmark.md` states them for readers).
//!
//! - **Safe**: no pair of agents closer than the safety distance D and no
//!   agent closer than D / 2 to an obstacle's boundary, at any integrator
//!   step, up to [`SAFETY_TOLERANCE`].
//! - **Reached**: at some step every agent is within the goal tolerance of
//!   its own goal (all at once), by the horizon.
//! - **Deadlocked**: for [`DEADLOCK_SECONDS`] on end, every agent moves
//!   slower than [`DEADLOCK_SPEED`] of its top speed while some agent is
//!   farther than the goal tolerance from its goal ([`Stall`]); speeds
//!   are those of the points the law drives (a unicycle's projection
//!   point, which moves when it turns on the spot). A run can deadlock and
//!   still reach later: the score says it stood still.
//! - **lambda_2 kept** (connectivity family): lambda_2 of the smooth
//!   proximity graph never below the filter's bound, up to
//!   [`LAMBDA2_TOLERANCE`].
//! - Time to goal, control effort (integral of the squared inputs in the
//!   model's metric), the fraction of QPs whose hard problem was infeasible
//!   (answered relaxed), and the wall time per control step.

use std::time::Instant;

use crate::control::P3;
use crate::deadline::Deadline;
use crate::scenario::{self, Scenario};

/// A pair or obstacle distance this much (m) below its bound still counts
/// as safe: the filter's rows hold to the solver's tolerance, not exactly.
pub const SAFETY_TOLERANCE: f64 = 1e-4;
/// A team slower than this fraction of its top speed is standing still.
pub const DEADLOCK_SPEED: f64 = 0.02;
/// How long (s) a team must stand still away from its goals to count as
/// deadlocked.
pub const DEADLOCK_SECONDS: f64 = 2.0;
/// lambda_2 this far below its bound still counts as kept.
pub const LAMBDA2_TOLERANCE: f64 = 1e-6;

/// One run's scores.
#[derive(Debug, Clone, PartialEq)]
pub struct Episode {
    /// No pair or obstacle distance below its bound.
    pub safe: bool,
    /// Smallest pair distance minus the safety distance (m).
    pub pair_margin: f64,
    /// Smallest obstacle clearance minus the agents' radius (m); none
    /// without obstacles.
    pub obstacle_margin: Option<f64>,
    /// Every agent at its goal at once, by the horizon.
    pub reached: bool,
    /// When that first held (s).
    pub time_to_goal: Option<f64>,
    /// A deadlock was detected.
    pub deadlocked: bool,
    /// When it was detected (s): the end of its still time.
    pub deadlock_time: Option<f64>,
    /// Integral of the squared inputs (model metric).
    pub effort: f64,
    /// Smallest lambda_2 of the smooth proximity graph.
    pub lambda2_min: f64,
    /// The filter's lambda_2 bound (connectivity family only).
    pub lambda2_bound: Option<f64>,
    /// lambda_2 kept above that bound.
    pub lambda2_kept: Option<bool>,
    /// Fraction of QPs whose hard problem was infeasible.
    pub relaxed_rate: f64,
    /// Wall time per control step (us).
    pub step_us: f64,
    /// Control steps run.
    pub steps: usize,
    /// How the run ended (`completed`, or why it stopped).
    pub ending: String,
}

/// The deadlock detector: fed every step's positions, it reports the first
/// time the team has stood still for [`DEADLOCK_SECONDS`] with some agent
/// away from its goal.
#[derive(Debug, Clone)]
pub struct Stall {
    goals: Vec<P3>,
    tolerance: f64,
    still_below: f64,
    last: Option<(f64, Vec<P3>)>,
    still_since: Option<f64>,
    /// When the deadlock was detected.
    pub detected: Option<f64>,
}

impl Stall {
    /// A detector for agents with these goals, counted at their goal within
    /// `tolerance` (m), standing still below `top_speed` times
    /// [`DEADLOCK_SPEED`].
    pub fn new(goals: Vec<P3>, tolerance: f64, top_speed: f64) -> Self {
        Self {
            goals,
            tolerance,
            still_below: DEADLOCK_SPEED * top_speed,
            last: None,
            still_since: None,
            detected: None,
        }
    }

    /// Accounts the positions at time `t`.
    pub fn observe(&mut self, t: f64, x: &[P3]) {
        if self.detected.is_some() {
            return;
        }
        if let Some((t0, x0)) = &self.last {
            let dt = t - t0;
            let fastest = x
                .iter()
                .zip(x0)
                .map(|(a, b)| dist(*a, *b))
                .fold(0.0, f64::max)
                / dt;
            let away = x
                .iter()
                .zip(&self.goals)
                .any(|(p, g)| dist(*p, *g) > self.tolerance);
            if dt > 0.0 && fastest < self.still_below && away {
                // Still since the previous sample: the interval counts.
                let since = *self.still_since.get_or_insert(*t0);
                if t - since >= DEADLOCK_SECONDS - 1e-9 {
                    self.detected = Some(t);
                }
            } else {
                self.still_since = None;
            }
        }
        self.last = Some((t, x.to_vec()));
    }
}

/// Runs `sc` (its own law and filter) and scores the run: `goals` are the
/// agents' own, `top_speed` the robots', `min_lambda2` the filter's bound
/// when it keeps connectivity.
pub fn score(
    sc: &Scenario,
    goals: Vec<P3>,
    top_speed: f64,
    min_lambda2: Option<f64>,
    deadline: &Deadline,
) -> Result<Episode, String> {
    let mut stall = Stall::new(goals, sc.goal_tolerance, top_speed);
    let began = Instant::now();
    let out = scenario::run_watched(
        sc,
        None,
        sc.steps.max(1),
        deadline,
        &crate::sim::admit_every_period,
        // Where the law runs: a unicycle turning on the spot moves its
        // projection point, not its centre, and is not standing still.
        |r| stall.observe(r.t, r.points),
    )
    .map_err(|e| e.to_string())?;
    let wall = began.elapsed().as_secs_f64();
    let m = &out.metrics;
    let d = sc.safety_distance;
    let pair_margin = m.min_pairwise_distance - d;
    let obstacle_margin = m.min_obstacle_clearance.map(|c| c - d / 2.0);
    let safe =
        pair_margin >= -SAFETY_TOLERANCE && obstacle_margin.is_none_or(|o| o >= -SAFETY_TOLERANCE);
    Ok(Episode {
        safe,
        pair_margin,
        obstacle_margin,
        reached: m.time_to_goal.is_some(),
        time_to_goal: m.time_to_goal,
        deadlocked: stall.detected.is_some(),
        deadlock_time: stall.detected,
        effort: m.control_effort,
        lambda2_min: m.lambda2_min,
        lambda2_bound: min_lambda2,
        lambda2_kept: min_lambda2.map(|b| m.lambda2_min >= b - LAMBDA2_TOLERANCE),
        relaxed_rate: m.infeasible_rate.unwrap_or(0.0),
        step_us: 1e6 * wall / out.steps.max(1) as f64,
        steps: out.steps,
        ending: out.ending.name().to_string(),
    })
}

fn dist(a: P3, b: P3) -> f64 {
    crate::control::norm(crate::control::sub(a, b))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn run(stall: &mut Stall, dt: f64, steps: usize, at: impl Fn(f64) -> Vec<P3>) {
        for k in 0..=steps {
            let t = k as f64 * dt;
            stall.observe(t, &at(t));
        }
    }

    #[test]
    fn a_team_frozen_away_from_its_goals_is_a_deadlock_after_the_still_time() {
        // Two agents stopped 1 m short of their goals from t = 1 s on
        // (moving at 0.5 m/s before): detected at t = 1 + 2 s.
        let goals = vec![[2.0, 0.0, 0.0], [-2.0, 0.0, 0.0]];
        let mut s = Stall::new(goals, 0.05, 0.5);
        run(&mut s, 0.05, 200, |t| {
            let d = 0.5 * t.min(1.0);
            vec![[0.5 + d, 0.0, 0.0], [-0.5 - d, 0.0, 0.0]]
        });
        let at = s.detected.expect("a deadlock");
        assert!((at - 3.0).abs() < 0.051, "{at}");
    }

    #[test]
    fn a_team_at_its_goals_or_still_moving_is_not_deadlocked() {
        let goals = vec![[1.0, 0.0, 0.0]];
        let mut s = Stall::new(goals.clone(), 0.05, 0.5);
        // Arrives at t = 2 s and stays: still, but at its goal.
        run(&mut s, 0.05, 200, |t| {
            vec![[0.5 * t.min(2.0) - 0.0, 0.0, 0.0]]
        });
        assert_eq!(s.detected, None);
        // Creeps at 3 % of top speed: slow, but above the still speed.
        let mut s = Stall::new(goals, 0.05, 0.5);
        run(&mut s, 0.05, 200, |t| vec![[-5.0 + 0.015 * t, 0.0, 0.0]]);
        assert_eq!(s.detected, None);
    }

    #[test]
    fn a_pause_shorter_than_the_still_time_is_not_a_deadlock() {
        let goals = vec![[10.0, 0.0, 0.0]];
        let mut s = Stall::new(goals, 0.05, 0.5);
        // Stops for 1.5 s out of every 3 s.
        run(&mut s, 0.05, 400, |t| {
            let cycles = (t / 3.0).floor();
            let phase = t - 3.0 * cycles;
            vec![[0.5 * (1.5 * cycles + phase.min(1.5)), 0.0, 0.0]]
        });
        assert_eq!(s.detected, None);
    }
}
