//! The floor of what an HTTP JSON service costs here: a bare axum handler
//! that parses the request body as JSON and echoes it back, on the same
//! tokio runtime settings as `connctl serve` (multi-threaded, one worker per
//! core). `api/load.sh` measures `control/step` against it in the same run.
//!
//! `cargo run --release --example echo_baseline -- 127.0.0.1:PORT`

use axum::routing::{get, post};
use axum::{Json, Router};

async fn echo(Json(body): Json<serde_json::Value>) -> Json<serde_json::Value> {
    Json(body)
}

fn main() -> std::io::Result<()> {
    let bind = std::env::args()
        .nth(1)
        .unwrap_or_else(|| "127.0.0.1:8099".into());
    let rt = tokio::runtime::Builder::new_multi_thread()
        .enable_all()
        .build()?;
    rt.block_on(async move {
        let app = Router::new()
            .route("/echo", post(echo))
            .route("/readyz", get(|| async { "ready" }));
        let listener = tokio::net::TcpListener::bind(bind).await?;
        axum::serve(listener, app).await
    })
}
