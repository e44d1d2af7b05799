//! The robot model of a `control/step` request or a scenario on the wire
//! (`api.md` "Robot models"): the model's state rows in, a validated
//! [`Model`] and [`Body`] out. What the models do is
//! [`crate::control::model`]'s.
//!
//! The dimension is the width of the first state row (2 or 3; unicycles are
//! planar), and every per-agent row must have it.

use serde::{Deserialize, Serialize};

use super::common::{optional_positive, positive, rows_of};
use super::row::Row;
use crate::control::model::{Body, Model, Tracking, DEFAULT_VELOCITY_GAIN};
use crate::control::P3;
use crate::optimize::double_integrator::{self as di, SecondOrder};
use crate::optimize::unicycle::{self as uni, Unicycle, Wheels};
use crate::validate::Invalids;

/// Wheel parameters on the wire.
#[derive(Debug, Clone, Copy, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WheelWire {
    /// Wheel radius r (m).
    pub radius: f64,
    /// Distance L between the wheels (m).
    pub base_length: f64,
    /// Wheel speed limit (rad/s).
    pub max_speed: f64,
}

/// `a_max`: one bound for the team or one per agent.
#[derive(Debug, Clone, Deserialize)]
#[serde(untagged)]
pub enum PerAgent {
    /// The same for every agent.
    One(f64),
    /// One per agent.
    Each(Vec<f64>),
}

impl PerAgent {
    /// One positive value per agent (pointers at `at`).
    pub fn resolve(&self, errs: &mut Invalids, at: &str, n: usize) -> Vec<f64> {
        match self {
            Self::One(a) => {
                positive(errs, at, *a);
                vec![*a; n]
            }
            Self::Each(v) => {
                if v.len() != n {
                    errs.push(
                        at,
                        format!("has {} entries, expected one per agent ({n})", v.len()),
                    );
                }
                for (i, &a) in v.iter().enumerate() {
                    positive(errs, &format!("{at}/{i}"), a);
                }
                v.clone()
            }
        }
    }
}

/// A unicycle model on the wire (the safety filter's and the step's).
#[derive(Debug, Clone, Copy, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct UnicycleWire {
    /// l (m).
    pub projection_distance: Option<f64>,
    /// |v| limit (m/s).
    pub v_max: Option<f64>,
    /// |omega| limit (rad/s).
    pub omega_max: Option<f64>,
    /// Wheel limits.
    pub wheel: Option<WheelWire>,
}

impl UnicycleWire {
    /// The validated model (pointers below `/model`).
    pub fn model(&self, errs: &mut Invalids) -> Unicycle {
        let l = self
            .projection_distance
            .unwrap_or(uni::DEFAULT_PROJECTION_DISTANCE);
        positive(errs, "/model/projection_distance", l);
        optional_positive(errs, "/model/v_max", self.v_max);
        optional_positive(errs, "/model/omega_max", self.omega_max);
        if let Some(w) = self.wheel {
            positive(errs, "/model/wheel/radius", w.radius);
            positive(errs, "/model/wheel/base_length", w.base_length);
            positive(errs, "/model/wheel/max_speed", w.max_speed);
        }
        Unicycle {
            projection_distance: l,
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

/// The second-order barrier on the wire.
#[derive(Debug, Clone, Copy, Default, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum FormWire {
    /// Braking distance (Wang, Ames & Egerstedt).
    #[default]
    Braking,
    /// Exponential / high-order CBF.
    Ecbf,
}

/// A double-integrator team on the wire: its tracking layer and the
/// second-order filter a request-level `filter` turns on.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TrackingWire {
    /// Acceleration bound(s) (m/s^2).
    pub a_max: PerAgent,
    /// k_v (1/s).
    pub velocity_gain: Option<f64>,
    /// Speed bound the filter keeps (m/s).
    pub v_max: Option<f64>,
    /// `braking` or `ecbf`.
    #[serde(default)]
    pub barrier: FormWire,
    /// ECBF poles [p1, p2] (1/s).
    pub poles: Option<[f64; 2]>,
    /// The braking barrier's gain gamma (1/s).
    pub gamma: Option<f64>,
}

/// The model on the wire (`kind`).
#[derive(Debug, Clone, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum StepModelWire {
    /// u = dp/dt: the law's output as it is.
    SingleIntegrator,
    /// Poses in, [v, omega] out.
    Unicycle(UnicycleWire),
    /// Positions and velocities in, accelerations out.
    DoubleIntegrator(TrackingWire),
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

/// How the law's velocities became the model's inputs, as the response
/// reports it (none for single integrators).
pub fn mapping_wire(model: &Model) -> Option<MappingWire> {
    match model {
        Model::SingleIntegrator => None,
        Model::Unicycle(m) => Some(MappingWire {
            kind: "near_identity",
            projection_distance: Some(m.projection_distance),
            velocity_gain: None,
        }),
        Model::DoubleIntegrator(t) => Some(MappingWire {
            kind: "velocity_tracking",
            projection_distance: None,
            velocity_gain: Some(t.gain),
        }),
    }
}

/// The second-order barrier form (pointers below `at`, the model's).
pub fn form_of(
    errs: &mut Invalids,
    at: &str,
    barrier: FormWire,
    poles: Option<[f64; 2]>,
) -> SecondOrder {
    match barrier {
        FormWire::Braking => {
            if poles.is_some() {
                errs.push(format!("{at}/poles"), "poles belong to the ecbf barrier");
            }
            SecondOrder::Braking
        }
        FormWire::Ecbf => {
            let [p1, p2] = poles.unwrap_or([di::DEFAULT_POLE; 2]);
            positive(errs, &format!("{at}/poles/0"), p1);
            positive(errs, &format!("{at}/poles/1"), p2);
            SecondOrder::Ecbf { p1, p2 }
        }
    }
}

impl TrackingWire {
    /// The validated tracking layer for `n` agents.
    pub fn tracking(&self, errs: &mut Invalids, n: usize) -> Tracking {
        let gain = self.velocity_gain.unwrap_or(DEFAULT_VELOCITY_GAIN);
        positive(errs, "/model/velocity_gain", gain);
        if let Some(v) = self.v_max {
            positive(errs, "/model/v_max", v);
        }
        let gamma = self.gamma.unwrap_or(di::DEFAULT_GAMMA);
        positive(errs, "/model/gamma", gamma);
        Tracking {
            gain,
            a_max: self.a_max.resolve(errs, "/model/a_max", n),
            v_max: self.v_max,
            form: form_of(errs, "/model", self.barrier, self.poles),
            gamma,
            barrier: di::DEFAULT_BARRIER,
        }
    }
}

/// The state rows of a request: positions (integrators), poses
/// (unicycles), velocities (double integrators), each at its pointer.
#[derive(Debug, Clone, Copy, Default)]
pub struct StateRows<'a> {
    /// `positions` and its pointer.
    pub positions: Option<(&'a str, &'a [Row])>,
    /// `poses` and its pointer.
    pub poses: Option<(&'a str, &'a [Row])>,
    /// `velocities` and its pointer.
    pub velocities: Option<(&'a str, &'a [Row])>,
}

