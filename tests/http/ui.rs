//! The dashboard's server side: the catalog it builds its pickers from, the
//! page and its assets under a strict CSP, and names that are never paths.

use crate::common::{assert_valid, Server};
use serde_json::json;

#[tokio::test]
async fn the_catalog_lists_every_shipped_scenario_and_law() {
    let s = Server::start().await;
    let r = s.get("/v1/scenarios").await;
    assert_eq!(r.status, 200);
    assert_valid("ScenarioList", &r.json);
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/examples/scenarios");
    let keys: Vec<&str> = r.json["scenarios"]
        .as_array()
        .unwrap()
        .iter()
        .map(|e| e["key"].as_str().unwrap())
        .collect();
    assert_eq!(keys.len(), std::fs::read_dir(dir).unwrap().count());
    for key in keys {
        let doc = s.get(&format!("/v1/scenarios/{key}")).await;
        assert_eq!(doc.status, 200, "{key}");
        let file = std::fs::read_to_string(format!("{dir}/{key}.json")).unwrap();
        let file: serde_json::Value = serde_json::from_str(&file).unwrap();
        assert_eq!(doc.json, file, "{key} is served as shipped");
        assert_valid("Scenario", &doc.json);
    }
    let r = s.get("/v1/laws").await;
    assert_eq!(r.status, 200);
    assert_valid("LawList", &r.json);
    let kinds: Vec<&str> = r.json["laws"]
        .as_array()
        .unwrap()
        .iter()
        .map(|l| l["kind"].as_str().unwrap())
        .collect();
    assert_eq!(kinds, connctl::control::KINDS);
}

fn spec_enum(path: &str) -> Vec<String> {
    let text =
        std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/openapi.yaml")).unwrap();
    let doc: serde_json::Value = serde_yaml::from_str(&text).unwrap();
    doc["paths"][path]["get"]["parameters"][0]["schema"]["enum"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_str().unwrap().to_string())
        .collect()
}

#[tokio::test]
async fn the_specs_name_lists_are_what_is_served() {
    let s = Server::start().await;
    let keys: Vec<String> = connctl::scenario::builtin::BUILTINS
        .iter()
        .map(|b| b.key.to_string())
        .collect();
    assert_eq!(spec_enum("/v1/scenarios/{key}"), keys);
    for file in spec_enum("/ui/{file}") {
        assert_eq!(s.get(&format!("/ui/{file}")).await.status, 200, "{file}");
    }
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/ui");
    assert_eq!(
        spec_enum("/ui/{file}").len(),
        std::fs::read_dir(dir).unwrap().count()
    );
}

#[tokio::test]
async fn a_scenario_name_or_asset_name_is_never_opened_as_a_path() {
    let s = Server::start().await;
    // Every depth from the crate root (the tests' working directory) and
    // from `ui/` and `examples/scenarios/` to a file that exists there, so
    // a handler that joined the name to any of those directories would
    // read Cargo.toml or /etc/passwd (shown failing once with a planted
    // `fs::read_to_string(Path::new("ui").join(name))` fallback).
    let mut bad: Vec<String> = vec![
        "/v1/scenarios/%2Fetc%2Fpasswd".into(),
        "/v1/scenarios/stress_split.json".into(),
        "/ui/%2Fetc%2Fpasswd".into(),
    ];
    for up in 0..4 {
        let dots = "..%2F".repeat(up);
        for base in ["/ui/", "/v1/scenarios/"] {
            bad.push(format!("{base}{dots}Cargo.toml"));
            bad.push(format!(
                "{base}{dots}..%2F..%2F..%2F..%2F..%2F..%2Fetc%2Fpasswd"
            ));
        }
        bad.push(format!(
            "/v1/scenarios/{dots}examples%2Fscenarios%2Fstress_split"
        ));
    }
    for bad in &bad {
        let r = s.get(bad).await;
        let p = r.assert_problem(404);
        assert!(
            !r.text.contains("root:") && !r.text.contains("[package]"),
            "{bad}: {}",
            r.text
        );
        assert!(p["detail"].as_str().unwrap().contains("no "), "{bad}: {p}");
    }
}

