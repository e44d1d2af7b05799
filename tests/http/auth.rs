//! Bearer tokens: no token, a wrong token, a rotated token, a token in the
//! query string, and the probes that stay open.

use connctl::config::Config;

use crate::common::Server;

const OLD: &str = "old-token-0123456789";
const NEW: &str = "new-token-9876543210";

async fn with_tokens() -> Server {
    Server::with_config(Config {
        tokens: vec![OLD.into(), NEW.into()],
        ..Config::default()
    })
    .await
}

async fn spectrum(
    s: &Server,
    path: &str,
    auth: Option<&str>,
) -> (u16, reqwest::header::HeaderMap, serde_json::Value) {
    let mut req = s
        .client
        .post(s.url(path))
        .header("content-type", "application/json")
        .body(r#"{"n": 2, "edges": [[0, 1]]}"#);
    if let Some(a) = auth {
        req = req.header("authorization", a);
    }
    let res = req.send().await.unwrap();
    let status = res.status().as_u16();
    let headers = res.headers().clone();
    let body = res.json().await.unwrap_or(serde_json::Value::Null);
    (status, headers, body)
}

#[tokio::test]
async fn a_request_needs_one_of_the_tokens_in_its_header() {
    let s = with_tokens().await;
    let (status, headers, body) = spectrum(&s, "/v1/graph/spectrum", None).await;
    assert_eq!(status, 401);
    assert_eq!(headers["content-type"], "application/problem+json");
    assert!(headers["www-authenticate"]
        .to_str()
        .unwrap()
        .starts_with("Bearer"));
    assert_eq!(body["status"], 401);
    let (status, _, body) =
        spectrum(&s, "/v1/graph/spectrum", Some("Bearer not-a-token-at-all")).await;
    assert_eq!(status, 403);
    assert_eq!(body["type"], "/problems/forbidden");
    // Both tokens work while one is rotated out; the scheme is case-blind.
    for t in [OLD, NEW] {
        let (status, _, body) =
            spectrum(&s, "/v1/graph/spectrum", Some(&format!("bearer {t}"))).await;
        assert_eq!(status, 200, "{body}");
        assert!(body["algebraic_connectivity"].is_number());
    }
    // A right token in the URL is refused: it is already leaked into logs.
    let (status, _, body) = spectrum(
        &s,
        &format!("/v1/graph/spectrum?token={NEW}"),
        Some(&format!("Bearer {NEW}")),
    )
    .await;
    assert_eq!(status, 401);
    assert!(body["detail"]
        .as_str()
        .unwrap()
        .contains("Authorization header"));
    // The probes answer an orchestrator that holds no token.
    for probe in ["/healthz", "/readyz", "/metrics"] {
        assert_eq!(s.get(probe).await.status, 200, "{probe}");
    }
    assert_eq!(s.get("/version").await.status, 401);
}

#[test]
fn serving_beyond_loopback_needs_tokens_or_insecure() {
    let open = Config {
        bind: "0.0.0.0:8080".parse().unwrap(),
        ..Config::default()
    };
    let err = open.check_exposure(false).unwrap_err().to_string();
    assert!(
        err.contains("--insecure") && err.contains("CONNCTL_TOKENS"),
        "{err}"
    );
    assert!(open.check_exposure(true).is_ok());
    let guarded = Config {
        tokens: vec![NEW.into()],
        ..open
    };
    assert!(guarded.check_exposure(false).is_ok());
    assert!(
        Config::default().check_exposure(false).is_ok(),
        "loopback is fine"
    );
}

/// A loopback server answers only its own names (DNS rebinding): a foreign
/// `Host`, or a port part that is no port, is a 421.
#[tokio::test]
async fn a_loopback_server_answers_only_its_own_host_names() {
    let s = Server::start().await;
    let status = |host: &'static str| {
        let req = s.client.get(s.url("/healthz")).header("host", host);
        async move { req.send().await.unwrap().status().as_u16() }
    };
    for ok in [
        "localhost",
        "LocalHost:8080",
        "127.0.0.1:9",
        "[::1]:80",
        "localhost.",
    ] {
        assert_eq!(status(ok).await, 200, "{ok}");
    }
    for foreign in [
        "rebound.example",
        "localhost:evil",
        "localhost.evil.example",
        "127.0.0.2",
    ] {
        assert_eq!(status(foreign).await, 421, "{foreign}");
    }
}
