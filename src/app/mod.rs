//! The application layer: one use case per endpoint, no HTTP.
//!
//! Each use case owns its request and response types (the wire form, apart
//! from the numerics' domain types) and a `run(&Config, Request, &Deadline)`
//! that validates, computes and encodes. The HTTP adapter ([`crate::api`]),
//! the CLI, the benches, the fuzz target and the examples all call this layer;
//! [`visit_use_cases`] is the one list of endpoints they share.
//!
//! Use cases are siblings: none imports another (`tests/architecture.rs`
//! holds them to it). What several speak lives at the bottom:
//! - [`common`]: positive and finite values, per-agent rows, solve times,
//!   a failed solve; [`row`]: a row as JSON spells it;
//! - [`graph_input`]: a graph as requests spell it;
//! - [`model_wire`]: the robot models' wire forms and their state rows;
//! - [`obstacle_wire`]: obstacles; [`scene_wire`]: the team's world and the
//!   validated law and filter around it;
//! - [`filter_report`]: how a safety filter's solve ended;
//! - [`period_price`]: what one control period costs.
//!
//! The use cases:
//! - [`graph`]: `laplacian` and `spectrum`; [`rigidity`]: `rigidity`;
//! - [`safe_velocity`]: the safety filter of every robot model;
//! - [`optimize`]: `edge-weights`, `add-edges`;
//! - [`control`]: the `control/step` endpoint; [`control_session`]: the same
//!   step as a long-lived session (its state kept between ticks);
//! - [`simulate`]: `simulate`, `compare`, with its parts [`scenario_wire`]
//!   (scenario documents) and [`run_price`] (a run's price);
//! - [`catalog`]: the shipped scenarios and the laws, by name;
//! - [`decode`]: JSON bytes to typed requests, with pointers ([`nulls`]).

pub mod catalog;
pub mod common;
pub mod control;
pub mod control_session;
pub mod decode;
pub mod filter_report;
pub mod graph;
pub mod graph_input;
pub mod model_wire;
pub mod nulls;
pub mod obstacle_wire;
pub mod optimize;
pub mod period_price;
pub mod rigidity;
pub mod row;
pub mod run_price;
pub mod safe_velocity;
pub mod scenario_wire;
pub mod scene_wire;
pub mod simulate;
pub mod warm_wire;

use std::time::Duration;

use serde::de::DeserializeOwned;
use serde::Serialize;
use serde_json::Value;

use crate::config::Config;
use crate::cost::Cost;
use crate::deadline::Deadline;
use crate::validate::Invalids;

/// Why a use case gave no answer; every variant is the caller's to report.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ServiceError {
    /// The document is not JSON.
    #[error("{0}")]
    Malformed(String),
    /// Values that break the contract, with pointers.
    #[error("{0}")]
    Invalid(Invalids),
    /// The time budget (this long) ran out before an answer.
    #[error("the request exceeded its time budget of {} ms", .0.as_millis())]
    Timeout(Duration),
    /// A bug: an invariant of the service failed.
    #[error("{0}")]
    Internal(String),
}

impl From<Invalids> for ServiceError {
    fn from(e: Invalids) -> Self {
        Self::Invalid(e)
    }
}

impl ServiceError {
    /// One invalid value.
    pub fn invalid(pointer: impl Into<String>, detail: impl Into<String>) -> Self {
        Self::Invalid(Invalids::one(pointer, detail))
    }
}

/// How far a use case that runs periods has got: period `period` of
/// `periods` in run `run` of `runs` (a comparison runs one per law).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub struct Progress {
    /// The run now going, from 0.
    pub run: usize,
    /// Runs in all.
    pub runs: usize,
    /// Periods of this run done.
    pub period: usize,
    /// Periods each run has.
    pub periods: usize,
}

