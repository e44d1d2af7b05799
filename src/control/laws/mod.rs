//! One module per control law, behind one trait, in one closed list.
//!
//! Each law's file owns everything about it: its parameters (a struct whose
//! `Default` is the documented default, declared nowhere else), their wire
//! form (the struct itself, read by serde with `#[serde(default,
//! deny_unknown_fields)]`, so an absent field takes its default), their
//! validation and the law's behaviour ([`Behaviour`]). The [`laws!`] list at
//! the bottom of this file is the one closed dispatch: it generates the
//! [`Law`] enum, the API names, [`Law::default_of`], [`KINDS`], parsing and
//! the match that hands each variant to its [`Behaviour`].
//!
//! # Adding a law
//! 1. Write `src/control/laws/my_law.rs`:
//!    ```ignore
//!    /// `my_law`: what it computes, with units.
//!    #[derive(Debug, Clone, PartialEq, Serialize, Deserialize, JsonSchema)]
//!    #[serde(default, deny_unknown_fields)]
//!    pub struct MyLaw { pub gain: f64 }
//!    impl Default for MyLaw { fn default() -> Self { Self { gain: 1.0 } } }
//!    impl LawKind for MyLaw { const KIND: &'static str = "my_law"; }
//!    impl Behaviour for MyLaw {
//!        fn validate(&self, at: &str, errs: &mut Invalids) { nonnegative(errs, at, "gain", self.gain) }
//!        fn accumulate(&self, cx: &Controller, x: &[P3], _: &LawState, u: &mut [P3],
//!                      _: &mut Eval, _: &Deadline) -> Result<bool, ControlError> { .. }
//!    }
//!    ```
//! 2. Add `mod my_law;` and `my_law::MyLaw,` to the `laws!` list below.
//!
//! Requests can then name it (`"my_law"` or `{"kind": "my_law", ...}`), and
//! `tests/spec_types.rs` asks for its schema in `openapi.yaml` (with the same
//! properties and defaults as the struct) until the contract documents it.

/// The nominal-law methods of [`Behaviour`] for a law whose task law is the
/// field `nominal: Option<Box<Law>>` (absent: no task law).
macro_rules! optional_nominal {
    () => {
        fn children(&self) -> Vec<($crate::control::laws::Child, &Law)> {
            self.nominal
                .iter()
                .map(|l| ($crate::control::laws::Child::Nominal, &**l))
                .collect()
        }

        fn set_nominal(&mut self, nominal: Law) -> bool {
            self.nominal = Some(Box::new(nominal));
            true
        }

        fn nominal(&self) -> Option<&Law> {
            self.nominal.as_deref()
        }
    };
}

/// The same for a law whose task law is the field `nominal: Box<Law>`.
macro_rules! required_nominal {
    () => {
        fn children(&self) -> Vec<($crate::control::laws::Child, &Law)> {
            vec![($crate::control::laws::Child::Nominal, &self.nominal)]
        }

        fn set_nominal(&mut self, nominal: Law) -> bool {
            *self.nominal = nominal;
            true
        }

        fn nominal(&self) -> Option<&Law> {
            Some(&self.nominal)
        }
    };
}

pub mod bounded;
/// The [`Behaviour`] methods of a law whose evaluation is one pass over
/// every agent-obstacle pair: local, and priced as that pass.
macro_rules! obstacle_pass {
    () => {
        /// O(pairs) arithmetic, no solver.
        fn local(&self) -> bool {
            true
        }

        /// Every agent against every obstacle, without polling the deadline.
        fn cost(
            &self,
            x: &[P3],
            scene: &super::CostScene,
            _: &crate::config::Config,
        ) -> crate::cost::Cost {
            super::obstacle_pairs(x, scene)
        }
    };
}

mod connectivity_potential;
mod consensus;
mod cyclic_pursuit;
mod edge_tension;
mod formation_displacement;
mod formation_distance;
mod goal;
mod hybrid_links;
mod lambda2_ascent;
mod lambda2_barrier;
mod lambda2_max;

pub use edge_tension::tension;
pub use hybrid_links::hybrid;
pub use lambda2_ascent::{ascent, estimator, EstimatorReport};
pub use lambda2_max::{kim_mesbahi, SdpReport};
mod obstacle_repulsion;
mod sum;
mod tangent_cone;