#[tokio::test]
async fn the_page_loads_only_its_own_scripts_under_a_strict_policy() {
    let s = Server::start().await;
    let r = s.get("/ui").await;
    assert_eq!(r.status, 200);
    assert!(r.content_type.starts_with("text/html"));
    let csp = r.headers["content-security-policy"].to_str().unwrap();
    for directive in [
        "default-src 'none'",
        "script-src 'self'",
        "connect-src 'self'",
        "style-src 'self'",
    ] {
        assert!(csp.contains(directive), "{csp}");
    }
    assert!(
        !csp.contains("unsafe-inline") && !csp.contains("unsafe-eval"),
        "{csp}"
    );
    // No inline script or style a strict policy would block, nothing off-origin.
    let html = &r.text;
    assert!(
        !html.contains(" style=") && !html.contains("<style"),
        "inline style"
    );
    let handler = html.split(" on").skip(1).find(|rest| {
        let name: String = rest
            .chars()
            .take_while(|c| c.is_ascii_lowercase())
            .collect();
        !name.is_empty() && rest[name.len()..].starts_with('=')
    });
    assert!(
        handler.is_none(),
        "inline event handler: on{}",
        handler.unwrap_or("")
    );
    let mut scripts = 0;
    for tag in html.split("<script").skip(1) {
        let head = &tag[..tag.find('>').unwrap()];
        assert!(
            head.contains("src=\"/ui/"),
            "inline or foreign script: {head}"
        );
        assert!(
            tag[tag.find('>').unwrap() + 1..].starts_with("</script>"),
            "script with a body"
        );
        scripts += 1;
    }
    assert_eq!(scripts, 1);
    assert!(
        !html.contains("http://") && !html.contains("https://"),
        "an absolute URL in the page"
    );
    // Every module the page imports is served, with the policy.
    let mut todo = vec!["main.js".to_string(), "app.css".to_string()];
    let mut seen = std::collections::BTreeSet::new();
    while let Some(name) = todo.pop() {
        if !seen.insert(name.clone()) {
            continue;
        }
        let a = s.get(&format!("/ui/{name}")).await;
        assert_eq!(a.status, 200, "{name}");
        assert!(a.headers.contains_key("content-security-policy"), "{name}");
        let want = if name.ends_with(".js") {
            "text/javascript"
        } else {
            "text/css"
        };
        assert!(
            a.content_type.starts_with(want),
            "{name}: {}",
            a.content_type
        );
        // The one absolute URL: the SVG namespace, which is a name, not a fetch.
        let text = a.text.replace("\"http://www.w3.org/2000/svg\"", "");
        assert!(
            !text.contains("http://") && !text.contains("https://"),
            "{name} names another origin"
        );
        for line in a.text.lines().filter(|l| l.starts_with("import ")) {
            let from = line.rsplit("from \"./").next().unwrap();
            todo.push(from[..from.find('"').unwrap()].to_string());
        }
    }
    assert!(seen.len() >= 8, "{seen:?}");
}

#[tokio::test]
async fn the_root_redirects_to_the_dashboard() {
    let s = Server::start().await;
    let client = reqwest::Client::builder()
        .redirect(reqwest::redirect::Policy::none())
        .build()
        .unwrap();
    let r = client.get(s.url("/")).send().await.unwrap();
    assert_eq!(r.status(), 307);
    assert_eq!(r.headers()["location"], "/ui");
}

#[tokio::test]
async fn compare_returns_the_trajectories_and_scene_it_was_asked_for() {
    let s = Server::start().await;
    let scenario: serde_json::Value = serde_json::from_str(
        connctl::scenario::builtin::find("stress_split")
            .unwrap()
            .json,
    )
    .unwrap();
    let body = json!({"scenario": scenario, "laws": ["consensus", "hybrid_links"]});
    let plain = s.post("/v1/compare", &body).await;
    assert_eq!(plain.status, 200, "{}", plain.text);
    assert!(plain.json["trajectories"].is_null() && plain.json["scene"].is_null());
    let mut body = body;
    body["trajectories"] = json!(true);
    let r = s.post("/v1/compare", &body).await;
    assert_eq!(r.status, 200, "{}", r.text);
    assert_valid("CompareResponse", &r.json);
    assert_eq!(
        r.json["table"], plain.json["table"],
        "the flag changes nothing else"
    );
    let trajs = r.json["trajectories"].as_array().unwrap();
    assert_eq!(trajs.len(), 2);
    // The scenario: 6 agents on the line from (0, 0) to (2.5, 0), radius 1.2 m.
    assert_eq!(r.json["scene"]["range"], 1.2);
    for t in trajs {
        let x0 = t["positions"][0].as_array().unwrap();
        assert_eq!(x0.len(), 6);
        for (i, p) in x0.iter().enumerate() {
            crate::common::assert_close(p[0].as_f64().unwrap(), 0.5 * i as f64, 1e-12);
            crate::common::assert_close(p[1].as_f64().unwrap(), 0.0, 1e-12);
        }
        // The last sample is the end of the horizon, as the table reports.
        let periods = r.json["table"][0]["periods"].as_f64().unwrap();
        let t_end = t["t"].as_array().unwrap().last().unwrap().as_f64().unwrap();
        crate::common::assert_close(
            t_end,
            periods * scenario["dt"].as_f64().unwrap_or(0.05),
            1e-9,
        );
    }
}
