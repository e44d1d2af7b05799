//! The `connctl` command line: `serve`, and one-shot commands that print
//! exactly the JSON the matching endpoint returns.

mod benchmark;
mod io;
mod runs;
pub mod sweep;

use std::path::PathBuf;

use clap::{Parser, Subcommand};

use crate::api;
use crate::app::{graph, rigidity, run_json, UseCase};
use crate::config::Config;
use crate::deadline::Deadline;
use io::one_shot;

#[derive(Debug, Parser)]
#[command(
    name = "connctl",
    version,
    about = "Multi-robot connectivity control service"
)]
/// Multi-robot connectivity control service.
pub struct Cli {
    /// What to do.
    #[command(subcommand)]
    pub command: Command,
}

/// The subcommands.
#[derive(Debug, Subcommand)]
pub enum Command {
    /// Run the HTTP service.
    Serve {
        /// Listen address; `127.0.0.1:0` picks a free port and logs it.
        #[arg(long, env = "CONNCTL_BIND")]
        bind: Option<std::net::SocketAddr>,
        /// Serve a non-loopback address without tokens (anyone reaching it
        /// can command the robots).
        #[arg(long)]
        insecure: bool,
        /// Another `Host` name to answer (repeatable); a loopback bind
        /// answers only `localhost`, its loopback addresses and these.
        #[arg(long = "allowed-host")]
        allowed_host: Vec<String>,
    },
    /// Print the spectrum of the graph in FILE (`-` for stdin), as POST /v1/graph/spectrum.
    Spectrum {
        /// The graph document (`-` for stdin).
        file: PathBuf,
    },
    /// Print the rigidity analysis of the framework in FILE, as POST /v1/graph/rigidity.
    Rigidity {
        /// The framework document (`-` for stdin).
        file: PathBuf,
    },
    /// Print the matrices of the graph in FILE (`-` for stdin), as POST /v1/graph/laplacian.
    Laplacian {
        /// The graph document (`-` for stdin).
        file: PathBuf,
    },
    /// Run the scenario in FILE; print (or write) the POST /v1/simulate answer.
    Simulate {
        /// The scenario document (`-` for stdin).
        file: PathBuf,
        /// A law kind or a JSON law object, instead of the scenario's own.
        #[arg(long)]
        law: Option<String>,
        /// Write the JSON result here instead of stdout.
        #[arg(long)]
        out: Option<PathBuf>,
        /// Write the trajectory plot (SVG) here.
        #[arg(long)]
        plot: Option<PathBuf>,
        /// Keep every k-th period in the trajectory.
        #[arg(long)]
        sample_every: Option<usize>,
    },
    /// Run a scenario family (its `random` initial seeded 1..N) under several
    /// laws on all cores; one CSV row per run with every metric.
    Sweep {
        /// The scenario document (its `initial` must be `random`).
        file: PathBuf,
        /// Comma-separated law kinds.
        #[arg(long, value_delimiter = ',', required = true)]
        laws: Vec<String>,
        /// Seeds: `a..b` (inclusive), `a`, or `a,b,c`.
        #[arg(long)]
        seeds: String,
        /// Where the rows go, and which shard of the jobs runs.
        #[command(flatten)]
        split: Split,
        /// Send the runs to these connctl servers (comma-separated URLs)
        /// instead of running them here.
        #[arg(long, value_delimiter = ',')]
        servers: Vec<String>,
    },
    /// The seeded benchmark (`docs/benchmark.md`): families x robots x team
    /// sizes x seeds, with the filter's deadlock rule off, on or both, on
    /// all cores; one CSV row per run.
    Benchmark {
        /// Families (comma-separated, or `all`): antipodal_circle,
        /// antipodal_sphere, crossing, obstacle_field[_DENSITY], corridor,
        /// doorway, connectivity.
        #[arg(long, value_delimiter = ',', default_value = "all")]
        families: Vec<String>,
        /// Robots (comma-separated, or `all`): single_integrator, unicycle,
        /// double_integrator.
        #[arg(long, value_delimiter = ',', default_value = "all")]
        robots: Vec<String>,
        /// Team sizes (comma-separated).
        #[arg(long, value_delimiter = ',', default_value = "8,16,32,64")]
        sizes: Vec<usize>,
        /// Seeds: `a..b` (inclusive), `a`, or `a,b,c`.
        #[arg(long)]
        seeds: String,
        /// The deadlock rule: off, on or both.
        #[arg(long, default_value = "both")]
        deadlock: String,
        /// The certificate: connctl, robotarium (the peer: the Robotarium's
        /// own, as the drop-in spells it) or both.
        #[arg(long, default_value = "connctl")]
        certificate: String,
        /// Where the rows go, and which shard of the jobs runs.
        #[command(flatten)]
        split: Split,
    },
    /// The benchmark's table and figures from its runs' CSV files (any
    /// shards, any order): writes benchmark.md and SVGs into `--dir`.
    BenchmarkReport {
        /// Where the table and figures go.
        #[arg(long)]
        dir: PathBuf,
        /// The runs' tables.
        #[arg(required = true)]
        inputs: Vec<PathBuf>,
    },
    /// Mean and spread of every metric per law in a sweep table; with
    /// `--plot` a figure of one metric.
    SweepSummary {
        /// The sweep table (CSV).
        table: PathBuf,
        /// Write an SVG of `--metric` per law here.
        #[arg(long)]
        plot: Option<PathBuf>,
        /// The metric to draw.
        #[arg(long)]
        metric: Option<String>,
    },
    /// Join sweep shards' tables into one, in job order: `--out ALL.csv
    /// SHARD.csv...` (the older `ALL.csv SHARD.csv...` still works while
    /// ALL.csv does not exist yet).
    SweepMerge {
        /// The joined table.
        #[arg(long)]
        out: Option<PathBuf>,
        /// The shards' tables.
        #[arg(required = true)]
        inputs: Vec<PathBuf>,
    },
    /// Run the scenario in FILE under several laws; print the comparison table.
    Compare {
        /// The scenario document (`-` for stdin).
        file: PathBuf,
        /// Comma-separated law kinds (defaults), e.g. `lambda2_barrier,edge_tension,hybrid_links`.
        #[arg(long, value_delimiter = ',', required = true)]
        laws: Vec<String>,
        /// Write trajectories.svg, lambda2.svg and min_distance.svg into this directory.
        #[arg(long)]
        plot: Option<PathBuf>,
        /// Write the JSON result (as POST /v1/compare) here.
        #[arg(long)]
        out: Option<PathBuf>,
    },
}

