//! `lambda2_ascent`: distributed supergradient ascent of lambda_2 on the
//! Yang et al. (2010) estimate ([`crate::control::ascent`],
//! [`crate::control::estimator`]). The estimator's variables are the law's
//! state; each step advances them over `dt`.

use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

use super::{
    nonnegative, positive, positive_opt, Behaviour, CostScene, EstimatorLaw, Law, LawKind,
};
use crate::config::Config;
use crate::control::{ControlError, Controller, Eval, LawState, P3};
use crate::cost::Cost;
use crate::deadline::Deadline;
use crate::graph::Graph;
use crate::validate::Invalids;
use estimator::Gains;

// The estimator and the ascent on it are this law's alone.
pub mod ascent;
pub mod estimator;

/// Ascent parameters: estimator gains (1/s), range, Gaussian width, threshold, gain.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(default, deny_unknown_fields)]
pub struct Lambda2Ascent {
    /// Range R (m); default the scene's communication radius.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub range: Option<f64>,
    /// Width sigma (m) of the Gaussian link weights; default R / 3.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub sigma: Option<f64>,
    /// Threshold eps the potential keeps lambda_2 above.
    pub epsilon: f64,
    /// Ascent gain k (m²/s).
    pub gain: f64,
    /// Estimator gain k1 (1/s).
    pub k1: f64,
    /// Estimator gain k2 (1/s).
    pub k2: f64,
    /// Estimator gain k3 (1/s).
    pub k3: f64,
    /// PI-consensus gain gamma (1/s).
    pub gamma: f64,
    /// PI-consensus proportional gain kP (1/s).
    pub kp: f64,
    /// PI-consensus integral gain kI (1/s).
    pub ki: f64,
    /// Optional task law added to the ascent.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub nominal: Option<Box<Law>>,
}

impl Default for Lambda2Ascent {
    fn default() -> Self {
        // Yang et al.'s equilibrium is stable for lambda_2 < 10 with these gains.
        Self {
            range: None,
            sigma: None,
            epsilon: 0.1,
            gain: 0.1,
            k1: 10.0,
            k2: 1.0,
            k3: 20.0,
            gamma: 25.0,
            kp: 50.0,
            ki: 200.0,
            nominal: None,
        }
    }
}

impl Lambda2Ascent {
    /// The estimator's gains.
    pub fn gains(&self) -> Gains {
        Gains {
            k1: self.k1,
            k2: self.k2,
            k3: self.k3,
            gamma: self.gamma,
            kp: self.kp,
            ki: self.ki,
        }
    }

    /// sigma at range R.
    pub fn sigma(&self, range: f64) -> f64 {
        self.sigma.unwrap_or(range / 3.0)
    }
}

impl EstimatorLaw for Lambda2Ascent {
    fn estimator_graph(&self, cx: &Controller, x: &[P3]) -> Graph {
        let range = cx.range(self.range);
        ascent::gaussian_graph(x, range, self.sigma(range))
    }

    fn gains(&self) -> Gains {
        Lambda2Ascent::gains(self)
    }
}

impl LawKind for Lambda2Ascent {
    const KIND: &'static str = "lambda2_ascent";
}

impl Behaviour for Lambda2Ascent {
    /// The Fiedler vector of the proximity graph, every evaluation.
    fn cost(&self, x: &[P3], scene: &CostScene, config: &Config) -> Cost {
        let edges = scene
            .range
            .map_or(0.0, |r| crate::graph::crowding::Crowding::of(x, r).pairs);
        crate::spectral::cost::fiedler(x.len(), edges, config.dense_max_nodes)
    }

    fn validate(&self, at: &str, errs: &mut Invalids) {
        for (name, v) in [
            ("k1", self.k1),
            ("k2", self.k2),
            ("k3", self.k3),
            ("gamma", self.gamma),
            ("kp", self.kp),
            ("ki", self.ki),
        ] {
            positive(errs, at, name, v);
        }
        positive_opt(errs, at, "range", self.range);
        positive_opt(errs, at, "sigma", self.sigma);
        nonnegative(errs, at, "epsilon", self.epsilon);
        nonnegative(errs, at, "gain", self.gain);
    }

    fn range(&self) -> Option<Option<f64>> {
        Some(self.range)
    }

    optional_nominal!();

    fn estimator(&self) -> Option<&dyn EstimatorLaw> {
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
        let range = cx.range(self.range);
        let sigma = self.sigma(range);
        let g = ascent::gaussian_graph(x, range, sigma);
        let Some(est) = state.estimator.as_ref() else {
            return Err(ControlError::Invalid(Invalids::one(
                "/state",
                "lambda2_ascent needs its estimator state (the step completes it)",
            )));
        };
        if let Some(nom) = &self.nominal {
            cx.accumulate(nom, x, state, u, eval, deadline)?;
        }
        let gains = self.gains();
        ascent::velocity(self, &g, x, sigma, est, u);
        eval.d_estimator = Some(estimator::derivative(&g, &gains, est));
        eval.diagnostics.lambda2_estimates = Some(est.lambda2_estimates(&gains));
        Ok(false)
    }
}

/// The law's section of the step's report: each agent's estimate against
/// lambda_2 of the graph the estimator runs on.
#[derive(Debug, Clone, PartialEq, Serialize, JsonSchema)]
pub struct EstimatorReport {
    /// Each agent's lambda_2 estimate.
    pub lambda2_estimates: Vec<f64>,
    /// lambda_2 of the graph the estimator runs on.
    pub lambda2_true: Option<f64>,
    /// Largest |estimate - truth|.
    pub max_error: Option<f64>,
}

impl EstimatorReport {
    /// The estimates against the truth, when the truth could be computed.
    pub fn new(lambda2_estimates: Vec<f64>, lambda2_true: Option<f64>) -> Self {
        Self {
            max_error: Self::worst_error(&lambda2_estimates, lambda2_true),
            lambda2_estimates,
            lambda2_true,
        }
    }

    /// Largest |estimate - truth| (the report's `max_error`).
    pub fn worst_error(estimates: &[f64], truth: Option<f64>) -> Option<f64> {
        truth.map(|t| estimates.iter().fold(0.0_f64, |a, e| a.max((e - t).abs())))
    }
}
