//! The benchmark's tables: one row per run in CSV (so shards join by
//! concatenation), and per (family, robot, n, certificate, deadlock rule)
//! the rates with their 95 % Wilson score intervals, the means of the
//! rest, and the median wall time per step.

use std::collections::BTreeMap;

use super::{Case, Episode};

/// The columns of a run's row, in order.
pub const COLUMNS: [&str; 20] = [
    "family",
    "robot",
    "n",
    "seed",
    "deadlock_rule",
    "safe",
    "pair_margin",
    "obstacle_margin",
    "reached",
    "time_to_goal",
    "deadlocked",
    "deadlock_time",
    "effort",
    "lambda2_min",
    "lambda2_bound",
    "lambda2_kept",
    "relaxed_rate",
    "step_us",
    "ending",
    "certificate",
];

/// A run's row: the case, then the episode's scores (empty for none).
pub fn row(c: &Case, e: &Episode) -> Vec<String> {
    let opt = |x: Option<f64>| x.map_or(String::new(), |v| format!("{v:.6e}"));
    vec![
        c.family.name(),
        c.robot.name().into(),
        c.n.to_string(),
        c.seed.to_string(),
        c.deadlock.to_string(),
        e.safe.to_string(),
        format!("{:.6e}", e.pair_margin),
        opt(e.obstacle_margin),
        e.reached.to_string(),
        opt(e.time_to_goal),
        e.deadlocked.to_string(),
        opt(e.deadlock_time),
        format!("{:.6e}", e.effort),
        format!("{:.6e}", e.lambda2_min),
        opt(e.lambda2_bound),
        e.lambda2_kept.map_or(String::new(), |k| k.to_string()),
        format!("{:.6e}", e.relaxed_rate),
        format!("{:.1}", e.step_us),
        e.ending.clone(),
        c.certificate.name().into(),
    ]
}

/// The 95 % Wilson score interval of `k` successes in `n` trials.
pub fn wilson(k: usize, n: usize) -> (f64, f64) {
    if n == 0 {
        return (0.0, 1.0);
    }
    let z = 1.959_963_984_540_054_f64;
    let (n, p) = (n as f64, k as f64 / n as f64);
    let centre = (p + z * z / (2.0 * n)) / (1.0 + z * z / n);
    let half = z / (1.0 + z * z / n) * (p * (1.0 - p) / n + z * z / (4.0 * n * n)).sqrt();
    ((centre - half).max(0.0), (centre + half).min(1.0))
}

/// A rate: successes of trials.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Rate {
    /// Successes.
    pub k: usize,
    /// Trials.
    pub n: usize,
}

impl Rate {
    fn add(&mut self, yes: bool) {
        self.n += 1;
        self.k += usize::from(yes);
    }

    /// "97.1 % [96.8, 97.4]", or "–" without trials.
    pub fn cell(&self) -> String {
        if self.n == 0 {
            return "–".into();
        }
        let (lo, hi) = wilson(self.k, self.n);
        format!(
            "{:.1} % [{:.1}, {:.1}]",
            100.0 * self.k as f64 / self.n as f64,
            100.0 * lo,
            100.0 * hi
        )
    }
}

/// One group's summary.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Summary {
    /// Runs.
    pub runs: usize,
    /// Safe runs.
    pub safe: Rate,
    /// Runs that reached.
    pub reached: Rate,
    /// Deadlocked runs.
    pub deadlocked: Rate,
    /// Runs that kept lambda_2 (connectivity family).
    pub lambda2_kept: Rate,
    /// Median over runs of the smallest lambda_2 over its bound.
    pub lambda2_ratio: Option<f64>,
    /// Mean time to goal over the runs that reached (s).
    pub time_to_goal: Option<f64>,
    /// Mean control effort.
    pub effort: f64,
    /// Mean fraction of infeasible QPs.
    pub relaxed_rate: f64,
    /// Median wall time per step (us).
    pub step_us: f64,
    /// Runs that stopped before their horizon (a solver failure).
    pub stopped: usize,
}

/// The group key: family, robot, n, certificate, deadlock rule.
pub type Key = (String, String, usize, String, bool);

/// Summaries by group from the runs' rows (the CSV's records, header
/// stripped); a row that does not parse is an error naming its line.
pub fn summarise(rows: &[Vec<String>]) -> Result<BTreeMap<Key, Summary>, String> {
    // Per group: the summary, and the times to goal, step times and
    // lambda_2 ratios whose mean or median it takes at the end.
    type Samples = (Summary, Vec<f64>, Vec<f64>, Vec<f64>);
    let mut acc: BTreeMap<Key, Samples> = BTreeMap::new();
    for (line, r) in rows.iter().enumerate() {
        let bad = |what: &str| format!("row {}: {what}", line + 1);
        if r.len() != COLUMNS.len() {
            return Err(bad(&format!(
                "{} fields, expected {}",
                r.len(),
                COLUMNS.len()
            )));
        }
        let flag = |k: usize| match r[k].as_str() {
            "true" => Ok(true),
            "false" => Ok(false),
            other => Err(bad(&format!("{} is {other:?}", COLUMNS[k]))),
        };
        let num = |k: usize| {
            r[k].parse::<f64>()
                .map_err(|_| bad(&format!("{} is {:?}", COLUMNS[k], r[k])))
        };
        let n: usize = r[2].parse().map_err(|_| bad("n"))?;
        let key = (r[0].clone(), r[1].clone(), n, r[19].clone(), flag(4)?);
        let (s, times, steps, ratios) = acc.entry(key).or_default();
        s.runs += 1;
        s.safe.add(flag(5)?);
        s.reached.add(flag(8)?);
        if !r[9].is_empty() {
            times.push(num(9)?);
        }
        s.deadlocked.add(flag(10)?);
        s.effort += num(12)?;
        if !r[14].is_empty() {
            ratios.push(num(13)? / num(14)?);
        }
        if !r[15].is_empty() {
            s.lambda2_kept.add(flag(15)?);
        }
        s.relaxed_rate += num(16)?;
        steps.push(num(17)?);
        if r[18] != "completed" {
            s.stopped += 1;
        }
    }
    Ok(acc
        .into_iter()
        .map(|(k, (mut s, times, mut steps, mut ratios))| {
            let runs = s.runs as f64;
            s.effort /= runs;
            s.relaxed_rate /= runs;
            s.time_to_goal =
                (!times.is_empty()).then(|| times.iter().sum::<f64>() / times.len() as f64);
            steps.sort_by(f64::total_cmp);
            s.step_us = steps[steps.len() / 2];
            ratios.sort_by(f64::total_cmp);
            s.lambda2_ratio = ratios.get(ratios.len() / 2).copied();
            (k, s)
        })
        .collect())
}