/// Runs the CLI; returns the process exit code.
pub fn run(cli: Cli) -> anyhow::Result<i32> {
    let mut config = Config::from_env()?;
    match cli.command {
        Command::Serve {
            bind,
            insecure,
            allowed_host,
        } => {
            if let Some(b) = bind {
                config.bind = b;
            }
            config.allowed_hosts.extend(allowed_host);
            config.check_exposure(insecure)?;
            let rt = tokio::runtime::Builder::new_multi_thread()
                .enable_all()
                .build()?;
            let served = rt.block_on(async move {
                let listener = tokio::net::TcpListener::bind(config.bind).await?;
                api::serve(listener, config, api::shutdown_signal()).await
            });
            // Blocking threads still computing for abandoned requests must
            // not hold the process: dropping the runtime would wait for them.
            rt.shutdown_background();
            served?;
            Ok(0)
        }
        Command::Spectrum { file } => endpoint::<graph::Spectrum>(&config, &file),
        Command::Rigidity { file } => endpoint::<rigidity::Rigidity>(&config, &file),
        Command::Laplacian { file } => endpoint::<graph::Laplacian>(&config, &file),
        Command::Simulate {
            file,
            law,
            out,
            plot,
            sample_every,
        } => runs::simulate(&config, &file, law, out, plot, sample_every),
        Command::Compare {
            file,
            laws,
            plot,
            out,
        } => runs::compare(&config, &file, laws, plot, out),
        Command::Sweep {
            file,
            laws,
            seeds,
            split,
            servers,
        } => sweep::run(
            &config,
            &file,
            &laws,
            &sweep::seeds(&seeds)?,
            split.shard()?,
            &servers,
            &split.out,
        ),
        Command::Benchmark {
            families,
            robots,
            sizes,
            seeds,
            deadlock,
            certificate,
            split,
        } => {
            let plan = benchmark::Plan::parse(
                &families,
                &robots,
                &sizes,
                sweep::seeds(&seeds)?,
                &deadlock,
                &certificate,
            )?;
            benchmark::run(&plan, split.shard()?, &split.out)
        }
        Command::BenchmarkReport { dir, inputs } => benchmark::report(&inputs, &dir),
        Command::SweepMerge { out, inputs } => {
            let (out, inputs) = merge_output(out, inputs)?;
            sweep::merge(&out, &inputs)
        }
        Command::SweepSummary {
            table,
            plot,
            metric,
        } => sweep::summary(&table, plot.as_deref(), metric.as_deref()),
    }
}

/// A table's path and the shard of a job list that writes it.
#[derive(clap::Args, Debug)]
pub struct Split {
    /// The CSV table to write.
    #[arg(long)]
    out: PathBuf,
    /// Run shard i of N (0-based), `i/N`.
    #[arg(long)]
    shard: Option<String>,
    /// Run the shard a batch engine names (JOB_COMPLETION_INDEX or
    /// SLURM_ARRAY_TASK_ID) out of this many.
    #[arg(long)]
    shards: Option<usize>,
}

impl Split {
    fn shard(&self) -> anyhow::Result<sweep::Shard> {
        sweep::Shard::resolve(self.shard.as_deref(), self.shards)
    }
}

/// The output of `sweep-merge` and its inputs: `--out`, or the older first
/// positional path. That one is taken only when it does not exist yet, so
/// `sweep-merge a.csv b.csv` without `--out` never overwrites shard a.
fn merge_output(
    out: Option<PathBuf>,
    mut inputs: Vec<PathBuf>,
) -> anyhow::Result<(PathBuf, Vec<PathBuf>)> {
    if let Some(out) = out {
        return Ok((out, inputs));
    }
    if inputs.len() < 2 || inputs[0].exists() {
        anyhow::bail!(
            "give the joined table with --out: connctl sweep-merge --out ALL.csv SHARD.csv..."
        );
    }
    let out = inputs.remove(0);
    eprintln!(
        "note: the output as the first argument is the older spelling; use --out {}",
        out.display()
    );
    Ok((out, inputs))
}

/// Prints what the endpoint of use case `U` answers for the document in FILE.
fn endpoint<U: UseCase>(config: &Config, file: &PathBuf) -> anyhow::Result<i32> {
    one_shot(file, |body| {
        let deadline = Deadline::after(config.request_timeout);
        io::to_json(&run_json::<U>(config, body, &deadline)?)
    })
}
