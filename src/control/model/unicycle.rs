//! `unicycle`: planar poses [x, y, theta], inputs [v, omega]
//! (`docs/dynamics.md` §1.2, §2.2). The law runs at the projection points
//! p = (x, y) + l e(theta), its velocities leave through the near-identity
//! map v = e . u, omega = e_perp . u / l, scaled into the actuator limits,
//! and the filter is the single-integrator rows at the projection points
//! plus the actuator rows ([`crate::optimize::unicycle`]). Poses move along
//! the exact arc of constant (v, omega).

use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

use super::{Body, Dynamics, Mapping, ModelKind, Safe, State};
use crate::control::P3;
use crate::deadline::Deadline;
use crate::optimize::team::Team;
use crate::optimize::unicycle::{self as program, Wheels};
use crate::optimize::Settings;
use crate::validate::{positive, Invalids};

/// A differential drive on the wire.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct Wheel {
    /// Wheel radius r (m).
    pub radius: f64,
    /// Distance L between the wheels (m).
    pub base_length: f64,
    /// Wheel speed limit (rad/s).
    pub max_speed: f64,
}

/// A unicycle team: the projection distance and the actuator limits (a
/// limit left out is free).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(default, deny_unknown_fields)]
pub struct Unicycle {
    /// l (m), as the Robotarium's `create_si_to_uni_mapping`.
    pub projection_distance: f64,
    /// |v| limit (m/s).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub v_max: Option<f64>,
    /// |omega| limit (rad/s).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub omega_max: Option<f64>,
    /// Wheel speed limits: |v| + (L/2)|omega| <= r max_speed.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub wheel: Option<Wheel>,
}

impl Default for Unicycle {
    fn default() -> Self {
        Self {
            projection_distance: program::DEFAULT_PROJECTION_DISTANCE,
            v_max: None,
            omega_max: None,
            wheel: None,
        }
    }
}

impl ModelKind for Unicycle {
    const KIND: &'static str = "unicycle";
}

impl Unicycle {
    /// The filter's and the mapping's model.
    pub fn program(&self) -> program::Unicycle {
        program::Unicycle {
            projection_distance: self.projection_distance,
            v_max: self.v_max,
            omega_max: self.omega_max,
            wheels: self.wheel.map(|w| Wheels {
                radius: w.radius,
                base_length: w.base_length,
                max_speed: w.max_speed,
            }),
        }
    }
}

impl Dynamics for Unicycle {
    fn validate(&self, errs: &mut Invalids, at: &str, _: usize) {
        positive(
            errs,
            &format!("{at}/projection_distance"),
            self.projection_distance,
        );
        for (name, v) in [("v_max", self.v_max), ("omega_max", self.omega_max)] {
            if let Some(v) = v {
                positive(errs, &format!("{at}/{name}"), v);
            }
        }
        if let Some(w) = self.wheel {
            positive(errs, &format!("{at}/wheel/radius"), w.radius);
            positive(errs, &format!("{at}/wheel/base_length"), w.base_length);
            positive(errs, &format!("{at}/wheel/max_speed"), w.max_speed);
        }
    }

    fn speed_limit(&self) -> Result<(), &'static str> {
        Err("limit v_max, omega_max or the wheels in the model")
    }

    fn state(&self) -> State {
        State::Poses
    }

    fn points(&self, body: &Body) -> Vec<P3> {
        let m = self.program();
        body.x.iter().map(|&p| m.point(p)).collect()
    }

    fn centres(&self, body: &Body) -> Vec<P3> {
        body.x.iter().map(|p| [p[0], p[1], 0.0]).collect()
    }

    fn input_width(&self, _: usize) -> usize {
        2
    }

    /// [v, omega, 0], each pose's near-identity image of the law's velocity,
    /// clamped into the actuator limits.
    fn inputs(&self, body: &Body, u: &[P3]) -> Vec<P3> {
        let m = self.program();
        self.targets(body, u)
            .into_iter()
            .map(|[v, omega, _]| {
                let [v, omega] = m.clamp([v, omega]);
                [v, omega, 0.0]
            })
            .collect()
    }

    /// [v, omega, 0], each pose's near-identity image of the law's
    /// velocity, unclamped: the filter's actuator rows hold the limits.
    fn targets(&self, body: &Body, u: &[P3]) -> Vec<P3> {
        let m = self.program();
        body.x
            .iter()
            .zip(u)
            .map(|(&p, &w)| {
                let [v, omega] = m.lower(p, w);
                [v, omega, 0.0]
            })
            .collect()
    }

    fn mapping(&self) -> Option<Mapping> {
        Some(Mapping::NearIdentity {
            projection_distance: self.projection_distance,
        })
    }

    /// The rows at the projection points of `body`'s poses, with the
    /// actuator rows; `inputs` are [v, omega, 0].
    fn filter(
        &self,
        team: Team,
        body: &Body,
        inputs: &[P3],
        settings: &Settings,
        deadline: &Deadline,
    ) -> Safe {
        let nominal: Vec<[f64; 2]> = inputs.iter().map(|u| [u[0], u[1]]).collect();
        let o = self
            .program()
            .solve(&team, &body.x, &nominal, settings, deadline);
        Safe {
            inputs: o
                .controls
                .map(|c| c.into_iter().map(|[v, w]| [v, w, 0.0]).collect()),
            objective: o.objective,
            outcome: o.points,
        }
    }

    /// sqrt(v^2 + l^2 omega^2): the projection point's speed.
    fn input_norm(&self, u: P3) -> f64 {
        u[0].hypot(self.projection_distance * u[1])
    }

    fn advance(&self, body: &mut Body, inputs: &[P3], dt: f64) {
        for (p, u) in body.x.iter_mut().zip(inputs) {
            *p = arc(*p, u[0], u[1], dt);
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
