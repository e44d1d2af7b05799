//! The hand-written contract against the Rust types: every law's schema in
//! `openapi.yaml`, the shared parameter schemas, and the sections of the
//! step's state and report, must list the same
//! properties, the same required fields and the same defaults as the types
//! that read them (whose schemas schemars derives from the serde attributes
//! and `Default` impls, where each default is declared once).
//!
//! The spec stays hand-written because it carries the formulas, units and
//! references a reader needs; this test makes drift impossible in the three
//! places where drift breaks clients.

use std::collections::BTreeSet;

use connctl::app::control::{DiagnosticsWire, StateWire};
use connctl::app::obstacle_wire::ObstacleWire;
use connctl::control::filter::Filter;
use connctl::control::filter::Workspace;
use connctl::control::laws::Law;
use connctl::control::model::{unicycle::Wheel, Model, MODEL_KINDS};
use connctl::optimize::Settings;
use schemars::generate::SchemaSettings;
use schemars::{JsonSchema, SchemaGenerator};
use serde_json::Value;

fn spec() -> Value {
    let text =
        std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/openapi.yaml")).unwrap();
    serde_yaml::from_str(&text).unwrap()
}

fn spec_schema<'a>(spec: &'a Value, name: &str) -> &'a Value {
    spec.pointer(&format!("/components/schemas/{name}"))
        .unwrap_or_else(|| panic!("openapi.yaml has no schema {name}: document it"))
}

fn camel(kind: &str) -> String {
    kind.split('_')
        .map(|w| {
            let mut c = w.chars();
            c.next()
                .map(|f| f.to_uppercase().chain(c).collect::<String>())
                .unwrap_or_default()
        })
        .collect()
}

/// The spec schema documenting each law kind.
fn spec_name(kind: &str) -> String {
    match kind {
        "cyclic_pursuit" | "formation_displacement" | "formation_distance" => "ConsensusLaw".into(),
        k => format!("{}Law", camel(k)),
    }
}

fn props(schema: &Value) -> BTreeSet<String> {
    schema["properties"]
        .as_object()
        .map(|m| m.keys().filter(|k| *k != "kind").cloned().collect())
        .unwrap_or_default()
}

fn required(schema: &Value) -> BTreeSet<String> {
    schema["required"]
        .as_array()
        .map(|a| {
            a.iter()
                .filter_map(|v| v.as_str())
                .filter(|k| *k != "kind")
                .map(String::from)
                .collect()
        })
        .unwrap_or_default()
}

/// A scalar default (objects, such as a default nominal law or the default
/// settings, are documented in prose and by their own schema).
fn scalar_default(prop: &Value) -> Option<Value> {
    let d = prop.get("default")?;
    (!d.is_object() && !d.is_array()).then(|| d.clone())
}

fn same(a: &Value, b: &Value) -> bool {
    match (a.as_f64(), b.as_f64()) {
        (Some(x), Some(y)) => x == y,
        _ => a == b,
    }
}

/// Compares one spec schema with the schema derived from the type.
fn compare(name: &str, spec: &Value, derived: &Value, problems: &mut Vec<String>) {
    let (sp, dp) = (props(spec), props(derived));
    if sp != dp {
        problems.push(format!(
            "{name}: properties {sp:?} in the spec, {dp:?} in the type"
        ));
    }
    let (sr, dr) = (required(spec), required(derived));
    if sr != dr {
        problems.push(format!(
            "{name}: required {sr:?} in the spec, {dr:?} in the type"
        ));
    }
    for p in sp.intersection(&dp) {
        let s = scalar_default(&spec["properties"][p]);
        let d = scalar_default(&derived["properties"][p]);
        match (&s, &d) {
            (Some(a), Some(b)) if same(a, b) => {}
            (None, None) => {}
            _ => problems.push(format!(
                "{name}.{p}: default {s:?} in the spec, {d:?} in the type"
            )),
        }
    }
}

fn derived<T: JsonSchema>() -> Value {
    SchemaGenerator::default()
        .into_root_schema_for::<T>()
        .to_value()
}

