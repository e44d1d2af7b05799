//! The double-integrator safety filter (`docs/dynamics.md` §2.3): accelerations a
//! for agents with positions p and velocities v, ||a_i|| <= a_max,i.
//!
//! `Braking` (Wang, Ames & Egerstedt 2017): for a gap g >= 0 closing at
//! rate s = dg/dt with braking authority A, h = sqrt(2 A g) + s >= 0 means
//! braking at A stops the approach within the gap. dh/dt >= -gamma alpha(h)
//! gives the row -c^T a <= gamma alpha(h) + kappa + A q, q = s / sqrt(2 A g),
//! where ds/dt = kappa + c^T a:
//! - pair: g = ||dp|| - D, s = n . dv, kappa = (||dv||^2 - s^2) / ||dp||,
//!   c = n on a_i and -n on a_j, A = a_max,i + a_max,j;
//! - obstacle (c, rho, w): the same with dp = p_i - c, dv = v_i - w, A = a_max,i;
//! - wall k: g = max_k - r_i - p_ik, s = -v_ik, c = -e_k,
//!   A = a_max,i / sqrt(dim) (every axis may brake at once), gain f gamma.
//!
//! When g < 1e-12, q = -1 if closing (s < 0), else 0; when g <= 0 the state
//! is already unsafe and the row asks for full braking, -c^T a <= -A
//! (relaxable, so it is reported, never silent).
//!
//! `Ecbf { p1, p2 }` (Nguyen & Sreenath 2016; Xiao & Belta 2019): for
//! h = dp^T S dp - D^2 of relative degree 2, h'' + k1 h' + k0 h >= 0 with
//! k1 = p1 + p2, k0 = p1 p2.
//!
//! `v_max`: 2 v_i . a_i <= gamma_v (v_max^2 - ||v_i||^2), gamma_v = 10 1/s.
//! A row that the acceleration cones alone imply is dropped (its b is at
//! least the largest value its left side can take), so the optimum is
//! unchanged. With c_z != 1 the pair rows use the scaled coordinates
//! (z / c_z), where braking authority is A / c_z.

use super::barrier_qp::{self as qp, Ball, Constraint, Program};
use super::decentralized;
use super::rows::{Barrier, Limit, Row};
use super::team::{dot, limit_norm, sub, Team, TeamOutcome, P3};
use super::Settings;
use crate::deadline::Deadline;

/// The velocity barrier's gain gamma_v (1/s).
pub const VELOCITY_GAIN: f64 = 10.0;
/// Default braking-form gain gamma (1/s).
pub const DEFAULT_GAMMA: f64 = 5.0;
/// Default ECBF pole (1/s), for both p1 and p2.
pub const DEFAULT_POLE: f64 = 2.0;

/// Which second-order barrier.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum SecondOrder {
    /// h = sqrt(2 A g) + s.
    Braking,
    /// h'' + (p1 + p2) h' + p1 p2 h >= 0.
    Ecbf {
        /// p1 > 0.
        p1: f64,
        /// p2 > 0.
        p2: f64,
    },
}

/// A double-integrator team: `team` holds positions, nominal accelerations,
/// radii and the rows' parameters (its speed limit is unused).
#[derive(Debug, Clone, PartialEq)]
pub struct DoubleIntegrators {
    /// The team (nominal = accelerations).
    pub team: Team,
    /// Velocities (m/s).
    pub velocities: Vec<P3>,
    /// Acceleration bound per agent (m/s^2).
    pub a_max: Vec<f64>,
    /// Speed bound (m/s), kept by a barrier row.
    pub v_max: Option<f64>,
    /// The barrier form.
    pub form: SecondOrder,
}

/// The braking row's right side for a gap `g` closing at `s` with
/// authority `a`, curvature `kappa`: (b, h), or None when g <= 0.
fn braking(
    gamma_alpha: &dyn Fn(f64) -> f64,
    a: f64,
    g: f64,
    s: f64,
    kappa: f64,
) -> Option<(f64, f64)> {
    if g <= 0.0 {
        return None;
    }
    let root = (2.0 * a * g).sqrt();
    let q = if g < 1e-12 {
        if s < 0.0 {
            -1.0
        } else {
            0.0
        }
    } else {
        s / root
    };
    let h = root + s;
    Some((gamma_alpha(h) + kappa + a * q, h))
}

