//! Bearer-token authentication, for a server that leaves loopback.
//!
//! With tokens configured (`CONNCTL_TOKENS`, comma-separated, or
//! `CONNCTL_TOKENS_FILE`, one per line), every request but the probes
//! (`/healthz`, `/readyz`, `/metrics`, which carry no robot commands and
//! must answer an orchestrator that holds no token) needs
//! `Authorization: Bearer <token>` with one of them. Several tokens are
//! accepted at once so one can be rotated without downtime. Each candidate
//! is compared in constant time (`subtle`), and every configured token is
//! tried, so the time taken says nothing about which one nearly matched.
//!
//! The dashboard's own files (`/`, `/ui`, `/ui/*`) and `/openapi.yaml` are
//! open too: they are static, and a browser cannot send a header when it
//! navigates; the dashboard then sends the token it is given (kept in the
//! tab's `sessionStorage`) as a Bearer header on every API call.
//!
//! No credentials is a 401 with `WWW-Authenticate`; a token in the query
//! string is a 401 even when it is right (URLs are logged by balancers and
//! proxies, so a token there is already leaked); a well-formed token that
//! matches none is a 403. TLS is the load balancer's job (`deploy/`).

use axum::extract::{Request, State};
use axum::http::header;
use axum::middleware::Next;
use axum::response::{IntoResponse, Response};
use subtle::ConstantTimeEq;

use super::error::ApiError;
use super::AppState;

/// Paths that stay open for probes, and the static dashboard and spec.
pub const OPEN_PATHS: [&str; 6] = [
    "/healthz",
    "/readyz",
    "/metrics",
    "/",
    "/ui",
    "/openapi.yaml",
];

/// True for the open paths and the dashboard's files.
fn open(path: &str) -> bool {
    OPEN_PATHS.contains(&path) || path.starts_with("/ui/")
}

/// True when `presented` is one of `tokens` (constant time per candidate).
pub fn accepts(tokens: &[String], presented: &str) -> bool {
    tokens
        .iter()
        .fold(subtle::Choice::from(0), |any, t| {
            any | t.as_bytes().ct_eq(presented.as_bytes())
        })
        .into()
}

/// True when the query string names a token parameter, however it is
/// spelt: pairs split on `&` or `;` (both are separators to some servers
/// and proxies), each percent-decoded (and `+` read as a space) before its
/// name is cut at the first `=`, so `%74oken=`, `access%5Ftoken=` and the
/// wholly encoded `token%3DX` are all recognised.
fn token_in_query(q: &str) -> bool {
    q.split(['&', ';']).any(|kv| {
        let plus = kv.replace('+', " ");
        let decoded = percent_encoding::percent_decode_str(&plus).decode_utf8_lossy();
        let key = decoded
            .split('=')
            .next()
            .unwrap_or("")
            .trim()
            .to_ascii_lowercase();
        matches!(
            key.as_str(),
            "token" | "access_token" | "bearer" | "auth" | "authorization"
        )
    })
}

/// Middleware: lets a request through when the server has no tokens, when
/// it is a probe, or when it carries one of the tokens.
pub async fn require(State(state): State<AppState>, req: Request, next: Next) -> Response {
    let tokens = &state.config.tokens;
    if tokens.is_empty() || open(req.uri().path()) {
        return next.run(req).await;
    }
    if req.uri().query().is_some_and(token_in_query) {
        return ApiError::Unauthorized(
            "tokens go in the Authorization header, never in the URL (URLs are logged)".into(),
        )
        .into_response();
    }
    let presented = req
        .headers()
        .get(header::AUTHORIZATION)
        .and_then(|v| v.to_str().ok())
        .and_then(|v| {
            let (scheme, token) = v.split_once(' ')?;
            scheme.eq_ignore_ascii_case("bearer").then(|| token.trim())
        });
    match presented {
        None => ApiError::Unauthorized("this server needs `Authorization: Bearer <token>`".into())
            .into_response(),
        Some(t) if accepts(tokens, t) => next.run(req).await,
        Some(_) => ApiError::Forbidden.into_response(),
    }
}

/// The host part of a `Host` value: lowercase, without port, brackets
/// or a trailing dot.
fn host_name(value: &str) -> String {
    let v = value.trim();
    let host = if let Some(rest) = v.strip_prefix('[') {
        rest.split(']').next().unwrap_or("")
    } else {
        match v.rsplit_once(':') {
            Some((h, port)) if port.bytes().all(|b| b.is_ascii_digit()) => h,
            _ => v,
        }
    };
    host.trim_end_matches('.').to_ascii_lowercase()
}

/// Middleware: answers only the hosts of [`crate::config::Config::host_allow_list`]
/// (a 421 otherwise). A request with no `Host` (HTTP/1.0, or a test
/// calling the router directly) passes: a browser always sends one, and
/// DNS rebinding is a browser's attack.
pub async fn allowed_host(State(state): State<AppState>, req: Request, next: Next) -> Response {
    let Some(list) = &state.hosts else {
        return next.run(req).await;
    };
    let given = req
        .headers()
        .get(header::HOST)
        .map(|v| String::from_utf8_lossy(v.as_bytes()).into_owned())
        .or_else(|| req.uri().authority().map(|a| a.to_string()));
    match given {
        Some(h) if !list.contains(&host_name(&h)) => {
            ApiError::MisdirectedHost(h.chars().take(100).collect()).into_response()
        }
        _ => next.run(req).await,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn host_names_lose_port_brackets_case_and_trailing_dot() {
        assert_eq!(host_name("LocalHost:8080"), "localhost");
        assert_eq!(host_name("127.0.0.1"), "127.0.0.1");
        assert_eq!(host_name("[::1]:9000"), "::1");
        assert_eq!(host_name("evil.example.:80"), "evil.example");
        assert_eq!(host_name("localhost:evil"), "localhost:evil");
    }

    #[test]
    fn every_configured_token_is_accepted_and_nothing_else() {
        let tokens = vec!["old-token".to_string(), "new-token".to_string()];
        assert!(accepts(&tokens, "old-token"));
        assert!(accepts(&tokens, "new-token"));
        assert!(!accepts(&tokens, "new-toke"));
        assert!(!accepts(&tokens, "new-tokenX"));
        assert!(!accepts(&tokens, ""));
        assert!(!accepts(&[], "anything"));
    }

    #[test]
    fn tokens_in_a_query_string_are_recognised() {
        assert!(token_in_query("token=abc"));
        assert!(token_in_query("x=1&Access_Token=abc"));
        for spelt in [
            "%74oken=X",
            "a=1;token=X",
            "access%5Ftoken=X",
            "token%3DX",
            "+token=X",
            "%54OKEN=X",
        ] {
            assert!(token_in_query(spelt), "{spelt}");
        }
        assert!(!token_in_query("tokens=3&atoken=1&token_count=2"));
        assert!(!token_in_query("scenario=stress_split&laws=consensus"));
    }
}
