//! `GET /v1/control/session`: a control session over one WebSocket.
//!
//! The use case ([`crate::app::control_session`]) reads and answers the
//! messages; this adapter owns the transport: the session limit (a 503
//! before the upgrade), the message size limit (close 1009), the idle
//! timeout and protocol violations (1008, 1003, 1007), the solve budget each
//! tick runs under (an `error` with status 503 and a retry hint when it is
//! full, never a silent drop), a client that stops reading (disconnected
//! after the send timeout, never buffered for), and shutdown (1001 after
//! the drain, with the `closed` message and its state first).
//!
//! Ticks are read one at a time: one arriving while the previous one solves
//! waits in the connection (its TCP window, then the client's), so answers
//! come in order and a session holds at most one tick's work.

use std::sync::atomic::{AtomicU64, AtomicUsize, Ordering};
use std::sync::Arc;
use std::time::{Duration, Instant};

use axum::extract::ws::{CloseFrame, Message, Utf8Bytes, WebSocket, WebSocketUpgrade};
use axum::extract::State;
use axum::response::Response;
use serde::Serialize;
use tokio::sync::{watch, Notify};

use super::error::{ApiError, Problem};
use super::AppState;
use crate::app::control_session::{read_message, ClientMessage, ControlSession, Unreadable};
use crate::deadline::Deadline;

/// The route.
pub const PATH: &str = "/v1/control/session";

/// Close codes (RFC 6455, section 7.4.1).
mod code {
    pub const NORMAL: u16 = 1000;
    pub const GOING_AWAY: u16 = 1001;
    pub const UNSUPPORTED: u16 = 1003;
    pub const INVALID_PAYLOAD: u16 = 1007;
    pub const POLICY: u16 = 1008;
    pub const TOO_BIG: u16 = 1009;
}

/// How long a client told "overloaded" should wait before its next tick.
const RETRY_AFTER_MS: u64 = 1000;

/// The sessions one server holds: how many are open, and the signal that
/// closes them all at shutdown.
#[derive(Debug)]
pub struct Sessions {
    open: AtomicUsize,
    next_id: AtomicU64,
    closing: watch::Sender<bool>,
    all_closed: Notify,
}

impl Default for Sessions {
    fn default() -> Self {
        Self {
            open: AtomicUsize::new(0),
            next_id: AtomicU64::new(0),
            closing: watch::Sender::new(false),
            all_closed: Notify::new(),
        }
    }
}

/// One open session's place in [`Sessions`], given back when dropped.
pub struct Slot {
    sessions: Arc<Sessions>,
    id: u64,
}

impl Drop for Slot {
    fn drop(&mut self) {
        if self.sessions.open.fetch_sub(1, Ordering::AcqRel) == 1 {
            self.sessions.all_closed.notify_waiters();
        }
    }
}

impl Sessions {
    /// A place for one more session, unless `limit` are open or the server
    /// is shutting down.
    fn admit(self: &Arc<Self>, limit: usize) -> Option<Slot> {
        if *self.closing.borrow() {
            return None;
        }
        let was = self.open.fetch_add(1, Ordering::AcqRel);
        let slot = Slot {
            sessions: self.clone(),
            id: self.next_id.fetch_add(1, Ordering::Relaxed),
        };
        // Dropping the slot gives the place back.
        (was < limit).then_some(slot)
    }

    /// Sessions open now.
    pub fn open(&self) -> usize {
        self.open.load(Ordering::Acquire)
    }

    /// Asks every session to send its `closed` message and close with 1001;
    /// new upgrades are refused from now on.
    pub fn close_all(&self) {
        self.closing.send_replace(true);
    }

    /// Resolves once no session is open.
    pub async fn drained(&self) {
        loop {
            let notified = self.all_closed.notified();
            if self.open() == 0 {
                return;
            }
            notified.await;
        }
    }
}

/// The upgrade: refused with a 503 (and `Retry-After`) when the server
/// holds its maximum of sessions, before any socket exists.
pub async fn upgrade(
    State(state): State<AppState>,
    ws: WebSocketUpgrade,
) -> Result<Response, ApiError> {
    let limit = state.config.max_sessions;
    let slot = state
        .sessions
        .admit(limit)
        .ok_or(ApiError::TooManySessions(limit))?;
    let max = state.config.session_max_message;
    Ok(ws
        .max_message_size(max)
        .max_frame_size(max)
        .on_upgrade(move |socket| async move {
            Connection {
                socket,
                state,
                slot,
            }
            .run()
            .await;
        }))
}