use schemars::JsonSchema;
use serde::de::DeserializeOwned;
use serde::{Deserialize, Serialize};
use serde_json::Value;

use super::estimator::Gains;
use super::{ControlError, Controller, Eval, Event, LawState, Scene, P3};
use crate::config::Config;
use crate::cost::Cost;
use crate::deadline::Deadline;
use crate::graph::Graph;
use crate::validate::{check_finite, Invalids, MAX_COORD};

/// A law's static identity: its API name. The struct is its own wire form.
pub trait LawKind:
    Behaviour + Default + Clone + PartialEq + Serialize + DeserializeOwned + JsonSchema + Into<Law>
{
    /// The API name (`"kind"` on the wire).
    const KIND: &'static str;
}

/// What a law does; every method but [`Behaviour::accumulate`] has the
/// answer of a plain, stateless, scene-independent law as its default.
pub trait Behaviour {
    /// Checks the parameter values (pointers below `at`, e.g. `/law`).
    fn validate(&self, _at: &str, _errs: &mut Invalids) {}

    /// Checks that the scene has what the law needs for `n` agents
    /// (pointers at the request's top level: `/goal`, `/formation`; `/law`
    /// for the law itself).
    fn require(&self, _scene: &Scene, _n: usize, _errs: &mut Invalids) {}

    /// `Some(own)` when the law needs a communication range: its own
    /// `range`, or `None` to take the scene's `communication_radius`.
    fn range(&self) -> Option<Option<f64>> {
        None
    }

    /// What one evaluation of this law alone (not its nested laws) costs at
    /// `x` in `scene` (see [`crate::cost`]); called before validation, so it
    /// must not assume valid values. Default: linear work.
    fn cost(&self, _x: &[P3], _scene: &CostScene, _config: &Config) -> Cost {
        Cost::default()
    }

    /// True when one evaluation of this law alone (not its nested laws) is
    /// at most [`crate::cost::PAIR_OPS`] per agent pair and agent-obstacle
    /// pair, with no solver, eigensolve or inner iteration: a small team's
    /// step with only such laws is bounded by construction and may run
    /// inline ([`Law::local_nodes`]). Default: not known to be, so never inline.
    fn local(&self) -> bool {
        false
    }

    /// The nested laws and where each sits (`/nominal`, `/terms/0`).
    fn children(&self) -> Vec<(Child, &Law)> {
        Vec::new()
    }

    /// Replaces the task law this law filters or adds to; false when it has none.
    fn set_nominal(&mut self, _nominal: Law) -> bool {
        false
    }

    /// The task law this law filters or adds to.
    fn nominal(&self) -> Option<&Law> {
        None
    }

    /// The most agents the service accepts for this law, and the name of the
    /// configuration limit that says so.
    fn agent_limit(&self, _config: &Config) -> Option<(&'static str, usize)> {
        None
    }

    /// The law that owns the link state (`edge_tension`, `hybrid_links`).
    fn links(&self) -> Option<&dyn LinkLaw> {
        None
    }

    /// The law that owns the estimator state (`lambda2_ascent`).
    fn estimator(&self) -> Option<&dyn EstimatorLaw> {
        None
    }

    /// A graph of its own the law acts on for `n` agents (the pursuit cycle).
    fn own_graph(&self, _n: usize) -> Option<Graph> {
        None
    }

    /// True when the law needs a rigid graph (distance formations), so a step
    /// reports the edges that would make it rigid.
    fn needs_rigidity(&self) -> bool {
        false
    }

    /// Adds the law's controls at `x` to `u`; true when a QP (which enforces
    /// the speed limit itself) produced them.
    fn accumulate(
        &self,
        cx: &Controller,
        x: &[P3],
        state: &LawState,
        u: &mut [P3],
        eval: &mut Eval,
        deadline: &Deadline,
    ) -> Result<bool, ControlError>;
}

/// A law whose discrete state is a link set (sorted pairs i < j).
pub trait LinkLaw {
    /// The documented initial links at x.
    fn initial_links(&self, cx: &Controller, x: &[P3]) -> Vec<[usize; 2]>;
    /// The discrete update at x: links added, deleted, refused or lost.
    fn update_links(&self, cx: &Controller, x: &[P3], links: &mut Vec<[usize; 2]>) -> Vec<Event>;
}

