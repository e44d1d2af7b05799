//! `formation_displacement`: u_i = −k Σ_j ((x_i − x_j) − (f_i − f_j)) on the
//! scene's graph, with the target shape f of the scene's `formation`.

use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

use super::{nonnegative, Behaviour, LawKind};
use crate::control::{task, ControlError, Controller, Eval, LawState, Scene, P3};
use crate::deadline::Deadline;
use crate::validate::Invalids;

/// Displacement-based formation control.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(default, deny_unknown_fields)]
pub struct FormationDisplacement {
    /// Gain k (1/s).
    pub gain: f64,
}

impl Default for FormationDisplacement {
    fn default() -> Self {
        Self { gain: 1.0 }
    }
}

impl LawKind for FormationDisplacement {
    const KIND: &'static str = "formation_displacement";
}

impl Behaviour for FormationDisplacement {
    /// O(pairs) arithmetic, no solver.
    fn local(&self) -> bool {
        true
    }

    fn validate(&self, at: &str, errs: &mut Invalids) {
        nonnegative(errs, at, "gain", self.gain);
    }

    fn require(&self, scene: &Scene, _: usize, errs: &mut Invalids) {
        if scene.formation.is_none() {
            errs.push(
                "/formation",
                "formation_displacement needs a target formation",
            );
        }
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
        let f = cx.formation().expect("checked by require");
        task::formation_displacement(&cx.scene().graph_at(x), x, f, self.gain, u);
        Ok(false)
    }
}
