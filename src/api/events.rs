//! Progress as server-sent events, for the use cases that run periods
//! (`simulate`, `compare`): a request that sends `Accept:
//! text/event-stream` gets `progress` events while it runs and one
//! `result` event (the JSON answer) or `problem` event (an RFC 9457
//! document) at the end.
//!
//! Admission is the same as for a JSON answer: the request is priced and
//! admitted by the solve budget, and the events begin only once the work
//! reports its first period, after validation. So a request refused (422,
//! 503, 413) gets its usual status and problem document; only a failure
//! after the first period (a 504 past the deadline) arrives as a `problem`
//! event inside a 200.
//!
//! Reports are coalesced on the worker thread, at most one every
//! [`EVERY`], into a channel of a few slots (a full channel drops the
//! report, never blocks the work): a slow reader costs the work nothing.

use std::collections::VecDeque;
use std::future::Future;
use std::pin::Pin;
use std::task::{Context, Poll};
use std::time::{Duration, Instant};

use axum::body::Bytes;
use axum::http::{header, HeaderMap, HeaderValue};
use axum::response::Response;
use http_body::{Body, Frame, SizeHint};
use tokio::sync::mpsc;
use tokio::task::JoinHandle;

use super::budget::Held;
use super::{ApiError, AppState};
use crate::app::{Progress, UseCase};
use crate::config::Config;
use crate::cost::Cost;

/// The shortest time between two progress events.
pub const EVERY: Duration = Duration::from_millis(100);

/// The answer's bytes go out in slices of this size.
const SLICE: usize = 256 << 10;

type Answer = Result<(Vec<u8>, Held), ApiError>;

/// True when the client lists `text/event-stream` among what it accepts.
pub fn wanted(headers: &HeaderMap) -> bool {
    headers
        .get_all(header::ACCEPT)
        .iter()
        .filter_map(|v| v.to_str().ok())
        .flat_map(|v| v.split(','))
        .any(|m| {
            m.split(';')
                .next()
                .is_some_and(|t| t.trim().eq_ignore_ascii_case("text/event-stream"))
        })
}

/// Runs `U` on the solve budget and answers with its events, or with the
/// error that stopped it before its first period.
pub async fn respond<U: UseCase>(
    state: &AppState,
    config: std::sync::Arc<Config>,
    req: U::Request,
    cost: Cost,
    left: Duration,
) -> Result<Response, ApiError> {
    let (tx, mut rx) = mpsc::channel::<Progress>(4);
    let budget = state.budget.clone();
    let mut task: JoinHandle<Answer> = tokio::spawn(async move {
        budget
            .run(left, cost, move |d| {
                let mut last: Option<Instant> = None;
                let mut report = |p: Progress| {
                    if last.is_none_or(|t| t.elapsed() >= EVERY) {
                        last = Some(Instant::now());
                        let _ = tx.try_send(p);
                    }
                };
                let res = U::run_reporting(&config, req, &d, &mut report)?;
                serde_json::to_vec(&res).map_err(|e| ApiError::Internal(e.to_string()))
            })
            .await
    });
    let first = tokio::select! {
        biased;
        p = rx.recv() => p,
        done = &mut task => return answered(rx, done),
    };
    // `None`: the work ended without a report; its answer decides.
    let Some(first) = first else {
        return answered(rx, task.await);
    };
    let mut body = EventBody::new(rx, Some(task));
    body.queue.push_back(progress_event(&first));
    Ok(body.into_response())
}

/// The work ended before its first report: its error keeps its status; an
/// answer is a stream of one `result` event.
fn answered(
    rx: mpsc::Receiver<Progress>,
    done: Result<Answer, tokio::task::JoinError>,
) -> Result<Response, ApiError> {
    let mut body = EventBody::new(rx, None);
    body.finish(Ok(joined(done)?));
    Ok(body.into_response())
}

fn joined(done: Result<Answer, tokio::task::JoinError>) -> Answer {
    done.map_err(|e| ApiError::Internal(format!("solver task failed: {e}")))?
}

fn progress_event(p: &Progress) -> Bytes {
    let data = serde_json::to_string(p).unwrap_or_default();
    Bytes::from(format!("event: progress\ndata: {data}\n\n"))
}

/// The event stream: progress while the work runs, then its answer.
pub struct EventBody {
    progress: Option<mpsc::Receiver<Progress>>,
    task: Option<JoinHandle<Answer>>,
    queue: VecDeque<Bytes>,
    held: Option<Held>,
}

impl EventBody {
    fn new(rx: mpsc::Receiver<Progress>, task: Option<JoinHandle<Answer>>) -> Self {
        Self {
            progress: Some(rx),
            task,
            queue: VecDeque::new(),
            held: None,
        }
    }

    /// Queues the last event; later reports are dropped.
    fn finish(&mut self, answer: Answer) {
        self.progress = None;
        self.task = None;
        match answer {
            Ok((bytes, held)) => {
                self.held = Some(held);
                self.queue
                    .push_back(Bytes::from_static(b"event: result\ndata: "));
                // serde_json's compact output has no newline: one data line.
                self.queue.push_back(Bytes::from(bytes));
                self.queue.push_back(Bytes::from_static(b"\n\n"));
            }
            Err(e) => {
                let problem = serde_json::to_string(&e.problem()).unwrap_or_default();
                self.queue
                    .push_back(Bytes::from(format!("event: problem\ndata: {problem}\n\n")));
            }
        }
    }

    fn into_response(self) -> Response {
        let mut res = Response::new(axum::body::Body::new(self));
        let h = res.headers_mut();
        h.insert(
            header::CONTENT_TYPE,
            HeaderValue::from_static("text/event-stream"),
        );
        h.insert(header::CACHE_CONTROL, HeaderValue::from_static("no-store"));
        res
    }
}

impl Body for EventBody {
    type Data = Bytes;
    type Error = std::convert::Infallible;

    fn poll_frame(
        mut self: Pin<&mut Self>,
        cx: &mut Context<'_>,
    ) -> Poll<Option<Result<Frame<Bytes>, Self::Error>>> {
        loop {
            if let Some(front) = self.queue.front_mut() {
                let slice = front.split_to(front.len().min(SLICE));
                if front.is_empty() {
                    self.queue.pop_front();
                }
                return Poll::Ready(Some(Ok(Frame::data(slice))));
            }
            if let Some(rx) = self.progress.as_mut() {
                match rx.poll_recv(cx) {
                    Poll::Ready(Some(p)) => {
                        return Poll::Ready(Some(Ok(Frame::data(progress_event(&p)))))
                    }
                    // The work has ended (its sender dropped): its answer is next.
                    Poll::Ready(None) => self.progress = None,
                    Poll::Pending => {}
                }
            }
            let Some(task) = self.task.as_mut() else {
                self.held = None;
                return Poll::Ready(None);
            };
            // A 504 answers while the work may still hold its sender.
            match Pin::new(task).poll(cx) {
                Poll::Ready(done) => {
                    let answer = joined(done);
                    self.finish(answer);
                }
                Poll::Pending => return Poll::Pending,
            }
        }
    }

    fn is_end_stream(&self) -> bool {
        self.queue.is_empty() && self.progress.is_none() && self.task.is_none()
    }

    fn size_hint(&self) -> SizeHint {
        SizeHint::default()
    }
}