/// One endpoint's computation.
pub trait UseCase: 'static {
    /// The POST path that serves it.
    const PATH: &'static str;
    /// The request document.
    type Request: DeserializeOwned + Send + 'static;
    /// The response document.
    type Response: Serialize + Send + 'static;
    /// What the request will cost, estimated from its size in O(n) or
    /// O(edges) before anything large is built; a request over
    /// [`Config::cost_limits`] is an `Invalid` naming the field to change
    /// (see [`admit`]). The default is for use cases whose work is linear in
    /// the request and already bounded by its body size.
    fn cost(config: &Config, req: &Self::Request) -> Result<Cost, ServiceError> {
        let _ = (config, req);
        Ok(Cost::default())
    }
    /// A bound on the scalar operations of the whole request (validation,
    /// the work, the report) that holds by construction, for requests small
    /// enough to run on the async thread that parsed them, outside the solve
    /// budget (see [`crate::cost::INLINE_WORK`]). `None` (the default) is
    /// "not bounded without a deadline": the request is admitted by the
    /// solve budget. An estimate that can read 0 for work it does not know
    /// must never be returned here.
    fn inline_work(config: &Config, req: &Self::Request) -> Option<f64> {
        let _ = (config, req);
        None
    }
    /// `Some(price)` when [`UseCase::cost`] is itself work worth admitting
    /// (a symbolic factorisation): it then runs inside the solve budget,
    /// holding `price`, instead of on an async thread. `None` (the default):
    /// the estimate is O(n) or O(edges), no more than parsing the body.
    fn estimate_price(config: &Config, req: &Self::Request) -> Option<Cost> {
        let _ = (config, req);
        None
    }
    /// Validates, computes and encodes.
    fn run(
        config: &Config,
        req: Self::Request,
        deadline: &Deadline,
    ) -> Result<Self::Response, ServiceError>;
    /// True when [`UseCase::run_reporting`] reports progress, so the
    /// adapter may stream it to a client that asks.
    const REPORTS_PROGRESS: bool = false;
    /// [`UseCase::run`], calling `progress` as the work advances (after
    /// validation: a request refused is refused before any report).
    fn run_reporting(
        config: &Config,
        req: Self::Request,
        deadline: &Deadline,
        progress: &mut dyn FnMut(Progress),
    ) -> Result<Self::Response, ServiceError> {
        let _ = progress;
        Self::run(config, req, deadline)
    }
}

/// `cost` if it fits the configured limits; else a 422 at `pointer` that
/// says what the request would build (`what`, for example "5000 agents with
/// no u_max means 12.5M pair rows"), what that costs, and `advice` on how
/// to change it.
pub fn admit(
    config: &Config,
    cost: Cost,
    pointer: &str,
    what: impl std::fmt::Display,
    advice: &str,
) -> Result<Cost, ServiceError> {
    config
        .cost_limits()
        .admit(cost)
        .map_err(|e| ServiceError::invalid(pointer, format!("{what}, which needs {e}; {advice}")))
}

/// Parses `body`, admits it by cost, runs the use case, and encodes its answer as JSON.
pub fn run_json<U: UseCase>(
    config: &Config,
    body: &[u8],
    deadline: &Deadline,
) -> Result<Value, ServiceError> {
    let req = decode::parse::<U::Request>(body)?;
    U::cost(config, &req)?;
    let res = U::run(config, req, deadline)?;
    serde_json::to_value(res).map_err(|e| ServiceError::Internal(e.to_string()))
}

/// Something done once per use case, with its type (the HTTP adapter adds a
/// route; the offline table stores [`run_json`]).
pub trait VisitUseCases {
    /// Called once per use case, in the documented order.
    fn visit<U: UseCase>(&mut self);
}

/// A use case by path, type-erased for the offline callers.
pub struct Endpoint {
    /// The POST path.
    pub path: &'static str,
    /// [`run_json`] of its use case.
    pub run: fn(&Config, &[u8], &Deadline) -> Result<Value, ServiceError>,
}

/// The one list of endpoints: visits every use case in the documented order.
pub fn visit_use_cases(v: &mut impl VisitUseCases) {
    v.visit::<graph::Laplacian>();
    v.visit::<graph::Spectrum>();
    v.visit::<rigidity::Rigidity>();
    v.visit::<safe_velocity::SafeVelocity>();
    v.visit::<control::Step>();
    v.visit::<optimize::EdgeWeights>();
    v.visit::<optimize::AddEdges>();
    v.visit::<simulate::Simulate>();
    v.visit::<simulate::Compare>();
}

struct Table(Vec<Endpoint>);

impl VisitUseCases for Table {
    fn visit<U: UseCase>(&mut self) {
        self.0.push(Endpoint {
            path: U::PATH,
            run: run_json::<U>,
        });
    }
}

/// Every POST endpoint, in the documented order.
pub fn endpoints() -> Vec<Endpoint> {
    let mut t = Table(Vec::new());
    visit_use_cases(&mut t);
    t.0
}

/// The use case at `path` run on `body`; `None` for an unknown path.
pub fn handle(
    path: &str,
    body: &[u8],
    config: &Config,
    deadline: &Deadline,
) -> Option<Result<Value, ServiceError>> {
    endpoints()
        .into_iter()
        .find(|e| e.path == path)
        .map(|e| (e.run)(config, body, deadline))
}
