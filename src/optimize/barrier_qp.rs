//! The quadratic program every safety filter solves, whatever the robot
//! model: minimise sum_c w_c (x_c - x^_c)^2 / 2 over the team's stacked
//! inputs x (velocities, projection-point velocities or accelerations),
//! subject to
//! - barrier rows `a^T x <= b`, relaxed with a slack each when the hard
//!   problem is infeasible (penalty RHO_L1 delta + RHO_L2 delta^2 / 2: exact,
//!   so only rows that must be violated are);
//! - actuator rows `a^T x <= b` and balls `||x[cols]|| <= radius`, never
//!   relaxed (x = 0 meets them, so the relaxed problem is always feasible).
//!
//! A model builds its rows (the label type `L` says what each protects) and
//! maps the answer back to its own inputs; this file owns the solve, the
//! relaxation and the reporting of active and relaxed rows.
//!
//! Which solver answers (reported as `RunInfo::solver`): a program without
//! balls goes to the exact dual active set ([`super::active_set`]) when it
//! has at most [`ACTIVE_SET_COLD_MAX_COLS`] columns, or at most
//! [`ACTIVE_SET_MAX_COLS`] with a warm start (the rows the caller believes
//! active); its work is capped at [`active_set_flops`]. A cold start adds
//! about one row per column, and past 64 columns that is slower than
//! clarabel (measured: 0.16 against 0.36 ms at 40 columns, 1.57 against
//! 0.78 ms at 100; `benches/optimize.rs`, `warm_filter`); warm, it is
//! faster at both. clarabel answers the rest, and every program the active set does not finish
//! (infeasible: the relaxation is clarabel's; stopped at its cap). Balls
//! (euclidean speed limits) are cones, which an active set over linear rows
//! does not hold exactly.

use std::collections::HashMap;
use std::hash::Hash;

use clarabel::solver::{DefaultSolver, SupportedConeT};

use super::active_set::{self, Outcome};
use super::csc::Triplets;
use super::{RunInfo, Settings, SolveStatus, Solver};
use crate::deadline::Deadline;

/// Penalty on a relaxed row's slack (linear part).
pub const RHO_L1: f64 = 1e4;
/// Penalty on a relaxed row's slack (quadratic part).
pub const RHO_L2: f64 = 1e2;
/// A row is reported active when its slack is below this (scaled by 1 + |b|).
pub const ACTIVE_TOL: f64 = 1e-6;
/// The most columns the active set takes from a warm start: its factor is
/// dense, O(cols^2) per row added, so its worst case is bounded by
/// [`active_set_flops`].
pub const ACTIVE_SET_MAX_COLS: usize = 160;
/// The most columns the active set takes from a cold start.
pub const ACTIVE_SET_COLD_MAX_COLS: usize = 64;

/// The active set's work cap for a program of `cols` columns and `nnz`
/// row entries: a cold solve of a team's program adds about one row per
/// column, each costing O(cols^2) for the factor and O(nnz) for the scan;
/// four times that covers the rows that leave and re-enter.
pub fn active_set_flops(cols: usize, nnz: usize) -> f64 {
    let (c, z) = (cols as f64, nnz as f64);
    4.0 * c * (3.0 * c * c + z + c) + 1e4
}

/// One linear row `sum a_k x_k <= b`, labelled.
#[derive(Debug, Clone, PartialEq)]
pub struct Constraint<L> {
    /// What the row protects.
    pub label: L,
    /// Sparse coefficients (column, value).
    pub a: Vec<(usize, f64)>,
    /// Right-hand side.
    pub b: f64,
}

/// `||x[first .. first + len]|| <= radius`, never relaxed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Ball<L> {
    /// What the ball limits.
    pub label: L,
    /// First column.
    pub first: usize,
    /// Number of columns.
    pub len: usize,
    /// Its radius (>= 0).
    pub radius: f64,
}

/// A filter's program.
#[derive(Debug, Clone, PartialEq)]
pub struct Program<L> {
    /// Objective weight per column (> 0).
    pub weights: Vec<f64>,
    /// The nominal input per column.
    pub target: Vec<f64>,
    /// Barrier rows (relaxable).
    pub barriers: Vec<Constraint<L>>,
    /// Actuator rows (never relaxed).
    pub limits: Vec<Constraint<L>>,
    /// Norm limits (never relaxed).
    pub balls: Vec<Ball<L>>,
}

