//! The robots a law drives (`dynamics.md` §1): every law computes velocities
//! for points, and a [`Model`] turns them into its own inputs, filters them
//! with its own safety rows, and moves its state exactly over a period.
//!
//! - single integrators: the law's velocities are the inputs;
//! - unicycles: the law runs at the projection points p = (x, y) + l e(theta)
//!   and its velocities leave through the near-identity map v = e . u,
//!   omega = e_perp . u / l, scaled into the actuator limits;
//! - double integrators: the tracking layer a = k_v (u - v) (k_v =
//!   `velocity_gain`, 2 1/s) turns velocities into accelerations, scaled
//!   into ||a_i|| <= a_max,i.
//!
//! Neither mapping certifies safety; [`Model::safe`] does, with the model's
//! own filter (§2.2, §2.3) built from a law-level [`Filter`]'s parameters.
//! Inputs are held over a period (zero-order hold, as a robot applies
//! them), and [`Model::advance`] integrates the model exactly under them.

use super::filter::Filter;
use super::{axpy, Scene, P3};
use crate::deadline::Deadline;
use crate::optimize::double_integrator::{DoubleIntegrators, SecondOrder};
use crate::optimize::safe_velocity::Barrier;
use crate::optimize::team::{limit_norm, TeamOutcome};
use crate::optimize::unicycle::Unicycle;

/// The tracking layer's default gain k_v (1/s), a connctl choice.
pub const DEFAULT_VELOCITY_GAIN: f64 = 2.0;

/// A double-integrator team's tracking layer and second-order filter.
#[derive(Debug, Clone, PartialEq)]
pub struct Tracking {
    /// k_v (1/s).
    pub gain: f64,
    /// ||a_i|| <= a_max,i (m/s^2).
    pub a_max: Vec<f64>,
    /// Speed bound (m/s) the filter keeps.
    pub v_max: Option<f64>,
    /// The filter's barrier form.
    pub form: SecondOrder,
    /// The filter's gain gamma.
    pub gamma: f64,
    /// The filter's alpha(h).
    pub barrier: Barrier,
}

/// The robot model of a team.
#[derive(Debug, Clone, PartialEq, Default)]
pub enum Model {
    /// dp/dt = u.
    #[default]
    SingleIntegrator,
    /// Poses [x, y, theta], inputs [v, omega].
    Unicycle(Unicycle),
    /// Positions and velocities, inputs a = dv/dt.
    DoubleIntegrator(Tracking),
}

/// A team's state: `x` holds positions (integrators) or poses [x, y, theta]
/// (unicycles); `v` the velocities of double integrators (else empty).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Body {
    /// Positions or poses.
    pub x: Vec<P3>,
    /// Velocities (double integrators).
    pub v: Vec<P3>,
}

/// The model's filter on a period's inputs.
#[derive(Debug, Clone, PartialEq)]
pub struct Safe {
    /// The filtered inputs, or none (the outcome says why).
    pub inputs: Option<Vec<P3>>,
    /// The QP behind them (the projection points' for unicycles).
    pub outcome: TeamOutcome,
}

