//! A control session: one team's loop of `control/step` calls with the
//! scene parsed and validated once and the law's state kept on the server.
//!
//! A session is a faster road to the answers of `POST /v1/control/step`,
//! never different answers: each tick is the stateless step of the open
//! request, completed by the tick's rows, from the state the previous tick
//! left (`tests/sessions.rs` holds every law and model to it). The messages
//! are those of `docs/api.md`, "Control sessions"; the transport (the
//! WebSocket, its limits and close codes) is the adapter's.
//!
//! Pointers in a tick's problems name the fields of the step request the
//! tick completes: `/positions/3` is the tick's own row, `/filter/radii` a
//! field of the open request.

use std::time::Instant;

use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

use super::control::{step_from, validate_step, StateWire, StepRequest, StepResponse};
use super::obstacle_wire::ObstacleWire;
use super::row::Row;
use super::scene_wire::GoalWire;
use super::ServiceError;
use crate::config::Config;
use crate::control::LawState;
use crate::deadline::Deadline;
use crate::validate::Invalids;

/// When the server sends the law's state back.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Deserialize, Serialize, JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum SendState {
    /// With every tick's controls: a client can resume anywhere at any tick.
    #[default]
    Every,
    /// Once, in the `closed` message.
    OnClose,
    /// Never: the session cannot be resumed elsewhere.
    Never,
}

/// `{"type": "open", ...}`: the scene, once.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct OpenMessage {
    /// Always `open`.
    #[serde(rename = "type")]
    pub kind: String,
    /// A `control/step` request: its rows are the team at open, which fix
    /// its size and dimension; each tick replaces them.
    pub request: StepRequest,
    /// The state to resume from, as an earlier answer returned it (from any
    /// replica).
    pub state: Option<StateWire>,
    /// When the state comes back.
    #[serde(default)]
    pub send_state: SendState,
}

/// `{"type": "tick", ...}`: one control period's rows.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TickMessage {
    /// Always `tick`.
    #[serde(rename = "type")]
    pub kind: String,
    /// The client's number for the tick, increasing.
    pub seq: u64,
    /// Agent positions (not for unicycles).
    pub positions: Option<Vec<Row>>,
    /// Unicycles: poses [x, y, theta].
    pub poses: Option<Vec<Row>>,
    /// Double integrators: velocities.
    pub velocities: Option<Vec<Row>>,
    /// The obstacles now, when they move (replaces the open request's).
    pub obstacles: Option<Vec<ObstacleWire>>,
    /// The goal now, when it moves.
    pub goal: Option<GoalWire>,
}

/// A client's message, read by its `type`.
#[derive(Debug, Clone)]
pub enum ClientMessage {
    /// Open the session.
    Open(Box<OpenMessage>),
    /// One tick.
    Tick(TickMessage),
    /// End the session.
    Close,
}

/// Only the `type` member (every other member is read by the typed parse).
#[derive(Deserialize)]
struct Kind {
    #[serde(rename = "type")]
    kind: Option<String>,
    seq: Option<serde_json::Value>,
}

/// Why a frame is not a message the session can answer with an `error`.
#[derive(Debug, Clone, PartialEq)]
pub enum Unreadable {
    /// Not JSON, or JSON without a known `type`: the connection is not
    /// speaking the protocol (close 1007).
    NotAMessage(String),
    /// A known message whose members break the contract, with the tick's
    /// `seq` when it could be read: answered by an `error`.
    Invalid(Option<u64>, ServiceError),
}