impl<L> Program<L> {
    /// A program over `target.len()` columns with unit weights and no rows.
    pub fn new(target: Vec<f64>) -> Self {
        Self {
            weights: vec![1.0; target.len()],
            target,
            barriers: Vec::new(),
            limits: Vec::new(),
            balls: Vec::new(),
        }
    }
}

/// How the solve ended and what it found.
#[derive(Debug, Clone, PartialEq)]
pub struct Answer<L> {
    /// The inputs, or none when no usable solution was found (see `info`).
    pub x: Option<Vec<f64>>,
    /// The solve (`InfeasibleRelaxed` when rows were relaxed).
    pub info: RunInfo,
    /// Rows and limits holding with equality at the answer.
    pub active: Vec<L>,
    /// Relaxed barrier rows with their slack.
    pub slacks: Vec<(L, f64)>,
    /// Rows (barriers, then limits) with a positive multiplier, and it; the
    /// keys are the warm start of the next solve of a program like this one.
    pub multipliers: Vec<(Key<L>, f64)>,
}

/// A row's name across solves: its label and its place among the rows of
/// that label (a box limit is four rows of one agent's `Speed` label).
pub type Key<L> = (L, u32);

/// Every row's key, barriers then limits.
pub fn keys<L: Copy + Eq + Hash>(p: &Program<L>) -> Vec<Key<L>> {
    let mut seen: HashMap<L, u32> = HashMap::new();
    p.barriers
        .iter()
        .chain(&p.limits)
        .map(|r| {
            let k = seen.entry(r.label).or_insert(0);
            *k += 1;
            (r.label, *k - 1)
        })
        .collect()
}

/// Solves the program; falls back to the relaxation when the hard problem is
/// infeasible.
pub fn solve<L: Copy + Eq + Hash>(
    p: &Program<L>,
    settings: &Settings,
    deadline: &Deadline,
) -> Answer<L> {
    solve_from(p, &[], settings, deadline)
}

/// [`solve`], the active set starting from the rows keyed `warm` (keys not
/// in the program are skipped: a stale or foreign start costs time only).
pub fn solve_from<L: Copy + Eq + Hash>(
    p: &Program<L>,
    warm: &[Key<L>],
    settings: &Settings,
    deadline: &Deadline,
) -> Answer<L> {
    let cols = p.target.len();
    let fits = if warm.is_empty() {
        cols <= ACTIVE_SET_COLD_MAX_COLS
    } else {
        cols <= ACTIVE_SET_MAX_COLS
    };
    if fits {
        if let Some(a) = solve_by_active_set(p, warm, deadline) {
            return a;
        }
    }
    solve_by_clarabel(p, settings, deadline)
}

/// The active set's answer whatever the program's size, or None when it
/// did not finish with one (the benches' road; [`solve_from`] decides).
pub fn solve_by_active_set<L: Copy + Eq + Hash>(
    p: &Program<L>,
    warm: &[Key<L>],
    deadline: &Deadline,
) -> Option<Answer<L>> {
    if !p.balls.is_empty() {
        // Cones are not rows: the active set cannot hold them.
        return None;
    }
    let began = std::time::Instant::now();
    let rows: Vec<&Constraint<L>> = p.barriers.iter().chain(&p.limits).collect();
    let view: Vec<active_set::Row> = rows
        .iter()
        .map(|r| active_set::Row { a: &r.a, b: r.b })
        .collect();
    let keys = keys(p);
    let start: Vec<usize> = if warm.is_empty() {
        Vec::new()
    } else {
        let at: HashMap<Key<L>, usize> = keys.iter().enumerate().map(|(j, &k)| (k, j)).collect();
        warm.iter().filter_map(|k| at.get(k).copied()).collect()
    };
    let nnz = rows.iter().map(|r| r.a.len()).sum();
    let cap = active_set_flops(p.target.len(), nnz);
    let Outcome::Optimal {
        x,
        multipliers,
        iterations,
    } = active_set::solve(&p.weights, &p.target, &view, &start, cap, deadline)
    else {
        return None;
    };
    // clarabel's convention: x^T W x / 2 - (W t)^T x, the constant dropped.
    let objective = x
        .iter()
        .zip(&p.target)
        .zip(&p.weights)
        .map(|((x, t), w)| w * (x * x / 2.0 - t * x))
        .sum::<f64>();
    let active = rows
        .iter()
        .filter(|r| dot(&r.a, &x) >= r.b - ACTIVE_TOL * (1.0 + r.b.abs()))
        .map(|r| r.label)
        .collect();
    Some(Answer {
        info: RunInfo {
            status: SolveStatus::Solved,
            iterations,
            solve_time: began.elapsed(),
            objective,
            objective_dual: objective,
            solver: Solver::ActiveSet,
        },
        active,
        slacks: Vec::new(),
        multipliers: multipliers
            .into_iter()
            .filter(|&(_, l)| l > 0.0)
            .map(|(j, l)| (keys[j], l))
            .collect(),
        x: Some(x),
    })
}