#[test]
fn law_schemas_match_the_law_types() {
    let spec = spec();
    let mut problems = Vec::new();
    for (kind, derived) in inlined(Law::schemas) {
        let name = spec_name(kind);
        let documented = spec_schema(&spec, &name);
        let kinds = &documented["properties"]["kind"];
        let listed = kinds["const"].as_str() == Some(kind)
            || kinds["enum"]
                .as_array()
                .is_some_and(|a| a.iter().any(|k| k == kind));
        if !listed {
            problems.push(format!("{name} does not list kind {kind}"));
        }
        compare(
            &format!("{name} ({kind})"),
            documented,
            &derived,
            &mut problems,
        );
    }
    assert!(
        problems.is_empty(),
        "openapi.yaml drifted from the law types:\n{}",
        problems.join("\n")
    );
}

#[test]
fn every_law_kind_is_offered_by_name_and_by_object() {
    let spec = spec();
    let names: BTreeSet<&str> = spec_schema(&spec, "LawSpec")["oneOf"][0]["enum"]
        .as_array()
        .unwrap()
        .iter()
        .filter_map(|v| v.as_str())
        .collect();
    let kinds: BTreeSet<&str> = connctl::control::KINDS
        .iter()
        .copied()
        .filter(|&k| k != "sum")
        .collect();
    assert_eq!(names, kinds, "LawSpec's bare names");
    let objects: BTreeSet<String> = spec_schema(&spec, "Law")["oneOf"]
        .as_array()
        .unwrap()
        .iter()
        .filter_map(|v| {
            v["$ref"]
                .as_str()
                .map(|r| r.rsplit('/').next().unwrap().to_string())
        })
        .collect();
    for kind in connctl::control::KINDS {
        assert!(
            objects.contains(&spec_name(kind)),
            "Law.oneOf lacks {}",
            spec_name(kind)
        );
    }
}

#[test]
fn the_derived_law_schema_offers_what_the_spec_offers() {
    // What a nested `nominal` or `terms` item is checked against: the bare
    // names the spec lists, or one law object per kind.
    let spec = spec();
    let law = derived::<Law>();
    let names = |v: &Value| -> BTreeSet<String> {
        v.as_array()
            .unwrap_or_else(|| panic!("an enum, got {v}"))
            .iter()
            .filter_map(|k| k.as_str().map(String::from))
            .collect()
    };
    assert_eq!(
        names(&law["oneOf"][0]["enum"]),
        names(&spec_schema(&spec, "LawSpec")["oneOf"][0]["enum"]),
        "{law}"
    );
    let objects = law["oneOf"][1]["oneOf"].as_array().expect("law objects");
    assert_eq!(objects.len(), connctl::control::KINDS.len(), "{law}");
    let kinds: BTreeSet<&str> = objects
        .iter()
        .map(|o| {
            assert_eq!(o["required"][0], "kind", "{o}");
            o["properties"]["kind"]["const"]
                .as_str()
                .unwrap_or_else(|| panic!("no kind const: {o}"))
        })
        .collect();
    assert_eq!(kinds, connctl::control::KINDS.iter().copied().collect());
    // Every law at its defaults, as the wire writes it, is valid; so is a
    // nested one; a stray property, an unknown kind and a bare `sum` are not.
    let validator = jsonschema::validator_for(&law).expect("the schema compiles");
    for kind in connctl::control::KINDS {
        let object = serde_json::to_value(Law::default_of(kind).unwrap()).unwrap();
        assert!(validator.is_valid(&object), "{object}");
    }
    let nested =
        serde_json::json!({"kind": "tangent_cone", "nominal": {"kind": "goal", "gain": 2}});
    assert!(validator.is_valid(&nested));
    for bad in [
        serde_json::json!({"kind": "goal", "gian": 2}),
        serde_json::json!({"kind": "tangent_cone", "nominal": {"kind": "goal", "gian": 2}}),
        serde_json::json!({"kind": "gaol"}),
        serde_json::json!("sum"),
    ] {
        assert!(!validator.is_valid(&bad), "{bad}");
    }
}

