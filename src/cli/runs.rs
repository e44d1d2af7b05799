//! `connctl simulate` and `connctl compare`: scenario runs from the command
//! line, with a progress bar on a terminal (quiet otherwise) and no time
//! budget (offline runs may be long).

use std::io::IsTerminal;
use std::path::PathBuf;

use indicatif::{ProgressBar, ProgressStyle};

use super::io::{one_shot, to_json, write};
use crate::app::decode::parse;
use crate::app::scenario_wire::{ending_name, ScenarioWire};
use crate::app::simulate::{
    compare_answer, compare_plots, compare_runs, simulate_with_progress, CompareRequest,
    SimulateRequest,
};
use crate::app::ServiceError;
use crate::config::Config;
use crate::control::laws::LawSpec;
use crate::deadline::Deadline;

fn bar(total: u64, what: &str) -> ProgressBar {
    if !std::io::stderr().is_terminal() {
        return ProgressBar::hidden();
    }
    let pb = ProgressBar::new(total);
    pb.set_style(
        ProgressStyle::with_template("{msg:>24} [{bar:40}] {pos}/{len} periods ({eta})")
            .expect("a valid template")
            .progress_chars("=> "),
    );
    pb.set_message(what.to_string());
    pb
}

fn scenario(body: &[u8]) -> Result<ScenarioWire, ServiceError> {
    parse(body)
}

/// A law given on the command line: a JSON object, or a kind name.
fn law_arg(s: &str) -> Result<LawSpec, ServiceError> {
    if s.trim_start().starts_with('{') {
        parse(s.as_bytes())
    } else {
        let name = serde_json::Value::String(s.trim().to_string());
        serde_json::from_value(name).map_err(|e| ServiceError::invalid("/law", e.to_string()))
    }
}

pub fn simulate(
    config: &Config,
    file: &PathBuf,
    law: Option<String>,
    out: Option<PathBuf>,
    plot: Option<PathBuf>,
    sample_every: Option<usize>,
) -> anyhow::Result<i32> {
    one_shot(file, |body| {
        let req = SimulateRequest {
            scenario: scenario(body)?,
            law: law.as_deref().map(law_arg).transpose()?,
            sample_every,
            plot: plot.is_some(),
        };
        let mut pb: Option<ProgressBar> = None;
        let res = simulate_with_progress(config, req, &Deadline::never(), |k, total| {
            pb.get_or_insert_with(|| bar(total as u64, "simulating"))
                .set_position(k as u64 + 1);
        })?;
        if let Some(pb) = pb {
            pb.finish_and_clear();
        }
        if let (Some(path), Some(svg)) = (&plot, &res.plot) {
            write(path, svg)?;
        }
        let json = to_json(&res)?;
        match &out {
            Some(path) => {
                write(path, &json)?;
                Ok(format!(
                    "{}: {} after {} periods; wrote {}",
                    res.run.law,
                    res.run.ending,
                    res.run.periods,
                    path.display()
                ))
            }
            None => Ok(json),
        }
    })
}

fn cell(v: Option<f64>) -> String {
    v.map_or("-".into(), |x| format!("{x:.4}"))
}

pub fn compare(
    config: &Config,
    file: &PathBuf,
    laws: Vec<String>,
    plot: Option<PathBuf>,
    out: Option<PathBuf>,
) -> anyhow::Result<i32> {
    one_shot(file, |body| {
        let req = CompareRequest {
            scenario: scenario(body)?,
            laws: laws.iter().map(|l| law_arg(l)).collect::<Result<_, _>>()?,
            plot: plot.is_some(),
            sample_every: None,
            trajectories: false,
        };
        let count = req.laws.len() as u64;
        let mut pb: Option<ProgressBar> = None;
        let (sc, names, outs, _) =
            compare_runs(config, req, &Deadline::never(), |k, step, total| {
                let pb = pb.get_or_insert_with(|| bar(total as u64 * count, "comparing"));
                pb.set_message(format!("law {}/{count}", k + 1));
                pb.set_position(k as u64 * total as u64 + step as u64 + 1);
            })?;
        if let Some(pb) = pb {
            pb.finish_and_clear();
        }
        if let Some(dir) = &plot {
            std::fs::create_dir_all(dir)
                .map_err(|e| ServiceError::Internal(format!("{}: {e}", dir.display())))?;
            let p = compare_plots(&sc, &names, &outs);
            write(&dir.join("trajectories.svg"), &p.trajectories)?;
            write(&dir.join("lambda2.svg"), &p.lambda2)?;
            write(&dir.join("min_distance.svg"), &p.min_distance)?;
        }
        if let Some(path) = &out {
            let res = compare_answer(&sc, &names, &outs, None);
            write(path, &to_json(&res)?)?;
        }
        let mut table = format!(
            "{:<24} {:>10} {:>10} {:>8} {:>9} {:>9} {:>10} {:>11} {:>9}\n",
            "law",
            "ending",
            "lambda2min",
            "breaks",
            "t_disc(s)",
            "min_dist",
            "collisions",
            "invasive",
            "effort"
        );
        for (n, o) in names.iter().zip(&outs) {
            let m = &o.metrics;
            table.push_str(&format!(
                "{:<24} {:>10} {:>10} {:>8} {:>9.2} {:>9.4} {:>10} {:>11} {:>9.3}\n",
                n,
                ending_name(&o.ending),
                cell(Some(m.lambda2_min)),
                m.link_breaks,
                m.time_disconnected,
                m.min_pairwise_distance,
                m.collisions,
                cell(m.invasiveness),
                m.control_effort,
            ));
        }
        Ok(table.trim_end().to_string())
    })
}