impl DoubleIntegrators {
    /// The row keeping `dp` (velocity `dv`) at least `keep` long: its
    /// coefficient on the acceleration difference and its right side, with
    /// braking authority `authority`; None when the cones (|c . a| <=
    /// `bound`) already imply it.
    fn separation(
        &self,
        ga: &dyn Fn(f64) -> f64,
        dp: P3,
        dv: P3,
        keep: f64,
        authority: f64,
        bound: f64,
    ) -> Option<(P3, f64)> {
        let dist = dot(dp, dp).sqrt();
        match self.form {
            SecondOrder::Braking => {
                let nrm = if dist > 0.0 {
                    dp.map(|x| x / dist)
                } else {
                    [1.0, 0.0, 0.0]
                };
                let s = dot(nrm, dv);
                let kappa = (dot(dv, dv) - s * s) / dist.max(1e-300);
                let b =
                    braking(ga, authority, dist - keep, s, kappa).map_or(-authority, |(b, _)| b);
                (b < bound).then_some((nrm, b))
            }
            SecondOrder::Ecbf { p1, p2 } => {
                let (k1, k0) = (p1 + p2, p1 * p2);
                let h = dot(dp, dp) - keep * keep;
                let b = 2.0 * dot(dv, dv) + 2.0 * k1 * dot(dp, dv) + k0 * h;
                (b < 2.0 * dist * bound).then_some((dp.map(|x| 2.0 * x), b))
            }
        }
    }

    /// Pairs whose row the cones may not imply: farther than the radius here
    /// (in scaled coordinates), b >= the left side's largest value.
    fn candidates(&self, scaled: &dyn Fn(P3) -> P3) -> Vec<(usize, usize)> {
        let t = &self.team;
        let d = t.dim;
        let pts: Vec<Vec<f64>> = t
            .positions
            .iter()
            .map(|&p| scaled(p)[..d].to_vec())
            .collect();
        let widest = 2.0 * t.radii.iter().copied().fold(0.0, f64::max);
        let vrel = 2.0
            * self
                .velocities
                .iter()
                .map(|&v| dot(v, v).sqrt())
                .fold(0.0, f64::max);
        let lo = 2.0 * self.a_max.iter().copied().fold(f64::INFINITY, f64::min);
        let hi = 2.0 * self.a_max.iter().copied().fold(0.0, f64::max);
        let h_star = |a: f64| match t.barrier {
            Barrier::Linear => 2.0 * a / t.gamma,
            Barrier::Cubic => (2.0 * a / t.gamma).cbrt(),
        };
        let radius = match self.form {
            // b >= gamma alpha(h) - A with h >= sqrt(2 A g) - vrel: past g*,
            // gamma alpha(h) >= 2A (convex or decreasing in A: ends suffice).
            SecondOrder::Braking => {
                let gap = |a: f64| (h_star(a) + vrel).powi(2) / (2.0 * a);
                let cz = if d == 3 { t.vertical_scale } else { 1.0 };
                widest + cz * gap(lo).max(gap(hi))
            }
            // b >= k0 (d^2 - D^2) - 2 k1 d vrel >= 2 d A past the root.
            SecondOrder::Ecbf { p1, p2 } => {
                let (k1, k0) = (p1 + p2, p1 * p2);
                let lin = 2.0 * k1 * vrel + 2.0 * hi;
                (lin + (lin * lin + 4.0 * k0 * k0 * widest * widest).sqrt()) / (2.0 * k0)
            }
        };
        if !(radius.is_finite() && radius > 0.0) {
            let n = pts.len();
            return (0..n)
                .flat_map(|i| (i + 1..n).map(move |j| (i, j)))
                .collect();
        }
        crate::graph::builders::grid_pairs(&pts, radius, usize::MAX)
            .expect("finite positions and radius")
            .into_iter()
            .map(|(i, j, _)| (i, j))
            .collect()
    }

