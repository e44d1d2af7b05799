//! Decentralized filters (`docs/dynamics.md` §3): one small QP per agent over its
//! own inputs, from any model's centralized program.
//!
//! Agent i keeps every row that touches its columns, restricted to them, with
//! its share of the right side: w_i / sum_{j in row} w_j of b (w = 1 splits
//! a pair in halves, as Borrmann et al.; w = a_max splits a braking row by
//! the agents' braking authority, as Wang et al.). Rows of one agent
//! (obstacles, walls, actuators, speed) stay whole. The lambda_2 row, a
//! global one, is split the same way among all agents.
//!
//! Kept: when every agent meets its part, the parts add up to every row, so
//! each barrier condition holds and the safe set stays invariant (same
//! parameters, synchronous states). Given up: optimality (a fixed split
//! ignores who can yield), joint feasibility (an agent pinned to a wall
//! cannot take its half; its QP is relaxed and reported in its status), and
//! any cover for agents that do not run the filter.

use std::time::Instant;

use serde::Deserialize;

use super::barrier_qp::{self as qp, Answer, Ball, Constraint, Key, Program};
use super::{Settings, SolveStatus};
use crate::deadline::Deadline;

/// Who solves the filter.
#[derive(
    Debug, Clone, Copy, PartialEq, Eq, Default, Deserialize, serde::Serialize, schemars::JsonSchema,
)]
#[serde(rename_all = "snake_case")]
pub enum Mode {
    /// One QP for the team.
    #[default]
    Centralized,
    /// One QP per agent over its own inputs (this module).
    Decentralized,
}

/// Solves `p` as `mode` says: the answer and, decentralized, each agent's
/// status. `warm` seeds the centralized active set (the parts are small).
pub fn solve_as<L: Copy + Eq + std::hash::Hash + Send + Sync>(
    p: &Program<L>,
    warm: &[Key<L>],
    mode: Mode,
    width: usize,
    weights: &[f64],
    settings: &Settings,
    deadline: &Deadline,
) -> (Answer<L>, Option<Vec<SolveStatus>>) {
    match mode {
        Mode::Centralized => (qp::solve_from(p, warm, settings, deadline), None),
        Mode::Decentralized => {
            let (a, s) = solve(p, width, weights, settings, deadline);
            (a, Some(s))
        }
    }
}

/// Which rows touch each agent's columns (one pass over the program).
struct Index {
    barriers: Vec<Vec<usize>>,
    limits: Vec<Vec<usize>>,
    balls: Vec<Vec<usize>>,
}

impl Index {
    fn of<L>(p: &Program<L>, agents: usize, width: usize) -> Self {
        let rows = |rows: &[Constraint<L>]| {
            let mut by = vec![Vec::new(); agents];
            for (k, row) in rows.iter().enumerate() {
                let mut last = usize::MAX;
                for &(c, _) in &row.a {
                    let i = c / width;
                    if i != last && by[i].last().is_none_or(|&r| r != k) {
                        by[i].push(k);
                    }
                    last = i;
                }
            }
            by
        };
        let mut balls = vec![Vec::new(); agents];
        for (k, b) in p.balls.iter().enumerate() {
            balls[b.first / width].push(k);
        }
        Self {
            barriers: rows(&p.barriers),
            limits: rows(&p.limits),
            balls,
        }
    }
}

/// Agent `i`'s program: its `width` columns, its rows and its share of each.
fn part<L: Copy>(
    p: &Program<L>,
    index: &Index,
    i: usize,
    width: usize,
    weights: &[f64],
) -> Program<L> {
    let own = i * width..(i + 1) * width;
    let local = |rows: &[Constraint<L>], which: &[usize], share: bool| -> Vec<Constraint<L>> {
        which
            .iter()
            .map(|&k| {
                let row = &rows[k];
                let a: Vec<(usize, f64)> = row
                    .a
                    .iter()
                    .filter(|(c, _)| own.contains(c))
                    .map(|&(c, v)| (c - own.start, v))
                    .collect();
                let b = if share {
                    let mut agents: Vec<usize> = row.a.iter().map(|(c, _)| c / width).collect();
                    agents.sort_unstable();
                    agents.dedup();
                    let total: f64 = agents.iter().map(|&j| weights[j]).sum();
                    if total > 0.0 {
                        row.b * weights[i] / total
                    } else {
                        row.b
                    }
                } else {
                    row.b
                };
                Constraint {
                    label: row.label,
                    a,
                    b,
                }
            })
            .collect()
    };
    Program {
        weights: p.weights[own.clone()].to_vec(),
        target: p.target[own.clone()].to_vec(),
        barriers: local(&p.barriers, &index.barriers[i], true),
        limits: local(&p.limits, &index.limits[i], false),
        balls: index.balls[i]
            .iter()
            .map(|&k| Ball {
                first: p.balls[k].first - own.start,
                ..p.balls[k]
            })
            .collect(),
    }
}

