//! Deadlock resolution for the safety filter: a tie-breaking rule on the
//! filter's nominal, off by default.
//!
//! A collision filter stops agents whose nominal velocities point straight
//! at each other (or at an obstacle between them and their goals): the
//! safe set's boundary is then normal to the nominal and the QP's answer is
//! zero, a stable equilibrium of the closed loop away from the goals
//! (Wang, Ames & Egerstedt, "Safety barrier certificates for collisions-free
//! multirobot systems", IEEE T-RO 33(3), 2017, §V; Grover, Liu & Sycara,
//! "Deadlock analysis and resolution for multi-robot systems", WAFR 2020).
//! The rule here is the traffic convention those works and Zhou et al.
//! ("Fast, on-line collision avoidance for dynamic vehicles using buffered
//! Voronoi cells", RA-L 2017, the right-hand rule) use: every agent keeps
//! right of the neighbours ahead of it.
//!
//! For agent i with nominal u_i and each neighbour j at distance
//! d < rho = reach (r_i + r_j), with e = (x_j - x_i) / d ahead of it
//! (e . u_i > 0), the nominal gains
//!
//! `kappa |u_i| (1 - d / rho) (e . u_i / |u_i|) t(e)`,
//!
//! where t(e) = (e_y, -e_x, 0) is e turned a right angle clockwise about
//! the vertical; the sum over neighbours is capped at kappa |u_i|. Two
//! agents meeting head on each veer to their own right and pass; an agent
//! at its goal (u_i = 0) is not moved.
//!
//! The trade: the filter's output leaves the task's direction whenever an
//! agent has a neighbour ahead, needed or not, so paths are longer and
//! invasiveness higher; symmetric standoffs are broken, but a deadlock the
//! geometry forces (a blocked doorway, a team pressed against a wall) is
//! not, and nothing here is a guarantee. The barrier rows are untouched:
//! safety is the filter's as before.

use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

use super::{Obstacle, P3};
use crate::cost::{Cost, PAIR_OPS};
use crate::validate::{check_finite, Invalids};

/// A deadlock-resolution rule (the filter's `deadlock`).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(tag = "rule", rename_all = "snake_case", deny_unknown_fields)]
pub enum Deadlock {
    /// Keep right of the neighbours ahead (module docs).
    KeepRight {
        /// kappa: the largest sideways term, as a fraction of the nominal
        /// speed (default 0.5).
        #[serde(default = "default_gain")]
        gain: f64,
        /// Neighbours within `reach` times their pair's safety distance
        /// count (default 3: a collision filter at its default gains has
        /// slowed a head-on pair to a stop by about 2, a unicycle's by 2.1).
        #[serde(default = "default_reach")]
        reach: f64,
    },
}

fn default_gain() -> f64 {
    0.5
}

fn default_reach() -> f64 {
    3.0
}

/// Bytes per neighbour pair found (the pair and its squared distance).
const PAIR_BYTES: f64 = 24.0;

impl Deadlock {
    /// Checks the parameters (pointers below `at`, e.g. `/filter/deadlock`).
    pub fn validate(&self, at: &str, errs: &mut Invalids) {
        let Self::KeepRight { gain, reach } = *self;
        check_finite(errs, || format!("{at}/gain"), gain, 1e3);
        if gain.is_finite() && gain <= 0.0 {
            errs.push(
                format!("{at}/gain"),
                format!("must be positive, got {gain}"),
            );
        }
        check_finite(errs, || format!("{at}/reach"), reach, 1e3);
        if reach.is_finite() && reach < 1.0 {
            errs.push(
                format!("{at}/reach"),
                format!("must be at least 1 (the safety distance), got {reach}"),
            );
        }
    }

    /// The search radius for agents at most `widest` across.
    fn radius(&self, widest: f64) -> f64 {
        let Self::KeepRight { reach, .. } = *self;
        reach * widest
    }

    /// What [`Self::nominal`] costs at `x`: the neighbour pairs within its
    /// radius, found on the grid and visited once each.
    pub fn cost<P: AsRef<[f64]>>(&self, x: &[P], widest: f64, obstacles: usize) -> Cost {
        let pairs = crate::graph::crowding::Crowding::of(x, self.radius(widest)).pairs;
        let n = x.len() as f64;
        let visits = pairs + n * (1.0 + obstacles as f64);
        Cost::memory(PAIR_BYTES * pairs + 48.0 * n).plus(Cost::scalar(PAIR_OPS * visits))
    }

