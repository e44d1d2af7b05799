//! The unicycle safety filter (`docs/dynamics.md` §2.2): the single-integrator
//! rows at the projection points p = (x, y) + l e(theta), with each body
//! radius grown by l (the body disc lies in the disc of radius r + l around
//! p, so D_s' = D_s + 2l), plus linear actuator rows at fixed theta:
//! |e . u| <= v_max, |e_perp . u| <= l omega_max, and the wheels
//! |e . u +- (L / 2l) e_perp . u| <= r omega_w.
//!
//! Near-identity map: u = v e + l omega e_perp in, v = e . u and
//! omega = e_perp . u / l out. At fixed theta it is a bijection with
//! ||u - u^||^2 = (v - v^)^2 + l^2 (omega - omega^)^2, so the QP in u is the
//! QP in (v, omega) with weights (1, l^2).

use super::barrier_qp::Constraint;
use super::rows::{Limit, Row};
use super::team::{Rows, Team, TeamOutcome, P3};
use super::Settings;
use crate::deadline::Deadline;

/// A differential drive: wheel radius r, base length L (between the
/// wheels) and wheel speed limit omega_w; wheels turn at (v -+ L omega / 2) / r.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Wheels {
    /// r (m).
    pub radius: f64,
    /// L (m).
    pub base_length: f64,
    /// omega_w (rad/s).
    pub max_speed: f64,
}

impl Wheels {
    /// The Robotarium's GRITS bot (rps `robotarium_abc.py`): r = 0.016 m,
    /// L = 0.11 m, omega_w = 12.5 rad/s (so |v| <= 0.2 m/s alone).
    pub const ROBOTARIUM: Self = Self {
        radius: 0.016,
        base_length: 0.11,
        max_speed: 12.5,
    };
}

/// The default projection distance l (m), as rps `create_si_to_uni_mapping`.
pub const DEFAULT_PROJECTION_DISTANCE: f64 = 0.05;

/// A unicycle model: the projection distance and the actuator limits.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Unicycle {
    /// l > 0 (m).
    pub projection_distance: f64,
    /// |v| limit (m/s).
    pub v_max: Option<f64>,
    /// |omega| limit (rad/s).
    pub omega_max: Option<f64>,
    /// Wheel speed limits.
    pub wheels: Option<Wheels>,
}

impl Default for Unicycle {
    fn default() -> Self {
        Self {
            projection_distance: DEFAULT_PROJECTION_DISTANCE,
            v_max: None,
            omega_max: None,
            wheels: None,
        }
    }
}

fn heading(theta: f64) -> ([f64; 2], [f64; 2]) {
    let (s, c) = theta.sin_cos();
    ([c, s], [-s, c])
}

/// What the unicycle filter returns.
#[derive(Debug, Clone, PartialEq)]
pub struct UnicycleOutcome {
    /// The filter at the projection points (its controls are the u's).
    pub points: TeamOutcome,
    /// (v, omega) per agent, within every actuator limit exactly.
    pub controls: Option<Vec<[f64; 2]>>,
    /// (v - v^)^2 + l^2 (omega - omega^)^2 summed.
    pub objective: Option<f64>,
}

impl Unicycle {
    /// The projection point of a pose [x, y, theta].
    pub fn point(&self, pose: [f64; 3]) -> P3 {
        let (e, _) = heading(pose[2]);
        let l = self.projection_distance;
        [pose[0] + l * e[0], pose[1] + l * e[1], 0.0]
    }

    /// u = v e + l omega e_perp.
    pub fn lift(&self, pose: [f64; 3], vw: [f64; 2]) -> P3 {
        let (e, n) = heading(pose[2]);
        let l = self.projection_distance;
        [
            vw[0] * e[0] + l * vw[1] * n[0],
            vw[0] * e[1] + l * vw[1] * n[1],
            0.0,
        ]
    }

    /// v = e . u, omega = e_perp . u / l.
    pub fn lower(&self, pose: [f64; 3], u: P3) -> [f64; 2] {
        let (e, n) = heading(pose[2]);
        [
            e[0] * u[0] + e[1] * u[1],
            (n[0] * u[0] + n[1] * u[1]) / self.projection_distance,
        ]
    }

    /// The largest (v, |omega|) each limit allows on its own.
    fn caps(&self) -> (f64, f64) {
        let (mut v, mut w) = (
            self.v_max.unwrap_or(f64::INFINITY),
            self.omega_max.unwrap_or(f64::INFINITY),
        );
        if let Some(wh) = self.wheels {
            let top = wh.radius * wh.max_speed;
            v = v.min(top);
            w = w.min(2.0 * top / wh.base_length);
        }
        (v, w)
    }

    /// Scales (v, omega) into every limit (exactly, after rounding).
    pub fn clamp(&self, vw: [f64; 2]) -> [f64; 2] {
        let (mut v, mut w) = (vw[0], vw[1]);
        if let Some(m) = self.v_max {
            v = v.clamp(-m, m);
        }
        if let Some(m) = self.omega_max {
            w = w.clamp(-m, m);
        }
        if let Some(wh) = self.wheels {
            let top = wh.radius * wh.max_speed;
            let load = |v: f64, w: f64| v.abs() + 0.5 * wh.base_length * w.abs();
            if load(v, w) > top {
                let mut f = top / load(v, w);
                while load(v * f, w * f) > top {
                    f *= 1.0 - f64::EPSILON;
                }
                (v, w) = (v * f, w * f);
            }
        }
        [v, w]
    }