/// A law whose continuous state is the distributed lambda_2 estimator
/// ([`crate::control::estimator`]), integrated with the positions.
pub trait EstimatorLaw {
    /// The weighted graph the estimator runs on at x.
    fn estimator_graph(&self, cx: &Controller, x: &[P3]) -> Graph;
    /// The estimator's gains.
    fn gains(&self) -> Gains;
}

/// A law that visits every agent-obstacle pair once per evaluation.
pub(crate) fn obstacle_pairs(x: &[P3], scene: &CostScene) -> Cost {
    Cost::scalar(x.len() as f64 * scene.obstacles as f64 * crate::cost::PAIR_OPS)
}

/// A positive finite parameter.
pub(crate) fn positive(errs: &mut Invalids, at: &str, name: &str, x: f64) {
    crate::validate::positive(errs, &format!("{at}/{name}"), x);
}

/// A nonnegative finite parameter (a gain: 0 switches the term off).
pub(crate) fn nonnegative(errs: &mut Invalids, at: &str, name: &str, x: f64) {
    let p = format!("{at}/{name}");
    check_finite(errs, || p.clone(), x, MAX_COORD);
    if x < 0.0 {
        errs.push(p, format!("must be nonnegative, got {x}"));
    }
}

/// An optional positive parameter.
pub(crate) fn positive_opt(errs: &mut Invalids, at: &str, name: &str, x: Option<f64>) {
    if let Some(x) = x {
        positive(errs, at, name, x);
    }
}

/// Reads one law's parameters from its object (without `kind`), keeping the
/// pointer of a nested error in the message (`at /nominal/gain: ...`) so the
/// request parser can put it back on the error's pointer.
fn parse_params<T: LawKind>(v: Value) -> Result<Law, String> {
    serde_path_to_error::deserialize::<_, T>(crate::strict::Strict(v))
        .map(Into::into)
        .map_err(|e| nested_error(&e))
}

/// The message of a nested parse error with its inner pointer in front.
pub(crate) fn nested_error<E: std::fmt::Display>(e: &serde_path_to_error::Error<E>) -> String {
    let pointer = crate::validate::pointer_of(e.path());
    let msg = e.inner().to_string();
    match (pointer.is_empty(), msg.strip_prefix("at /")) {
        (true, _) => msg,
        // Already carries the rest of the path (a law nested in a law).
        (false, Some(rest)) => format!("at {pointer}/{rest}"),
        (false, None) => format!("at {pointer}: {msg}"),
    }
}

/// Serialises a law's parameters with its `kind` in front.
fn tagged<T: Serialize>(kind: &str, params: &T) -> Result<Value, serde_json::Error> {
    let mut v = serde_json::to_value(params)?;
    if let Value::Object(m) = &mut v {
        m.insert("kind".into(), Value::String(kind.into()));
    }
    Ok(v)
}

/// Where a nested law sits in its parent: a pointer suffix, formatted only
/// when a message needs it (visiting laws every step allocates no strings).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Child {
    /// `/nominal`.
    Nominal,
    /// `/terms/k`.
    Term(usize),
}

impl std::fmt::Display for Child {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Self::Nominal => f.write_str("/nominal"),
            Self::Term(k) => write!(f, "/terms/{k}"),
        }
    }
}

pub use super::CostScene;