/// `{"type": "error", ...}`: a tick the session could not answer.
#[derive(Serialize)]
struct ErrorMessage {
    #[serde(rename = "type")]
    kind: &'static str,
    #[serde(skip_serializing_if = "Option::is_none")]
    seq: Option<u64>,
    problem: Problem,
    #[serde(skip_serializing_if = "Option::is_none")]
    retry_after_ms: Option<u64>,
}

impl ErrorMessage {
    fn new(seq: Option<u64>, e: &ApiError) -> Self {
        let overloaded = matches!(e, ApiError::Overloaded);
        Self {
            kind: "error",
            seq,
            problem: e.problem(),
            retry_after_ms: overloaded.then_some(RETRY_AFTER_MS),
        }
    }
}

/// Why the loop stopped.
enum End {
    /// Close with this code and reason.
    Close(u16, String),
    /// The connection is gone (or cannot take a close frame).
    Gone,
}

struct Connection {
    socket: WebSocket,
    state: AppState,
    slot: Slot,
}

impl Connection {
    async fn run(mut self) {
        let mut session = None;
        let end = self.serve(&mut session).await;
        if let End::Close(code, reason) = end {
            if let Some(s) = &session {
                // The client may be gone already: nothing to do then.
                let _ = self.send(Message::Text(encode(&s.closed()).into())).await;
            }
            let frame = CloseFrame {
                code,
                reason: Utf8Bytes::from(reason),
            };
            let _ = self.send(Message::Close(Some(frame))).await;
        }
    }

    /// Reads and answers messages until the session ends.
    async fn serve(&mut self, session: &mut Option<ControlSession>) -> End {
        let mut closing = self.state.sessions.closing.subscribe();
        let idle = self.state.config.session_idle;
        loop {
            let next = tokio::select! {
                biased;
                _ = closing.wait_for(|c| *c) => {
                    return End::Close(code::GOING_AWAY, "server shutting down".into());
                }
                next = tokio::time::timeout(idle, self.socket.recv()) => next,
            };
            let frame = match next {
                Err(_) => {
                    let why = format!("idle for {} ms", idle.as_millis());
                    return End::Close(code::POLICY, why);
                }
                Ok(None) => return End::Gone,
                Ok(Some(Err(e))) => return read_error(e),
                Ok(Some(Ok(frame))) => frame,
            };
            let text = match frame {
                Message::Text(t) => t,
                Message::Binary(_) => {
                    let why = "binary frames are not spoken here: send JSON text";
                    return End::Close(code::UNSUPPORTED, why.into());
                }
                // Pings are answered by the socket itself.
                Message::Ping(_) | Message::Pong(_) => continue,
                Message::Close(_) => return End::Gone,
            };
            let arrived = Instant::now();
            // Parsing counts against the body budget, as a request body's
            // does: many sessions' large messages are not parsed at once.
            let parsing = self
                .state
                .body_budget
                .take(Some(text.len() as u64), Duration::from_secs(1))
                .await;
            let Ok(parsing) = parsing else {
                self.state.metrics.tick("overloaded");
                let answer = error_text(None, &ApiError::Overloaded);
                if self.send(Message::Text(answer.into())).await.is_err() {
                    return End::Gone;
                }
                continue;
            };
            let read = read_message(text.as_bytes());
            drop((parsing, text));
            let answer = match (read, session.as_mut()) {
                (Err(Unreadable::NotAMessage(why)), _) => {
                    return End::Close(code::INVALID_PAYLOAD, why);
                }
                (Err(Unreadable::Invalid(seq, e)), _) => {
                    self.state.metrics.tick("error");
                    error_text(seq, &e.into())
                }
                (Ok(ClientMessage::Open(_)), Some(_)) => {
                    return End::Close(code::POLICY, "the session is already open".into());
                }
                (Ok(ClientMessage::Open(msg)), None) => {
                    let id = format!("s{}", self.slot.id);
                    match open(&self.state, *msg, id).await {
                        Ok((s, opened)) => {
                            *session = Some(s);
                            encode(&opened)
                        }
                        Err(e) => error_text(None, &e),
                    }
                }
                (Ok(ClientMessage::Tick(_)), None) => {
                    return End::Close(code::POLICY, "a tick before open".into());
                }
                (Ok(ClientMessage::Tick(msg)), Some(s)) => tick(&self.state, s, msg, arrived).await,
                (Ok(ClientMessage::Close), _) => {
                    return End::Close(code::NORMAL, "closed by the client".into());
                }
            };
            if self.send(Message::Text(answer.into())).await.is_err() {
                return End::Gone;
            }
        }
    }

