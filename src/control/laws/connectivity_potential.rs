//! `connectivity_potential` (Zavlanos & Pappas 2007): u = u_nom − k ∇phi with
//! phi = 1/det(Pᵀ L P) or 1/lambda_2 on smooth proximity weights
//! ([`crate::control::potential`]).

use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

use super::{nonnegative, positive_opt, Behaviour, CostScene, Law, LawKind};
use crate::config::Config;
use crate::control::{potential, ControlError, Controller, Eval, LawState, PotentialVariant, P3};
use crate::cost::Cost;
use crate::deadline::Deadline;
use crate::validate::Invalids;

/// The connectivity potential.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(default, deny_unknown_fields)]
pub struct ConnectivityPotential {
    /// Which potential.
    pub variant: PotentialVariant,
    /// Gain k.
    pub gain: f64,
    /// Range R (m); default the scene's communication radius.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub range: Option<f64>,
    /// Optional task law the potential adds to.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub nominal: Option<Box<Law>>,
}

impl Default for ConnectivityPotential {
    fn default() -> Self {
        Self {
            variant: PotentialVariant::Determinant,
            gain: 0.1,
            range: None,
            nominal: None,
        }
    }
}

impl LawKind for ConnectivityPotential {
    const KIND: &'static str = "connectivity_potential";
}

impl Behaviour for ConnectivityPotential {
    /// The Fiedler vector of the proximity graph, every evaluation.
    fn cost(&self, x: &[P3], scene: &CostScene, config: &Config) -> Cost {
        let edges = scene
            .range
            .map_or(0.0, |r| crate::graph::crowding::Crowding::of(x, r).pairs);
        crate::spectral::cost::fiedler(x.len(), edges, config.dense_max_nodes)
    }

    fn validate(&self, at: &str, errs: &mut Invalids) {
        nonnegative(errs, at, "gain", self.gain);
        positive_opt(errs, at, "range", self.range);
    }

    fn range(&self) -> Option<Option<f64>> {
        Some(self.range)
    }

    optional_nominal!();

    /// Every step is a dense eigendecomposition of the n × n Laplacian.
    fn agent_limit(&self, config: &Config) -> Option<(&'static str, usize)> {
        Some(("dense_max_nodes", config.dense_max_nodes))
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
        if let Some(nom) = &self.nominal {
            cx.accumulate(nom, x, state, u, eval, deadline)?;
        }
        let range = cx.range(self.range);
        match potential::velocity(self.variant, self.gain, x, range, u, deadline) {
            Ok(phi) => eval.diagnostics.potential = Some(phi),
            Err(ControlError::OutOfTime) => return Err(ControlError::OutOfTime),
            Err(e) => eval.diagnostics.warnings.push(e.to_string()),
        }
        Ok(false)
    }
}
