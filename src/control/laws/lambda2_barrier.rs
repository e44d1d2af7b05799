//! `lambda2_barrier`: the centralized lambda_2 barrier (Capelli & Sabattini
//! 2020): the nominal law filtered by the safe-velocity QP with a row that
//! keeps lambda_2 of the smooth proximity graph above `min_lambda2`. The same
//! law, with the request's own defaults, is what a request-level `filter`
//! wraps around any law ([`Law::filtered`]).
//!
//! Its parameters are the [`Filter`]'s, read flat next to `nominal`; its
//! defaults differ from a plain filter's: min_lambda2 = 0.05 and a linear
//! barrier with gamma = 5 (the cubic Robotarium default is for collision
//! distances in metres, not for lambda_2 margins).

use schemars::JsonSchema;
use serde::{Deserialize, Serialize};
use serde_json::Value;

use super::{nested_error, Behaviour, CostScene, Goal, Law, LawKind};
use crate::config::Config;
use crate::control::filter::Filter;
use crate::control::{ControlError, Controller, Eval, LawState, Scene, P3};
use crate::cost::Cost;
use crate::deadline::Deadline;
use crate::optimize::rows::Barrier;
use crate::validate::Invalids;

/// A nominal law run through the safe-velocity QP.
#[derive(Debug, Clone, PartialEq)]
pub struct Lambda2Barrier {
    /// The filtered law (default: the all-agents goal).
    pub nominal: Box<Law>,
    /// The QP's parameters.
    pub filter: Filter,
}

impl Default for Lambda2Barrier {
    fn default() -> Self {
        Self {
            nominal: Box::new(Goal::default().into()),
            filter: Filter {
                min_lambda2: Some(0.05),
                barrier: Barrier::Linear,
                gamma: 5.0,
                ..Filter::default()
            },
        }
    }
}

impl Lambda2Barrier {
    /// `nominal` run through `filter`.
    pub fn new(nominal: Law, filter: Filter) -> Self {
        Self {
            nominal: Box::new(nominal),
            filter,
        }
    }
}

/// The flat object: `nominal` beside the filter's fields, each absent field
/// taking this law's default (not the plain filter's).
impl<'de> Deserialize<'de> for Lambda2Barrier {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        use serde::de::Error;
        let mut given = serde_json::Map::deserialize(d)?;
        let defaults = Self::default();
        let nominal = match given.remove("nominal") {
            Some(v) => Box::new(
                serde_path_to_error::deserialize::<_, Law>(crate::strict::Strict(v))
                    .map_err(|e| D::Error::custom(prefixed("/nominal", &nested_error(&e))))?,
            ),
            None => defaults.nominal,
        };
        let Ok(Value::Object(mut merged)) = serde_json::to_value(&defaults.filter) else {
            return Err(D::Error::custom("the default filter is an object"));
        };
        merged.extend(given);
        let filter = serde_path_to_error::deserialize::<_, Filter>(crate::strict::Strict(
            Value::Object(merged),
        ))
        .map_err(|e| D::Error::custom(nested_error(&e)))?;
        Ok(Self { nominal, filter })
    }
}

/// A nested message (`at /x: ...` or a bare one) re-rooted under `prefix`.
fn prefixed(prefix: &str, msg: &str) -> String {
    match msg.strip_prefix("at ") {
        Some(rest) => format!("at {prefix}{rest}"),
        None => format!("at {prefix}: {msg}"),
    }
}

impl Serialize for Lambda2Barrier {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        use serde::ser::Error;
        let mut v = serde_json::to_value(&self.filter).map_err(S::Error::custom)?;
        let nominal = serde_json::to_value(&*self.nominal).map_err(S::Error::custom)?;
        if let Value::Object(m) = &mut v {
            m.insert("nominal".into(), nominal);
        }
        v.serialize(s)
    }
}

impl JsonSchema for Lambda2Barrier {
    fn schema_name() -> std::borrow::Cow<'static, str> {
        "Lambda2Barrier".into()
    }

    /// The filter's schema plus `nominal`, with this law's defaults.
    fn json_schema(generator: &mut schemars::SchemaGenerator) -> schemars::Schema {
        let mut schema = Filter::json_schema(generator);
        let nominal = generator.subschema_for::<Law>();
        let defaults = serde_json::to_value(Self::default().filter).unwrap_or_default();
        if let Some(Value::Object(props)) = schema.get_mut("properties") {
            props.insert("nominal".into(), nominal.to_value());
            for (name, prop) in props.iter_mut() {
                if let (Some(d), Value::Object(p)) = (defaults.get(name), prop) {
                    p.insert("default".into(), d.clone());
                }
            }
        }
        schema
    }
}

impl LawKind for Lambda2Barrier {
    const KIND: &'static str = "lambda2_barrier";
}

impl Behaviour for Lambda2Barrier {
    fn validate(&self, at: &str, errs: &mut Invalids) {
        self.filter.validate(at, errs);
    }

    fn require(&self, scene: &Scene, n: usize, errs: &mut Invalids) {
        self.filter.require("/law", scene, n, errs);
    }

    fn range(&self) -> Option<Option<f64>> {
        self.filter.needs_range().then_some(self.filter.range)
    }

    required_nominal!();

    fn cost(&self, x: &[P3], scene: &CostScene, config: &Config) -> Cost {
        self.filter.cost(x, scene, config.dense_max_nodes)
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
        let mut v = vec![[0.0; 3]; x.len()];
        cx.accumulate(&self.nominal, x, state, &mut v, eval, deadline)?;
        let range = self
            .filter
            .needs_range()
            .then(|| cx.range(self.filter.range));
        let warm = state.filter.as_deref().unwrap_or(&[]);
        let out = self.filter.apply(cx.scene(), x, &v, range, warm, deadline);
        match &out.controls {
            Some(c) if c.iter().flatten().all(|z| z.is_finite()) => super::super::add(u, c),
            _ => eval.failure = Some((Self::KIND, out.info.status.name())),
        }
        eval.diagnostics.qp = Some(out);
        Ok(true)
    }
}
