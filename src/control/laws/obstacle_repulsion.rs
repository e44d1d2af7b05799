//! `obstacle_repulsion`: u_i += k (x_i − q)/‖x_i − q‖ (`inverse`) or
//! /‖x_i − q‖² (`inverse_square`) from each obstacle whose boundary is within
//! `influence` (problem set eqs. 19–20).

use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

use super::{nonnegative, positive, Behaviour, LawKind};
use crate::control::{task, ControlError, Controller, Eval, Falloff, LawState, P3};
use crate::deadline::Deadline;
use crate::validate::Invalids;

/// Thresholded obstacle repulsion.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(default, deny_unknown_fields)]
pub struct ObstacleRepulsion {
    /// Gain k (m/s for `inverse`; m²/s for `inverse_square`).
    pub gain: f64,
    /// Reach (m) beyond each obstacle's boundary (its centre for a point).
    pub influence: f64,
    /// Strength profile.
    pub falloff: Falloff,
}

impl Default for ObstacleRepulsion {
    fn default() -> Self {
        Self {
            gain: 1.0,
            influence: 0.5,
            falloff: Falloff::Inverse,
        }
    }
}

impl LawKind for ObstacleRepulsion {
    const KIND: &'static str = "obstacle_repulsion";
}

impl Behaviour for ObstacleRepulsion {
    obstacle_pass!();

    fn validate(&self, at: &str, errs: &mut Invalids) {
        nonnegative(errs, at, "gain", self.gain);
        positive(errs, at, "influence", self.influence);
    }

    fn accumulate(
        &self,
        cx: &Controller,
        x: &[P3],
        _: &LawState,
        u: &mut [P3],
        _: &mut Eval,
        _: &Deadline,
    ) -> Result<bool, ControlError> {
        let params = (self.gain, self.influence, self.falloff);
        task::repulsion(x, &cx.scene().obstacles, params, u);
        Ok(false)
    }
}
