//! Convex programs solved with clarabel.
//!
//! - [`team`], [`unicycle`], [`double_integrator`], [`decentralized`]: the
//!   barrier-certificate QPs of every robot model (collision, obstacle,
//!   workspace and connectivity rows, speed limits), one program
//!   ([`barrier_qp`]) with a slack-relaxed fallback when the hard problem is
//!   infeasible, in the vocabulary of [`rows`], answered exactly by the
//!   dual [`active_set`] when it can and by clarabel otherwise;
//! - [`edge_weights`]: lambda_2-maximising edge weights (Boyd 2006) as an SDP
//!   on a banded basis of the complement of 1;
//! - [`add_edges`]: choosing k edges to add (Ghosh & Boyd 2006): SDP
//!   relaxation bound, its rounding, and the Fiedler-vector greedy;
//! - [`laplacian_sdp`]: the banded PSD block both SDPs share;
//! - [`weights_method`]: which edge-weight method runs, one certified answer;
//! - [`csc`]: a small column-major builder for clarabel's sparse matrices.
//!
//! How a solve ended is data ([`SolveStatus`]), never an error: callers get
//! the status, iterations and times of every solve they asked for.

pub mod active_set;
pub mod add_edges;
pub mod barrier_qp;
pub mod csc;
pub mod decentralized;
pub mod double_integrator;
pub mod edge_weights;
pub mod embedding;
mod feasible;
pub mod lambda2_subspace;
pub mod laplacian_sdp;
mod pacing;
pub mod qp_cost;
pub mod rows;
pub mod speed_polygon;
pub mod supergradient;
pub mod team;
pub mod tiny_qp;
pub mod unicycle;
pub mod weights_method;

use std::time::Duration;

use clarabel::solver::SolverStatus;
use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

/// Solver settings shared by every program; defaults suit control loops.
/// Requests spell them as they are here (`settings: {...}`); absent fields
/// keep the defaults.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(default, deny_unknown_fields)]
pub struct Settings {
    /// Absolute duality-gap tolerance (clarabel's `tol_gap_abs`).
    pub eps_abs: f64,
    /// Relative gap and feasibility tolerance (`tol_gap_rel`, `tol_feas`).
    pub eps_rel: f64,
    /// Interior-point iteration limit.
    pub max_iter: u32,
    /// Wall-clock limit (ms) passed to clarabel, also capped by the
    /// request's time budget; absent is unbounded.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub time_limit_ms: Option<u64>,
}

impl Default for Settings {
    fn default() -> Self {
        Self {
            eps_abs: 1e-8,
            eps_rel: 1e-8,
            max_iter: 200,
            time_limit_ms: None,
        }
    }
}

impl Settings {
    /// The wall-clock limit, if any.
    pub fn time_limit(&self) -> Option<Duration> {
        self.time_limit_ms.map(Duration::from_millis)
    }

    /// Checks the values (pointers below `at`, e.g. `/settings`).
    pub fn validate(&self, at: &str, errs: &mut crate::validate::Invalids) {
        for (name, x) in [("eps_abs", self.eps_abs), ("eps_rel", self.eps_rel)] {
            if !(x.is_finite() && x > 0.0 && x < 1.0) {
                errs.push(
                    format!("{at}/{name}"),
                    format!("must be in (0, 1), got {x}"),
                );
            }
        }
        if self.max_iter == 0 {
            errs.push(format!("{at}/max_iter"), "must be at least 1");
        }
    }

    /// These settings with the time limit capped at `remaining`.
    pub fn capped(&self, remaining: Option<Duration>) -> Self {
        let limit = match (self.time_limit(), remaining) {
            (Some(a), Some(b)) => Some(a.min(b)),
            (a, b) => a.or(b),
        };
        Self {
            // Round up so a sub-millisecond remainder is not read as "none".
            time_limit_ms: limit.map(|d| d.as_micros().div_ceil(1000) as u64),
            ..*self
        }
    }

    pub(crate) fn clarabel(&self) -> clarabel::solver::DefaultSettings<f64> {
        let mut s = clarabel::solver::DefaultSettings::<f64> {
            verbose: false,
            tol_gap_abs: self.eps_abs,
            tol_gap_rel: self.eps_rel,
            tol_feas: self.eps_rel,
            max_iter: self.max_iter,
            ..Default::default()
        };
        if let Some(t) = self.time_limit() {
            s.time_limit = t.as_secs_f64().max(1e-6);
        }
        s
    }
}

/// How a solve ended (the API's `status` strings).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SolveStatus {
    /// Solved to the requested tolerance.
    Solved,
    /// Solved to a reduced tolerance.
    SolvedInaccurate,
    /// The hard problem is infeasible; the answer solves the slack relaxation.
    InfeasibleRelaxed,
    /// The problem has no solution (no relaxation applies).
    Infeasible,
    /// The iteration limit was reached.
    MaxIterations,
    /// The time limit was reached.
    MaxTime,
    /// The solver failed numerically.
    NumericalError,
}

