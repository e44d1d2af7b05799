//! `edge_tension` (Ji & Egerstedt 2007): links join at ‖x_ij‖ ≤ delta − eps
//! and are kept; u = −k ∇V with the tension V_ij = ‖x_ij‖² / (delta − ‖x_ij‖)
//! ([`crate::control::tension`]). The link set is the law's state.

use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

use super::{nonnegative, positive, Behaviour, LawKind, LinkLaw};
use crate::control::{ControlError, Controller, Eval, Event, LawState, Scene, P3};
use crate::deadline::Deadline;
use crate::validate::Invalids;

// The tension potential and its gradient are this law's alone.
pub mod tension;

/// Edge-tension rendezvous or formation.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(default, deny_unknown_fields)]
pub struct EdgeTension {
    /// Range delta (m).
    pub delta: f64,
    /// Hysteresis eps (m), 0 < eps < delta.
    pub epsilon: f64,
    /// Gain k (u in m/s when positions are in m).
    pub gain: f64,
    /// Use the target formation's offsets.
    pub formation: bool,
}

impl Default for EdgeTension {
    fn default() -> Self {
        Self {
            delta: 1.0,
            epsilon: 0.1,
            gain: 1.0,
            formation: false,
        }
    }
}

impl EdgeTension {
    fn offsets<'a>(&self, cx: &'a Controller) -> Option<&'a [P3]> {
        self.formation.then(|| cx.formation()).flatten()
    }
}

impl LawKind for EdgeTension {
    const KIND: &'static str = "edge_tension";
}

impl Behaviour for EdgeTension {
    /// O(pairs) arithmetic, no solver.
    fn local(&self) -> bool {
        true
    }

    fn validate(&self, at: &str, errs: &mut Invalids) {
        positive(errs, at, "delta", self.delta);
        positive(errs, at, "epsilon", self.epsilon);
        if self.epsilon >= self.delta {
            errs.push(
                format!("{at}/epsilon"),
                format!("must be below delta = {}", self.delta),
            );
        }
        nonnegative(errs, at, "gain", self.gain);
    }

    fn require(&self, scene: &Scene, _: usize, errs: &mut Invalids) {
        if self.formation && scene.formation.is_none() {
            errs.push(
                "/formation",
                "edge_tension with formation: true needs a target formation",
            );
        }
    }

    fn links(&self) -> Option<&dyn LinkLaw> {
        Some(self)
    }

    fn accumulate(
        &self,
        cx: &Controller,
        x: &[P3],
        state: &LawState,
        u: &mut [P3],
        _: &mut Eval,
        _: &Deadline,
    ) -> Result<bool, ControlError> {
        let links = state.links.as_deref().unwrap_or_default();
        tension::velocity(self, x, self.offsets(cx), links, u);
        Ok(false)
    }
}

impl LinkLaw for EdgeTension {
    fn initial_links(&self, cx: &Controller, x: &[P3]) -> Vec<[usize; 2]> {
        let mut links = Vec::new();
        tension::update(self, x, self.offsets(cx), &mut links);
        links
    }

    fn update_links(&self, cx: &Controller, x: &[P3], links: &mut Vec<[usize; 2]>) -> Vec<Event> {
        tension::update(self, x, self.offsets(cx), links)
    }
}
