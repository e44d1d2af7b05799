//! `connctl sweep`: a scenario family over seeds and laws, one CSV row per
//! run (scenario, seed, law, how it ended, every metric but the solver
//! times), on all cores.
//!
//! The job list is fixed by the arguments alone: seed-major, then the laws
//! in the order given. `--shard i/N` runs the jobs j with j mod N = i, so an
//! existing batch engine runs a sweep as N independent tasks (a Kubernetes
//! Indexed Job's `JOB_COMPLETION_INDEX`, a Slurm array's
//! `SLURM_ARRAY_TASK_ID`, with `--shards N`); `connctl sweep-merge` joins
//! the shards' tables. `--servers URL,...` sends the runs to connctl
//! servers instead (`POST /v1/simulate`, retried elsewhere on a failed
//! connection, a 502 or a 503). Every run is seeded by the scenario and its
//! seed alone, so the same seeds give the same rows whatever the split.

use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Mutex;

use anyhow::Context;
use indicatif::{ProgressBar, ProgressStyle};

use crate::app::decode::parse;
use crate::app::scenario_wire::{ending_name, law_for, InitialWire, MetricsWire, ScenarioWire};
use crate::config::Config;
use crate::control::laws::LawSpec;
use crate::deadline::Deadline;
use crate::scenario;

/// Which shard of how many this process runs.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Shard {
    /// 0-based index.
    pub index: usize,
    /// Number of shards.
    pub count: usize,
}

impl Shard {
    /// `i/N`, or the batch engine's index with `shards` N.
    pub fn resolve(arg: Option<&str>, shards: Option<usize>) -> anyhow::Result<Self> {
        if let Some(s) = arg {
            let (i, n) = s.split_once('/').context("--shard is i/N (0-based i)")?;
            let (index, count): (usize, usize) = (i.trim().parse()?, n.trim().parse()?);
            anyhow::ensure!(count > 0 && index < count, "--shard {s}: need 0 <= i < N");
            return Ok(Self { index, count });
        }
        let Some(count) = shards else {
            return Ok(Self { index: 0, count: 1 });
        };
        let var = ["JOB_COMPLETION_INDEX", "SLURM_ARRAY_TASK_ID"]
            .iter()
            .find_map(|v| std::env::var(v).ok())
            .context(
                "--shards needs JOB_COMPLETION_INDEX (Kubernetes) or SLURM_ARRAY_TASK_ID (Slurm)",
            )?;
        let index: usize = var
            .trim()
            .parse()
            .context("the shard index does not parse")?;
        anyhow::ensure!(
            count > 0 && index < count,
            "shard index {index} is not below {count}"
        );
        Ok(Self { index, count })
    }
}

/// `a..b` (inclusive), `a`, or `a,b,c`.
pub fn seeds(s: &str) -> anyhow::Result<Vec<u64>> {
    if let Some((a, b)) = s.split_once("..") {
        let (a, b): (u64, u64) = (a.trim().parse()?, b.trim().parse()?);
        anyhow::ensure!(a <= b, "--seeds {s}: empty range");
        anyhow::ensure!(b - a < 10_000_000, "--seeds {s}: at most ten million seeds");
        return Ok((a..=b).collect());
    }
    s.split(',').map(|x| Ok(x.trim().parse()?)).collect()
}

const FIXED: [&str; 6] = [
    "scenario",
    "seed",
    "law_index",
    "law",
    "ending",
    "truncated",
];

