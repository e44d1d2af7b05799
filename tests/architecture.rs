//! The module graph the code promises (ARCHITECTURE.md, "Layers"): the
//! numerics know nothing of the application or HTTP, and `app/`'s use
//! cases are siblings that share a vocabulary at the bottom of the layer
//! and never import one another. Read off the sources, so a new `use`
//! that breaks the shape fails here with the file and the module it named.

use std::collections::BTreeSet;
use std::path::{Path, PathBuf};

fn sources(dir: &str) -> Vec<(PathBuf, String)> {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("src").join(dir);
    let mut out = Vec::new();
    let mut stack = vec![root];
    while let Some(d) = stack.pop() {
        for e in std::fs::read_dir(&d).unwrap() {
            let p = e.unwrap().path();
            if p.is_dir() {
                stack.push(p);
            } else if p.extension().is_some_and(|x| x == "rs") {
                let text = std::fs::read_to_string(&p).unwrap();
                out.push((p, text));
            }
        }
    }
    assert!(!out.is_empty(), "no sources under src/{dir}");
    out
}

/// Code lines only: comments and doc comments may name any module.
fn code(text: &str) -> impl Iterator<Item = &str> {
    text.lines().filter(|l| {
        let t = l.trim_start();
        !(t.starts_with("//") || t.starts_with("*"))
    })
}

/// The sibling modules of `app/` a file names as `super::m`.
fn app_siblings(text: &str) -> BTreeSet<String> {
    let mut found = BTreeSet::new();
    for line in code(text) {
        let mut rest = line;
        while let Some(i) = rest.find("super::") {
            rest = &rest[i + "super::".len()..];
            let name: String = rest
                .chars()
                .take_while(|c| c.is_ascii_lowercase() || *c == '_' || c.is_ascii_digit())
                .collect();
            if !name.is_empty() {
                found.insert(name);
            }
        }
    }
    found
}

/// The vocabulary at the bottom of `app/`: what every use case may speak.
const VOCABULARY: &[&str] = &[
    "common",
    "row",
    "graph_input",
    "model_wire",
    "obstacle_wire",
    "scene_wire",
    "filter_report",
    "period_price",
    "nulls",
];

/// Each use case and the modules that are its own parts.
const USE_CASES: &[(&str, &[&str])] = &[
    ("graph", &[]),
    ("rigidity", &[]),
    ("optimize", &[]),
    ("safe_velocity", &[]),
    ("control", &[]),
    ("simulate", &["scenario_wire", "run_price"]),
    ("scenario_wire", &["run_price"]),
    ("run_price", &["scenario_wire"]),
    ("catalog", &[]),
    ("decode", &[]),
];

#[test]
fn use_cases_are_siblings_that_share_only_the_vocabulary() {
    let mut broken = Vec::new();
    for (path, text) in sources("app") {
        let file = path.file_stem().unwrap().to_string_lossy().to_string();
        if file == "mod" {
            continue;
        }
        let vocabulary = VOCABULARY.contains(&file.as_str());
        let own: &[&str] = match USE_CASES.iter().find(|(u, _)| *u == file) {
            Some((_, parts)) => parts,
            None if vocabulary => &[],
            None => panic!("src/app/{file}.rs is neither a use case nor vocabulary: list it here"),
        };
        for m in app_siblings(&text) {
            let known = VOCABULARY.contains(&m.as_str()) || USE_CASES.iter().any(|(u, _)| *u == m);
            // `super::*` in a test module, `super::ServiceError` and the
            // layer's own items are not modules.
            if !known {
                continue;
            }
            let allowed = VOCABULARY.contains(&m.as_str()) || own.contains(&m.as_str());
            // The vocabulary never reaches up into a use case.
            let upward = vocabulary && !VOCABULARY.contains(&m.as_str());
            if !allowed || upward {
                broken.push(format!("src/app/{file}.rs names the use case `{m}`"));
            }
        }
    }
    assert!(broken.is_empty(), "{broken:#?}");
}

#[test]
fn the_numerics_know_nothing_of_the_application_or_http() {
    let layers: &[(&str, &[&str])] = &[
        (
            "graph",
            &["control", "optimize", "app", "api", "sim", "scenario"],
        ),
        (
            "spectral",
            &["control", "optimize", "app", "api", "sim", "scenario"],
        ),
        ("rigidity", &["control", "app", "api", "sim", "scenario"]),
        ("optimize", &["control", "app", "api", "sim", "scenario"]),
        ("control", &["app", "api", "sim", "scenario"]),
        ("sim", &["app", "api", "scenario"]),
        ("scenario", &["app", "api"]),
        ("app", &["api"]),
    ];
    let mut broken = Vec::new();
    for (layer, above) in layers {
        for (path, text) in sources(layer) {
            for line in code(&text) {
                for m in *above {
                    if line.contains(&format!("crate::{m}::"))
                        || line.contains(&format!("crate::{m};"))
                    {
                        broken.push(format!("{}: names crate::{m}", path.display()));
                    }
                }
            }
        }
    }
    assert!(broken.is_empty(), "{broken:#?}");
}