/// Reads one text frame.
pub fn read_message(text: &[u8]) -> Result<ClientMessage, Unreadable> {
    let not = |why: String| Unreadable::NotAMessage(why);
    let kind: Kind = super::decode::parse(text).map_err(|e| not(e.to_string()))?;
    let seq = kind.seq.as_ref().and_then(serde_json::Value::as_u64);
    let typed = |e: ServiceError| match e {
        ServiceError::Malformed(m) => not(m),
        e => Unreadable::Invalid(seq, e),
    };
    match kind.kind.as_deref() {
        Some("open") => super::decode::parse(text)
            .map(|m| ClientMessage::Open(Box::new(m)))
            .map_err(typed),
        Some("tick") => super::decode::parse(text)
            .map(ClientMessage::Tick)
            .map_err(typed),
        Some("close") => Ok(ClientMessage::Close),
        Some(other) => Err(not(format!(
            "unknown message type {other:?}: expected open, tick or close"
        ))),
        None => Err(not("a message needs a \"type\"".into())),
    }
}

/// `{"type": "opened", ...}`.
#[derive(Debug, Clone, Serialize, JsonSchema)]
pub struct Opened {
    /// Always `opened`.
    #[serde(rename = "type")]
    pub kind: &'static str,
    /// The session's id (for logs; a session lives on one connection).
    pub session: String,
    /// Agents in the team.
    pub n: usize,
    /// Its dimension (2 or 3).
    pub dim: usize,
    /// Its robot model.
    pub model: &'static str,
}

/// `{"type": "controls", ...}`: the `control/step` answer of one tick.
#[derive(Debug, Clone, Serialize)]
pub struct Controls {
    /// Always `controls`.
    #[serde(rename = "type")]
    pub kind: &'static str,
    /// The tick's `seq`.
    pub seq: u64,
    /// Microseconds from the tick's arrival to its answer.
    pub server_us: u64,
    /// The step's answer (`state` only when the client asked for it).
    #[serde(flatten)]
    pub step: StepResponse,
}

/// `{"type": "closed", ...}`: the last message of a session.
#[derive(Debug, Clone, Serialize)]
pub struct Closed {
    /// Always `closed`.
    #[serde(rename = "type")]
    pub kind: &'static str,
    /// Ticks answered with controls.
    pub ticks: u64,
    /// The state to resume from (unless the client asked for none).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub state: Option<StateWire>,
}

/// One open session.
#[derive(Debug)]
pub struct ControlSession {
    /// The open request, its rows taken out.
    scene: StepRequest,
    state: LawState,
    n: usize,
    send_state: SendState,
    last_seq: Option<u64>,
    ticks: u64,
}

/// A tick made into the step request it completes, ready to run.
#[derive(Debug)]
pub struct Tick {
    /// The tick's `seq`.
    pub seq: u64,
    /// The step request (its `state` is unused: the session's is passed).
    pub request: StepRequest,
    /// The state the step starts from.
    pub state: LawState,
    /// Whether the answer carries the new state.
    pub send_state: bool,
}

impl ControlSession {
    /// Validates the scene at the open request's rows (pointers under
    /// `/request`, the state's under `/state`) and returns the session and
    /// its `opened` message.
    pub fn open(
        config: &Config,
        msg: OpenMessage,
        id: String,
    ) -> Result<(Self, Opened), ServiceError> {
        let mut errs = Invalids::default();
        if msg.request.state.is_some() {
            errs.push(
                "/request/state",
                "a session resumes from the state beside the request (/state)",
            );
        }
        let state = msg.state.map(|s| s.into_state(&mut errs));
        errs.into_result()?;
        let (n, dim, model) = validate_step(config, msg.request.clone()).map_err(under_request)?;
        let mut scene = msg.request;
        (scene.positions, scene.poses, scene.velocities) = (None, None, None);
        let opened = Opened {
            kind: "opened",
            session: id,
            n,
            dim,
            model,
        };
        let session = Self {
            scene,
            state: state.unwrap_or_default(),
            n,
            send_state: msg.send_state,
            last_seq: None,
            ticks: 0,
        };
        Ok((session, opened))
    }

    /// What opening costs: the price of the open request's step (a 422
    /// under `/request` when it can never fit), as a step is priced before
    /// it is validated.
    pub fn open_cost(
        config: &Config,
        msg: &OpenMessage,
    ) -> Result<crate::cost::Cost, ServiceError> {
        <super::control::Step as super::UseCase>::cost(config, &msg.request).map_err(under_request)
    }