fn dot(a: &[(usize, f64)], x: &[f64]) -> f64 {
    a.iter().map(|&(c, v)| v * x[c]).sum()
}

/// The program by clarabel alone, relaxed when infeasible: the reference
/// the active set is held to, and the road of every program it does not take.
pub fn solve_by_clarabel<L: Copy + Eq + Hash>(
    p: &Program<L>,
    settings: &Settings,
    deadline: &Deadline,
) -> Answer<L> {
    let budget = |s: &Settings| s.capped(deadline.remaining());
    let hard = run(p, false, &budget(settings));
    if hard.0.status != SolveStatus::Infeasible {
        return finish(p, hard, false);
    }
    let relaxed = run(p, true, &budget(settings));
    let mut out = finish(p, relaxed, true);
    out.info.status = if out.info.status.has_solution() {
        SolveStatus::InfeasibleRelaxed
    } else {
        SolveStatus::Infeasible
    };
    out
}

/// How the solve ended, x, the cone's slacks and its multipliers.
type Run = (RunInfo, Vec<f64>, Vec<f64>, Vec<f64>);

/// One clarabel solve; with `relaxed`, a slack per barrier row.
fn run<L>(p: &Program<L>, relaxed: bool, settings: &Settings) -> Run {
    // The limit was read off the deadline just now: building the program
    // and clarabel's setup count against it.
    let began = std::time::Instant::now();
    let cols = p.target.len();
    let k = p.barriers.len();
    let nvar = cols + if relaxed { k } else { 0 };
    let mut pm = Triplets::new(nvar, nvar);
    let mut q = vec![0.0; nvar];
    for (c, (w, t)) in p.weights.iter().zip(&p.target).enumerate() {
        pm.push(c, c, *w);
        q[c] = -w * t;
    }
    if relaxed {
        for j in 0..k {
            pm.push(cols + j, cols + j, RHO_L2);
            q[cols + j] = RHO_L1;
        }
    }
    let mut a = Triplets::new(0, nvar);
    let mut b = Vec::new();
    let mut r = 0;
    let mut grow = |a: &mut Triplets, extra: usize| {
        a.set_rows(r + extra);
        let first = r;
        r += extra;
        first
    };
    for (j, row) in p.barriers.iter().enumerate() {
        let at = grow(&mut a, 1);
        for &(col, val) in &row.a {
            a.push(at, col, val);
        }
        if relaxed {
            a.push(at, cols + j, -1.0);
        }
        b.push(row.b);
    }
    if relaxed {
        for j in 0..k {
            let at = grow(&mut a, 1);
            a.push(at, cols + j, -1.0);
            b.push(0.0);
        }
    }
    for row in &p.limits {
        let at = grow(&mut a, 1);
        for &(col, val) in &row.a {
            a.push(at, col, val);
        }
        b.push(row.b);
    }
    let mut cones = vec![SupportedConeT::NonnegativeConeT(b.len())];
    for ball in &p.balls {
        let at = grow(&mut a, 1 + ball.len);
        b.push(ball.radius);
        for c in 0..ball.len {
            a.push(at + 1 + c, ball.first + c, -1.0);
            b.push(0.0);
        }
        cones.push(SupportedConeT::SecondOrderConeT(1 + ball.len));
    }
    // P is diagonal, so it is its own upper triangle, as clarabel wants.
    let (pm, am) = (pm.into_csc(), a.into_csc());
    let clarabel = settings.clarabel();
    let end = super::pacing::end_of(began, clarabel.time_limit);
    let mut solver = match DefaultSolver::new(&pm, &q, &am, &b, &cones, clarabel) {
        Ok(s) => s,
        Err(_) => return (RunInfo::not_started(), Vec::new(), Vec::new(), Vec::new()),
    };
    super::pacing::solve(&mut solver, end);
    let s = &solver.solution;
    (
        RunInfo::from_solution(s),
        s.x.clone(),
        s.s.clone(),
        s.z.clone(),
    )
}