    /// The actuator rows of one agent at heading theta (columns 2i, 2i + 1).
    fn limits(&self, i: usize, theta: f64, out: &mut Vec<Constraint<Row>>) {
        let (e, n) = heading(theta);
        let l = self.projection_distance;
        let mut both = |limit: Limit, a: [f64; 2], b: f64| {
            for sign in [1.0, -1.0] {
                out.push(Constraint {
                    label: Row::Actuator { agent: i, limit },
                    a: vec![(2 * i, sign * a[0]), (2 * i + 1, sign * a[1])],
                    b,
                });
            }
        };
        if let Some(m) = self.v_max {
            both(Limit::LinearSpeed, e, m);
        }
        if let Some(m) = self.omega_max {
            both(Limit::AngularSpeed, n, l * m);
        }
        if let Some(wh) = self.wheels {
            let k = wh.base_length / (2.0 * l);
            let top = wh.radius * wh.max_speed;
            for s in [1.0, -1.0] {
                both(
                    Limit::Wheel,
                    [e[0] + s * k * n[0], e[1] + s * k * n[1]],
                    top,
                );
            }
        }
    }

    /// The team at the projection points and its program (the team's rows
    /// with radii grown by l, and each unicycle's v, omega and wheel rows).
    /// `team` carries the filter's parameters with the body radii; its
    /// positions, nominal and speed limit are replaced here.
    pub fn program(
        &self,
        team: &Team,
        poses: &[[f64; 3]],
        nominal: &[[f64; 2]],
        deadline: &Deadline,
    ) -> (Team, Rows) {
        let l = self.projection_distance;
        let mut t = team.clone();
        t.dim = 2;
        t.positions = poses.iter().map(|&p| self.point(p)).collect();
        t.nominal = poses
            .iter()
            .zip(nominal)
            .map(|(&p, &vw)| self.lift(p, vw))
            .collect();
        t.radii = team.radii.iter().map(|r| r + l).collect();
        t.u_max = None;
        let (v, w) = self.caps();
        let bound = v.hypot(l * w);
        t.speed_bound = bound.is_finite().then_some(bound);
        let mut rows = t.rows(deadline, true);
        for (i, p) in poses.iter().enumerate() {
            self.limits(i, p[2], &mut rows.program.limits);
        }
        (t, rows)
    }

    /// Filters (v^, omega^) for unicycles at `poses` (see [`Unicycle::program`]).
    pub fn solve(
        &self,
        team: &Team,
        poses: &[[f64; 3]],
        nominal: &[[f64; 2]],
        settings: &Settings,
        deadline: &Deadline,
    ) -> UnicycleOutcome {
        let l = self.projection_distance;
        let (t, rows) = self.program(team, poses, nominal, deadline);
        let points = t.solve_rows(rows, &team.warm, settings, deadline);
        let controls: Option<Vec<[f64; 2]>> = points.controls.as_ref().map(|us| {
            poses
                .iter()
                .zip(us)
                .map(|(&p, &u)| self.clamp(self.lower(p, u)))
                .collect()
        });
        let objective = controls.as_ref().map(|c| {
            c.iter()
                .zip(nominal)
                .map(|(a, b)| (a[0] - b[0]).powi(2) + (l * (a[1] - b[1])).powi(2))
                .sum()
        });
        UnicycleOutcome {
            points,
            controls,
            objective,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_map_is_a_bijection_at_fixed_heading() {
        let m = Unicycle::default();
        for &(theta, vw) in &[(0.3, [0.2, -1.5]), (-2.9, [-0.1, 4.0]), (7.0, [0.0, 0.5])] {
            let pose = [0.4, -0.2, theta];
            let back = m.lower(pose, m.lift(pose, vw));
            assert!(
                (back[0] - vw[0]).abs() < 1e-15 && (back[1] - vw[1]).abs() < 1e-13,
                "{back:?}"
            );
            // ||u||^2 = v^2 + l^2 omega^2.
            let u = m.lift(pose, vw);
            let l = m.projection_distance;
            assert!(
                (u[0].hypot(u[1]).powi(2) - (vw[0].powi(2) + (l * vw[1]).powi(2))).abs() < 1e-15
            );
        }
    }

    #[test]
    fn clamping_meets_every_limit_exactly() {
        let m = Unicycle {
            v_max: Some(0.15),
            omega_max: Some(2.0),
            wheels: Some(Wheels::ROBOTARIUM),
            ..Unicycle::default()
        };
        for vw in [[0.3, 0.0], [0.0, 10.0], [-0.2, -3.0], [0.14, 1.9]] {
            let [v, w] = m.clamp(vw);
            assert!(v.abs() <= 0.15 && w.abs() <= 2.0, "{v} {w}");
            assert!(v.abs() + 0.055 * w.abs() <= 0.2, "{v} {w}");
        }
    }
}