impl Model {
    /// The model's name on the wire.
    pub fn name(&self) -> &'static str {
        match self {
            Self::SingleIntegrator => "single_integrator",
            Self::Unicycle(_) => "unicycle",
            Self::DoubleIntegrator(_) => "double_integrator",
        }
    }

    /// Where the laws run: the projection points of unicycles, else the
    /// positions.
    pub fn points(&self, body: &Body) -> Vec<P3> {
        match self {
            Self::Unicycle(m) => body.x.iter().map(|&p| m.point(p)).collect(),
            _ => body.x.clone(),
        }
    }

    /// Where the robots are: a unicycle's centre (x, y), else the position.
    pub fn centres(&self, body: &Body) -> Vec<P3> {
        match self {
            Self::Unicycle(_) => body.x.iter().map(|p| [p[0], p[1], 0.0]).collect(),
            _ => body.x.clone(),
        }
    }

    /// The model's inputs for the law's velocities `u` at `body`, within its
    /// limits: [v, omega, 0] for unicycles, accelerations for double
    /// integrators.
    pub fn inputs(&self, body: &Body, u: &[P3]) -> Vec<P3> {
        match self {
            Self::SingleIntegrator => u.to_vec(),
            Self::Unicycle(m) => body
                .x
                .iter()
                .zip(u)
                .map(|(&p, &w)| {
                    let [v, omega] = m.clamp(m.lower(p, w));
                    [v, omega, 0.0]
                })
                .collect(),
            Self::DoubleIntegrator(t) => u
                .iter()
                .zip(&body.v)
                .zip(&t.a_max)
                .map(|((&w, &v), &m)| {
                    let mut a = super::sub(w, v);
                    a = super::scale(a, t.gain);
                    limit_norm(&mut a, m);
                    a
                })
                .collect(),
        }
    }

    /// The model's safety filter (`dynamics.md` §2) on `inputs`, with the
    /// rows' parameters of `filter` (a double integrator's barrier form and
    /// gain are its own) and the scene's obstacles.
    pub fn safe(
        &self,
        filter: &Filter,
        scene: &Scene,
        body: &Body,
        inputs: &[P3],
        range: Option<f64>,
        deadline: &Deadline,
    ) -> Safe {
        let team = filter.team(scene, &self.points(body), inputs, range);
        match self {
            Self::SingleIntegrator => {
                let outcome = team.solve(&filter.settings, deadline);
                Safe {
                    inputs: outcome.controls.clone(),
                    outcome,
                }
            }
            Self::Unicycle(m) => {
                let nominal: Vec<[f64; 2]> = inputs.iter().map(|u| [u[0], u[1]]).collect();
                let o = m.solve(&team, &body.x, &nominal, &filter.settings, deadline);
                Safe {
                    inputs: o
                        .controls
                        .map(|c| c.into_iter().map(|[v, w]| [v, w, 0.0]).collect()),
                    outcome: o.points,
                }
            }
            Self::DoubleIntegrator(t) => {
                let mut team = team;
                team.gamma = t.gamma;
                team.barrier = t.barrier;
                team.u_max = None;
                let outcome = DoubleIntegrators {
                    team,
                    velocities: body.v.clone(),
                    a_max: t.a_max.clone(),
                    v_max: t.v_max,
                    form: t.form,
                }
                .solve(&filter.settings, deadline);
                Safe {
                    inputs: outcome.controls.clone(),
                    outcome,
                }
            }
        }
    }

    /// The size of an input in the filter's own metric: a unicycle's
    /// sqrt(v^2 + l^2 omega^2) (its projection point's speed), else ||u||.
    /// Control effort and invasiveness are measured in it.
    pub fn input_norm(&self, u: P3) -> f64 {
        match self {
            Self::Unicycle(m) => u[0].hypot(m.projection_distance * u[1]),
            _ => super::norm(u),
        }
    }

    /// Moves `body` over `dt` with `inputs` held, exactly: single
    /// integrators p += u dt; unicycles along the arc of constant (v, omega);
    /// double integrators p += v dt + a dt^2 / 2, v += a dt.
    pub fn advance(&self, body: &mut Body, inputs: &[P3], dt: f64) {
        match self {
            Self::SingleIntegrator => {
                for (p, &u) in body.x.iter_mut().zip(inputs) {
                    axpy(p, dt, u);
                }
            }
            Self::Unicycle(_) => {
                for (p, u) in body.x.iter_mut().zip(inputs) {
                    *p = arc(*p, u[0], u[1], dt);
                }
            }
            Self::DoubleIntegrator(_) => {
                for ((p, v), &a) in body.x.iter_mut().zip(&mut body.v).zip(inputs) {
                    axpy(p, dt, *v);
                    axpy(p, 0.5 * dt * dt, a);
                    axpy(v, dt, a);
                }
            }
        }
    }
}

/// The pose after `dt` at constant (v, omega): the chord of the arc,
/// v dt sinc(omega dt / 2) along the mid-period heading, which is exact and
/// tends to the straight line as omega -> 0. Only omega = 0 is special:
/// sin(h) / h is correctly rounded for every other h (below 1e-8 sin(h)
/// rounds to h itself).
pub fn arc(pose: P3, v: f64, omega: f64, dt: f64) -> P3 {
    let half = 0.5 * omega * dt;
    let sinc = if half == 0.0 { 1.0 } else { half.sin() / half };
    let mid = pose[2] + half;
    let chord = v * dt * sinc;
    [
        pose[0] + chord * mid.cos(),
        pose[1] + chord * mid.sin(),
        pose[2] + omega * dt,
    ]
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The arc integrator against the kinematics integrated by many tiny
    /// Euler steps (an independent construction of the same flow).
    #[test]
    fn the_arc_is_the_flow_of_the_kinematics() {
        for &(v, w) in &[
            (0.2, 1.3),
            (-0.1, -3.6),
            (0.15, 0.0),
            (0.0, 2.0),
            (0.2, 1e-10),
        ] {
            let p0 = [0.3, -0.4, 0.7];
            let exact = arc(p0, v, w, 0.5);
            let mut p = p0;
            let k = 200_000;
            let h = 0.5 / k as f64;
            for _ in 0..k {
                p = [
                    p[0] + h * v * p[2].cos(),
                    p[1] + h * v * p[2].sin(),
                    p[2] + h * w,
                ];
            }
            for c in 0..3 {
                assert!(
                    (exact[c] - p[c]).abs() < 2e-6,
                    "{v} {w}: {exact:?} vs {p:?}"
                );
            }
        }
    }
}
