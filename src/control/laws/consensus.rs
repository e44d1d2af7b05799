//! `consensus`: u = -k (L ⊗ I) x on the scene's graph (directed edge (i, j):
//! i uses j's state).

use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

use super::{nonnegative, Behaviour, LawKind};
use crate::control::{task, ControlError, Controller, Eval, LawState, P3};
use crate::deadline::Deadline;
use crate::validate::Invalids;

/// Consensus on the scene's graph.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(default, deny_unknown_fields)]
pub struct Consensus {
    /// Gain k (1/s).
    pub gain: f64,
}

impl Default for Consensus {
    fn default() -> Self {
        Self { gain: 1.0 }
    }
}

impl LawKind for Consensus {
    const KIND: &'static str = "consensus";
}

impl Behaviour for Consensus {
    /// O(pairs) arithmetic, no solver.
    fn local(&self) -> bool {
        true
    }

    fn validate(&self, at: &str, errs: &mut Invalids) {
        nonnegative(errs, at, "gain", self.gain);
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
        task::consensus(&cx.scene().graph_at(x), x, self.gain, u);
        Ok(false)
    }
}
