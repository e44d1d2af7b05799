//! Which certificate keeps a case's team safe: connctl's filter as the
//! benchmark configures it, or the peer, the Robotarium's own certificate
//! (rps `barrier_certificates.py`) as connctl's drop-in
//! (`connctl.robotarium`) spells it, on the same cases and scores.
//!
//! The peer is the Robotarium's program and conventions, not connctl's:
//! - pair rows with the cubic barrier at rps's gain 100, on single
//!   integrators' velocities, or at the unicycles' projection points with
//!   D + 2l;
//! - its octagon speed limit on those velocities (eight rows per robot at
//!   m cos(pi/8), the +x row at m) in place of the disc or the wheel rows;
//!   unicycles then leave through the near-identity map and the wheel
//!   limits, as the Robotarium's simulator applies them;
//! - its solver's stopping rule, cvxopt's `reltol = feastol = 1e-2` and 50
//!   iterations (given to clarabel; the absolute gap stays cvxopt's default
//!   1e-7);
//! - zero velocities whenever the program does not end solved, where
//!   connctl answers the relaxed program ([`Fallback::Stop`]).
//!
//! Obstacles are fixed discs with the same rows as connctl's, as the
//! drop-in keeps them (rps itself appends obstacle points as agents the QP
//! may move). The peer has no deadlock rule and no lambda_2 row, as the
//! Robotarium has neither; the connectivity family still scores lambda_2
//! against the bound connctl's filter keeps.

use crate::control::filter::{Fallback, Filter};
use crate::optimize::rows::Barrier;
use crate::optimize::speed_polygon::SpeedPolygon;
use crate::optimize::Settings;

/// rps's barrier gain.
const GAIN: f64 = 100.0;

/// The certificate a case runs.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Certificate {
    /// connctl's filter, as [`super::Case::scenario`] configures it.
    Connctl,
    /// The Robotarium's, as the drop-in spells it.
    Robotarium,
}

impl Certificate {
    /// Every certificate, in table order.
    pub const ALL: [Certificate; 2] = [Certificate::Connctl, Certificate::Robotarium];

    /// The name in tables and on the command line.
    pub fn name(&self) -> &'static str {
        match self {
            Self::Connctl => "connctl",
            Self::Robotarium => "robotarium",
        }
    }

    /// The certificate a name names.
    pub fn parse(s: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|c| c.name() == s)
    }
}

/// The Robotarium's certificate at pair distance `d` (between the points
/// it filters) and speed magnitude `m`, both in metres and m/s.
pub fn robotarium(d: f64, m: f64) -> Filter {
    Filter {
        safety_distance: d,
        gamma: GAIN,
        barrier: Barrier::Cubic,
        speed_polygon: Some(octagon(m)),
        settings: Settings {
            eps_abs: 1e-7,
            eps_rel: 1e-2,
            max_iter: 50,
            time_limit_ms: None,
        },
        fallback: Fallback::Stop,
        ..Filter::default()
    }
}

/// rps's octagon of magnitude `m`: facets (cos k pi/4, sin k pi/4) at
/// m cos(pi/8), except the +x facet at m (the wall-less certificate's
/// rows, row for row).
pub fn octagon(m: f64) -> SpeedPolygon {
    let c8 = m * (std::f64::consts::PI / 8.0).cos();
    let rows = (0..8)
        .map(|k| {
            let t = k as f64 * std::f64::consts::FRAC_PI_4;
            [t.cos(), t.sin(), if k == 0 { m } else { c8 }]
        })
        .collect();
    SpeedPolygon::new(rows).expect("the octagon is a bounded polygon around the origin")
}