/// A validated team: its dimension, model and state.
#[derive(Debug, Clone, PartialEq)]
pub struct Team {
    /// 2 or 3.
    pub dim: usize,
    /// The model.
    pub model: Model,
    /// Its state.
    pub body: Body,
}

/// The width of the first row, which sets the team's dimension (2 or 3);
/// `None` (reported) for any other width.
pub fn dimension(errs: &mut Invalids, at: &str, rows: &[Row]) -> Option<usize> {
    let dim = rows.first().map_or(2, Row::count);
    if !(dim == 2 || dim == 3) {
        errs.push(
            format!("{at}/0"),
            format!("has {dim} entries; positions are 2-D or 3-D"),
        );
        return None;
    }
    Some(dim)
}

/// Checks the model's state rows and returns the team.
pub fn prepare(errs: &mut Invalids, model: Option<&StepModelWire>, rows: StateRows) -> Team {
    let model = model.unwrap_or(&StepModelWire::SingleIntegrator);
    let unicycle = matches!(model, StepModelWire::Unicycle(_));
    if let (false, Some((at, _))) = (unicycle, rows.poses) {
        errs.push(at, "only unicycles have poses; send positions");
    }
    if let (false, Some((at, _))) = (
        matches!(model, StepModelWire::DoubleIntegrator(_)),
        rows.velocities,
    ) {
        errs.push(at, "only double integrators have velocities");
    }
    let positions = |errs: &mut Invalids| -> (usize, Vec<P3>) {
        match rows.positions {
            Some((at, p)) => {
                if p.is_empty() {
                    errs.push(at, "needs at least one agent");
                }
                let Some(dim) = dimension(errs, at, p) else {
                    return (2, Vec::new());
                };
                let why = format!("the team is {dim}-D, set by {at}/0");
                (dim, rows_of(errs, at, p, dim, &why))
            }
            None => {
                errs.push("/positions", "is required");
                (2, Vec::new())
            }
        }
    };
    match model {
        StepModelWire::SingleIntegrator => {
            let (dim, x) = positions(errs);
            Team {
                dim,
                model: Model::SingleIntegrator,
                body: Body { x, v: Vec::new() },
            }
        }
        StepModelWire::Unicycle(wire) => {
            if let Some((at, p)) = rows.positions {
                if !p.is_empty() {
                    errs.push(at, "a unicycle team sends poses [x, y, theta]");
                }
            }
            let m = wire.model(errs);
            let x = match rows.poses {
                Some((at, p)) => {
                    if p.is_empty() {
                        errs.push(at, "needs at least one agent");
                    }
                    rows_of(errs, at, p, 3, "[x, y, theta]")
                }
                None => {
                    errs.push("/poses", "is required by the unicycle model");
                    Vec::new()
                }
            };
            Team {
                dim: 2,
                model: Model::Unicycle(m),
                body: Body { x, v: Vec::new() },
            }
        }
        StepModelWire::DoubleIntegrator(wire) => {
            let (dim, x) = positions(errs);
            let n = x.len();
            let v = match rows.velocities {
                Some((at, v)) => {
                    if v.len() != n {
                        errs.push(
                            at,
                            format!("has {} rows, expected one per agent ({n})", v.len()),
                        );
                    }
                    rows_of(errs, at, v, dim, &format!("the team is {dim}-D"))
                }
                None => vec![[0.0; 3]; n],
            };
            Team {
                dim,
                model: Model::DoubleIntegrator(wire.tracking(errs, n)),
                body: Body { x, v },
            }
        }
    }
}