    /// The open request's bound on scalar operations when it is small
    /// enough to validate inline (see [`super::UseCase::inline_work`]).
    pub fn open_inline_work(msg: &OpenMessage) -> Option<f64> {
        let links = msg
            .state
            .as_ref()
            .and_then(|s| s.links.as_ref())
            .map_or(0, Vec::len);
        super::control::inline_work(&msg.request, links)
    }

    /// The step request a tick completes, or why the tick cannot run (its
    /// `seq` not above the last one, or rows for another team).
    pub fn tick(&self, msg: TickMessage) -> Result<Tick, ServiceError> {
        let mut errs = Invalids::default();
        if let Some(last) = self.last_seq.filter(|&last| msg.seq <= last) {
            errs.push(
                "/seq",
                format!("must increase: the last tick answered was {last}"),
            );
        }
        for (at, rows) in [
            ("/positions", &msg.positions),
            ("/poses", &msg.poses),
            ("/velocities", &msg.velocities),
        ] {
            if let Some(r) = rows.as_ref().filter(|r| r.len() != self.n) {
                errs.push(
                    at,
                    format!("has {} rows; the session's team has {}", r.len(), self.n),
                );
            }
        }
        errs.into_result()?;
        let mut request = self.scene.clone();
        (request.positions, request.poses, request.velocities) =
            (msg.positions, msg.poses, msg.velocities);
        if let Some(obstacles) = msg.obstacles {
            request.obstacles = obstacles;
        }
        if msg.goal.is_some() {
            request.goal = msg.goal;
        }
        Ok(Tick {
            seq: msg.seq,
            request,
            state: self.state.clone(),
            send_state: self.send_state == SendState::Every,
        })
    }

    /// Records a tick answered with `state` as its new state.
    pub fn advance(&mut self, seq: u64, state: LawState) {
        self.last_seq = Some(seq);
        self.state = state;
        self.ticks += 1;
    }

    /// The `closed` message.
    pub fn closed(&self) -> Closed {
        Closed {
            kind: "closed",
            ticks: self.ticks,
            state: (self.send_state != SendState::Never)
                .then(|| StateWire::from_state(&self.state)),
        }
    }
}

impl Tick {
    /// What the tick costs, as the stateless step of the same request is
    /// priced (a 422 naming the field when it can never fit).
    pub fn cost(&self, config: &Config) -> Result<crate::cost::Cost, ServiceError> {
        <super::control::Step as super::UseCase>::cost(config, &self.request)
    }

    /// The tick's bound on scalar operations when it is small enough to run
    /// inline (see [`super::UseCase::inline_work`]).
    pub fn inline_work(&self) -> Option<f64> {
        let links = self.state.links.as_ref().map_or(0, Vec::len);
        super::control::inline_work(&self.request, links)
    }

    /// Runs the tick: its `controls` message, encoded, and the new state.
    pub fn run(
        self,
        config: &Config,
        arrived: Instant,
        deadline: &Deadline,
    ) -> Result<(String, LawState), ServiceError> {
        let (mut step, state) = step_from(config, self.request, Some(self.state), deadline)?;
        if !self.send_state {
            step.state = None;
        }
        let msg = Controls {
            kind: "controls",
            seq: self.seq,
            server_us: arrived.elapsed().as_micros().min(u64::MAX as u128) as u64,
            step,
        };
        let text =
            serde_json::to_string(&msg).map_err(|e| ServiceError::Internal(e.to_string()))?;
        Ok((text, state))
    }
}

/// The open request's problems point into `/request`.
fn under_request(e: ServiceError) -> ServiceError {
    match e {
        ServiceError::Invalid(errs) => ServiceError::Invalid(errs.prefixed("/request")),
        e => e,
    }
}