macro_rules! laws {
    ($($module:ident :: $name:ident),+ $(,)?) => {
        $(pub use $module::$name;)+

        /// Every law connctl implements, with its parameters (units in each module).
        #[derive(Debug, Clone, PartialEq)]
        pub enum Law {
            $(
                #[doc = concat!("See [`", stringify!($name), "`].")]
                $name($name),
            )+
        }

        $(impl From<$name> for Law {
            fn from(l: $name) -> Self {
                Self::$name(l)
            }
        })+

        /// Every API kind name, in the documented order.
        pub const KINDS: &[&str] = &[$(<$name as LawKind>::KIND),+];

        impl Law {
            /// The API name of the law.
            pub fn kind(&self) -> &'static str {
                match self {
                    $(Self::$name(_) => <$name as LawKind>::KIND,)+
                }
            }

            /// The law with its documented defaults, by API name.
            pub fn default_of(kind: &str) -> Option<Self> {
                match kind {
                    $(<$name as LawKind>::KIND => Some(Self::$name($name::default())),)+
                    _ => None,
                }
            }

            /// The law's behaviour.
            pub fn behaviour(&self) -> &dyn Behaviour {
                match self {
                    $(Self::$name(l) => l,)+
                }
            }

            fn behaviour_mut(&mut self) -> &mut dyn Behaviour {
                match self {
                    $(Self::$name(l) => l,)+
                }
            }

            fn parse_kind(kind: &str, params: Value) -> Result<Self, String> {
                match kind {
                    $(<$name as LawKind>::KIND => parse_params::<$name>(params),)+
                    other => Err(unknown(other)),
                }
            }

            fn to_value(&self) -> Result<Value, serde_json::Error> {
                match self {
                    $(Self::$name(l) => tagged(<$name as LawKind>::KIND, l),)+
                }
            }

            /// Each law's parameter schema, by API name (for the spec test and docs).
            pub fn schemas(generator: &mut schemars::SchemaGenerator) -> Vec<(&'static str, schemars::Schema)> {
                vec![$((<$name as LawKind>::KIND, generator.subschema_for::<$name>())),+]
            }

            /// Each law's object as the wire has it: its parameter schema
            /// inlined (a `$ref` could not take the tag beside its closed
            /// properties) with the `kind` tag required.
            fn tagged_schemas(generator: &mut schemars::SchemaGenerator) -> Vec<Value> {
                vec![$(tag_schema(<$name as LawKind>::KIND, <$name as JsonSchema>::json_schema(generator).to_value())),+]
            }
        }
    };
}

laws! {
    consensus::Consensus,
    cyclic_pursuit::CyclicPursuit,
    formation_displacement::FormationDisplacement,
    formation_distance::FormationDistance,
    goal::Goal,
    obstacle_repulsion::ObstacleRepulsion,
    tangent_cone::TangentCone,
    lambda2_barrier::Lambda2Barrier,
    lambda2_max::Lambda2Max,
    lambda2_ascent::Lambda2Ascent,
    edge_tension::EdgeTension,
    connectivity_potential::ConnectivityPotential,
    hybrid_links::HybridLinks,
    sum::Sum,
}

pub use goal::GoalMode;

fn unknown(name: &str) -> String {
    format!("unknown law `{name}`; expected one of {}", KINDS.join(", "))
}

impl Law {
    /// The law with `nominal` as its task law, for the laws that filter or
    /// add to one; other laws are returned as they are.
    pub fn with_nominal(mut self, nominal: Law) -> Law {
        self.behaviour_mut().set_nominal(nominal);
        self
    }

    /// The law run through the safe-velocity `filter`, when there is one.
    pub fn filtered(self, filter: Option<&super::filter::Filter>) -> Law {
        match filter {
            Some(f) => Lambda2Barrier::new(self, f.clone()).into(),
            None => self,
        }
    }

    /// What one evaluation of the law and its nested laws costs at `x` in
    /// `scene` (whose `range` is the scene's communication radius; each law
    /// sees its own range if it has one).
    pub fn cost(&self, x: &[P3], scene: &CostScene, config: &Config) -> Cost {
        let mut total = Cost::default();
        self.visit(&mut |l: &Law| {
            let b = l.behaviour();
            let own = CostScene {
                range: b.range().flatten().or(scene.range),
                ..*scene
            };
            // One evaluation runs every law of the tree without polling.
            total = total.plus(b.cost(x, &own, config));
        });
        total
    }

    /// How many laws this tree holds when every one of them is
    /// [`Behaviour::local`]; `None` when any is not.
    pub fn local_nodes(&self) -> Option<usize> {
        let (mut nodes, mut local) = (0usize, true);
        self.visit(&mut |l| {
            nodes += 1;
            local &= l.behaviour().local();
        });
        local.then_some(nodes)
    }

    /// Visits this law and every law nested in it.
    pub fn visit<'a>(&'a self, f: &mut dyn FnMut(&'a Law)) {
        f(self);
        for (_, child) in self.behaviour().children() {
            child.visit(f);
        }
    }

