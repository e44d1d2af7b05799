//! The robots a law drives (`docs/dynamics.md` §1): one module per robot
//! model, behind one trait, in one closed list.
//!
//! Every law computes velocities for points; a model says where those
//! points are, turns the law's velocities into its own inputs, filters them
//! with its own safety rows (§2) and moves its state exactly over a period
//! under inputs held (zero-order hold, as a robot applies them). Neither
//! mapping certifies safety; [`Dynamics::safe`] does.
//!
//! Each model's file owns everything about it: its parameters (a struct
//! that is also its wire form, read by serde with `deny_unknown_fields`;
//! defaults declared once, in the file), their validation, its state layout,
//! input mapping, filter and integrator ([`Dynamics`]). The [`models!`] list
//! at the bottom of this file is the one closed dispatch: it generates the
//! [`Model`] enum, its tagged wire form (`{"kind": "unicycle", ...}`), the
//! kind names and the match that hands each variant to its [`Dynamics`].
//!
//! # Adding a model
//! 1. Write `src/control/model/my_model.rs`: a struct with
//!    `#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]`
//!    and `#[serde(deny_unknown_fields)]`, `impl ModelKind` (its wire name)
//!    and `impl Dynamics` (at least `validate`, `state`, `inputs`,
//!    `filter`, `advance`).
//! 2. Add `pub mod my_model;` and `my_model::MyModel,` to the `models!`
//!    list below.
//! 3. Document its schema `MyModelModel` in `openapi.yaml` and list it in
//!    `RobotModel`; `tests/spec_types.rs` fails until it is there, with the
//!    struct's properties, required fields and defaults.

use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

use super::filter::Filter;
use super::{norm, P3};
use crate::deadline::Deadline;
use crate::optimize::rows::Barrier;
use crate::optimize::team::{Team, TeamOutcome};
use crate::optimize::Settings;
use crate::validate::Invalids;

/// A team's state: `x` holds positions (integrators) or poses [x, y, theta]
/// (unicycles); `v` the velocities of double integrators (else empty).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Body {
    /// Positions or poses.
    pub x: Vec<P3>,
    /// Velocities (double integrators).
    pub v: Vec<P3>,
}

/// Which rows a request sends for a model's state.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum State {
    /// `positions` (n x d).
    Positions,
    /// `poses` (n x [x, y, theta]); the team is planar.
    Poses,
    /// `positions` and `velocities` (n x d each).
    PositionsAndVelocities,
}

/// How a model turns the law's velocities into its inputs.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Mapping {
    /// v = e . u, omega = e_perp . u / l at the projection distance l (m).
    NearIdentity {
        /// l (m).
        projection_distance: f64,
    },
    /// a = k_v (u - v) with gain k_v (1/s).
    VelocityTracking {
        /// k_v (1/s).
        velocity_gain: f64,
    },
}

/// The model's filter on a period's inputs.
#[derive(Debug, Clone, PartialEq)]
pub struct Safe {
    /// The filtered inputs, or none (the outcome says why).
    pub inputs: Option<Vec<P3>>,
    /// sum_i ||inputs_i - nominal_i||^2 in the model's own metric.
    pub objective: Option<f64>,
    /// The QP behind them (the projection points' for unicycles).
    pub outcome: TeamOutcome,
}

impl Safe {
    /// The answer of a program whose variables are the model's inputs.
    pub fn of_inputs(outcome: TeamOutcome) -> Self {
        Self {
            inputs: outcome.controls.clone(),
            objective: outcome.objective,
            outcome,
        }
    }
}

/// A model's wire name.
pub trait ModelKind {
    /// The `kind` requests name it by.
    const KIND: &'static str;
}

/// What a robot model does; each model's file implements it.
pub trait Dynamics {
    /// Checks the parameters for a team of `n` (pointers below `at`).
    fn validate(&self, errs: &mut Invalids, at: &str, n: usize);

    /// The rows its state arrives in.
    fn state(&self) -> State;

    /// Where the laws run (the projection points of unicycles).
    fn points(&self, body: &Body) -> Vec<P3> {
        body.x.clone()
    }

    /// Where the robots are (a unicycle's centre (x, y)).
    fn centres(&self, body: &Body) -> Vec<P3> {
        body.x.clone()
    }

    /// The width of an input for a `dim`-D team.
    fn input_width(&self, dim: usize) -> usize {
        dim
    }

    /// True when the law's velocities are the inputs, so the safety filter
    /// wraps the law itself rather than the model's inputs.
    fn filter_wraps_law(&self) -> bool {
        false
    }

