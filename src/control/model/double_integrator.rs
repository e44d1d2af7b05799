//! `double_integrator`: positions and velocities in 2-D or 3-D, inputs
//! a = dv/dt (`docs/dynamics.md` §1.3, §2.3). A velocity law drives it
//! through the tracking layer a = k_v (u - v), scaled into
//! ||a_i|| <= a_max,i; the filter is the second-order program of
//! [`crate::optimize::double_integrator`] (braking distance or ECBF), and
//! the state moves exactly: p += v dt + a dt^2 / 2, v += a dt.

use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

use super::{Body, Dynamics, Mapping, ModelKind, Safe, State};
use crate::control::filter::Filter;
use crate::control::{axpy, scale, sub, P3};
use crate::deadline::Deadline;
use crate::optimize::double_integrator::{self as program, DoubleIntegrators, SecondOrder};
use crate::optimize::rows::Barrier;
use crate::optimize::team::{limit_norm, Team};
use crate::optimize::Settings;
use crate::validate::{positive, Invalids};

/// The tracking layer's default gain k_v (1/s), a connctl choice: a
/// velocity error halves in ln 2 / k_v = 0.35 s.
pub const DEFAULT_VELOCITY_GAIN: f64 = 2.0;

/// `a_max`: one bound for the team or one per agent (m/s^2).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(untagged)]
pub enum PerAgent {
    /// The same for every agent.
    One(f64),
    /// One per agent.
    Each(Vec<f64>),
}

impl PerAgent {
    /// Checks one positive value per agent (pointers at `at`).
    pub fn validate(&self, errs: &mut Invalids, at: &str, n: usize) {
        match self {
            Self::One(a) => positive(errs, at, *a),
            Self::Each(v) => {
                if v.len() != n {
                    errs.push(
                        at,
                        format!("has {} entries, expected one per agent ({n})", v.len()),
                    );
                }
                for (i, &a) in v.iter().enumerate() {
                    positive(errs, &format!("{at}/{i}"), a);
                }
            }
        }
    }

    /// The bound of each of `n` agents.
    pub fn each(&self, n: usize) -> Vec<f64> {
        match self {
            Self::One(a) => vec![*a; n],
            Self::Each(v) => v.clone(),
        }
    }
}

/// The second-order barrier.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum Form {
    /// Braking distance (Wang, Ames & Egerstedt 2017).
    #[default]
    Braking,
    /// Exponential / high-order CBF with `poles`.
    Ecbf,
}

/// A double-integrator team: its acceleration bounds, tracking layer and
/// second-order filter.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct DoubleIntegrator {
    /// Acceleration bound(s) (m/s^2).
    pub a_max: PerAgent,
    /// k_v (1/s) of the tracking layer (absent: [`DEFAULT_VELOCITY_GAIN`]).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    #[schemars(default = "default_velocity_gain")]
    pub velocity_gain: Option<f64>,
    /// Speed bound the filter keeps (m/s).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub v_max: Option<f64>,
    /// `braking` or `ecbf`.
    #[serde(default)]
    pub barrier: Form,
    /// ECBF poles [p1, p2] (1/s), default [2, 2].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub poles: Option<[f64; 2]>,
    /// The barrier's gain gamma (1/s) (absent: 5, or the safety filter's
    /// own `gamma` on `safe-velocity`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    #[schemars(default = "default_gamma")]
    pub gamma: Option<f64>,
}

fn default_velocity_gain() -> Option<f64> {
    Some(DEFAULT_VELOCITY_GAIN)
}

fn default_gamma() -> Option<f64> {
    Some(program::DEFAULT_GAMMA)
}

impl ModelKind for DoubleIntegrator {
    const KIND: &'static str = "double_integrator";
}

impl DoubleIntegrator {
    /// k_v (1/s).
    pub fn velocity_gain(&self) -> f64 {
        self.velocity_gain.unwrap_or(DEFAULT_VELOCITY_GAIN)
    }

    /// The barrier form with its poles.
    pub fn form(&self) -> SecondOrder {
        match self.barrier {
            Form::Braking => SecondOrder::Braking,
            Form::Ecbf => {
                let [p1, p2] = self.poles.unwrap_or([program::DEFAULT_POLE; 2]);
                SecondOrder::Ecbf { p1, p2 }
            }
        }
    }

