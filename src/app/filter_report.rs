//! How a safety filter's solve ended, on the wire: the controls, the status,
//! the active rows and slacks. `safe-velocity` answers with it and a step's
//! diagnostics carry it for the law's QP or the model's own filter.

use serde::Serialize;

use super::row::Row as WireRow;
use crate::optimize::rows::{Limit, Row};
use crate::optimize::team::{TeamOutcome, P3};
use crate::optimize::{RunInfo, SolveStatus};

/// A row on the wire.
#[derive(Debug, Clone, Serialize)]
pub struct ActiveWire {
    /// `pair`, `obstacle`, `workspace`, `keep_edge`, `lambda2`, `speed` or `actuator`.
    pub kind: &'static str,
    /// The agents in the row.
    pub agents: Vec<usize>,
    /// The obstacle's index.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub obstacle: Option<usize>,
    /// The wall (`x_min` ... `z_max`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub wall: Option<&'static str>,
    /// The actuator limit (`linear_speed`, `angular_speed`, `wheel`, `acceleration`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub limit: Option<&'static str>,
}

/// A relaxed row and its slack.
#[derive(Debug, Clone, Serialize)]
pub struct SlackWire {
    /// The row.
    #[serde(flatten)]
    pub row: ActiveWire,
    /// By how much it is relaxed.
    pub slack: f64,
}

/// The `SafeVelocityResponse` document.
#[derive(Debug, Clone, Serialize)]
pub struct SafeVelocityResponse {
    /// How the solve ended.
    pub status: &'static str,
    /// `single_integrator`, `unicycle` or `double_integrator`.
    pub model: &'static str,
    /// 2 or 3.
    pub dim: usize,
    /// The filtered inputs (velocities, [v, omega] or accelerations), or null.
    pub controls: Option<Vec<WireRow>>,
    /// ||x - nominal||^2 (unicycles: (v - v^)^2 + l^2 (omega - omega^)^2).
    pub objective: Option<f64>,
    /// Interior-point iterations, or the active set's rows added and removed.
    pub iterations: u32,
    /// Which method answered (`clarabel`, `active_set`, `enumeration`, or
    /// `mixed` over a decentralized team's parts).
    pub method: &'static str,
    /// Solve time (us).
    pub solve_time_us: u64,
    /// Rows that hold with equality.
    pub active_constraints: Vec<ActiveWire>,
    /// Relaxed rows (status infeasible_relaxed).
    pub slacks: Vec<SlackWire>,
    /// Pair rows after pruning.
    pub pairs_considered: usize,
    /// lambda_2 of the smooth proximity graph (with min_lambda2).
    pub lambda2: Option<f64>,
    /// `centralized` or `decentralized`.
    pub mode: &'static str,
    /// Decentralized: each agent's status (`status` is the worst).
    pub statuses: Option<Vec<&'static str>>,
}

pub(crate) fn row_wire(r: Row) -> ActiveWire {
    const WALLS: [&str; 6] = ["x_min", "x_max", "y_min", "y_max", "z_min", "z_max"];
    let (kind, agents, obstacle, wall, limit) = match r {
        Row::Pair(i, j) => ("pair", vec![i, j], None, None, None),
        Row::Obstacle { agent, obstacle } => ("obstacle", vec![agent], Some(obstacle), None, None),
        Row::Workspace { agent, wall } => ("workspace", vec![agent], None, Some(WALLS[wall]), None),
        Row::KeepEdge(i, j) => ("keep_edge", vec![i, j], None, None, None),
        Row::Lambda2 => ("lambda2", Vec::new(), None, None, None),
        Row::Speed(i) => ("speed", vec![i], None, None, None),
        Row::Actuator { agent, limit } => {
            let name = match limit {
                Limit::LinearSpeed => "linear_speed",
                Limit::AngularSpeed => "angular_speed",
                Limit::Wheel => "wheel",
                Limit::Acceleration => "acceleration",
            };
            ("actuator", vec![agent], None, None, Some(name))
        }
    };
    ActiveWire {
        kind,
        agents,
        obstacle,
        wall,
        limit,
    }
}

fn finite_rows(rows: Vec<WireRow>) -> Option<Vec<WireRow>> {
    rows.iter()
        .all(|r| r.entries().iter().all(|x| x.is_finite()))
        .then_some(rows)
}

/// What a model's filter found, before encoding.
pub(crate) struct Report {
    /// The model's wire name.
    model: &'static str,
    dim: usize,
    controls: Option<Vec<WireRow>>,
    objective: Option<f64>,
    info: RunInfo,
    active: Vec<Row>,
    slacks: Vec<(Row, f64)>,
    pairs_considered: usize,
    lambda2: Option<f64>,
    statuses: Option<Vec<SolveStatus>>,
}

impl Report {
    pub(crate) fn of_team(
        model: &'static str,
        dim: usize,
        controls: Option<Vec<WireRow>>,
        objective: Option<f64>,
        o: TeamOutcome,
    ) -> Self {
        Self {
            model,
            dim,
            controls,
            objective,
            info: o.info,
            active: o.active,
            slacks: o.slacks,
            pairs_considered: o.pairs_considered,
            lambda2: o.lambda2,
            statuses: o.statuses,
        }
    }

    pub(crate) fn wire(self) -> SafeVelocityResponse {
        let had = self.controls.is_some();
        let controls = self.controls.and_then(finite_rows);
        SafeVelocityResponse {
            status: if had && controls.is_none() {
                "numerical_error"
            } else {
                self.info.status.name()
            },
            model: self.model,
            dim: self.dim,
            controls,
            objective: self.objective.filter(|x| x.is_finite()),
            iterations: self.info.iterations,
            method: self.info.solver.name(),
            solve_time_us: self.info.solve_time_us(),
            active_constraints: self.active.into_iter().map(row_wire).collect(),
            slacks: self
                .slacks
                .into_iter()
                .map(|(r, s)| SlackWire {
                    row: row_wire(r),
                    slack: s,
                })
                .collect(),
            pairs_considered: self.pairs_considered,
            lambda2: self.lambda2.filter(|x| x.is_finite()),
            mode: if self.statuses.is_some() {
                "decentralized"
            } else {
                "centralized"
            },
            statuses: self
                .statuses
                .map(|s| s.into_iter().map(SolveStatus::name).collect()),
        }
    }
}

fn rows(v: Vec<P3>, d: usize) -> Vec<WireRow> {
    super::row::rows(&v, d)
}

/// The wire form of a filter's outcome inside a step's diagnostics: the
/// law's QP (single-integrator rows at the points) or a model's filter,
/// whose `controls` are the model's inputs (width `input` entries).
pub(crate) fn team_wire(
    model: &crate::control::model::Model,
    dim: usize,
    input: usize,
    mut out: TeamOutcome,
    controls: Option<Vec<P3>>,
) -> SafeVelocityResponse {
    let own = out.controls.take();
    let c = controls.or(own).map(|c| rows(c, input));
    let objective = out.objective;
    Report::of_team(model.name(), dim, c, objective, out).wire()
}
