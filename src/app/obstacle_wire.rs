//! Obstacles as every endpoint spells them: a disc or ball, optionally
//! moving at a constant velocity, `radius: 0` a point.

use serde::Deserialize;

use super::common::vector;
use super::graph_input::MAX_COORD;
use crate::optimize::team::MovingObstacle;
use crate::validate::{check_finite, Invalids};

/// An obstacle on the wire: a disc or ball, optionally moving.
#[derive(Debug, Clone, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct ObstacleWire {
    /// Centre (m), d entries.
    pub center: Vec<f64>,
    /// Radius (m); 0 for a point.
    pub radius: f64,
    /// Constant velocity (m/s), d entries; absent is static.
    pub velocity: Option<Vec<f64>>,
}

/// The obstacles of a `d`-D team (pointers `/obstacles/k/...`): centres and
/// velocities of width d, finite radii >= 0 (0 is a point).
pub(crate) fn obstacles_of(
    errs: &mut Invalids,
    wires: &[ObstacleWire],
    d: usize,
) -> Vec<MovingObstacle> {
    let why = format!("the team is {d}-D");
    let mut obstacles = Vec::with_capacity(wires.len());
    for (k, o) in wires.iter().enumerate() {
        let at = format!("/obstacles/{k}");
        let c = vector(errs, &format!("{at}/center"), &o.center, d, &why);
        let v = o
            .velocity
            .as_ref()
            .map(|v| vector(errs, &format!("{at}/velocity"), v, d, &why));
        check_finite(errs, || format!("{at}/radius"), o.radius, MAX_COORD);
        if o.radius < 0.0 {
            errs.push(
                format!("{at}/radius"),
                format!("must be nonnegative, got {}", o.radius),
            );
        }
        obstacles.push(MovingObstacle {
            center: c,
            radius: o.radius,
            velocity: v.unwrap_or([0.0; 3]),
        });
    }
    obstacles
}