    /// Whether a filter's speed limit `u_max` bounds this model's inputs;
    /// if not, what bounds its speed instead.
    fn speed_limit(&self) -> Result<(), &'static str> {
        Ok(())
    }

    /// The model's inputs for the law's velocities `u` at `body`, within
    /// its limits.
    fn inputs(&self, body: &Body, u: &[P3]) -> Vec<P3>;

    /// What the model's own filter tracks for the law's velocities `u` at
    /// `body`: the inputs before the actuator limits, which the filter's
    /// rows hold and never relax. Clamping first would shrink a far
    /// nominal to the limit before the barrier rows act, and where a row
    /// binds only its small sideways part would be left: a standstill in
    /// symmetric standoffs (`docs/benchmark.md`, the peer row). The
    /// default is [`Dynamics::inputs`].
    fn targets(&self, body: &Body, u: &[P3]) -> Vec<P3> {
        self.inputs(body, u)
    }

    /// How [`Dynamics::inputs`] maps velocities (none: they are the inputs).
    fn mapping(&self) -> Option<Mapping> {
        None
    }

    /// The model's safety filter (`docs/dynamics.md` §2) on `inputs` at
    /// `body`, over the rows `team` describes (their parameters; positions
    /// and nominal at the model's points). Every endpoint's filter ends here.
    fn filter(
        &self,
        team: Team,
        body: &Body,
        inputs: &[P3],
        settings: &Settings,
        deadline: &Deadline,
    ) -> Safe;

    /// The barrier gain gamma and alpha of the model's filter when a
    /// request names neither.
    fn filter_gains(&self) -> (f64, Barrier) {
        // The filter's own defaults, declared once in `Filter::default`.
        let d = Filter::default();
        (d.gamma, d.barrier)
    }

    /// Checks the model for filtering its own inputs directly, with the
    /// request's `gamma` beside the model (`safe-velocity`; pointers below
    /// `at`, where the model sits).
    fn check_direct(&self, _errs: &mut Invalids, _at: &str, _gamma: Option<f64>) {}

    /// Why `filter`'s rows do not fit the model, if they do not.
    fn refuses(&self, _filter: &Filter) -> Option<&'static str> {
        None
    }

    /// The rows' parameters the model owns rather than the law-level
    /// filter (a double integrator's gamma and alpha).
    fn own_rows(&self, team: Team) -> Team {
        team
    }

    /// The model's filter over `team`, the rows of a law-level `filter`
    /// at the model's points (`Filter::team`, with its warm start), as a
    /// period applies it.
    fn safe(
        &self,
        filter: &Filter,
        team: Team,
        body: &Body,
        inputs: &[P3],
        deadline: &Deadline,
    ) -> Safe {
        self.filter(
            self.own_rows(team),
            body,
            inputs,
            &filter.settings,
            deadline,
        )
    }

    /// The size of an input in the filter's own metric; control effort and
    /// invasiveness are measured in it.
    fn input_norm(&self, u: P3) -> f64 {
        norm(u)
    }

    /// Moves `body` over `dt` with `inputs` held, exactly.
    fn advance(&self, body: &mut Body, inputs: &[P3], dt: f64);
}

// Plain `mod` items, not generated by `models!`: rustfmt and cargo-mutants
// find a module's file only through a `mod` they can read, so a module the
// macro declared was neither formatted nor mutated (tests/architecture.rs).
pub mod double_integrator;
pub mod single_integrator;
pub mod unicycle;

/// The one closed dispatch over the models: the [`Model`] enum (its serde
/// form is the tagged wire object), kind names and the behaviour of each.
macro_rules! models {
    ($($module:ident :: $name:ident),+ $(,)?) => {
        $(pub use $module::$name;)+

        /// The robot model of a team (absent on the wire: a single integrator).
        #[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
        #[serde(tag = "kind", rename_all = "snake_case")]
        pub enum Model {
            $(
                #[doc = concat!("See [`", stringify!($name), "`].")]
                $name($name),
            )+
        }

        $(impl From<$name> for Model {
            fn from(m: $name) -> Self {
                Self::$name(m)
            }
        })+

        /// Every model's wire name, in the documented order.
        pub const MODEL_KINDS: &[&str] = &[$(<$name as ModelKind>::KIND),+];

        impl Model {
            /// The model's name on the wire.
            pub fn name(&self) -> &'static str {
                match self {
                    $(Self::$name(_) => <$name as ModelKind>::KIND,)+
                }
            }

            /// What the model does.
            pub fn dynamics(&self) -> &(dyn Dynamics + 'static) {
                match self {
                    $(Self::$name(m) => m,)+
                }
            }

            /// Each model's parameter schema, by wire name (for the spec test).
            pub fn schemas(generator: &mut schemars::SchemaGenerator) -> Vec<(&'static str, schemars::Schema)> {
                vec![$((<$name as ModelKind>::KIND, generator.subschema_for::<$name>())),+]
            }
        }
    };
}

models! {
    single_integrator::SingleIntegrator,
    unicycle::Unicycle,
    double_integrator::DoubleIntegrator,
}

impl Default for Model {
    fn default() -> Self {
        SingleIntegrator {}.into()
    }
}

/// A model is used as what it does (`model.advance(..)`), so call sites need
/// neither a match nor a `dynamics()` hop.
impl std::ops::Deref for Model {
    type Target = dyn Dynamics;
    fn deref(&self) -> &Self::Target {
        self.dynamics()
    }
}
