//! A team on the wire (`docs/api.md` "Robot models"): the model's state
//! rows in, a validated [`Model`] and [`Body`] out. The model's own wire
//! form and what it does are [`crate::control::model`]'s; this file knows
//! only the state layouts.
//!
//! The dimension is the width of the first state row (2 or 3; unicycles are
//! planar), and every per-agent row must have it.

use serde::Serialize;

use super::common::rows_of;
use super::row::Row;
use crate::control::model::{Body, Mapping, Model, State};
use crate::control::P3;
use crate::validate::Invalids;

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
    model.mapping().map(|m| match m {
        Mapping::NearIdentity {
            projection_distance,
        } => MappingWire {
            kind: "near_identity",
            projection_distance: Some(projection_distance),
            velocity_gain: None,
        },
        Mapping::VelocityTracking { velocity_gain } => MappingWire {
            kind: "velocity_tracking",
            projection_distance: None,
            velocity_gain: Some(velocity_gain),
        },
    })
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

/// Checks the model and its state rows and returns the team.
pub fn prepare(errs: &mut Invalids, model: Option<&Model>, rows: StateRows) -> Team {
    let model = model.cloned().unwrap_or_default();
    let state = model.state();
    if let (false, Some((at, _))) = (state == State::Poses, rows.poses) {
        errs.push(at, "only unicycles have poses; send positions");
    }
    if let (false, Some((at, _))) = (state == State::PositionsAndVelocities, rows.velocities) {
        errs.push(at, "only double integrators have velocities");
    }
    let (dim, x) = match state {
        State::Poses => poses(errs, rows),
        _ => positions(errs, rows),
    };
    let v = match state {
        State::PositionsAndVelocities => velocities(errs, rows, dim, x.len()),
        _ => Vec::new(),
    };
    model.validate(errs, "/model", x.len());
    Team {
        dim,
        model,
        body: Body { x, v },
    }
}

/// An integrator team's positions and the dimension they set.
fn positions(errs: &mut Invalids, rows: StateRows) -> (usize, Vec<P3>) {
    let Some((at, p)) = rows.positions else {
        errs.push("/positions", "is required");
        return (2, Vec::new());
    };
    if p.is_empty() {
        errs.push(at, "needs at least one agent");
    }
    let Some(dim) = dimension(errs, at, p) else {
        // The nearest dimension, so the other rows are still checked
        // against a width the request could have meant.
        let near = p.first().map_or(2, Row::count).clamp(2, 3);
        return (near, Vec::new());
    };
    let why = format!("the team is {dim}-D, set by {at}/0");
    (dim, rows_of(errs, at, p, dim, &why))
}

/// A unicycle team's poses [x, y, theta]; the team is planar.
fn poses(errs: &mut Invalids, rows: StateRows) -> (usize, Vec<P3>) {
    if let Some((at, p)) = rows.positions {
        if !p.is_empty() {
            errs.push(at, "a unicycle team sends poses [x, y, theta]");
        }
    }
    let Some((at, p)) = rows.poses else {
        errs.push("/poses", "is required by the unicycle model");
        return (2, Vec::new());
    };
    if p.is_empty() {
        errs.push(at, "needs at least one agent");
    }
    (2, rows_of(errs, at, p, 3, "[x, y, theta]"))
}

/// A double-integrator team's velocities (absent: at rest).
fn velocities(errs: &mut Invalids, rows: StateRows, dim: usize, n: usize) -> Vec<P3> {
    let Some((at, v)) = rows.velocities else {
        return vec![[0.0; 3]; n];
    };
    if v.len() != n {
        errs.push(
            at,
            format!("has {} rows, expected one per agent ({n})", v.len()),
        );
    }
    rows_of(errs, at, v, dim, &format!("the team is {dim}-D"))
}