impl SolveStatus {
    /// The API's status string.
    pub fn name(self) -> &'static str {
        match self {
            Self::Solved => "solved",
            Self::SolvedInaccurate => "solved_inaccurate",
            Self::InfeasibleRelaxed => "infeasible_relaxed",
            Self::Infeasible => "infeasible",
            Self::MaxIterations => "max_iterations",
            Self::MaxTime => "max_time",
            Self::NumericalError => "numerical_error",
        }
    }

    /// Whether the primal solution is usable as an answer.
    pub fn has_solution(self) -> bool {
        matches!(
            self,
            Self::Solved | Self::SolvedInaccurate | Self::InfeasibleRelaxed
        )
    }

    pub(crate) fn from_clarabel(s: SolverStatus) -> Self {
        match s {
            SolverStatus::Solved => Self::Solved,
            SolverStatus::AlmostSolved => Self::SolvedInaccurate,
            SolverStatus::PrimalInfeasible
            | SolverStatus::AlmostPrimalInfeasible
            | SolverStatus::DualInfeasible
            | SolverStatus::AlmostDualInfeasible => Self::Infeasible,
            SolverStatus::MaxIterations => Self::MaxIterations,
            // Only the pacer terminates by callback: a time limit.
            SolverStatus::MaxTime | SolverStatus::CallbackTerminated => Self::MaxTime,
            _ => Self::NumericalError,
        }
    }
}

/// Which method answered a program.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Solver {
    /// clarabel's interior point.
    Clarabel,
    /// The exact dual active set ([`active_set`]).
    ActiveSet,
    /// Enumeration of the active sets of a tiny program ([`tiny_qp`]).
    Enumeration,
    /// A decentralized team whose parts were answered by different methods.
    Mixed,
}

impl Solver {
    /// The name the API reports.
    pub fn name(self) -> &'static str {
        match self {
            Self::Clarabel => "clarabel",
            Self::ActiveSet => "active_set",
            Self::Enumeration => "enumeration",
            Self::Mixed => "mixed",
        }
    }
}

/// Facts about one solve.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RunInfo {
    /// How the solve ended.
    pub status: SolveStatus,
    /// Interior-point iterations, or rows the active set added and removed.
    pub iterations: u32,
    /// Wall-clock solve time.
    pub solve_time: Duration,
    /// Primal objective value.
    pub objective: f64,
    /// Dual objective value.
    pub objective_dual: f64,
    /// Which method answered.
    pub solver: Solver,
}

impl RunInfo {
    /// The solve time in whole microseconds, as the API reports it.
    pub fn solve_time_us(&self) -> u64 {
        self.solve_time.as_micros().min(u128::from(u64::MAX)) as u64
    }

    /// A run that never started (clarabel rejected the problem data).
    pub(crate) fn not_started() -> Self {
        Self {
            status: SolveStatus::NumericalError,
            iterations: 0,
            solve_time: Duration::ZERO,
            objective: f64::NAN,
            objective_dual: f64::NAN,
            solver: Solver::Clarabel,
        }
    }

    /// What clarabel's solution says about how the run ended.
    pub(crate) fn from_solution(s: &clarabel::solver::DefaultSolution<f64>) -> Self {
        Self {
            status: SolveStatus::from_clarabel(s.status),
            iterations: s.iterations,
            solve_time: Duration::from_secs_f64(s.solve_time.max(0.0)),
            objective: s.obj_val,
            objective_dual: s.obj_val_dual,
            solver: Solver::Clarabel,
        }
    }
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;
    use clarabel::algebra::CscMatrix;
    use clarabel::solver::{DefaultSolver, IPSolver, SupportedConeT};

    /// min x^2/2 - x subject to x <= 10: solved at x = 1 in a few
    /// iterations when nothing stops it.
    pub(crate) fn small_qp(settings: &Settings) -> DefaultSolver<f64> {
        let p = CscMatrix::new(1, 1, vec![0, 1], vec![0], vec![1.0]);
        let a = CscMatrix::new(1, 1, vec![0, 1], vec![0], vec![1.0]);
        let cones = [SupportedConeT::NonnegativeConeT(1)];
        DefaultSolver::new(&p, &[-1.0], &a, &[10.0], &cones, settings.clarabel()).unwrap()
    }

    /// How clarabel ended the small QP with `settings`.
    fn ended(settings: &Settings) -> SolveStatus {
        let mut s = small_qp(settings);
        s.solve();
        SolveStatus::from_clarabel(s.solution.status)
    }

    #[test]
    fn an_iteration_limit_reads_as_one_not_as_a_numerical_error() {
        assert_eq!(ended(&Settings::default()), SolveStatus::Solved);
        let one = Settings {
            max_iter: 1,
            ..Settings::default()
        };
        assert_eq!(ended(&one), SolveStatus::MaxIterations);
    }
}