#[test]
fn shared_parameter_schemas_match_their_types() {
    let spec = spec();
    let mut problems = Vec::new();
    for (name, derived) in [
        ("Filter", derived::<Filter>()),
        ("SolverSettings", derived::<Settings>()),
        ("Workspace", derived::<Workspace>()),
        ("StepObstacle", derived::<ObstacleWire>()),
        ("Wheel", derived::<Wheel>()),
    ] {
        compare(name, spec_schema(&spec, name), &derived, &mut problems);
    }
    assert!(
        problems.is_empty(),
        "openapi.yaml drifted from the types:\n{}",
        problems.join("\n")
    );
}

/// The schema of a type as serde writes it (every field without
/// `skip_serializing_if` is present, so required) or reads it.
fn derived_as<T: JsonSchema>(settings: SchemaSettings) -> Value {
    settings
        .into_generator()
        .into_root_schema_for::<T>()
        .to_value()
}

/// A property's object schema: the non-null branch of an optional, its
/// `$ref` followed into the root's definitions.
fn section<'a>(root: &'a Value, prop: &'a Value) -> &'a Value {
    let branch = ["anyOf", "oneOf"]
        .iter()
        .find_map(|k| prop[k].as_array())
        .and_then(|a| a.iter().find(|b| b["type"] != "null"))
        .unwrap_or(prop);
    match branch["$ref"].as_str() {
        Some(r) => &root["$defs"][r.rsplit('/').next().unwrap()],
        None => branch,
    }
}

#[test]
fn step_state_and_report_sections_match_their_types() {
    let spec = spec();
    let mut problems = Vec::new();
    let report = derived_as::<DiagnosticsWire>(SchemaSettings::default().for_serialize());
    let documented = spec_schema(&spec, "StepDiagnostics");
    compare("StepDiagnostics", documented, &report, &mut problems);
    let state = derived_as::<StateWire>(SchemaSettings::default().for_deserialize());
    let documented_state = spec_schema(&spec, "LawState");
    compare("LawState", documented_state, &state, &mut problems);
    let sections = [
        ("diagnostics", documented, &report, "sdp"),
        ("diagnostics", documented, &report, "estimator"),
        ("diagnostics", documented, &report, "failure"),
        ("LawState", documented_state, &state, "estimator"),
    ];
    for (owner, spec_owner, root, name) in sections {
        let derived = section(root, &root["properties"][name]);
        if derived["properties"]
            .as_object()
            .is_none_or(|p| p.is_empty())
        {
            problems.push(format!("{owner}.{name}: the type derives no properties"));
        }
        compare(
            &format!("{owner}.{name}"),
            &spec_owner["properties"][name],
            derived,
            &mut problems,
        );
    }
    assert!(
        problems.is_empty(),
        "openapi.yaml drifted from the step's state and report types:\n{}",
        problems.join("\n")
    );
}

