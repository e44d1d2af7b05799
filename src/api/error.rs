//! The one error type of the API and its mapping to RFC 9457 problems.
//!
//! Handlers return [`ApiError`]; [`normalize`] turns every other 4xx/5xx the
//! stack produces (axum's 404/405 fallbacks, the body limit, timeouts) into
//! the same `application/problem+json` shape, keeping headers such as
//! `Allow` and `Retry-After`.

use axum::body::Body;
use axum::http::{header, HeaderValue, Response, StatusCode};
use axum::response::IntoResponse;
use serde::Serialize;

use crate::validate::Invalids;

/// The media type of every error body (RFC 9457).
pub const PROBLEM_JSON: &str = "application/problem+json";

/// Everything that can go wrong in a request, one variant per status.
#[derive(Debug, thiserror::Error)]
pub enum ApiError {
    /// 400: the body is not JSON.
    #[error("{0}")]
    MalformedJson(String),
    /// 415: the body is not declared as JSON.
    #[error("expected Content-Type: application/json")]
    UnsupportedMediaType,
    /// 408: the body did not arrive in time.
    #[error("the request body did not arrive within the body timeout")]
    BodyTimeout,
    /// 404: no resource by that name (the detail says which names exist).
    #[error("{0}")]
    NotFound(String),
    /// 422: values that break the contract, with pointers.
    #[error("{0}")]
    Invalid(Invalids),
    /// 401: no credentials, or credentials in the wrong place.
    #[error("{0}")]
    Unauthorized(String),
    /// 403: a bearer token that matches none of the configured ones.
    #[error("the bearer token is not one of this server's tokens")]
    Forbidden,
    /// 421: the `Host` is not one this server answers (its allow-list).
    #[error("this server does not answer for the host {0:?}; an operator can add it with --allowed-host")]
    MisdirectedHost(String),
    /// 503: the solve budget is full (sent with Retry-After).
    #[error("the solve budget is full; retry shortly")]
    Overloaded,
    /// 503: every control session the server holds is taken (sent with
    /// Retry-After).
    #[error("the server holds its maximum of {0} control sessions; retry shortly or close one")]
    TooManySessions(usize),
    /// 504: the time budget (ms) ran out.
    #[error("the request exceeded its time budget of {0} ms")]
    Timeout(u128),
    /// 500: a bug.
    #[error("{0}")]
    Internal(String),
}

impl From<Invalids> for ApiError {
    fn from(e: Invalids) -> Self {
        Self::Invalid(e)
    }
}

impl From<crate::app::ServiceError> for ApiError {
    fn from(e: crate::app::ServiceError) -> Self {
        use crate::app::ServiceError as S;
        match e {
            S::Malformed(m) => Self::MalformedJson(m),
            S::Invalid(i) => Self::Invalid(i),
            S::Timeout(d) => Self::Timeout(d.as_millis()),
            S::Internal(m) => Self::Internal(m),
        }
    }
}

impl ApiError {
    /// A 422 for one value.
    pub fn invalid(pointer: impl Into<String>, detail: impl Into<String>) -> Self {
        Self::Invalid(Invalids::one(pointer, detail))
    }

    /// The HTTP status of the error.
    pub fn status(&self) -> StatusCode {
        match self {
            Self::MalformedJson(_) => StatusCode::BAD_REQUEST,
            Self::UnsupportedMediaType => StatusCode::UNSUPPORTED_MEDIA_TYPE,
            Self::BodyTimeout => StatusCode::REQUEST_TIMEOUT,
            Self::NotFound(_) => StatusCode::NOT_FOUND,
            Self::Unauthorized(_) => StatusCode::UNAUTHORIZED,
            Self::Forbidden => StatusCode::FORBIDDEN,
            Self::MisdirectedHost(_) => StatusCode::MISDIRECTED_REQUEST,
            Self::Invalid(_) => StatusCode::UNPROCESSABLE_ENTITY,
            Self::Overloaded | Self::TooManySessions(_) => StatusCode::SERVICE_UNAVAILABLE,
            Self::Timeout(_) => StatusCode::GATEWAY_TIMEOUT,
            Self::Internal(_) => StatusCode::INTERNAL_SERVER_ERROR,
        }
    }

