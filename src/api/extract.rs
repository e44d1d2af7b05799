//! The JSON body extractor: content type, size, syntax and shape checks,
//! each failure a problem naming the field.

use axum::body::Bytes;
use axum::extract::{FromRequest, Request};
use axum::http::header;
use serde::de::DeserializeOwned;

use super::error::ApiError;
use crate::app::decode::parse;

/// Like `axum::Json`, but failures carry JSON pointers (via
/// `serde_path_to_error`) and are split as the API promises: 415 wrong
/// content type, 413 too large, 400 not JSON, 422 JSON of the wrong shape.
pub struct JsonBody<T>(pub T);

impl<S: Send + Sync, T: DeserializeOwned> FromRequest<S> for JsonBody<T> {
    type Rejection = axum::response::Response;

    async fn from_request(req: Request, state: &S) -> Result<Self, Self::Rejection> {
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
        parse(&bytes)
            .map(JsonBody)
            .map_err(|e| ApiError::from(e).into_response())
    }
}
