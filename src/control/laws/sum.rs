//! `sum`: the sum of several laws' controls (a task law plus obstacle terms).

use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

use super::{Behaviour, Child, Law, LawKind};
use crate::control::{ControlError, Controller, Eval, LawState, P3};
use crate::deadline::Deadline;
use crate::validate::Invalids;

/// A sum of laws.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct Sum {
    /// The terms (at least one).
    pub terms: Vec<Law>,
}

impl LawKind for Sum {
    const KIND: &'static str = "sum";
}

impl Behaviour for Sum {
    /// Nothing of its own beyond adding its terms.
    fn local(&self) -> bool {
        true
    }

    fn validate(&self, at: &str, errs: &mut Invalids) {
        if self.terms.is_empty() {
            errs.push(format!("{at}/terms"), "needs at least one law");
        }
    }

    fn children(&self) -> Vec<(Child, &Law)> {
        self.terms
            .iter()
            .enumerate()
            .map(|(k, t)| (Child::Term(k), t))
            .collect()
    }

    fn accumulate(
        &self,
        cx: &Controller,
        x: &[P3],
        state: &LawState,
        u: &mut [P3],
        eval: &mut Eval,
        deadline: &Deadline,
    ) -> Result<bool, ControlError> {
        let mut filtered = false;
        for t in &self.terms {
            filtered |= cx.accumulate(t, x, state, u, eval, deadline)?;
        }
        // Only a lone filtered term keeps the QP's speed limit intact.
        Ok(filtered && self.terms.len() == 1)
    }
}