    /// Sends one frame, or gives up on a client that does not read it.
    async fn send(&mut self, msg: Message) -> Result<(), ()> {
        let within = self.state.config.session_send_timeout;
        match tokio::time::timeout(within, self.socket.send(msg)).await {
            Ok(Ok(())) => Ok(()),
            _ => Err(()),
        }
    }
}

/// Opens a session as a step is admitted: priced first (a 422 when it can
/// never fit), validated on the async thread only when the step's inline
/// bound holds, else under the solve budget at the step's price.
async fn open(
    state: &AppState,
    msg: crate::app::control_session::OpenMessage,
    id: String,
) -> Result<(ControlSession, crate::app::control_session::Opened), ApiError> {
    let config = state.config.clone();
    let cost = ControlSession::open_cost(&config, &msg)?;
    let inline = cost.is_trivial()
        && ControlSession::open_inline_work(&msg).is_some_and(|w| w <= crate::cost::INLINE_WORK);
    if inline {
        return Ok(ControlSession::open(&config, msg, id)?);
    }
    let run = move |_: Deadline| ControlSession::open(&config, msg, id).map_err(ApiError::from);
    let budget = state.config.tick_timeout;
    state
        .budget
        .run(budget, cost, run)
        .await
        .map(|(out, _held)| out)
}

/// One tick under the solve budget (inline when it is microseconds of
/// work by construction), as `POST /v1/control/step` runs.
async fn tick(
    state: &AppState,
    session: &mut ControlSession,
    msg: crate::app::control_session::TickMessage,
    arrived: Instant,
) -> String {
    let seq = msg.seq;
    let config = state.config.clone();
    let tick = match session.tick(msg) {
        Ok(t) => t,
        Err(e) => {
            state.metrics.tick("error");
            return error_text(Some(seq), &e.into());
        }
    };
    let cost = match tick.cost(&config) {
        Ok(c) => c,
        Err(e) => {
            state.metrics.tick("error");
            return error_text(Some(seq), &e.into());
        }
    };
    let budget = config.tick_timeout;
    let _running = state.in_flight.enter(PATH);
    let inline = cost.is_trivial()
        && tick
            .inline_work()
            .is_some_and(|w| w <= crate::cost::INLINE_WORK);
    let ran = if inline {
        tick.run(&config, arrived, &Deadline::after(budget))
            .map_err(ApiError::from)
    } else {
        let left = budget.saturating_sub(arrived.elapsed());
        let run = move |d: Deadline| tick.run(&config, arrived, &d).map_err(ApiError::from);
        state
            .budget
            .run(left, cost, run)
            .await
            .map(|(out, _held)| out)
    };
    match ran {
        Ok((text, law_state)) => {
            session.advance(seq, law_state);
            state.metrics.tick("controls");
            text
        }
        Err(e) => {
            let outcome = if matches!(e, ApiError::Overloaded) {
                "overloaded"
            } else {
                "error"
            };
            state.metrics.tick(outcome);
            error_text(Some(seq), &e)
        }
    }
}

/// A read error: a message over the size limit closes with 1009; anything
/// else means the connection is broken.
fn read_error(e: axum::Error) -> End {
    let too_big = e
        .into_inner()
        .downcast_ref::<tungstenite::Error>()
        .is_some_and(|e| matches!(e, tungstenite::Error::Capacity(_)));
    if too_big {
        End::Close(code::TOO_BIG, "message over the size limit".into())
    } else {
        End::Gone
    }
}

fn error_text(seq: Option<u64>, e: &ApiError) -> String {
    encode(&ErrorMessage::new(seq, e))
}

fn encode(msg: &impl Serialize) -> String {
    // The messages are plain data with finite numbers: encoding cannot fail.
    serde_json::to_string(msg).unwrap_or_else(|e| {
        tracing::error!(%e, "a session message did not encode");
        r#"{"type":"error","problem":{"type":"/problems/internal","title":"Internal Server Error","status":500,"detail":"a message did not encode; this is a bug"}}"#.into()
    })
}

/// Waits (at most `within`) for every session to close after
/// [`Sessions::close_all`].
pub async fn drain(sessions: &Sessions, within: Duration) {
    if tokio::time::timeout(within, sessions.drained())
        .await
        .is_err()
    {
        tracing::warn!(
            open = sessions.open(),
            "sessions still open after the drain timeout"
        );
    }
}
