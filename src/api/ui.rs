//! `GET /ui`: the dashboard, a plain-JS page with SVG compiled into the
//! binary (`ui/`), so nothing is downloaded at run time.
//!
//! Every asset is a key of one table; a request path is never opened as a
//! file. Every response carries a strict Content-Security-Policy: scripts,
//! styles and requests go to this origin only, and no inline script or style
//! would run, so a scenario name or a pasted graph can never become code.

use axum::extract::Path;
use axum::http::{header, HeaderName, HeaderValue};
use axum::response::{IntoResponse, Redirect, Response};

use super::ApiError;

/// The policy every page response carries.
pub const CONTENT_SECURITY_POLICY: &str = "default-src 'none'; script-src 'self'; \
style-src 'self'; img-src 'self' data:; connect-src 'self'; base-uri 'none'; \
form-action 'none'; frame-ancestors 'none'";

struct Asset {
    name: &'static str,
    mime: &'static str,
    body: &'static str,
}

macro_rules! assets {
    ($($name:literal => $mime:literal),+ $(,)?) => {
        const ASSETS: &[Asset] = &[$(Asset {
            name: $name,
            mime: $mime,
            body: include_str!(concat!("../../ui/", $name)),
        }),+];
    };
}

assets!(
    "index.html" => "text/html; charset=utf-8",
    "app.css" => "text/css; charset=utf-8",
    "main.js" => "text/javascript; charset=utf-8",
    "api.js" => "text/javascript; charset=utf-8",
    "dom.js" => "text/javascript; charset=utf-8",
    "chart.js" => "text/javascript; charset=utf-8",
    "compare.js" => "text/javascript; charset=utf-8",
    "playback.js" => "text/javascript; charset=utf-8",
    "live.js" => "text/javascript; charset=utf-8",
    "table.js" => "text/javascript; charset=utf-8",
    "graph.js" => "text/javascript; charset=utf-8",
);

fn page(asset: &Asset) -> Response {
    let headers = [
        (header::CONTENT_TYPE, HeaderValue::from_static(asset.mime)),
        (
            header::CONTENT_SECURITY_POLICY,
            HeaderValue::from_static(CONTENT_SECURITY_POLICY),
        ),
        (
            header::X_CONTENT_TYPE_OPTIONS,
            HeaderValue::from_static("nosniff"),
        ),
        (
            header::REFERRER_POLICY,
            HeaderValue::from_static("no-referrer"),
        ),
        (header::CACHE_CONTROL, HeaderValue::from_static("no-cache")),
        (
            HeaderName::from_static("cross-origin-opener-policy"),
            HeaderValue::from_static("same-origin"),
        ),
    ];
    (headers, asset.body).into_response()
}

fn asset(name: &str) -> Result<Response, ApiError> {
    ASSETS
        .iter()
        .find(|a| a.name == name)
        .map(page)
        .ok_or_else(|| {
            ApiError::NotFound(format!(
                "the dashboard has no file `{}`",
                name.escape_debug()
            ))
        })
}

/// `GET /ui`: the page (its query string is read by the page itself).
pub async fn index() -> Result<Response, ApiError> {
    asset("index.html")
}

/// `GET /ui/{file}`: one of the page's scripts or its style sheet.
pub async fn file(Path(name): Path<String>) -> Result<Response, ApiError> {
    asset(&name)
}

/// `GET /`: to the dashboard.
pub async fn root() -> Redirect {
    Redirect::temporary("/ui")
}