    /// The problem document (also what the CLI prints on failure).
    pub fn problem(&self) -> Problem {
        let status = self.status();
        let errors = match self {
            Self::Invalid(e) => {
                e.0.iter()
                    .map(|i| FieldError {
                        pointer: i.pointer.clone(),
                        detail: i.detail.clone(),
                    })
                    .collect()
            }
            _ => Vec::new(),
        };
        let detail = match self {
            Self::Invalid(e) if e.0.len() == 1 => format!(
                "{} is invalid: {}",
                pointer_name(&e.0[0].pointer),
                e.0[0].detail
            ),
            Self::Invalid(e) => format!("{} values are invalid: {e}", e.0.len()),
            other => other.to_string(),
        };
        Problem::new(status, detail, errors)
    }
}

fn pointer_name(p: &str) -> &str {
    if p.is_empty() {
        "the request body"
    } else {
        p
    }
}

/// One entry of a problem's `errors` member.
#[derive(Debug, Clone, Serialize)]
pub struct FieldError {
    /// RFC 6901 pointer to the value.
    pub pointer: String,
    /// Why it is refused.
    pub detail: String,
}

/// An RFC 9457 problem document.
#[derive(Debug, Clone, Serialize)]
pub struct Problem {
    /// A URI reference naming the kind of problem.
    #[serde(rename = "type")]
    pub type_: String,
    /// The status's reason phrase.
    pub title: String,
    /// The HTTP status.
    pub status: u16,
    /// What went wrong, for a person.
    pub detail: String,
    /// Every invalid value (422 only).
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub errors: Vec<FieldError>,
}

impl Problem {
    /// The problem document of a status.
    pub fn new(status: StatusCode, detail: String, errors: Vec<FieldError>) -> Self {
        let slug = match status.as_u16() {
            400 => "malformed-json",
            401 => "unauthorized",
            403 => "forbidden",
            404 => "not-found",
            405 => "method-not-allowed",
            408 => "request-timeout",
            413 => "body-too-large",
            415 => "unsupported-media-type",
            421 => "misdirected-host",
            422 => "validation",
            503 => "overloaded",
            504 => "timeout",
            _ => "internal",
        };
        Self {
            type_: format!("/problems/{slug}"),
            title: status.canonical_reason().unwrap_or("Error").to_string(),
            status: status.as_u16(),
            detail,
            errors,
        }
    }

    fn into_response_with(self, mut headers: axum::http::HeaderMap) -> Response<Body> {
        let status = StatusCode::from_u16(self.status).unwrap_or(StatusCode::INTERNAL_SERVER_ERROR);
        let body = serde_json::to_vec(&self).expect("problems serialize");
        headers.insert(header::CONTENT_TYPE, HeaderValue::from_static(PROBLEM_JSON));
        headers.remove(header::CONTENT_LENGTH);
        let mut res = Response::new(Body::from(body));
        *res.status_mut() = status;
        *res.headers_mut() = headers;
        res
    }
}

impl IntoResponse for ApiError {
    fn into_response(self) -> axum::response::Response {
        let mut headers = axum::http::HeaderMap::new();
        if matches!(self, Self::Overloaded | Self::TooManySessions(_)) {
            headers.insert(header::RETRY_AFTER, HeaderValue::from_static("1"));
        }
        if matches!(self, Self::Unauthorized(_)) {
            headers.insert(
                header::WWW_AUTHENTICATE,
                HeaderValue::from_static("Bearer realm=\"connctl\""),
            );
        }
        if let Self::Internal(msg) = &self {
            tracing::error!(%msg, "internal error");
        }
        self.problem().into_response_with(headers)
    }
}

/// Middleware body: rewrites any error response that is not already a
/// problem document, so clients see one error shape whatever produced it.
pub async fn normalize(res: axum::response::Response) -> axum::response::Response {
    let status = res.status();
    let is_problem = res
        .headers()
        .get(header::CONTENT_TYPE)
        .is_some_and(|v| v.as_bytes().starts_with(PROBLEM_JSON.as_bytes()));
    if !(status.is_client_error() || status.is_server_error()) || is_problem {
        return res;
    }
    let (parts, body) = res.into_parts();
    let text = axum::body::to_bytes(body, 4096)
        .await
        .ok()
        .and_then(|b| String::from_utf8(b.to_vec()).ok())
        .filter(|s| !s.trim().is_empty());
    let detail = match status.as_u16() {
        404 => "no such resource; GET /openapi.yaml lists the endpoints".to_string(),
        405 => {
            let allow = parts
                .headers
                .get(header::ALLOW)
                .and_then(|v| v.to_str().ok())
                .unwrap_or("");
            format!("method not allowed here; allowed: {allow}")
        }
        413 => "the request body exceeds the configured size limit".to_string(),
        _ => text.unwrap_or_else(|| status.canonical_reason().unwrap_or("error").to_string()),
    };
    Problem::new(status, detail, Vec::new()).into_response_with(parts.headers)
}