fn finish<L: Copy + Eq + Hash>(p: &Program<L>, run: Run, relaxed: bool) -> Answer<L> {
    let (info, x, slack, z) = run;
    let cols = p.target.len();
    if !info.status.has_solution() || x.len() < cols || x.iter().any(|v| !v.is_finite()) {
        return Answer {
            x: None,
            info,
            active: Vec::new(),
            slacks: Vec::new(),
            multipliers: Vec::new(),
        };
    }
    let near = |s: f64, b: f64| s <= ACTIVE_TOL * (1.0 + b.abs());
    let k = p.barriers.len();
    // Slack rows of the cone: barriers, then (relaxed) the k slack signs, then limits.
    let limit_start = k + if relaxed { k } else { 0 };
    let mut active: Vec<L> = p
        .barriers
        .iter()
        .zip(&slack)
        .filter(|(row, s)| near(**s, row.b))
        .map(|(row, _)| row.label)
        .collect();
    active.extend(
        p.limits
            .iter()
            .zip(&slack[limit_start.min(slack.len())..])
            .filter(|(row, s)| near(**s, row.b))
            .map(|(row, _)| row.label),
    );
    let slacks = if relaxed {
        p.barriers
            .iter()
            .enumerate()
            .map(|(j, row)| (row.label, x[cols + j].max(0.0)))
            .filter(|(_, d)| *d > ACTIVE_TOL)
            .collect()
    } else {
        Vec::new()
    };
    // The cone's rows in order: barriers, (relaxed) slack signs, limits.
    let duals = z
        .get(..k)
        .unwrap_or(&[])
        .iter()
        .chain(z.get(limit_start..).unwrap_or(&[]));
    let multipliers = keys(p)
        .into_iter()
        .zip(duals)
        .filter(|(_, &y)| y > ACTIVE_TOL)
        .map(|(key, &y)| (key, y))
        .collect();
    Answer {
        x: Some(x[..cols].to_vec()),
        info,
        active,
        slacks,
        multipliers,
    }
}

/// Largest violation `a^T x - b` over `rows` (<= 0 when all hold).
pub fn max_violation<L>(rows: &[Constraint<L>], x: &[f64]) -> f64 {
    rows.iter()
        .map(|r| r.a.iter().map(|&(c, v)| v * x[c]).sum::<f64>() - r.b)
        .fold(f64::NEG_INFINITY, f64::max)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn weighted_projection_onto_a_half_plane_has_its_closed_form() {
        // min w1 (x1 - 1)^2 + w2 (x2 - 1)^2 s.t. x1 + x2 <= 0: the KKT point is
        // x = t - lambda W^-1 1 with lambda = (t1 + t2) / (1/w1 + 1/w2).
        let mut p: Program<u8> = Program::new(vec![1.0, 1.0]);
        p.weights = vec![1.0, 4.0];
        p.barriers.push(Constraint {
            label: 0,
            a: vec![(0, 1.0), (1, 1.0)],
            b: 0.0,
        });
        let ans = solve(&p, &Settings::default(), &Deadline::never());
        let x = ans.x.unwrap();
        let lambda = 2.0 / (1.0 + 0.25);
        assert!((x[0] - (1.0 - lambda)).abs() < 1e-7, "{x:?}");
        assert!((x[1] - (1.0 - lambda / 4.0)).abs() < 1e-7, "{x:?}");
        assert_eq!(ans.active, vec![0]);
    }

    #[test]
    fn conflicting_rows_are_relaxed_and_limits_are_not() {
        // x >= 1 (a barrier) against ||x|| <= 0.5 (a ball): the ball wins.
        let mut p: Program<u8> = Program::new(vec![0.0]);
        p.barriers.push(Constraint {
            label: 7,
            a: vec![(0, -1.0)],
            b: -1.0,
        });
        p.balls.push(Ball {
            label: 9,
            first: 0,
            len: 1,
            radius: 0.5,
        });
        let ans = solve(&p, &Settings::default(), &Deadline::never());
        assert_eq!(ans.info.status, SolveStatus::InfeasibleRelaxed);
        let x = ans.x.unwrap();
        assert!(x[0] <= 0.5 + 1e-7 && x[0] > 0.49, "{x:?}");
        assert_eq!(ans.slacks.len(), 1);
        assert!((ans.slacks[0].1 - 0.5).abs() < 1e-5, "{:?}", ans.slacks);
    }
}
