//! `lambda2_max` (Kim & Mesbahi 2006): each step solves an SDP for the
//! displacement dx that maximises lambda_2 of the linearised smooth proximity
//! Laplacian, with ‖dx_i‖ ≤ trust_region and a conservative linearised
//! minimum separation; u = dx / tau ([`crate::control::kim_mesbahi`]).

use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

use super::{positive, positive_opt, Behaviour, CostScene, LawKind};
use crate::config::Config;
use crate::control::{axpy, ControlError, Controller, Eval, LawState, P3};
use crate::cost::Cost;
use crate::deadline::Deadline;
use crate::optimize::lambda2_subspace::Method;
use crate::optimize::{RunInfo, Settings};
use crate::validate::Invalids;

// The Kim & Mesbahi step SDP is this law's alone.
pub mod kim_mesbahi;

/// The lambda_2-maximising step.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(default, deny_unknown_fields)]
pub struct Lambda2Max {
    /// Range R (m); default the scene's communication radius.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub range: Option<f64>,
    /// Trust region rho (m) on each agent's displacement.
    pub trust_region: f64,
    /// Minimum separation s (m).
    pub min_separation: f64,
    /// Time constant tau (s): speeds up to rho / tau.
    pub tau: f64,
    /// Solver settings.
    pub settings: Settings,
}

impl Default for Lambda2Max {
    fn default() -> Self {
        Self {
            range: None,
            trust_region: 0.05,
            min_separation: 0.15,
            tau: 0.5,
            settings: Settings::default(),
        }
    }
}

impl LawKind for Lambda2Max {
    const KIND: &'static str = "lambda2_max";
}

impl Behaviour for Lambda2Max {
    fn validate(&self, at: &str, errs: &mut Invalids) {
        positive_opt(errs, at, "range", self.range);
        positive(errs, at, "trust_region", self.trust_region);
        positive(errs, at, "min_separation", self.min_separation);
        positive(errs, at, "tau", self.tau);
        self.settings.validate(&format!("{at}/settings"), errs);
    }

    fn range(&self) -> Option<Option<f64>> {
        Some(self.range)
    }

    /// Above the agent limit validation answers; below it, the PSD block
    /// at the bandwidth of the proximity graph decides.
    fn cost(&self, x: &[P3], scene: &CostScene, config: &Config) -> Cost {
        match scene.range {
            Some(r) if x.len() <= config.sdp_max_nodes && r.is_finite() && r > 0.0 => {
                kim_mesbahi::cost(x, scene.dim, r)
            }
            _ => Cost::default(),
        }
    }

    /// The SDP's PSD block is n − 1 square: its KKT system grows like n⁴.
    fn agent_limit(&self, config: &Config) -> Option<(&'static str, usize)> {
        Some(("sdp_max_nodes", config.sdp_max_nodes))
    }

    fn accumulate(
        &self,
        cx: &Controller,
        x: &[P3],
        _: &LawState,
        u: &mut [P3],
        eval: &mut Eval,
        deadline: &Deadline,
    ) -> Result<bool, ControlError> {
        let step = kim_mesbahi::solve(self, x, cx.scene().dim, cx.range(self.range), deadline);
        match &step.dx {
            Some(dx) => {
                for (ui, d) in u.iter_mut().zip(dx) {
                    axpy(ui, 1.0 / self.tau, *d);
                }
            }
            None => eval.failure = Some((Self::KIND, step.info.status.name())),
        }
        eval.diagnostics.sdp = Some((step.info, step.lambda2_linearized, step.method));
        Ok(false)
    }
}

/// The law's section of the step's report: how the SDP ended, its t, and
/// which program answered.
#[derive(Debug, Clone, PartialEq, Serialize, JsonSchema)]
pub struct SdpReport {
    /// How the SDP ended.
    pub status: &'static str,
    /// Interior-point iterations, summed over the subspace rounds.
    pub iterations: u32,
    /// Solve time (us).
    pub solve_time_us: u64,
    /// The SDP's t: lambda_2 of the linearised Laplacian at the step.
    pub lambda2_linearized: Option<f64>,
    /// `subspace` (the certified relaxation) or `interior_point` (the full SDP).
    pub method: &'static str,
    /// The subspace's order when `method` is `subspace`.
    pub subspace_order: Option<usize>,
}

impl SdpReport {
    /// The report of one solve: its run, its t and its method, as
    /// [`Eval`]'s diagnostics hold them (a t that is not finite is absent).
    pub fn new(&(info, t, method): &(RunInfo, Option<f64>, Method)) -> Self {
        Self {
            status: info.status.name(),
            iterations: info.iterations,
            solve_time_us: info.solve_time_us(),
            lambda2_linearized: t.filter(|v| v.is_finite()),
            method: method.name(),
            subspace_order: match method {
                Method::Subspace { order, .. } => Some(order),
                Method::InteriorPoint => None,
            },
        }
    }
}