    /// The second-order program over `team` (nominal: accelerations), whose
    /// gains the caller has set.
    pub fn program(&self, team: Team, velocities: Vec<P3>) -> DoubleIntegrators {
        DoubleIntegrators {
            a_max: self.a_max.each(team.positions.len()),
            team,
            velocities,
            v_max: self.v_max,
            form: self.form(),
        }
    }
}

impl Dynamics for DoubleIntegrator {
    fn validate(&self, errs: &mut Invalids, at: &str, n: usize) {
        self.a_max.validate(errs, &format!("{at}/a_max"), n);
        for (name, v) in [
            ("velocity_gain", self.velocity_gain),
            ("v_max", self.v_max),
            ("gamma", self.gamma),
        ] {
            if let Some(v) = v {
                positive(errs, &format!("{at}/{name}"), v);
            }
        }
        match (self.barrier, self.poles) {
            (Form::Braking, Some(_)) => {
                errs.push(format!("{at}/poles"), "poles belong to the ecbf barrier")
            }
            (Form::Ecbf, Some([p1, p2])) => {
                positive(errs, &format!("{at}/poles/0"), p1);
                positive(errs, &format!("{at}/poles/1"), p2);
            }
            _ => {}
        }
    }

    fn speed_limit(&self) -> Result<(), &'static str> {
        Err("bound speeds with the model's v_max")
    }

    fn state(&self) -> State {
        State::PositionsAndVelocities
    }

    /// a = k_v (u - v), scaled into ||a_i|| <= a_max,i.
    fn inputs(&self, body: &Body, u: &[P3]) -> Vec<P3> {
        let k = self.velocity_gain();
        u.iter()
            .zip(&body.v)
            .zip(self.a_max.each(u.len()))
            .map(|((&w, &v), m)| {
                let mut a = scale(sub(w, v), k);
                limit_norm(&mut a, m);
                a
            })
            .collect()
    }

    fn mapping(&self) -> Option<Mapping> {
        Some(Mapping::VelocityTracking {
            velocity_gain: self.velocity_gain(),
        })
    }

    fn filter_gains(&self) -> (f64, Barrier) {
        (
            self.gamma.unwrap_or(program::DEFAULT_GAMMA),
            program::DEFAULT_BARRIER,
        )
    }

    /// Filtering accelerations directly leaves no tracking layer, and one
    /// gamma must not be given in two places.
    fn check_direct(&self, errs: &mut Invalids, at: &str, gamma: Option<f64>) {
        if let (Some(_), Some(_)) = (self.gamma, gamma) {
            errs.push(
                format!("{at}/gamma"),
                "give gamma once: in the model or beside it",
            );
        }
        if self.velocity_gain.is_some() {
            errs.push(
                format!("{at}/velocity_gain"),
                "is the tracking layer of control/step and scenarios; the nominal here is already an acceleration",
            );
        }
    }

    fn refuses(&self, filter: &Filter) -> Option<&'static str> {
        filter.first_order_rows().then_some(
            "kept edges and the lambda_2 barrier are first-order rows: a double-integrator team's filter keeps its pairs, obstacles and walls (filter velocities instead: nest a lambda2_barrier law, or use a single-integrator or unicycle team)",
        )
    }

    /// The model's own gamma and alpha; the law-level filter's first-order
    /// gain and speed limit do not apply.
    fn own_rows(&self, mut team: Team) -> Team {
        (team.gamma, team.barrier) = self.filter_gains();
        team.u_max = None;
        team
    }

    fn filter(
        &self,
        team: Team,
        body: &Body,
        _: &[P3],
        settings: &Settings,
        deadline: &Deadline,
    ) -> Safe {
        Safe::of_inputs(self.program(team, body.v.clone()).solve(settings, deadline))
    }

    fn advance(&self, body: &mut Body, inputs: &[P3], dt: f64) {
        for ((p, v), &a) in body.x.iter_mut().zip(&mut body.v).zip(inputs) {
            axpy(p, dt, *v);
            axpy(p, 0.5 * dt * dt, a);
            axpy(v, dt, a);
        }
    }
}
