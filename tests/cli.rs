//! The one-shot CLI commands print what the endpoints return.

mod common;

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

/// A sweep gives the same table run whole, as three shards merged, or as
/// two batch-engine tasks (JOB_COMPLETION_INDEX, SLURM_ARRAY_TASK_ID).
#[test]
fn a_sweep_is_the_same_table_however_it_is_split() {
    let dir = std::env::temp_dir().join(format!("connctl-sweep-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = |name: &str| dir.join(name).to_string_lossy().into_owned();
    // The shipped random scenario with a radio range, so the lambda_2
    // barrier (a QP every period) can run on it.
    let text = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/examples/scenarios/cyclic_pursuit_random.json"
    ))
    .unwrap();
    let mut doc: Value = serde_json::from_str(&text).unwrap();
    doc["graph"] = serde_json::json!({"communication_radius": 2.0});
    doc["horizon"] = serde_json::json!(2.0);
    std::fs::write(path("scenario.json"), doc.to_string()).unwrap();
    let sc_path = path("scenario.json");
    let sc = sc_path.as_str();
    let sweep = |extra: &[&str], out: &str, env: Option<(&str, &str)>| {
        let mut cmd = Command::new(env!("CARGO_BIN_EXE_connctl"));
        // lambda2_barrier solves a QP every period: its rows must not
        // depend on timing either.
        cmd.args([
            "sweep",
            sc,
            "--laws",
            "consensus,lambda2_barrier",
            "--seeds",
            "1..6",
            "--out",
            out,
        ]);
        cmd.args(extra);
        if let Some((k, v)) = env {
            cmd.env(k, v);
        }
        let o = cmd.output().unwrap();
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    };
    sweep(&[], &path("whole.csv"), None);
    for i in 0..3 {
        sweep(
            &["--shard", &format!("{i}/3")],
            &path(&format!("s{i}.csv")),
            None,
        );
    }
    sweep(
        &["--shards", "2"],
        &path("k0.csv"),
        Some(("JOB_COMPLETION_INDEX", "0")),
    );
    sweep(
        &["--shards", "2"],
        &path("k1.csv"),
        Some(("SLURM_ARRAY_TASK_ID", "1")),
    );
    let merge = |inputs: &[String], out: &str| {
        let o = Command::new(env!("CARGO_BIN_EXE_connctl"))
            .arg("sweep-merge")
            .arg("--out")
            .arg(out)
            .args(inputs)
            .output()
            .unwrap();
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    };
    // Two servers on loopback run the same runs.
    let servers: Vec<(std::process::Child, String)> = (0..2)
        .map(|_| {
            let (child, port) = common::serve_binary(&[]);
            for _ in 0..200 {
                if std::net::TcpStream::connect(("127.0.0.1", port)).is_ok() {
                    break;
                }
                std::thread::sleep(std::time::Duration::from_millis(25));
            }
            (child, format!("http://127.0.0.1:{port}"))
        })
        .collect();
    let urls = servers
        .iter()
        .map(|(_, u)| u.as_str())
        .collect::<Vec<_>>()
        .join(",");
    sweep(&["--servers", &urls], &path("servers.csv"), None);
    for (mut child, _) in servers {
        child.kill().ok();
        child.wait().ok();
    }
    merge(
        &[path("s2.csv"), path("s0.csv"), path("s1.csv")],
        &path("three.csv"),
    );
    merge(&[path("k1.csv"), path("k0.csv")], &path("two.csv"));
    let whole = std::fs::read_to_string(path("whole.csv")).unwrap();
    assert_eq!(whole, std::fs::read_to_string(path("three.csv")).unwrap());
    assert_eq!(whole, std::fs::read_to_string(path("two.csv")).unwrap());
    assert_eq!(whole, std::fs::read_to_string(path("servers.csv")).unwrap());
    let lines: Vec<&str> = whole.lines().collect();
    assert_eq!(lines.len(), 1 + 6 * 2);
    assert!(lines[0].starts_with("scenario,seed,law_index,law,ending,truncated,"));
    assert!(lines[0].contains("lambda2_min") && lines[0].contains("collisions"));
    // Different seeds are different runs; the same seed under one law is one run.
    assert_ne!(
        lines[1].split(',').skip(6).collect::<Vec<_>>(),
        lines[3].split(',').skip(6).collect::<Vec<_>>()
    );
    // The summary's mean and spread are the table's, law by law.
    let o = Command::new(env!("CARGO_BIN_EXE_connctl"))
        .args([
            "sweep-summary",
            &path("whole.csv"),
            "--plot",
            &path("spread.svg"),
            "--metric",
            "control_effort",
        ])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let summary = String::from_utf8(o.stdout).unwrap();
    let mut r = csv::Reader::from_path(path("whole.csv")).unwrap();
    let col = r
        .headers()
        .unwrap()
        .iter()
        .position(|h| h == "control_effort")
        .unwrap();
    let effort: Vec<f64> = r
        .records()
        .map(|x| x.unwrap())
        .filter(|x| &x[3] == "consensus")
        .map(|x| x[col].parse().unwrap())
        .collect();
    let mean = effort.iter().sum::<f64>() / effort.len() as f64;
    let sd = (effort.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / effort.len() as f64).sqrt();
    let row = summary
        .lines()
        .find(|l| l.starts_with("| control_effort |"))
        .unwrap();
    assert!(
        row.contains(&format!("{mean:.4} ± {sd:.4} (n = 6)")),
        "{row} vs {mean} {sd}"
    );
    assert!(std::fs::read_to_string(path("spread.svg"))
        .unwrap()
        .starts_with("<svg"));
    // Overlapping shards are refused.
    let o = Command::new(env!("CARGO_BIN_EXE_connctl"))
        .args([
            "sweep-merge",
            &path("bad.csv"),
            &path("s0.csv"),
            &path("s0.csv"),
        ])
        .output()
        .unwrap();
    assert!(!o.status.success());
    // Without --out an existing first path is a shard, never overwritten.
    let before = std::fs::read(path("s0.csv")).unwrap();
    let o = Command::new(env!("CARGO_BIN_EXE_connctl"))
        .args(["sweep-merge", &path("s0.csv"), &path("s1.csv")])
        .output()
        .unwrap();
    assert!(!o.status.success());
    assert!(String::from_utf8_lossy(&o.stderr).contains("--out"));
    assert_eq!(std::fs::read(path("s0.csv")).unwrap(), before);
    // The older spelling still joins into a new file, and says the new one.
    let o = Command::new(env!("CARGO_BIN_EXE_connctl"))
        .args([
            "sweep-merge",
            &path("old.csv"),
            &path("k1.csv"),
            &path("k0.csv"),
        ])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(String::from_utf8_lossy(&o.stderr).contains("use --out"));
    assert_eq!(whole, std::fs::read_to_string(path("old.csv")).unwrap());
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn benchmark_shards_partition_the_runs_and_the_report_joins_them() {
    let dir = std::env::temp_dir().join(format!("connctl-bench-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = |name: &str| dir.join(name).to_string_lossy().into_owned();
    let run = |extra: &[&str], out: &str| {
        let mut args = vec![
            "benchmark",
            "--families",
            "antipodal_circle",
            "--robots",
            "unicycle",
            "--sizes",
            "4",
            "--seeds",
            "0..2",
            "--deadlock",
            "both",
            "--certificate",
            "both",
            "--out",
        ];
        args.push(out);
        args.extend_from_slice(extra);
        let (code, _, err) = connctl(&args, None);
        assert_eq!(code, 0, "{err}");
    };
    run(&[], &path("all.csv"));
    run(&["--shard", "0/2"], &path("a.csv"));
    run(&["--shard", "1/2"], &path("b.csv"));
    // The rows but the wall time: a run is a function of its case alone.
    let rows = |names: &[&str]| {
        let mut out = Vec::new();
        for n in names {
            let text = std::fs::read_to_string(path(n)).unwrap();
            for line in text.lines().skip(1) {
                let mut f: Vec<&str> = line.split(',').collect();
                f.remove(17);
                out.push(f.join(","));
            }
        }
        out.sort();
        out
    };
    let whole = rows(&["all.csv"]);
    // The peer has no deadlock rule: its rows are the rule-free ones.
    assert_eq!(whole.len(), 9, "3 seeds x (2 rules + the peer)");
    assert_eq!(rows(&["a.csv", "b.csv"]), whole);
    assert_eq!(rows(&["a.csv"]).len(), 5);
    let (code, table, err) = connctl(
        &[
            "benchmark-report",
            "--dir",
            &path("report"),
            &path("a.csv"),
            &path("b.csv"),
        ],
        None,
    );
    assert_eq!(code, 0, "{err}");
    assert_eq!(
        table.matches("| antipodal_circle | unicycle | 4 |").count(),
        3,
        "{table}"
    );
    for certificate in ["connctl", "connctl, keep right", "Robotarium (peer)"] {
        assert!(table.contains(&format!("| {certificate} | 3 |")), "{table}");
    }
    for f in [
        "benchmark.md",
        "step_time.svg",
        "safe_rate.svg",
        "reached_rate.svg",
        "deadlocked_rate.svg",
    ] {
        assert!(dir.join("report").join(f).exists(), "{f}");
    }
    let (code, _, err) = connctl(
        &[
            "benchmark",
            "--families",
            "maze",
            "--seeds",
            "0",
            "--out",
            &path("x.csv"),
        ],
        None,
    );
    assert_ne!(code, 0);
    assert!(err.contains("unknown family"), "{err}");
    std::fs::remove_dir_all(&dir).ok();
}
