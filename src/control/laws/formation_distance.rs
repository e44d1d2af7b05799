//! `formation_distance`: u_i = −k Σ_j (‖x_ij‖² − ‖f_i − f_j‖²) x_ij on the
//! scene's graph. A step on a graph that is not rigid warns and suggests the
//! edges that would make it rigid (the shape is only defined up to flexes).

use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

use super::{nonnegative, Behaviour, LawKind};
use crate::control::{task, ControlError, Controller, Eval, LawState, Scene, P3};
use crate::deadline::Deadline;
use crate::validate::Invalids;

/// Distance-based formation control.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(default, deny_unknown_fields)]
pub struct FormationDistance {
    /// Gain k (1/(s m²)).
    pub gain: f64,
}

impl Default for FormationDistance {
    fn default() -> Self {
        Self { gain: 1.0 }
    }
}

impl LawKind for FormationDistance {
    const KIND: &'static str = "formation_distance";
}

impl Behaviour for FormationDistance {
    /// O(pairs) arithmetic, no solver.
    fn local(&self) -> bool {
        true
    }

    fn validate(&self, at: &str, errs: &mut Invalids) {
        nonnegative(errs, at, "gain", self.gain);
    }

    fn require(&self, scene: &Scene, _: usize, errs: &mut Invalids) {
        if scene.formation.is_none() {
            errs.push("/formation", "formation_distance needs a target formation");
        }
    }

    fn needs_rigidity(&self) -> bool {
        true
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
        task::formation_distance(&cx.scene().graph_at(x), x, f, self.gain, u);
        Ok(false)
    }
}