/// Runs the sweep (locally, or on `servers` when given); writes the CSV
/// table to `out`.
pub fn run(
    config: &Config,
    file: &Path,
    laws: &[String],
    seed_list: &[u64],
    shard: Shard,
    servers: &[String],
    out: &Path,
) -> anyhow::Result<i32> {
    anyhow::ensure!(
        out.extension()
            .is_some_and(|e| e.eq_ignore_ascii_case("csv")),
        "--out {}: sweeps write CSV tables (.csv); Parquet is not supported",
        out.display()
    );
    let text = std::fs::read(file).with_context(|| format!("reading {}", file.display()))?;
    let wire: ScenarioWire =
        parse(&text).map_err(|e| anyhow::anyhow!("{}: {e:?}", file.display()))?;
    let doc: serde_json::Value = serde_json::from_slice(&text)?;
    anyhow::ensure!(
        matches!(wire.initial, InitialWire::Random { .. }),
        "a sweep varies the seed of a `random` initial configuration; {} has another kind",
        file.display()
    );
    let specs: Vec<LawSpec> = laws
        .iter()
        .map(|l| serde_json::from_value(serde_json::Value::String(l.trim().into())))
        .collect::<Result<_, _>>()
        .context("a law name")?;
    let jobs: Vec<(u64, usize)> = seed_list
        .iter()
        .flat_map(|&s| (0..specs.len()).map(move |k| (s, k)))
        .enumerate()
        .filter(|(j, _)| j % shard.count == shard.index)
        .map(|(_, job)| job)
        .collect();
    let bar = if std::io::IsTerminal::is_terminal(&std::io::stderr()) {
        let pb = ProgressBar::new(jobs.len() as u64);
        pb.set_style(
            ProgressStyle::with_template("sweep [{bar:40}] {pos}/{len} runs ({per_sec}, {eta})")
                .expect("a valid template")
                .progress_chars("=> "),
        );
        pb
    } else {
        ProgressBar::hidden()
    };
    let rows: Mutex<Vec<Option<Vec<String>>>> = Mutex::new(vec![None; jobs.len()]);
    let next = AtomicUsize::new(0);
    let failure: Mutex<Option<String>> = Mutex::new(None);
    let workers = if servers.is_empty() {
        std::thread::available_parallelism().map_or(2, |n| n.get())
    } else {
        4 * servers.len()
    };
    let agent: ureq::Agent = ureq::Agent::config_builder()
        .http_status_as_error(false)
        .timeout_global(Some(std::time::Duration::from_secs(120)))
        .build()
        .into();
    std::thread::scope(|scope| {
        for w in 0..workers {
            let (agent, doc, next, rows, failure, bar, jobs) =
                (&agent, &doc, &next, &rows, &failure, &bar, &jobs);
            let (specs, wire) = (&specs, &wire);
            scope.spawn(move || loop {
                let j = next.fetch_add(1, Ordering::Relaxed);
                if j >= jobs.len() {
                    return;
                }
                let (seed, k) = jobs[j];
                let row = if servers.is_empty() {
                    one(config, wire, seed, &specs[k], k, &laws[k])
                } else {
                    remote(agent, servers, w, doc, seed, k, &laws[k])
                };
                match row {
                    Ok(row) => rows.lock().expect("no panics")[j] = Some(row),
                    Err(e) => {
                        *failure.lock().expect("no panics") =
                            Some(format!("seed {seed}, {}: {e}", laws[k]));
                        next.store(jobs.len(), Ordering::Relaxed);
                    }
                }
                bar.inc(1);
            });
        }
    });
    bar.finish_and_clear();
    if let Some(f) = failure.into_inner().expect("no panics") {
        anyhow::bail!(f);
    }
    let mut w =
        csv::Writer::from_path(out).with_context(|| format!("writing {}", out.display()))?;
    w.write_record(header())?;
    for row in rows.into_inner().expect("no panics").into_iter().flatten() {
        w.write_record(&row)?;
    }
    w.flush()?;
    eprintln!(
        "sweep: {} runs (shard {}/{}) written to {}",
        jobs.len(),
        shard.index,
        shard.count,
        out.display()
    );
    Ok(0)
}

/// Every metric but the solver times: those measure the machine, not the
/// run, and would make two splits of one sweep differ.
fn metric_names() -> Vec<String> {
    let m = serde_json::to_value(MetricsWire::from(&scenario::Metrics::default()))
        .expect("metrics serialize");
    m.as_object()
        .expect("an object")
        .keys()
        .filter(|k| !k.starts_with("solver_time"))
        .cloned()
        .collect()
}

