//! The barrier rows' vocabulary (`docs/dynamics.md` §2): the class-K
//! function alpha, the speed limit's norm, what each row protects, the
//! Robotarium's defaults, and where a pair row stops binding. Every filter
//! (`team`, `unicycle`, `double_integrator`, `decentralized`) speaks it.
//!
//! Scale: a pair row can only bind when gamma alpha(h) < 2 ||x_ij|| v_rel,
//! v_rel = max ||u_i - u_j|| under the speed limit (2 u_max euclidean,
//! 2 sqrt(2) u_max box), so pairs farther apart than the root of
//! gamma alpha(d^2 - D_s^2) = 2 d v_rel are dropped (found with the spatial
//! grid, never all pairs); the optimum is unchanged.

use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

/// alpha in the barrier condition dh/dt >= -gamma alpha(h).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum Barrier {
    /// alpha(h) = h.
    Linear,
    /// alpha(h) = h^3 (the Robotarium's default).
    #[default]
    Cubic,
}

impl Barrier {
    /// alpha(h).
    pub fn alpha(self, h: f64) -> f64 {
        match self {
            Self::Linear => h,
            Self::Cubic => h * h * h,
        }
    }
}

/// The norm of the speed limit.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum SpeedNorm {
    /// ||u_i||_2 <= u_max, a second-order cone.
    #[default]
    Euclidean,
    /// |u_ix|, |u_iy| <= u_max.
    Box,
}

/// The Robotarium's centre-to-centre safety distance D_s (m).
pub const DEFAULT_SAFETY_DISTANCE: f64 = 0.15;
/// The Robotarium's barrier gain gamma.
pub const DEFAULT_GAMMA: f64 = 100.0;

/// What a constraint row protects.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Row {
    /// Collision avoidance between agents i and j.
    Pair(usize, usize),
    /// An agent kept off an obstacle.
    Obstacle {
        /// The agent.
        agent: usize,
        /// The obstacle's index.
        obstacle: usize,
    },
    /// Wall 2k is axis k's minimum, 2k + 1 its maximum (x_min, x_max,
    /// y_min, y_max, z_min, z_max).
    Workspace {
        /// The agent.
        agent: usize,
        /// 0..2 dim.
        wall: usize,
    },
    /// A kept edge (i, j) within range.
    KeepEdge(usize, usize),
    /// The lambda_2 barrier.
    Lambda2,
    /// Agent i's speed limit.
    Speed(usize),
    /// An actuator limit of a unicycle or double integrator (never relaxed).
    Actuator {
        /// The agent.
        agent: usize,
        /// Which limit.
        limit: Limit,
    },
}

/// The actuator limits of the robot models (`docs/dynamics.md` §1).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Limit {
    /// |v| <= v_max (unicycle; a double integrator's v_max is a relaxable
    /// `Row::Speed` barrier).
    LinearSpeed,
    /// |omega| <= omega_max.
    AngularSpeed,
    /// A wheel at its speed limit.
    Wheel,
    /// ||a|| <= a_max.
    Acceleration,
}

/// Largest relative speed between two agents under the speed limit.
fn relative_speed(u_max: f64, norm: SpeedNorm) -> f64 {
    match norm {
        SpeedNorm::Euclidean => 2.0 * u_max,
        SpeedNorm::Box => 2.0 * std::f64::consts::SQRT_2 * u_max,
    }
}

/// Distance beyond which a pair row cannot bind under a speed limit
/// `u_max` in `norm`: the root d > d0 of gamma alpha(d^2 - d0^2) = 2 d v,
/// v the largest relative speed (the left side is convex, the right linear).
/// The cost model calls it before a team exists.
pub fn cutoff(d0: f64, gamma: f64, barrier: Barrier, u_max: f64, norm: SpeedNorm) -> f64 {
    let v = relative_speed(u_max, norm);
    let f = |d: f64| gamma * barrier.alpha(d * d - d0 * d0) - 2.0 * d * v;
    let (mut lo, mut hi) = (d0, d0.max(1e-9) * 2.0);
    while f(hi) < 0.0 && hi.is_finite() {
        lo = hi;
        hi *= 2.0;
    }
    for _ in 0..100 {
        let mid = 0.5 * (lo + hi);
        if f(mid) < 0.0 {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    hi
}
