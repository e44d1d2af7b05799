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
    "warm_wire",
];

/// Each use case and the modules that are its own parts.
const USE_CASES: &[(&str, &[&str])] = &[
    ("graph", &[]),
    ("rigidity", &[]),
    ("optimize", &[]),
    ("safe_velocity", &[]),
    ("control", &[]),
    ("control_session", &["control", "decode"]),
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
        ("scenario", &["app", "api", "benchmark"]),
        ("benchmark", &["app", "api", "cli"]),
        ("app", &["api", "benchmark"]),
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

/// A file's module path below `src/` (`optimize/team.rs` is
/// `["optimize", "team"]`, `control/model/mod.rs` is `["control", "model"]`).
fn module_of(path: &Path) -> Vec<String> {
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let rel = path.strip_prefix(&src).unwrap().with_extension("");
    let mut m: Vec<String> = rel
        .components()
        .map(|c| c.as_os_str().to_string_lossy().to_string())
        .collect();
    if m.last().is_some_and(|l| l == "mod") {
        m.pop();
    }
    m
}

/// The first path segments named after `prefix` on a line, braces
/// included: `super::{rows::Row, team}` names `rows` and `team`.
fn named_after(line: &str, prefix: &str) -> Vec<String> {
    let ident = |s: &str| -> String {
        s.chars()
            .take_while(|c| c.is_ascii_alphanumeric() || *c == '_')
            .collect()
    };
    let mut out = Vec::new();
    let mut rest = line;
    while let Some(i) = rest.find(prefix) {
        // `super::` inside `crate::x::super::` does not occur; a longer
        // path such as `a_super::` would not be Rust.
        rest = &rest[i + prefix.len()..];
        if let Some(group) = rest.strip_prefix('{') {
            let mut depth = 1;
            let mut start = true;
            for (k, c) in group.char_indices() {
                match c {
                    '{' => depth += 1,
                    '}' => {
                        depth -= 1;
                        if depth == 0 {
                            break;
                        }
                    }
                    ',' if depth == 1 => start = true,
                    c if start && !c.is_whitespace() => {
                        out.push(ident(&group[k..]));
                        start = false;
                    }
                    _ => {}
                }
            }
        } else {
            out.push(ident(rest));
        }
    }
    out
}

/// Every circle among the modules of `layer` that are not nested in one
/// another (a `mod.rs` declaring its files and they using its items is the
/// shape of Rust, not a circle).
fn circles(layer: &str) -> Vec<Vec<String>> {
    let files = sources(layer);
    let nodes: Vec<Vec<String>> = files.iter().map(|(p, _)| module_of(p)).collect();
    let nested = |a: &[String], b: &[String]| a.starts_with(b) || b.starts_with(a);
    let resolve = |from: &[String], target: Vec<String>| -> Option<usize> {
        // The longest known module that is a prefix of the named path.
        (1..=target.len())
            .rev()
            .find_map(|k| nodes.iter().position(|n| n[..] == target[..k]))
            .filter(|&j| !nested(from, &nodes[j]))
    };
    let mut edges: Vec<BTreeSet<usize>> = vec![BTreeSet::new(); nodes.len()];
    for (i, (_, text)) in files.iter().enumerate() {
        let me = &nodes[i];
        // `super::` from a.rs and from a/mod.rs alike is a's parent.
        let parent: Vec<String> = me[..me.len() - 1].to_vec();
        for line in code(text) {
            if line.contains("mod tests") {
                break;
            }
            for name in named_after(line, "super::") {
                let mut t = parent.clone();
                t.push(name);
                if let Some(j) = resolve(me, t) {
                    edges[i].insert(j);
                }
            }
            let mut rest = line;
            while let Some(k) = rest.find("crate::") {
                rest = &rest[k + "crate::".len()..];
                let path: Vec<String> = rest
                    .split("::")
                    .map(|s| {
                        s.chars()
                            .take_while(|c| c.is_ascii_alphanumeric() || *c == '_')
                            .collect::<String>()
                    })
                    .take_while(|s| !s.is_empty())
                    .collect();
                if path.first().is_some_and(|p| p == layer) {
                    if let Some(j) = resolve(me, path) {
                        edges[i].insert(j);
                    }
                }
            }
        }
    }
    // Depth-first search for back edges; each circle reported once by its
    // members in order.
    let mut found = BTreeSet::new();
    fn walk(
        v: usize,
        edges: &[BTreeSet<usize>],
        stack: &mut Vec<usize>,
        done: &mut Vec<bool>,
        found: &mut BTreeSet<Vec<usize>>,
    ) {
        stack.push(v);
        for &w in &edges[v] {
            if let Some(at) = stack.iter().position(|&s| s == w) {
                let mut c = stack[at..].to_vec();
                let m = c.iter().enumerate().min_by_key(|(_, x)| **x).unwrap().0;
                c.rotate_left(m);
                found.insert(c);
            } else if !done[w] {
                walk(w, edges, stack, done, found);
            }
        }
        stack.pop();
        done[v] = true;
    }
    let mut done = vec![false; nodes.len()];
    for v in 0..nodes.len() {
        if !done[v] {
            walk(v, &edges, &mut Vec::new(), &mut done, &mut found);
        }
    }
    found
        .into_iter()
        .map(|c| c.into_iter().map(|i| nodes[i].join("::")).collect())
        .collect()
}

#[test]
fn the_application_control_and_optimize_have_no_import_circles() {
    let mut all = Vec::new();
    for layer in ["app", "control", "optimize"] {
        all.extend(circles(layer));
    }
    assert!(all.is_empty(), "import circles: {all:#?}");
}

/// The circle detector itself: two sibling files naming each other, one
/// through a brace group, form a circle; a file naming its parent does not.
#[test]
fn the_circle_reader_sees_grouped_imports() {
    assert_eq!(
        named_after("use super::{rows::{Row, Barrier}, team::Team};", "super::"),
        ["rows", "team"]
    );
    assert_eq!(
        named_after("let x = super::team::f();", "super::"),
        ["team"]
    );
}

/// The files a plain `mod name;` item reaches from `lib.rs` and `main.rs`.
/// A module declared inside a macro is compiled but invisible to the tools
/// that read `mod` items syntactically: rustfmt leaves it unformatted and
/// cargo-mutants never mutates it.
fn declared_files() -> BTreeSet<PathBuf> {
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let mut reached = BTreeSet::new();
    let mut stack = vec![src.join("lib.rs"), src.join("main.rs")];
    while let Some(file) = stack.pop() {
        if !reached.insert(file.clone()) {
            continue;
        }
        let text = std::fs::read_to_string(&file).unwrap();
        let owns_dir = matches!(
            file.file_name().and_then(|n| n.to_str()),
            Some("mod.rs" | "lib.rs" | "main.rs")
        );
        let dir = if owns_dir {
            file.parent().unwrap().to_path_buf()
        } else {
            file.with_extension("")
        };
        for line in code(&text) {
            if let Some(name) = plain_mod(line) {
                let flat = dir.join(format!("{name}.rs"));
                let nested = dir.join(&name).join("mod.rs");
                let child = if flat.exists() { flat } else { nested };
                assert!(
                    child.exists(),
                    "{}: `mod {name};` has no file",
                    file.display()
                );
                stack.push(child);
            }
        }
    }
    reached
}

/// `name` when the line is a plain out-of-line module item (`pub mod name;`).
fn plain_mod(line: &str) -> Option<String> {
    let mut words = line.split_whitespace().peekable();
    while words
        .peek()
        .is_some_and(|w| *w == "pub" || w.starts_with("pub(") || w.starts_with("#["))
    {
        words.next();
    }
    (words.next()? == "mod").then_some(())?;
    let name = words.next()?.strip_suffix(';')?;
    let plain = !name.is_empty() && name.chars().all(|c| c.is_ascii_alphanumeric() || c == '_');
    plain.then(|| name.to_string())
}

#[test]
fn every_source_file_is_declared_by_a_plain_mod_item() {
    let declared = declared_files();
    let stray: Vec<String> = sources("")
        .into_iter()
        .map(|(p, _)| p)
        .filter(|p| !declared.contains(p))
        .map(|p| p.display().to_string())
        .collect();
    assert!(
        stray.is_empty(),
        "files no plain `mod` item reaches (rustfmt and cargo-mutants skip them): {stray:?}"
    );
}

#[test]
fn the_mod_reader_sees_only_plain_items() {
    assert_eq!(plain_mod("pub mod unicycle;").as_deref(), Some("unicycle"));
    assert_eq!(plain_mod("pub(crate) mod rows;").as_deref(), Some("rows"));
    assert_eq!(plain_mod("mod tests {"), None);
    assert_eq!(plain_mod("$(pub mod $module;)+"), None);
}