fn header() -> Vec<String> {
    FIXED
        .iter()
        .map(|s| s.to_string())
        .chain(metric_names())
        .collect()
}

fn one(
    config: &Config,
    wire: &ScenarioWire,
    seed: u64,
    spec: &LawSpec,
    k: usize,
    name: &str,
) -> anyhow::Result<Vec<String>> {
    let mut w = wire.clone();
    if let InitialWire::Random { seed: s, .. } = &mut w.initial {
        *s = seed;
    }
    let sc = w
        .build(config)
        .map_err(|e| anyhow::anyhow!("the scenario: {e}"))?;
    let mut errs = crate::validate::Invalids::default();
    let law = law_for(config, &sc, "/laws", spec.clone(), &mut errs)
        .ok_or_else(|| anyhow::anyhow!("{errs}"))?;
    // Only the metrics are kept: sample the trajectory as little as possible.
    let out = scenario::run(
        &sc,
        Some(&law),
        sc.steps.max(1),
        &Deadline::never(),
        &crate::sim::admit_every_period,
        |_| {},
    )
    .map_err(|e| anyhow::anyhow!("{e}"))?;
    // The same fields a server's answer has, so both paths give one row.
    let answer = serde_json::json!({
        "name": sc.name,
        "ending": ending_name(&out.ending),
        "truncated": out.steps < sc.steps,
        "metrics": MetricsWire::from(&out.metrics),
    });
    Ok(row_of(&answer, seed, k, name))
}

/// One run on a server (`POST /v1/simulate`), retried on another server
/// when a connection fails, a balancer answers 502, or the server is full
/// (503, after its Retry-After): the run is a pure function of its request.
fn remote(
    agent: &ureq::Agent,
    servers: &[String],
    worker: usize,
    doc: &serde_json::Value,
    seed: u64,
    k: usize,
    name: &str,
) -> anyhow::Result<Vec<String>> {
    let mut scenario = doc.clone();
    scenario["initial"]["seed"] = seed.into();
    let body =
        serde_json::json!({"scenario": scenario, "law": name, "sample_every": 1_000_000_000u64});
    let mut last = String::new();
    for attempt in 0..12 {
        let url = format!(
            "{}/v1/simulate",
            servers[(worker + attempt) % servers.len()].trim_end_matches('/')
        );
        match agent.post(&url).send_json(&body) {
            Ok(mut res) => {
                let status = res.status().as_u16();
                if status == 200 {
                    let r: serde_json::Value = res.body_mut().read_json()?;
                    return Ok(row_of(&r, seed, k, name));
                }
                let wait = res
                    .headers()
                    .get("retry-after")
                    .and_then(|v| v.to_str().ok()?.parse::<f64>().ok())
                    .unwrap_or(0.05 * f64::from(1u32 << attempt.min(6)));
                let text = res.body_mut().read_to_string().unwrap_or_default();
                if status != 502 && status != 503 {
                    anyhow::bail!("{url}: {status} {text}");
                }
                last = format!("{url}: {status}");
                std::thread::sleep(std::time::Duration::from_secs_f64(wait.min(5.0)));
            }
            Err(e) => {
                last = format!("{url}: {e}");
                std::thread::sleep(std::time::Duration::from_secs_f64(
                    0.05 * f64::from(1u32 << attempt.min(6)),
                ));
            }
        }
    }
    anyhow::bail!("no server answered: {last}")
}

fn row_of(r: &serde_json::Value, seed: u64, k: usize, name: &str) -> Vec<String> {
    let mut row = vec![
        r["name"].as_str().unwrap_or_default().to_string(),
        seed.to_string(),
        k.to_string(),
        name.to_string(),
        r["ending"].as_str().unwrap_or_default().to_string(),
        r["truncated"].as_bool().unwrap_or(false).to_string(),
    ];
    for key in metric_names() {
        row.push(match &r["metrics"][&key] {
            serde_json::Value::Null => String::new(),
            v => v.to_string(),
        });
    }
    row
}

