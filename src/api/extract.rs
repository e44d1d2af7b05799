//! The JSON body extractor: content type, size, syntax and shape checks,
//! each failure a problem naming the field.

use axum::body::Bytes;
use axum::extract::{FromRequest, Request};
use axum::http::header;
use serde::de::DeserializeOwned;

use std::sync::Arc;
use std::time::Duration;

use tokio::sync::Semaphore;

use super::error::ApiError;
use super::AppState;
use crate::app::decode::parse;

/// Like `axum::Json`, but failures carry JSON pointers (via
/// `serde_path_to_error`) and are split as the API promises: 415 wrong
/// content type, 413 too large, 400 not JSON, 422 JSON of the wrong shape.
///
/// The body is read and parsed inside the server's body budget
/// ([`BodyBudget`]): the permit for its bytes is taken before the first
/// byte is read and travels with the parsed value, so the handler holds it
/// until it answers.
pub struct JsonBody<T>(pub T, pub BodyPermit, pub std::time::Instant);

/// A request's share of the body budget.
pub type BodyPermit = tokio::sync::OwnedSemaphorePermit;

/// Body bytes in flight across all requests, in KiB permits.
#[derive(Debug, Clone)]
pub struct BodyBudget {
    kib: Arc<Semaphore>,
    max_body: usize,
}

/// Bodies up to this size are parsed on the async thread (tens of
/// microseconds); larger ones on a blocking thread.
const PARSE_INLINE_BYTES: usize = 256 * 1024;

impl BodyBudget {
    /// `total` bytes at once, one body at most `max_body`.
    pub fn new(total: usize, max_body: usize) -> Self {
        Self {
            kib: Arc::new(Semaphore::new(total.div_ceil(1024).max(1))),
            max_body,
        }
    }

    /// KiB free now.
    pub fn free_kib(&self) -> usize {
        self.kib.available_permits()
    }

    /// A permit for a body of `declared` bytes (the body limit when the
    /// length is not declared, as with chunked bodies), waiting at most
    /// `wait` for room.
    pub async fn take(
        &self,
        declared: Option<u64>,
        wait: Duration,
    ) -> Result<BodyPermit, ApiError> {
        let bytes = declared.map_or(self.max_body, |d| (d as usize).min(self.max_body));
        let kib = bytes.div_ceil(1024).max(1) as u32;
        tokio::time::timeout(wait, self.kib.clone().acquire_many_owned(kib))
            .await
            .map_err(|_| ApiError::Overloaded)?
            .map_err(|_| ApiError::Internal("body budget closed".into()))
    }
}

/// Reads `body` chunk by chunk and drops each, for at most `limit`.
async fn discard(body: axum::body::Body, limit: Duration) {
    use http_body_util::BodyExt;
    let mut body = body;
    let _ = tokio::time::timeout(limit, async {
        while let Some(frame) = body.frame().await {
            if frame.is_err() {
                break;
            }
        }
    })
    .await;
}

impl<T: DeserializeOwned + Send + 'static> FromRequest<AppState> for JsonBody<T> {
    type Rejection = axum::response::Response;

    async fn from_request(req: Request, state: &AppState) -> Result<Self, Self::Rejection> {
        // The request's time budget runs from here: waiting for room,
        // reading and parsing count against it.
        let arrived = std::time::Instant::now();
        use axum::response::IntoResponse;
        let json = req
            .headers()
            .get(header::CONTENT_TYPE)
            .and_then(|v| v.to_str().ok())
            .and_then(|v| v.split(';').next())
            .is_some_and(|m| {
                let m = m.trim().to_ascii_lowercase();
                m == "application/json" || (m.starts_with("application/") && m.ends_with("+json"))
            });
        if !json {
            return Err(ApiError::UnsupportedMediaType.into_response());
        }
        let declared = req
            .headers()
            .get(header::CONTENT_LENGTH)
            .and_then(|v| v.to_str().ok())
            .and_then(|v| v.parse::<u64>().ok());
        if declared.is_some_and(|d| d > state.config.max_body_bytes as u64) {
            // Refused before any room is taken: axum's limit would say 413
            // only after the permit.
            return Err(axum::http::StatusCode::PAYLOAD_TOO_LARGE.into_response());
        }
        // A body waits for room as a solve waits for a worker: at most half
        // the request's time budget.
        let wait = state.config.request_timeout / 2;
        let permit = match state.body_budget.take(declared, wait).await {
            Ok(p) => p,
            Err(e) => {
                // Read the refused body to its end without keeping it, so a
                // client that writes the whole body before reading (most
                // do) gets the 503 instead of a reset connection.
                discard(req.into_body(), state.config.body_timeout).await;
                return Err(e.into_response());
            }
        };
        let bytes = Bytes::from_request(req, state).await.map_err(|e| {
            // A slow client's body trips the body timeout deep in the
            // error chain: answer 408, not axum's generic 400.
            let mut source: Option<&(dyn std::error::Error + 'static)> = Some(&e);
            while let Some(err) = source {
                if err.is::<tower_http::timeout::TimeoutError>() {
                    return ApiError::BodyTimeout.into_response();
                }
                source = err.source();
            }
            e.into_response()
        })?;
        // A large body takes a fraction of a second to parse: off the async
        // threads, so probes and small requests keep answering.
        let parsed = if bytes.len() > PARSE_INLINE_BYTES {
            tokio::task::spawn_blocking(move || parse::<T>(&bytes))
                .await
                .map_err(|e| ApiError::Internal(format!("parse failed: {e}")).into_response())?
        } else {
            parse(&bytes)
        };
        parsed
            .map(|v| JsonBody(v, permit, arrived))
            .map_err(|e| ApiError::from(e).into_response())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[tokio::test]
    async fn bodies_share_the_budget_and_wait_for_room() {
        let b = BodyBudget::new(64 << 20, 32 << 20);
        let first = b.take(Some(30 << 20), Duration::ZERO).await.unwrap();
        let _second = b.take(Some(30 << 20), Duration::ZERO).await.unwrap();
        let third = b.take(Some(30 << 20), Duration::from_millis(50)).await;
        assert!(matches!(third, Err(ApiError::Overloaded)), "{third:?}");
        // An undeclared length takes the whole body limit.
        drop(first);
        let chunked = b.take(None, Duration::from_millis(50)).await;
        assert!(chunked.is_ok());
        assert_eq!(b.free_kib(), (64 << 10) - (30 << 10) - (32 << 10));
    }
}
