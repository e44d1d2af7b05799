//! The robot model of a `control/step` request (`dynamics.md` §1): every law
//! computes velocities for points in the plane, and a model maps them to its
//! own inputs.
//!
//! - `unicycle`: the law runs at the projection points p = (x, y) + l e(theta)
//!   of the `poses`, and its velocities leave through the near-identity map
//!   v = e . u, omega = e_perp . u / l, scaled into the actuator limits.
//! - `double_integrator`: the law runs at `positions`, and the documented
//!   tracking layer a = k_v (u - v) (k_v = `velocity_gain`, 2 1/s) turns its
//!   velocities into accelerations, scaled into ||a_i|| <= a_max,i.
//!
//! Neither mapping certifies safety for the model; the model's own filter
//! (`/v1/control/safe-velocity` with the same `model`) does.

use serde::{Deserialize, Serialize};

use super::optimize::positive;
use super::safe_velocity::{rows_of, PerAgent, UnicycleWire};
use crate::optimize::team::limit_norm;
use crate::optimize::unicycle::Unicycle;
use crate::validate::Invalids;

/// The tracking layer's default gain k_v (1/s), a connctl choice.
pub const DEFAULT_VELOCITY_GAIN: f64 = 2.0;

/// The model on the wire (`kind`).
#[derive(Debug, Clone, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum StepModelWire {
    /// u = dp/dt: the law's output as it is.
    SingleIntegrator,
    /// Poses in, [v, omega] out.
    Unicycle(UnicycleWire),
    /// Positions and velocities in, accelerations out.
    DoubleIntegrator {
        /// Acceleration bound(s) (m/s^2).
        a_max: PerAgent,
        /// k_v (1/s).
        velocity_gain: Option<f64>,
    },
}

/// How the law's velocities become the model's inputs.
#[derive(Debug, Clone, PartialEq)]
pub enum Mapping {
    /// Single integrators.
    Identity,
    /// Unicycles at these poses.
    NearIdentity(Unicycle, Vec<[f64; 3]>),
    /// Double integrators with these velocities.
    Tracking {
        /// k_v.
        gain: f64,
        /// Per-agent bounds.
        a_max: Vec<f64>,
        /// Current velocities.
        velocities: Vec<[f64; 2]>,
    },
}

/// The mapping on the wire.
#[derive(Debug, Clone, Serialize)]
pub struct MappingWire {
    /// `near_identity` or `velocity_tracking`.
    pub kind: &'static str,
    /// l (m), unicycles.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub projection_distance: Option<f64>,
    /// k_v (1/s), double integrators.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub velocity_gain: Option<f64>,
}

impl Mapping {
    /// The model's name.
    pub fn model(&self) -> &'static str {
        match self {
            Self::Identity => "single_integrator",
            Self::NearIdentity(..) => "unicycle",
            Self::Tracking { .. } => "double_integrator",
        }
    }

    /// The mapping as the response reports it.
    pub fn wire(&self) -> Option<MappingWire> {
        match self {
            Self::Identity => None,
            Self::NearIdentity(m, _) => Some(MappingWire {
                kind: "near_identity",
                projection_distance: Some(m.projection_distance),
                velocity_gain: None,
            }),
            Self::Tracking { gain, .. } => Some(MappingWire {
                kind: "velocity_tracking",
                projection_distance: None,
                velocity_gain: Some(*gain),
            }),
        }
    }

    /// The model's inputs for the law's velocities `u` (one per agent).
    pub fn apply(&self, u: &[[f64; 2]]) -> Vec<Vec<f64>> {
        match self {
            Self::Identity => u.iter().map(|v| v.to_vec()).collect(),
            Self::NearIdentity(m, poses) => poses
                .iter()
                .zip(u)
                .map(|(&p, &v)| m.clamp(m.lower(p, [v[0], v[1], 0.0])).to_vec())
                .collect(),
            Self::Tracking {
                gain,
                a_max,
                velocities,
            } => u
                .iter()
                .zip(velocities)
                .zip(a_max)
                .map(|((w, v), &m)| {
                    let mut a = [gain * (w[0] - v[0]), gain * (w[1] - v[1]), 0.0];
                    limit_norm(&mut a, m);
                    vec![a[0], a[1]]
                })
                .collect(),
        }
    }
}

/// Checks the model's state and returns the points the law runs at (the
/// projection points for unicycles) with the mapping out.
pub fn prepare(
    errs: &mut Invalids,
    model: Option<&StepModelWire>,
    positions: &[[f64; 2]],
    poses: Option<&[Vec<f64>]>,
    velocities: Option<&[Vec<f64>]>,
) -> (Vec<[f64; 2]>, Mapping) {
    let model = model.unwrap_or(&StepModelWire::SingleIntegrator);
    let unicycle = matches!(model, StepModelWire::Unicycle(_));
    if !unicycle && poses.is_some() {
        errs.push("/poses", "only unicycles have poses; send positions");
    }
    if !matches!(model, StepModelWire::DoubleIntegrator { .. }) && velocities.is_some() {
        errs.push("/velocities", "only double integrators have velocities");
    }
    match model {
        StepModelWire::SingleIntegrator => (positions.to_vec(), Mapping::Identity),
        StepModelWire::Unicycle(wire) => {
            if !positions.is_empty() {
                errs.push("/positions", "a unicycle team sends poses [x, y, theta]");
            }
            let Some(poses) = poses else {
                errs.push("/poses", "is required by the unicycle model");
                return (Vec::new(), Mapping::Identity);
            };
            let poses = rows_of(errs, "/poses", poses, 3, "[x, y, theta]");
            let m = wire.model(errs);
            let points = poses.iter().map(|&p| {
                let q = m.point(p);
                [q[0], q[1]]
            });
            (points.collect(), Mapping::NearIdentity(m, poses))
        }
        StepModelWire::DoubleIntegrator {
            a_max,
            velocity_gain,
        } => {
            let n = positions.len();
            let velocities: Vec<[f64; 2]> = match velocities {
                Some(v) => {
                    if v.len() != n {
                        errs.push(
                            "/velocities",
                            format!("has {} rows, expected one per agent ({n})", v.len()),
                        );
                    }
                    let v = rows_of(errs, "/velocities", v, 2, "a planar velocity");
                    v.into_iter().map(|p| [p[0], p[1]]).collect()
                }
                None => {
                    errs.push("/velocities", "is required by the double_integrator model");
                    Vec::new()
                }
            };
            let gain = velocity_gain.unwrap_or(DEFAULT_VELOCITY_GAIN);
            positive(errs, "/model/velocity_gain", gain);
            let bounds = a_max.resolve(errs, "/model/a_max", n);
            (
                positions.to_vec(),
                Mapping::Tracking {
                    gain,
                    a_max: bounds,
                    velocities,
                },
            )
        }
    }
}