/// Each kind's parameter schema, by kind, inlined: a derived schema is a
/// `$ref` into the generator's definitions.
fn inlined(
    schemas: fn(&mut SchemaGenerator) -> Vec<(&'static str, schemars::Schema)>,
) -> Vec<(&'static str, Value)> {
    let mut generator = SchemaGenerator::default();
    let schemas = schemas(&mut generator);
    let defs = generator.definitions().clone();
    schemas
        .into_iter()
        .map(|(kind, schema)| {
            let mut derived = schema.to_value();
            if let Some(r) = derived.get("$ref").and_then(|r| r.as_str()) {
                derived = defs[r.rsplit('/').next().unwrap()].clone();
            }
            (kind, derived)
        })
        .collect()
}

#[test]
fn model_schemas_match_the_model_types() {
    let spec = spec();
    let mut problems = Vec::new();
    for (kind, derived) in inlined(Model::schemas) {
        let name = format!("{}Model", camel(kind));
        let documented = spec_schema(&spec, &name);
        if documented["properties"]["kind"]["const"].as_str() != Some(kind) {
            problems.push(format!("{name} does not name kind {kind}"));
        }
        if documented["additionalProperties"] != Value::Bool(false) {
            problems.push(format!("{name} must close its properties, as serde does"));
        }
        compare(
            &format!("{name} ({kind})"),
            documented,
            &derived,
            &mut problems,
        );
    }
    assert!(
        problems.is_empty(),
        "openapi.yaml drifted from the model types:\n{}",
        problems.join("\n")
    );
}

/// Every endpoint that takes a team's model takes the one `RobotModel`,
/// which offers each model once.
#[test]
fn every_endpoint_takes_the_one_model_form() {
    let spec = spec();
    let offered: BTreeSet<String> = spec_schema(&spec, "RobotModel")["oneOf"]
        .as_array()
        .expect("RobotModel is a oneOf")
        .iter()
        .filter_map(|v| v["$ref"].as_str())
        .map(|r| r.rsplit('/').next().unwrap().to_string())
        .collect();
    let models: BTreeSet<String> = MODEL_KINDS
        .iter()
        .map(|k| format!("{}Model", camel(k)))
        .collect();
    assert_eq!(offered, models, "RobotModel.oneOf");
    for request in ["SafeVelocityRequest", "StepRequest", "Scenario"] {
        let model = &spec_schema(&spec, request)["properties"]["model"];
        let refs: Vec<&str> = model["oneOf"]
            .as_array()
            .unwrap_or_else(|| panic!("{request}.model is a oneOf"))
            .iter()
            .filter_map(|v| v["$ref"].as_str())
            .collect();
        assert_eq!(
            refs,
            ["#/components/schemas/RobotModel"],
            "{request}.model takes RobotModel (or null)"
        );
    }
}

/// The wire reads what the spec documents: each model's example object
/// parses, and a property from another model's form does not.
#[test]
fn the_model_wire_reads_each_documented_form() {
    for ok in [
        serde_json::json!({"kind": "single_integrator"}),
        serde_json::json!({"kind": "unicycle", "projection_distance": 0.03, "wheel": {"radius": 0.016, "base_length": 0.11, "max_speed": 12.5}}),
        serde_json::json!({"kind": "double_integrator", "a_max": [1, 2], "velocity_gain": 3, "gamma": 4, "barrier": "ecbf", "poles": [1, 2]}),
    ] {
        let m: Model = serde_json::from_value(ok.clone()).unwrap_or_else(|e| panic!("{ok}: {e}"));
        assert_eq!(m.name(), ok["kind"]);
    }
    for bad in [
        serde_json::json!({"kind": "single_integrator", "v_max": 1}),
        serde_json::json!({"kind": "unicycle", "a_max": 1}),
        serde_json::json!({"kind": "double_integrator"}),
        serde_json::json!({"kind": "bicycle"}),
    ] {
        assert!(
            serde_json::from_value::<Model>(bad.clone()).is_err(),
            "{bad}"
        );
    }
}

/// The router's POST endpoints and the spec's POST paths are the same set:
/// a new use case is served and documented, or this fails naming it.
#[test]
fn every_post_endpoint_is_documented_and_every_documented_post_is_served() {
    let spec = spec();
    let documented: BTreeSet<String> = spec["paths"]
        .as_object()
        .unwrap()
        .iter()
        .filter(|(_, ops)| ops.get("post").is_some())
        .map(|(p, _)| p.clone())
        .collect();
    let served: BTreeSet<String> = connctl::app::endpoints()
        .iter()
        .map(|e| e.path.to_string())
        .collect();
    assert_eq!(
        served.difference(&documented).collect::<Vec<_>>(),
        Vec::<&String>::new(),
        "served but not in openapi.yaml's paths"
    );
    assert_eq!(
        documented.difference(&served).collect::<Vec<_>>(),
        Vec::<&String>::new(),
        "in openapi.yaml's paths but not served"
    );
}