    /// The nominal `u` at `x` with the rule's term added; `radii` are the
    /// agents' (half their pair distances). An obstacle counts as a
    /// neighbour of the agent's own size touching its boundary from inside.
    pub fn nominal(&self, x: &[P3], u: &[P3], radii: &[f64], obstacles: &[Obstacle]) -> Vec<P3> {
        let Self::KeepRight { gain, reach } = *self;
        let widest = 2.0 * radii.iter().copied().fold(0.0, f64::max);
        let pts: Vec<Vec<f64>> = x.iter().map(|p| p.to_vec()).collect();
        let mut side = vec![[0.0; 3]; x.len()];
        // Validated positions: the search cannot fail below usize::MAX pairs.
        let pairs = crate::graph::builders::grid_pairs(&pts, self.radius(widest), usize::MAX)
            .unwrap_or_default();
        // Agent a sees something `d` away along `e` within `rho`.
        let mut sees = |a: usize, e: P3, d: f64, rho: f64| {
            let speed = super::norm(u[a]);
            let ahead = super::dot(e, u[a]);
            if speed == 0.0 || ahead <= 0.0 || d >= rho {
                return;
            }
            let w = (1.0 - d / rho) * ahead / speed;
            side[a][0] += w * e[1];
            side[a][1] -= w * e[0];
        };
        for (i, j, d2) in pairs {
            let d = d2.sqrt();
            if d == 0.0 {
                continue;
            }
            let e = std::array::from_fn::<f64, 3, _>(|k| (x[j][k] - x[i][k]) / d);
            let rho = reach * (radii[i] + radii[j]);
            // i sees j along e, j sees i along -e: each keeps its own right.
            sees(i, e, d, rho);
            sees(j, e.map(|v| -v), d, rho);
        }
        for (i, p) in x.iter().enumerate() {
            for o in obstacles {
                let c = super::sub(o.center, *p);
                let to_centre = super::norm(c);
                if to_centre == 0.0 {
                    continue;
                }
                // The centre distance of an agent like i touching the
                // boundary, on the line to the obstacle's centre.
                let d = (to_centre - o.radius + radii[i]).max(0.0);
                sees(i, c.map(|v| v / to_centre), d, reach * 2.0 * radii[i]);
            }
        }
        u.iter()
            .zip(&side)
            .map(|(&ui, s)| {
                let cap = gain * super::norm(ui);
                let len = super::norm(*s);
                let k = if len > 1.0 { cap / len } else { cap };
                [ui[0] + k * s[0], ui[1] + k * s[1], ui[2]]
            })
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn rule() -> Deadlock {
        Deadlock::KeepRight {
            gain: 0.5,
            reach: 2.0,
        }
    }

    #[test]
    fn two_agents_head_on_each_veer_to_their_own_right() {
        // i at the origin heading +x, j at 0.2 heading -x; radii 0.1
        // (rho = 0.4): w = (1 - 0.2 / 0.4) * 1 = 0.5, so each gains
        // kappa |u| w = 0.5 * 0.2 * 0.5 = 0.05 to its right.
        let x = [[0.0, 0.0, 0.0], [0.2, 0.0, 0.0]];
        let u = [[0.2, 0.0, 0.0], [-0.2, 0.0, 0.0]];
        let v = rule().nominal(&x, &u, &[0.1, 0.1], &[]);
        assert!((v[0][0] - 0.2).abs() < 1e-15 && (v[0][1] + 0.05).abs() < 1e-15);
        assert!((v[1][0] + 0.2).abs() < 1e-15 && (v[1][1] - 0.05).abs() < 1e-15);
    }

    #[test]
    fn neighbours_behind_far_away_or_an_agent_at_rest_change_nothing() {
        let x = [[0.0, 0.0, 0.0], [0.2, 0.0, 0.0], [5.0, 0.0, 0.0]];
        // 0 moves away from 1, 1 is at rest, 2 is beyond the reach.
        let u = [[-0.2, 0.0, 0.0], [0.0, 0.0, 0.0], [-0.3, 0.1, 0.0]];
        assert_eq!(rule().nominal(&x, &u, &[0.1; 3], &[]), u.to_vec());
    }

    #[test]
    fn the_sideways_term_is_capped_at_gain_times_the_speed() {
        // A wall of close neighbours ahead: the weights sum past 1.
        let x: Vec<P3> = std::iter::once([0.0, 0.0, 0.0])
            .chain((0..5).map(|k| [0.05, -0.02 + 0.01 * k as f64, 0.0]))
            .collect();
        let mut u = vec![[0.0; 3]; x.len()];
        u[0] = [0.3, 0.0, 0.0];
        let v = rule().nominal(&x, &u, &[0.1; 6], &[]);
        let side = [v[0][0] - u[0][0], v[0][1] - u[0][1]];
        assert!(
            (side[0].hypot(side[1]) - 0.5 * 0.3).abs() < 1e-12,
            "{side:?}"
        );
    }

    #[test]
    fn an_obstacle_ahead_is_kept_right_of_like_an_agent_at_its_boundary() {
        // A disc of radius 0.5 centred 0.7 ahead: its boundary is 0.2 away,
        // as agent j of the head-on test was, so the term is the same.
        let x = [[0.0, 0.0, 0.0]];
        let u = [[0.2, 0.0, 0.0]];
        let o = Obstacle {
            center: [0.7, 0.0, 0.0],
            radius: 0.5,
            velocity: [0.0; 3],
        };
        let v = rule().nominal(&x, &u, &[0.1], &[o]);
        // d = 0.7 - 0.5 + 0.1 = 0.3 against rho = 0.4: w = 0.25.
        assert!((v[0][1] + 0.5 * 0.2 * 0.25).abs() < 1e-15, "{v:?}");
        // Behind the agent it changes nothing.
        let behind = Obstacle {
            center: [-0.7, 0.0, 0.0],
            ..o
        };
        assert_eq!(rule().nominal(&x, &u, &[0.1], &[behind]), u.to_vec());
    }

    #[test]
    fn parameters_out_of_range_are_named() {
        let mut errs = Invalids::default();
        Deadlock::KeepRight {
            gain: 0.0,
            reach: 0.5,
        }
        .validate("/filter/deadlock", &mut errs);
        let text = errs.to_string();
        assert!(text.contains("/filter/deadlock/gain"), "{text}");
        assert!(text.contains("/filter/deadlock/reach"), "{text}");
    }
}