/// The summaries as a markdown table.
pub fn markdown(groups: &BTreeMap<Key, Summary>) -> String {
    let mut out = String::from(
        "| family | robot | n | certificate | runs | safe | reached | deadlocked | lambda_2 kept (min / bound) | relaxed QPs | time to goal (s) | effort | step (ms) |\n\
         | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |\n",
    );
    for ((family, robot, n, certificate, rule), s) in groups {
        out.push_str(&format!(
            "| {family} | {robot} | {n} | {} | {}{} | {} | {} | {} | {} | {:.2} % | {} | {:.3} | {:.3} |\n",
            match (certificate.as_str(), rule) {
                ("connctl", false) => "connctl".to_string(),
                ("connctl", true) => "connctl, keep right".to_string(),
                ("robotarium", _) => "Robotarium (peer)".to_string(),
                (other, _) => other.to_string(),
            },
            s.runs,
            if s.stopped > 0 {
                format!(" ({} stopped)", s.stopped)
            } else {
                String::new()
            },
            s.safe.cell(),
            s.reached.cell(),
            s.deadlocked.cell(),
            match s.lambda2_ratio {
                Some(r) => format!("{} ({r:.3})", s.lambda2_kept.cell()),
                None => s.lambda2_kept.cell(),
            },
            100.0 * s.relaxed_rate,
            s.time_to_goal.map_or("–".into(), |t| format!("{t:.1}")),
            s.effort,
            s.step_us / 1e3,
        ));
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn wilson_matches_its_closed_form_at_known_points() {
        // 0 of 10: [0, z^2 / (n + z^2)] = [0, 0.2775].
        let (lo, hi) = wilson(0, 10);
        assert_eq!(lo, 0.0);
        let z2 = 1.959_963_984_540_054_f64.powi(2);
        assert!((hi - z2 / (10.0 + z2)).abs() < 1e-12, "{hi}");
        // 50 of 100: symmetric about 0.5, half-width z sqrt(0.25 / n + z^2 / 4n^2) / (1 + z^2 / n).
        let (lo, hi) = wilson(50, 100);
        assert!((lo + hi - 1.0).abs() < 1e-12);
        let half =
            1.959_963_984_540_054 * (0.25 / 100.0 + z2 / 40000.0).sqrt() / (1.0 + z2 / 100.0);
        assert!((hi - 0.5 - half).abs() < 1e-12, "{hi}");
        // 10 of 10 mirrors 0 of 10.
        let (lo10, hi10) = wilson(10, 10);
        assert!((lo10 - (1.0 - z2 / (10.0 + z2))).abs() < 1e-12 && (hi10 - 1.0).abs() < 1e-12);
    }

    fn episode(safe: bool, reached: bool, deadlocked: bool, step_us: f64) -> Episode {
        Episode {
            safe,
            pair_margin: 0.01,
            obstacle_margin: None,
            reached,
            time_to_goal: reached.then_some(10.0),
            deadlocked,
            deadlock_time: deadlocked.then_some(5.0),
            effort: 2.0,
            lambda2_min: 0.3,
            lambda2_bound: None,
            lambda2_kept: None,
            relaxed_rate: 0.0,
            step_us,
            steps: 100,
            ending: "completed".into(),
        }
    }

    #[test]
    fn rows_round_trip_into_their_groups_rates() {
        let rows: Vec<Vec<String>> = [
            (true, true, false, 100.0),
            (true, false, true, 300.0),
            (false, false, true, 200.0),
        ]
        .iter()
        .enumerate()
        .map(|(k, &(s, r, d, t))| {
            let case = Case {
                family: super::super::Family::Doorway,
                robot: super::super::Robot::Unicycle,
                n: 8,
                seed: k as u64,
                deadlock: false,
                certificate: super::super::Certificate::Robotarium,
            };
            row(&case, &episode(s, r, d, t))
        })
        .collect();
        let g = summarise(&rows).unwrap();
        let s = &g[&(
            "doorway".into(),
            "unicycle".into(),
            8,
            "robotarium".into(),
            false,
        )];
        assert_eq!(
            (s.runs, s.safe.k, s.reached.k, s.deadlocked.k),
            (3, 2, 1, 2)
        );
        assert_eq!(s.step_us, 200.0);
        assert_eq!(s.time_to_goal, Some(10.0));
        assert_eq!(s.lambda2_kept.n, 0);
        let mut broken = rows[0].clone();
        broken[5] = "yes".into();
        assert!(summarise(&[broken]).unwrap_err().contains("safe"));
    }
}