    /// Checks every parameter of this law and the laws nested in it.
    pub fn validate(&self, at: &str, errs: &mut Invalids) {
        self.behaviour().validate(at, errs);
        for (suffix, child) in self.behaviour().children() {
            child.validate(&format!("{at}{suffix}"), errs);
        }
    }
}

impl Law {
    /// A law from its JSON: a kind name or an object with `kind`.
    fn from_json(v: Value) -> Result<Self, String> {
        match v {
            Value::String(name) => Law::default_of(&name).ok_or_else(|| unknown(&name)),
            Value::Object(mut m) => {
                let kind = match m.remove("kind") {
                    Some(Value::String(k)) => k,
                    Some(_) => return Err("at /kind: must be a law name".into()),
                    None => return Err("missing field `kind`".into()),
                };
                Law::parse_kind(&kind, Value::Object(m))
            }
            _ => Err("expected a law object {\"kind\": ...} or a kind name".into()),
        }
    }
}

impl<'de> Deserialize<'de> for Law {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        Law::from_json(bounded::read(d)?).map_err(serde::de::Error::custom)
    }
}

impl Serialize for Law {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        self.to_value()
            .map_err(serde::ser::Error::custom)?
            .serialize(s)
    }
}

/// `schema` with the property `kind: const` first among the required ones.
fn tag_schema(kind: &str, mut schema: Value) -> Value {
    schema["properties"]["kind"] = serde_json::json!({"const": kind});
    match schema["required"].as_array_mut() {
        Some(r) => r.insert(0, "kind".into()),
        None => schema["required"] = serde_json::json!(["kind"]),
    }
    schema
}

impl JsonSchema for Law {
    fn schema_name() -> std::borrow::Cow<'static, str> {
        "LawSpec".into()
    }

    fn json_schema(generator: &mut schemars::SchemaGenerator) -> schemars::Schema {
        let objects = Law::tagged_schemas(generator);
        // A bare name is the law at its defaults, so only the kinds whose
        // defaults are valid (not `sum`, which needs its terms).
        let names: Vec<&str> = KINDS
            .iter()
            .copied()
            .filter(|k| {
                Law::default_of(k).is_some_and(|l| {
                    let mut errs = Invalids::default();
                    l.validate("", &mut errs);
                    errs.is_empty()
                })
            })
            .collect();
        schemars::json_schema!({
            "oneOf": [
                {"type": "string", "enum": names},
                {"oneOf": objects},
            ]
        })
    }
}

/// A law as a request names it: an object, or a bare kind name meaning that
/// law with its defaults. The difference matters once: a bare name next to a
/// scenario inherits the scenario's task law as its nominal
/// ([`LawSpec::inheriting`]), so connectivity laws compare on the same task.
#[derive(Debug, Clone, PartialEq)]
pub struct LawSpec {
    /// The law.
    pub law: Law,
    /// Named by its kind alone.
    pub bare: bool,
}

impl LawSpec {
    /// The named law, as a bare name would give it.
    pub fn named(kind: &str) -> Option<Self> {
        Law::default_of(kind).map(|law| Self { law, bare: true })
    }

    /// The law, with `task` as its nominal when it was named bare and is
    /// another kind of law than `task`.
    pub fn inheriting(self, task: &Law) -> Law {
        if self.bare && self.law.kind() != task.kind() {
            self.law.with_nominal(task.clone())
        } else {
            self.law
        }
    }

    /// The law, checked (pointers below `at`).
    pub fn validated(self, at: &str, errs: &mut Invalids) -> Law {
        self.law.validate(at, errs);
        self.law
    }
}

impl<'de> Deserialize<'de> for LawSpec {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let v = bounded::read(d)?;
        let bare = v.is_string();
        let law = Law::from_json(v).map_err(serde::de::Error::custom)?;
        Ok(Self { law, bare })
    }
}

impl Serialize for LawSpec {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        self.law.serialize(s)
    }
}

impl JsonSchema for LawSpec {
    fn schema_name() -> std::borrow::Cow<'static, str> {
        Law::schema_name()
    }

    fn json_schema(generator: &mut schemars::SchemaGenerator) -> schemars::Schema {
        Law::json_schema(generator)
    }
}
