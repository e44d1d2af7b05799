//! The one-shot CLI commands print what the endpoints return.

use std::io::Write;
use std::process::{Command, Stdio};

use serde_json::Value;

fn connctl(args: &[&str], stdin: Option<&str>) -> (i32, String, String) {
    let mut child = Command::new(env!("CARGO_BIN_EXE_connctl"))
        .args(args)
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    if let Some(text) = stdin {
        child
            .stdin
            .take()
            .unwrap()
            .write_all(text.as_bytes())
            .unwrap();
    }
    drop(child.stdin.take());
    let out = child.wait_with_output().unwrap();
    (
        out.status.code().unwrap(),
        String::from_utf8(out.stdout).unwrap(),
        String::from_utf8(out.stderr).unwrap(),
    )
}

#[test]
fn spectrum_and_laplacian_print_the_endpoint_json() {
    let file = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/api/examples/spectrum_fig1.request.json"
    );
    let (code, out, err) = connctl(&["spectrum", file], None);
    assert_eq!(code, 0, "{err}");
    let v: Value = serde_json::from_str(&out).unwrap();
    assert!((v["algebraic_connectivity"].as_f64().unwrap() - 1.381966011250105).abs() < 1e-12);

    let (code, out, _) = connctl(
        &["laplacian", "-"],
        Some(r#"{"n": 3, "edges": [[0, 1], [1, 2]]}"#),
    );
    assert_eq!(code, 0);
    let v: Value = serde_json::from_str(&out).unwrap();
    assert_eq!(v["laplacian"][1], serde_json::json!([-1.0, 2.0, -1.0]));
}

#[test]
fn invalid_input_prints_a_problem_and_exits_2() {
    let (code, out, err) = connctl(&["spectrum", "-"], Some(r#"{"n": 2, "edges": [[0, 2]]}"#));
    assert_eq!(code, 2);
    assert!(out.is_empty());
    let p: Value = serde_json::from_str(&err).unwrap();
    assert_eq!(p["status"], 422);
    assert_eq!(p["errors"][0]["pointer"], "/edges/0/1");
    let (code, _, err) = connctl(&["spectrum", "/no/such/file.json"], None);
    assert_eq!(code, 1);
    assert!(err.contains("/no/such/file.json"));
}