/// `connctl sweep-merge OUT IN...`: the shards' rows in job order
/// (seed, then law), under their one header.
pub fn merge(out: &Path, inputs: &[PathBuf]) -> anyhow::Result<i32> {
    let mut header: Option<csv::StringRecord> = None;
    let mut rows: Vec<csv::StringRecord> = Vec::new();
    for path in inputs {
        let mut r =
            csv::Reader::from_path(path).with_context(|| format!("reading {}", path.display()))?;
        let h = r.headers()?.clone();
        match &header {
            Some(first) => anyhow::ensure!(first == &h, "{} has another header", path.display()),
            None => header = Some(h),
        }
        for rec in r.records() {
            rows.push(rec?);
        }
    }
    let key = |r: &csv::StringRecord| -> (u64, usize) {
        (
            r[1].parse().unwrap_or(u64::MAX),
            r[2].parse().unwrap_or(usize::MAX),
        )
    };
    rows.sort_by_key(key);
    let before = rows.len();
    rows.dedup_by(|a, b| key(a) == key(b));
    anyhow::ensure!(
        rows.len() == before,
        "the shards overlap: a (seed, law) appears twice"
    );
    let mut w = csv::Writer::from_path(out)?;
    w.write_record(header.as_ref().context("no input")?)?;
    for r in &rows {
        w.write_record(r)?;
    }
    w.flush()?;
    eprintln!(
        "sweep-merge: {} rows written to {}",
        rows.len(),
        out.display()
    );
    Ok(0)
}

/// `connctl sweep-summary TABLE`: mean and standard deviation of every
/// metric per law (a markdown table on stdout), and with `--plot FILE
/// --metric NAME` that metric's spread per law as an SVG figure.
pub fn summary(table: &Path, plot: Option<&Path>, metric: Option<&str>) -> anyhow::Result<i32> {
    let mut r =
        csv::Reader::from_path(table).with_context(|| format!("reading {}", table.display()))?;
    let header = r.headers()?.clone();
    let records: Vec<csv::StringRecord> = r.records().collect::<Result<_, _>>()?;
    let mut laws: Vec<String> = Vec::new();
    for rec in &records {
        if !laws.iter().any(|l| l == &rec[3]) {
            laws.push(rec[3].to_string());
        }
    }
    let column = |name: &str, law: &str| -> Vec<f64> {
        let Some(c) = header.iter().position(|h| h == name) else {
            return Vec::new();
        };
        records
            .iter()
            .filter(|r| &r[3] == law)
            .filter_map(|r| r[c].parse::<f64>().ok())
            .collect()
    };
    let metrics: Vec<&str> = header.iter().skip(FIXED.len()).collect();
    if let Some(path) = plot {
        let m = metric.context("--plot needs --metric NAME")?;
        anyhow::ensure!(metrics.contains(&m), "no metric {m} in the table");
        let groups: Vec<(String, Vec<f64>)> =
            laws.iter().map(|l| (l.clone(), column(m, l))).collect();
        let svg = crate::plot::spread(&format!("{m} per law (mean ± sd, min and max)"), m, &groups);
        std::fs::write(path, svg).with_context(|| format!("writing {}", path.display()))?;
    }
    let mut text = format!(
        "| metric | {} |\n| --- |{}\n",
        laws.join(" | "),
        " --- |".repeat(laws.len())
    );
    for m in &metrics {
        let cells: Vec<String> = laws
            .iter()
            .map(|l| {
                let v = column(m, l);
                if v.is_empty() {
                    return "—".into();
                }
                let n = v.len() as f64;
                let mean = v.iter().sum::<f64>() / n;
                let sd = (v.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / n).sqrt();
                format!("{mean:.4} ± {sd:.4} (n = {})", v.len())
            })
            .collect();
        text.push_str(&format!("| {m} | {} |\n", cells.join(" | ")));
    }
    // A reader that stops early (`| head`) is not an error.
    use std::io::Write;
    match std::io::stdout().lock().write_all(text.as_bytes()) {
        Err(e) if e.kind() != std::io::ErrorKind::BrokenPipe => return Err(e.into()),
        _ => {}
    }
    Ok(0)
}
