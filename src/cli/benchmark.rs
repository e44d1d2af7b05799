//! `connctl benchmark`: the seeded benchmark of [`crate::benchmark`] over
//! families, robots, team sizes, seeds, certificates (connctl's, the
//! Robotarium's peer) and the deadlock rule, on all cores,
//! one CSV row per run; `connctl benchmark-report` turns the rows (any
//! number of shards' files) into the markdown table and the figures.
//!
//! The job list is fixed by the arguments alone (family, robot, size,
//! certificate, rule, then seed), and `--shard i/N` runs the jobs j with j mod N = i, as
//! `connctl sweep` does; the shards' files are joined by the report, which
//! groups rows by case, so their order does not matter.

use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Mutex;

use anyhow::Context;

use super::sweep::Shard;
use crate::benchmark::{table, Case, Certificate, Family, Robot};
use crate::deadline::Deadline;

/// What `connctl benchmark` runs.
pub struct Plan {
    /// Families.
    pub families: Vec<Family>,
    /// Robots.
    pub robots: Vec<Robot>,
    /// Team sizes.
    pub sizes: Vec<usize>,
    /// Seeds.
    pub seeds: Vec<u64>,
    /// The deadlock rule off, on, or both.
    pub rules: Vec<bool>,
    /// The certificates.
    pub certificates: Vec<Certificate>,
}

impl Plan {
    /// The plan the arguments name (`all` for every family or robot; rules
    /// `off`, `on` or `both`; certificates `connctl`, `robotarium` or
    /// `both`).
    pub fn parse(
        families: &[String],
        robots: &[String],
        sizes: &[usize],
        seeds: Vec<u64>,
        rule: &str,
        certificate: &str,
    ) -> anyhow::Result<Self> {
        let families = if families.iter().any(|f| f == "all") {
            Family::ALL.to_vec()
        } else {
            families
                .iter()
                .map(|f| {
                    Family::parse(f.trim()).with_context(|| {
                        format!(
                            "unknown family {f:?}: antipodal_circle, antipodal_sphere, crossing, \
                             obstacle_field[_DENSITY], corridor, doorway, connectivity or all"
                        )
                    })
                })
                .collect::<anyhow::Result<_>>()?
        };
        let robots = if robots.iter().any(|r| r == "all") {
            Robot::ALL.to_vec()
        } else {
            robots
                .iter()
                .map(|r| {
                    Robot::parse(r.trim()).with_context(|| {
                        format!(
                            "unknown robot {r:?}: single_integrator, unicycle, double_integrator or all"
                        )
                    })
                })
                .collect::<anyhow::Result<_>>()?
        };
        anyhow::ensure!(
            sizes.iter().all(|&n| (2..=4096).contains(&n)),
            "--sizes: every team has 2 to 4096 agents"
        );
        let rules = match rule {
            "off" => vec![false],
            "on" => vec![true],
            "both" => vec![false, true],
            other => anyhow::bail!("--deadlock {other:?}: off, on or both"),
        };
        let certificates = match certificate {
            "both" => Certificate::ALL.to_vec(),
            c => vec![Certificate::parse(c)
                .with_context(|| format!("--certificate {c:?}: connctl, robotarium or both"))?],
        };
        Ok(Self {
            families,
            robots,
            sizes: sizes.to_vec(),
            seeds,
            rules,
            certificates,
        })
    }

    /// Every case, in job order; cases that cannot run (unicycles on the
    /// sphere, double integrators in the connectivity family, the peer with
    /// a deadlock rule, in 3-D or for double integrators) are left out.
    pub fn cases(&self) -> Vec<Case> {
        let mut out = Vec::new();
        for &family in &self.families {
            for &robot in &self.robots {
                for &n in &self.sizes {
                    for &certificate in &self.certificates {
                        for &deadlock in &self.rules {
                            if !runs(family, robot, certificate, deadlock) {
                                continue;
                            }
                            out.extend(self.seeds.iter().map(|&seed| Case {
                                family,
                                robot,
                                n,
                                seed,
                                deadlock,
                                certificate,
                            }));
                        }
                    }
                }
            }
        }
        out
    }
}

/// Whether the family has a version for the robot under the certificate.
fn runs(family: Family, robot: Robot, certificate: Certificate, deadlock: bool) -> bool {
    let peer = certificate == Certificate::Robotarium;
    !matches!(
        (family, robot),
        (Family::Antipodal { dim: 3 }, Robot::Unicycle)
            | (Family::Connectivity, Robot::DoubleIntegrator)
    ) && !(peer && (deadlock || family.dim() == 3 || robot == Robot::DoubleIntegrator))
}