/// One agent's program: exactly by enumeration when it is small and
/// feasible (most are), else by clarabel with the relaxation.
fn solve_part<L: Copy + Eq + std::hash::Hash>(
    p: &Program<L>,
    settings: &Settings,
    deadline: &Deadline,
) -> Answer<L> {
    let start = Instant::now();
    if let Some((x, active)) = super::tiny_qp::solve(p) {
        let objective = x
            .iter()
            .zip(&p.target)
            .map(|(a, b)| (a - b).powi(2))
            .sum::<f64>()
            / 2.0;
        return Answer {
            x: Some(x),
            info: super::RunInfo {
                status: SolveStatus::Solved,
                iterations: 0,
                solve_time: start.elapsed(),
                objective,
                objective_dual: objective,
                solver: super::Solver::Enumeration,
            },
            multipliers: Vec::new(),
            active,
            slacks: Vec::new(),
        };
    }
    qp::solve(p, settings, deadline)
}

/// An agent whose part the deadline left unsolved.
fn out_of_time<L>() -> Answer<L> {
    let mut info = super::RunInfo::not_started();
    info.status = SolveStatus::MaxTime;
    Answer {
        x: None,
        info,
        multipliers: Vec::new(),
        active: Vec::new(),
        slacks: Vec::new(),
    }
}

/// How bad a status is, for reporting the team's worst.
fn rank(s: SolveStatus) -> u8 {
    match s {
        SolveStatus::Solved => 0,
        SolveStatus::SolvedInaccurate => 1,
        SolveStatus::InfeasibleRelaxed => 2,
        SolveStatus::MaxIterations | SolveStatus::MaxTime => 3,
        _ => 4,
    }
}

/// The team's answer from one QP per agent, solved in parallel; `statuses`
/// holds each agent's status and `info.status` the worst. Controls are
/// returned only when every agent has one. `weights` has one entry per agent.
pub fn solve<L: Copy + Eq + std::hash::Hash + Send + Sync>(
    p: &Program<L>,
    width: usize,
    weights: &[f64],
    settings: &Settings,
    deadline: &Deadline,
) -> (Answer<L>, Vec<SolveStatus>) {
    let start = Instant::now();
    let agents = weights.len();
    let threads = std::thread::available_parallelism()
        .map_or(1, |n| n.get())
        .min(agents.max(1));
    let chunk = agents.div_ceil(threads.max(1)).max(1);
    let mut answers: Vec<Option<Answer<L>>> = (0..agents).map(|_| None).collect();
    let index = Index::of(p, agents, width);
    let index = &index;
    std::thread::scope(|scope| {
        for (c, slot) in answers.chunks_mut(chunk).enumerate() {
            scope.spawn(move || {
                for (k, out) in slot.iter_mut().enumerate() {
                    // A fleet's parts are many and short: the deadline is
                    // polled between them, not only inside clarabel.
                    if deadline.expired() {
                        *out = Some(out_of_time());
                        continue;
                    }
                    let i = c * chunk + k;
                    let mine = part(p, index, i, width, weights);
                    *out = Some(solve_part(&mine, settings, deadline));
                }
            });
        }
    });
    let answers: Vec<Answer<L>> = answers.into_iter().flatten().collect();
    let statuses: Vec<SolveStatus> = answers.iter().map(|a| a.info.status).collect();
    let worst = answers
        .iter()
        .max_by_key(|a| rank(a.info.status))
        .map(|a| a.info);
    let mut info = worst.unwrap_or_else(super::RunInfo::not_started);
    info.iterations = answers.iter().map(|a| a.info.iterations).max().unwrap_or(0);
    info.solve_time = start.elapsed();
    if answers.iter().any(|a| a.info.solver != info.solver) {
        info.solver = super::Solver::Mixed;
    }
    let mut x = Some(Vec::with_capacity(agents * width));
    let (mut active, mut slacks, mut multipliers) = (Vec::new(), Vec::new(), Vec::new());
    for a in answers {
        match (&mut x, a.x) {
            (Some(all), Some(xi)) => all.extend(xi),
            _ => x = None,
        }
        active.extend(a.active);
        slacks.extend(a.slacks);
        multipliers.extend(a.multipliers);
    }
    (
        Answer {
            x,
            info,
            active,
            slacks,
            multipliers,
        },
        statuses,
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::optimize::SolveStatus;

    /// A fleet whose deadline has passed stops between its parts: every
    /// part is `max_time`, and no controls are given. The parts here are
    /// all for the enumeration, which never looks at the deadline itself,
    /// so only the poll between parts can stop them.
    #[test]
    fn a_passed_deadline_stops_the_parts_it_has_not_reached() {
        let team = crate::workloads::fleet::team(2000, 2, 3);
        let settings = Settings::default();
        let solved = team.solve(&settings, &Deadline::never());
        assert_eq!(solved.info.status, SolveStatus::Solved);
        assert_eq!(solved.info.solver, crate::optimize::Solver::Enumeration);
        let late = team.solve(&settings, &Deadline::after(std::time::Duration::ZERO));
        assert_eq!(late.info.status, SolveStatus::MaxTime);
        assert!(late.controls.is_none());
        let statuses = late.statuses.expect("one per agent");
        assert_eq!(statuses.len(), 2000);
        assert!(statuses.iter().all(|&s| s == SolveStatus::MaxTime));
    }
}
