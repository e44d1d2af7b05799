//! Operational endpoints: liveness, readiness, version and limits, metrics, the contract.

use std::sync::atomic::Ordering;

use axum::extract::State;
use axum::http::{header, StatusCode};
use axum::response::IntoResponse;
use axum::Json;
use serde_json::json;

use super::AppState;

/// The contract, compiled in so the served copy always matches the binary.
pub const OPENAPI_YAML: &str = include_str!("../../openapi.yaml");

/// `GET /healthz`: the process answers.
pub async fn healthz() -> impl IntoResponse {
    Json(json!({"status": "ok"}))
}

/// `GET /readyz`: 200 while serving, 503 once draining.
pub async fn readyz(State(state): State<AppState>) -> impl IntoResponse {
    if state.ready.load(Ordering::Acquire) {
        (StatusCode::OK, Json(json!({"status": "ready"}))).into_response()
    } else {
        super::error::ApiError::Overloaded.into_response()
    }
}

/// `GET /version`: name, version and the limits in force.
pub async fn version(State(state): State<AppState>) -> impl IntoResponse {
    let c = &state.config;
    Json(json!({
        "name": env!("CARGO_PKG_NAME"),
        "version": env!("CARGO_PKG_VERSION"),
        "limits": {
            "max_nodes": c.graph.max_nodes,
            "max_edges": c.graph.max_edges,
            "dense_max_nodes": c.dense_max_nodes,
            "matrix_max_nodes": c.matrix_max_nodes,
            "rigidity_dense_max_nodes": c.rigidity_dense_max_nodes,
            "max_agents": c.max_agents,
            "max_fleet_agents": c.max_fleet_agents,
            "sdp_max_nodes": c.sdp_max_nodes,
            "max_sim_steps": c.max_sim_steps,
            "max_body_bytes": c.max_body_bytes,
            "max_body_in_flight_bytes": c.max_body_in_flight,
            "max_connections": c.max_connections,
            "solve_workers": c.solve_workers,
            "max_pending": c.max_pending,
            "request_timeout_ms": c.request_timeout.as_millis() as u64,
            "body_timeout_ms": c.body_timeout.as_millis() as u64,
            "drain_delay_ms": c.drain_delay.as_millis() as u64,
            "drain_timeout_ms": c.drain_timeout.as_millis() as u64,
            "max_request_memory_bytes": c.max_request_memory,
            "memory_budget_bytes": c.memory_budget,
            "max_step_ms": c.max_step.as_millis() as u64,
            "max_sessions": c.max_sessions,
            "session_idle_ms": c.session_idle.as_millis() as u64,
            "session_max_message_bytes": c.session_max_message,
            "tick_timeout_ms": c.tick_timeout.as_millis() as u64,
            "session_send_timeout_ms": c.session_send_timeout.as_millis() as u64,
        }
    }))
}

/// `GET /metrics`: Prometheus text format.
pub async fn metrics(State(state): State<AppState>) -> impl IntoResponse {
    (
        [(
            header::CONTENT_TYPE,
            "text/plain; version=0.0.4; charset=utf-8",
        )],
        state.metrics.render(&state),
    )
}

/// `GET /openapi.yaml`: the contract.
pub async fn openapi() -> impl IntoResponse {
    ([(header::CONTENT_TYPE, "application/yaml")], OPENAPI_YAML)
}