/// Runs the plan's shard on all cores and writes one row per run to `out`.
pub fn run(plan: &Plan, shard: Shard, out: &Path) -> anyhow::Result<i32> {
    let jobs: Vec<Case> = plan
        .cases()
        .into_iter()
        .enumerate()
        .filter(|(j, _)| j % shard.count == shard.index)
        .map(|(_, c)| c)
        .collect();
    let rows: Mutex<Vec<Option<Vec<String>>>> = Mutex::new(vec![None; jobs.len()]);
    let next = AtomicUsize::new(0);
    let failure: Mutex<Option<String>> = Mutex::new(None);
    let done = AtomicUsize::new(0);
    let workers = std::thread::available_parallelism().map_or(2, |n| n.get());
    let quiet = !std::io::IsTerminal::is_terminal(&std::io::stderr());
    std::thread::scope(|scope| {
        for _ in 0..workers {
            scope.spawn(|| loop {
                let j = next.fetch_add(1, Ordering::Relaxed);
                if j >= jobs.len() {
                    return;
                }
                let c = &jobs[j];
                match c.run(&Deadline::never()) {
                    Ok(e) => {
                        let row = table::row(c, &e);
                        rows.lock().expect("no panics")[j] = Some(row);
                    }
                    Err(e) => {
                        *failure.lock().expect("no panics") = Some(format!(
                            "{}/{}/{}/seed {}: {e}",
                            c.family.name(),
                            c.robot.name(),
                            c.n,
                            c.seed
                        ));
                        next.store(jobs.len(), Ordering::Relaxed);
                    }
                }
                let k = done.fetch_add(1, Ordering::Relaxed) + 1;
                if !quiet && (k % 50 == 0 || k == jobs.len()) {
                    eprint!("\rbenchmark: {k}/{} runs", jobs.len());
                }
            });
        }
    });
    if let Some(f) = failure.into_inner().expect("no panics") {
        anyhow::bail!(f);
    }
    let mut w =
        csv::Writer::from_path(out).with_context(|| format!("writing {}", out.display()))?;
    w.write_record(table::COLUMNS)?;
    for row in rows.into_inner().expect("no panics").into_iter().flatten() {
        w.write_record(&row)?;
    }
    w.flush()?;
    eprintln!(
        "\nbenchmark: {} runs (shard {}/{}) written to {}",
        jobs.len(),
        shard.index,
        shard.count,
        out.display()
    );
    Ok(0)
}

/// Reads the shards' rows, writes `benchmark.md` (the table) and the
/// figures into `dir`, and prints the table.
pub fn report(inputs: &[PathBuf], dir: &Path) -> anyhow::Result<i32> {
    let mut rows = Vec::new();
    for path in inputs {
        let mut r =
            csv::Reader::from_path(path).with_context(|| format!("reading {}", path.display()))?;
        let header: Vec<String> = r.headers()?.iter().map(str::to_string).collect();
        anyhow::ensure!(
            header == table::COLUMNS,
            "{}: not a benchmark table (its header is {header:?})",
            path.display()
        );
        for rec in r.records() {
            rows.push(rec?.iter().map(str::to_string).collect::<Vec<_>>());
        }
    }
    let groups = table::summarise(&rows).map_err(|e| anyhow::anyhow!(e))?;
    std::fs::create_dir_all(dir).with_context(|| format!("creating {}", dir.display()))?;
    let md = table::markdown(&groups);
    std::fs::write(dir.join("benchmark.md"), &md)?;
    type Lines = Vec<(String, Vec<(f64, f64)>)>;
    let mut step: Lines = Vec::new();
    let mut rates: [Lines; 3] = Default::default();
    for ((family, robot, n, certificate, rule), s) in &groups {
        let label = format!(
            "{family} / {robot}{}{}",
            if certificate == "connctl" {
                String::new()
            } else {
                format!(" / {certificate}")
            },
            if *rule { " / keep right" } else { "" }
        );
        let at = |lines: &mut Lines, y: f64| match lines.iter_mut().find(|(l, _)| *l == label) {
            Some((_, pts)) => pts.push((*n as f64, y)),
            None => lines.push((label.clone(), vec![(*n as f64, y)])),
        };
        at(&mut step, s.step_us / 1e3);
        for (k, r) in [s.safe, s.reached, s.deadlocked].iter().enumerate() {
            at(&mut rates[k], 100.0 * r.k as f64 / r.n.max(1) as f64);
        }
    }
    std::fs::write(
        dir.join("step_time.svg"),
        crate::plot::series(
            "Wall time per control step against team size",
            "ms per step (x: agents)",
            &step,
        ),
    )?;
    for (k, name) in ["safe", "reached", "deadlocked"].iter().enumerate() {
        std::fs::write(
            dir.join(format!("{name}_rate.svg")),
            crate::plot::series(
                &format!("Runs {name} (%) against team size"),
                &format!("% {name} (x: agents)"),
                &rates[k],
            ),
        )?;
    }
    print!("{md}");
    Ok(0)
}
