//! `cyclic_pursuit`: consensus on the directed cycle 0 → 1 → … → n−1 → 0,
//! u_i = k (x_{i+1} − x_i) (the problem set's pursuit; needs two agents).

use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

use super::{nonnegative, Behaviour, LawKind};
use crate::control::{task, ControlError, Controller, Eval, LawState, Scene, P3};
use crate::deadline::Deadline;
use crate::graph::{builders, Graph};
use crate::validate::Invalids;

/// Cyclic pursuit.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(default, deny_unknown_fields)]
pub struct CyclicPursuit {
    /// Gain k (1/s).
    pub gain: f64,
}

impl Default for CyclicPursuit {
    fn default() -> Self {
        Self { gain: 1.0 }
    }
}

impl LawKind for CyclicPursuit {
    const KIND: &'static str = "cyclic_pursuit";
}

impl Behaviour for CyclicPursuit {
    /// O(pairs) arithmetic, no solver.
    fn local(&self) -> bool {
        true
    }

    fn validate(&self, at: &str, errs: &mut Invalids) {
        nonnegative(errs, at, "gain", self.gain);
    }

    fn require(&self, _: &Scene, n: usize, errs: &mut Invalids) {
        if n < 2 {
            errs.push("/positions", "cyclic pursuit needs at least two agents");
        }
    }

    fn own_graph(&self, n: usize) -> Option<Graph> {
        Some(builders::directed_cycle(n))
    }

    fn accumulate(
        &self,
        _: &Controller,
        x: &[P3],
        _: &LawState,
        u: &mut [P3],
        _: &mut Eval,
        _: &Deadline,
    ) -> Result<bool, ControlError> {
        task::consensus(&builders::directed_cycle(x.len()), x, self.gain, u);
        Ok(false)
    }
}
