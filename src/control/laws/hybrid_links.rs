//! `hybrid_links` (Zavlanos & Pappas 2008): links are added within the add
//! radius and deleted only when the graph stays connected, one granted
//! deletion per step; kept links are held by potentials that blow up at the
//! range ([`crate::control::hybrid`]). The link set is the law's state.

use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

use super::{nonnegative, positive_opt, Behaviour, Law, LawKind, LinkLaw};
use crate::control::{ControlError, Controller, Eval, Event, LawState, P3};
use crate::deadline::Deadline;
use crate::validate::Invalids;

// The link rounds and their potentials are this law's alone.
pub mod hybrid;

/// Hybrid link control.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(default, deny_unknown_fields)]
pub struct HybridLinks {
    /// Range R (m); default the scene's communication radius.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub range: Option<f64>,
    /// Add radius r (m), below R; default 0.8 R.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub add_radius: Option<f64>,
    /// Potential gain k.
    pub gain: f64,
    /// Optional task law the potentials add to.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub nominal: Option<Box<Law>>,
}

impl Default for HybridLinks {
    fn default() -> Self {
        Self {
            range: None,
            add_radius: None,
            gain: 1.0,
            nominal: None,
        }
    }
}

impl HybridLinks {
    /// The add radius at range R.
    pub fn add_radius(&self, range: f64) -> f64 {
        self.add_radius.unwrap_or(0.8 * range)
    }
}

impl LawKind for HybridLinks {
    const KIND: &'static str = "hybrid_links";
}

impl Behaviour for HybridLinks {
    /// O(pairs) arithmetic, no solver.
    fn local(&self) -> bool {
        true
    }

    fn validate(&self, at: &str, errs: &mut Invalids) {
        positive_opt(errs, at, "range", self.range);
        positive_opt(errs, at, "add_radius", self.add_radius);
        if let (Some(r), Some(a)) = (self.range, self.add_radius) {
            if a >= r {
                errs.push(
                    format!("{at}/add_radius"),
                    format!("must be below range = {r}"),
                );
            }
        }
        nonnegative(errs, at, "gain", self.gain);
    }

    fn range(&self) -> Option<Option<f64>> {
        Some(self.range)
    }

    optional_nominal!();

    fn links(&self) -> Option<&dyn LinkLaw> {
        Some(self)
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
        let links = state.links.as_deref().unwrap_or_default();
        let r = cx.range(self.range);
        hybrid::velocity(self.gain, x, (r, self.add_radius(r)), links, u);
        Ok(false)
    }
}

impl LinkLaw for HybridLinks {
    fn initial_links(&self, cx: &Controller, x: &[P3]) -> Vec<[usize; 2]> {
        hybrid::initial_links(x, cx.range(self.range))
    }

    fn update_links(&self, cx: &Controller, x: &[P3], links: &mut Vec<[usize; 2]>) -> Vec<Event> {
        let r = cx.range(self.range);
        hybrid::update(x, r, self.add_radius(r), links)
    }
}
