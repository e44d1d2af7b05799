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

use clarabel::solver::{DefaultSolver, SupportedConeT};

use super::csc::Triplets;
use super::{RunInfo, Settings, SolveStatus};
use crate::deadline::Deadline;

/// Penalty on a relaxed row's slack (linear part).
pub const RHO_L1: f64 = 1e4;
/// Penalty on a relaxed row's slack (quadratic part).
pub const RHO_L2: f64 = 1e2;
/// A row is reported active when its slack is below this (scaled by 1 + |b|).
pub const ACTIVE_TOL: f64 = 1e-6;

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
}

/// Solves the program; falls back to the relaxation when the hard problem is
/// infeasible.
pub fn solve<L: Copy>(p: &Program<L>, settings: &Settings, deadline: &Deadline) -> Answer<L> {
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

type Run = (RunInfo, Vec<f64>, Vec<f64>);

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
        Err(_) => return (RunInfo::not_started(), Vec::new(), Vec::new()),
    };
    super::pacing::solve(&mut solver, end);
    let s = &solver.solution;
    (RunInfo::from_solution(s), s.x.clone(), s.s.clone())
}

fn finish<L: Copy>(p: &Program<L>, run: Run, relaxed: bool) -> Answer<L> {
    let (info, x, slack) = run;
    let cols = p.target.len();
    if !info.status.has_solution() || x.len() < cols || x.iter().any(|v| !v.is_finite()) {
        return Answer {
            x: None,
            info,
            active: Vec::new(),
            slacks: Vec::new(),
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
    Answer {
        x: Some(x[..cols].to_vec()),
        info,
        active,
        slacks,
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
