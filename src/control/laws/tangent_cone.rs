//! `tangent_cone`: the nominal law projected, within `band` of each
//! obstacle's boundary, onto the tangent cone {v · n ≥ 0} (n the outward
//! normal), so no agent moves into an obstacle.

use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

use super::{positive, Behaviour, Goal, Law, LawKind};
use crate::control::{task, ControlError, Controller, Eval, LawState, P3};
use crate::deadline::Deadline;
use crate::validate::Invalids;

/// Tangent-cone projection of a nominal law.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(default, deny_unknown_fields)]
pub struct TangentCone {
    /// The projected law (default: the all-agents goal).
    pub nominal: Box<Law>,
    /// Width (m) of the band around each obstacle where projection acts.
    pub band: f64,
}

impl Default for TangentCone {
    fn default() -> Self {
        Self {
            nominal: Box::new(Goal::default().into()),
            band: 0.2,
        }
    }
}

impl LawKind for TangentCone {
    const KIND: &'static str = "tangent_cone";
}

impl Behaviour for TangentCone {
    obstacle_pass!();

    fn validate(&self, at: &str, errs: &mut Invalids) {
        positive(errs, at, "band", self.band);
    }

    required_nominal!();

    fn accumulate(
        &self,
        cx: &Controller,
        x: &[P3],
        state: &LawState,
        u: &mut [P3],
        eval: &mut Eval,
        deadline: &Deadline,
    ) -> Result<bool, ControlError> {
        let mut v = vec![[0.0; 3]; x.len()];
        let filtered = cx.accumulate(&self.nominal, x, state, &mut v, eval, deadline)?;
        eval.diagnostics.projected +=
            task::tangent_cone(x, &cx.scene().obstacles, self.band, &mut v);
        super::super::add(u, &v);
        Ok(filtered)
    }
}