    /// Every row: barriers (pruned when the cones imply them) and the cones.
    pub fn rows(&self) -> (Program<Row>, usize) {
        let t = &self.team;
        let (n, d) = (t.positions.len(), t.dim);
        let col = |i: usize, k: usize| d * i + k;
        let target = t
            .nominal
            .iter()
            .flat_map(|u| u[..d].iter().copied())
            .collect();
        let mut p = Program::new(target);
        let ga = |h: f64| t.gamma * t.barrier.alpha(h);
        let cz = if d == 3 { t.vertical_scale } else { 1.0 };
        let root_s = [1.0, 1.0, 1.0 / cz];
        let scaled = |x: P3| [x[0] * root_s[0], x[1] * root_s[1], x[2] * root_s[2]];
        let mut pairs = 0;
        for (i, j) in self.candidates(&scaled) {
            let dp = scaled(sub(t.positions[i], t.positions[j]));
            let dv = scaled(sub(self.velocities[i], self.velocities[j]));
            let big_a = self.a_max[i] + self.a_max[j];
            let dij = t.radii[i] + t.radii[j];
            // In scaled coordinates the authority is A / c_z; |n . (a_i - a_j)| <= A
            // whatever the scaling. The row on a: coefficient c_k sqrt(S_k).
            let Some((c, b)) = self.separation(&ga, dp, dv, dij, big_a / cz, big_a) else {
                continue;
            };
            pairs += 1;
            p.barriers.push(Constraint {
                label: Row::Pair(i, j),
                a: (0..d)
                    .flat_map(|k| {
                        let ck = c[k] * root_s[k];
                        [(col(i, k), -ck), (col(j, k), ck)]
                    })
                    .collect(),
                b,
            });
        }
        for (o_idx, o) in t.obstacles.iter().enumerate() {
            for i in 0..n {
                let dp = sub(t.positions[i], o.center);
                let dv = sub(self.velocities[i], o.velocity);
                let margin = o.radius + t.radii[i];
                let big_a = self.a_max[i];
                let Some((c, b)) = self.separation(&ga, dp, dv, margin, big_a, big_a) else {
                    continue;
                };
                p.barriers.push(Constraint {
                    label: Row::Obstacle {
                        agent: i,
                        obstacle: o_idx,
                    },
                    a: (0..d).map(|k| (col(i, k), -c[k])).collect(),
                    b,
                });
            }
        }
        if let Some((lo, hi)) = t.workspace {
            let fga = |h: f64| t.wall_gain_factor * ga(h);
            for i in 0..n {
                let (x, v, r) = (t.positions[i], self.velocities[i], t.radii[i]);
                let aw = self.a_max[i] / (d as f64).sqrt();
                for k in 0..d {
                    // (wall, sign of a_ik in the row, gap, closing rate)
                    for (w, sign, g, s) in [
                        (2 * k, -1.0, x[k] - r - lo[k], v[k]),
                        (2 * k + 1, 1.0, hi[k] - r - x[k], -v[k]),
                    ] {
                        let b = match self.form {
                            SecondOrder::Braking => {
                                braking(&fga, aw, g, s, 0.0).map_or(-aw, |(b, _)| b)
                            }
                            SecondOrder::Ecbf { p1, p2 } => p1 * p2 * g + (p1 + p2) * s,
                        };
                        if b >= self.a_max[i] {
                            continue;
                        }
                        p.barriers.push(Constraint {
                            label: Row::Workspace { agent: i, wall: w },
                            a: vec![(col(i, k), sign)],
                            b,
                        });
                    }
                }
            }
        }
        if let Some(vm) = self.v_max {
            for i in 0..n {
                let v = self.velocities[i];
                let b = VELOCITY_GAIN * (vm * vm - dot(v, v));
                if b >= 2.0 * dot(v, v).sqrt() * self.a_max[i] {
                    continue;
                }
                p.barriers.push(Constraint {
                    label: Row::Speed(i),
                    a: (0..d).map(|k| (col(i, k), 2.0 * v[k])).collect(),
                    b,
                });
            }
        }
        for i in 0..n {
            p.balls.push(Ball {
                label: Row::Actuator {
                    agent: i,
                    limit: Limit::Acceleration,
                },
                first: col(i, 0),
                len: d,
                radius: self.a_max[i],
            });
        }
        (p, pairs)
    }

    /// Solves the filter.
    pub fn solve(&self, settings: &Settings, deadline: &Deadline) -> TeamOutcome {
        let d = self.team.dim;
        let (program, pairs_considered) = self.rows();
        // A braking pair row splits by braking authority, an ECBF one in halves.
        let weights = match self.form {
            SecondOrder::Braking => self.a_max.clone(),
            SecondOrder::Ecbf { .. } => vec![1.0; self.a_max.len()],
        };
        let (ans, statuses) = decentralized::solve_as(
            &program,
            &self.team.warm,
            self.team.mode,
            d,
            &weights,
            settings,
            deadline,
        );
        let controls = ans.x.map(|x| {
            x.chunks(d)
                .zip(&self.a_max)
                .map(|(c, &m)| {
                    let mut a = [0.0; 3];
                    a[..d].copy_from_slice(c);
                    limit_norm(&mut a, m);
                    a
                })
                .collect::<Vec<P3>>()
        });
        let mut active = ans.active;
        if let Some(c) = &controls {
            for (i, a) in c.iter().enumerate() {
                if dot(*a, *a).sqrt() >= self.a_max[i] * (1.0 - qp::ACTIVE_TOL) {
                    active.push(Row::Actuator {
                        agent: i,
                        limit: Limit::Acceleration,
                    });
                }
            }
        }
        TeamOutcome {
            objective: controls.as_ref().map(|c| {
                c.iter()
                    .zip(&self.team.nominal)
                    .map(|(a, w)| dot(sub(*a, *w), sub(*a, *w)))
                    .sum()
            }),
            controls,
            info: ans.info,
            active,
            slacks: ans.slacks,
            pairs_considered,
            lambda2: None,
            statuses,
            warm: ans.multipliers.iter().map(|&(k, _)| k).collect(),
        }
    }
}

/// The barrier a double-integrator filter defaults to (linear, gamma 5).
pub const DEFAULT_BARRIER: Barrier = Barrier::Linear;
