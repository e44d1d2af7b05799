//! The HTTP adapter: the only module that knows axum. It is thin: every
//! endpoint is a [`crate::app`] use case, routed by [`endpoint`].
//!
//! - [`error`]: [`ApiError`] (the use case's [`ServiceError`] plus the
//!   transport's own failures) and the RFC 9457 mapping of every error response;
//! - [`extract`]: the JSON body extractor (415/413/408 here; 400/422 from
//!   [`crate::app::decode`]);
//! - [`budget`]: the global solve budget (503 + Retry-After) and time budget (504);
//! - [`events`]: progress as server-sent events for the use cases that run periods;
//! - [`session`]: `GET /v1/control/session`, the control session's WebSocket;
//! - [`ops`]: health, readiness, version, metrics, the OpenAPI document;
//! - [`metrics`]: Prometheus instrumentation;
//! - [`catalog`]: the shipped scenarios and the laws, by name;
//! - [`ui`]: the dashboard page and its strict Content-Security-Policy.
//!
//! [`router`] assembles routes and middleware in one place; [`serve`] runs
//! it on a listener until a shutdown future resolves.

pub mod auth;
pub mod body;
pub mod budget;
pub mod catalog;
pub mod error;
pub mod events;
pub mod extract;
pub mod listener;
pub mod metrics;
pub mod ops;
pub mod session;
pub mod ui;

use std::future::Future;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;

use axum::extract::{DefaultBodyLimit, State};
use axum::routing::{get, post};
use axum::Router;
use tokio::net::TcpListener;
use tower_http::catch_panic::CatchPanicLayer;
use tower_http::timeout::RequestBodyTimeoutLayer;
use tower_http::trace::TraceLayer;

pub use error::ApiError;

use crate::app::{UseCase, VisitUseCases};

use crate::config::Config;
use crate::deadline::Deadline;

/// Shared, cheaply cloned state of one server.
#[derive(Clone)]
pub struct AppState {
    /// Limits and budgets in force.
    pub config: Arc<Config>,
    /// The solve budget every use case runs under.
    pub budget: Arc<budget::SolveBudget>,
    /// Prometheus instrumentation.
    pub metrics: Arc<metrics::Metrics>,
    /// False once shutdown has begun: `/readyz` answers 503.
    pub ready: Arc<AtomicBool>,
    /// The requests running now (named when a shutdown abandons them).
    pub in_flight: Arc<budget::InFlight>,
    /// The `Host` names answered (`None`: any).
    pub hosts: Option<Arc<Vec<String>>>,
    /// Request body bytes being read and parsed, across all requests.
    pub body_budget: extract::BodyBudget,
    /// The control sessions open now.
    pub sessions: Arc<session::Sessions>,
}

impl AppState {
    /// A fresh server state for `config`.
    pub fn new(config: Config) -> Self {
        Self {
            budget: Arc::new(budget::SolveBudget::new(
                config.solve_workers,
                config.max_pending,
                config.memory_budget,
            )),
            hosts: config.host_allow_list().map(Arc::new),
            body_budget: extract::BodyBudget::new(config.max_body_in_flight, config.max_body_bytes),
            config: Arc::new(config),
            metrics: Arc::new(metrics::Metrics::default()),
            ready: Arc::new(AtomicBool::new(true)),
            in_flight: Arc::new(budget::InFlight::default()),
            sessions: Arc::new(session::Sessions::default()),
        }
    }
}

/// The handler of every POST endpoint: the body is parsed on the async
/// thread (a malformed request never takes a solve slot), then the use case
/// runs on the solve budget with the request's time budget as its deadline.
///
/// The request is admitted by its estimated cost first (a 422 when it can
/// never fit, a wait or a 503 while the memory budget is taken), and the
/// answer is encoded on the blocking thread, inside the budget that counted
/// its memory.
pub async fn endpoint<U: UseCase>(
    State(state): State<AppState>,
    headers: axum::http::HeaderMap,
    extract::JsonBody(req, _body, arrived): extract::JsonBody<U::Request>,
) -> Result<axum::response::Response, ApiError> {
    let config = state.config.clone();
    // Estimating is O(n) or O(edges), inline; one that is work of its own
    // (a symbolic factorisation) is admitted by the budget at its price.
    // One time budget for the whole request, from its arrival: each phase
    // admitted by the budget gets what is left of it.
    let left = || config.request_timeout.saturating_sub(arrived.elapsed());
    let (cost, req) = match U::estimate_price(&config, &req) {
        Some(price) => {
            let config = config.clone();
            state
                .budget
                .run(left(), price, move |_| Ok((U::cost(&config, &req), req)))
                .await?
                .0
        }
        None => (U::cost(&config, &req), req),
    };
    let cost = cost?;
    let _running = state.in_flight.enter(U::PATH);
    if U::REPORTS_PROGRESS && events::wanted(&headers) {
        let left = left();
        return events::respond::<U>(&state, config, req, cost, left).await;
    }
    let encode =
        |res: U::Response| serde_json::to_vec(&res).map_err(|e| ApiError::Internal(e.to_string()));
    let inline = cost.is_trivial()
        && U::inline_work(&config, &req).is_some_and(|w| w <= crate::cost::INLINE_WORK);
    let body = if inline {
        // Bounded microseconds of work: the blocking-pool hop would cost more.
        axum::body::Body::from(encode(U::run(&config, req, &Deadline::after(left()))?)?)
    } else {
        let (bytes, held) = state
            .budget
            .run(left(), cost, move |d| encode(U::run(&config, req, &d)?))
            .await?;
        axum::body::Body::new(body::HeldBody::new(bytes, held))
    };
    Ok(axum::response::IntoResponse::into_response((
        [(
            axum::http::header::CONTENT_TYPE,
            axum::http::HeaderValue::from_static("application/json"),
        )],
        body,
    )))
}

struct Routes(Router<AppState>);

impl VisitUseCases for Routes {
    fn visit<U: UseCase>(&mut self) {
        let r = std::mem::take(&mut self.0);
        self.0 = r.route(U::PATH, post(endpoint::<U>));
    }
}

/// Routes plus the middleware stack (outermost first: tracing, metrics,
/// problem normalisation, panic catching, body timeout, body size limit).
pub fn router(state: AppState) -> Router {
    let mut routes = Routes(Router::new());
    crate::app::visit_use_cases(&mut routes);
    let routes = routes
        .0
        .route("/healthz", get(ops::healthz))
        .route("/readyz", get(ops::readyz))
        .route("/version", get(ops::version))
        .route("/metrics", get(ops::metrics))
        .route("/openapi.yaml", get(ops::openapi))
        .route("/v1/scenarios", get(catalog::scenarios))
        .route("/v1/scenarios/{key}", get(catalog::scenario))
        .route("/v1/laws", get(catalog::laws))
        .route(session::PATH, get(session::upgrade))
        .route("/", get(ui::root))
        .route("/ui", get(ui::index))
        .route("/ui/{file}", get(ui::file))
        .fallback(|| async { axum::http::StatusCode::NOT_FOUND });
    with_middleware(routes, state)
}

/// The middleware stack every route runs under (outermost first: tracing,
/// metrics, bearer tokens, problem normalisation, panic catching, body
/// timeout, body size limit). Public so tests can put a route the service does not have (one
/// that panics) under exactly the stack the service uses.
pub fn with_middleware(routes: Router<AppState>, state: AppState) -> Router {
    let body_limit = state.config.max_body_bytes;
    let body_timeout = state.config.body_timeout;
    routes
        .layer(DefaultBodyLimit::max(body_limit))
        .layer(RequestBodyTimeoutLayer::new(body_timeout))
        .layer(CatchPanicLayer::custom(|_| {
            axum::response::IntoResponse::into_response(ApiError::Internal(
                "a handler panicked; this is a bug".into(),
            ))
        }))
        .layer(axum::middleware::map_response(error::normalize))
        .layer(axum::middleware::from_fn_with_state(
            state.clone(),
            auth::require,
        ))
        .layer(axum::middleware::from_fn_with_state(
            state.clone(),
            auth::allowed_host,
        ))
        .layer(axum::middleware::from_fn_with_state(
            state.clone(),
            metrics::track,
        ))
        .layer(TraceLayer::new_for_http())
        .with_state(state)
}

/// Serves until `shutdown` resolves, then marks the server unready, waits
/// the configured drain delay, stops accepting, and lets in-flight requests
/// finish for at most the drain timeout. Past it, the requests still running
/// are logged as abandoned and `serve` returns anyway; the caller must not
/// wait for their blocking threads (see [`crate::cli`]: the runtime is shut
/// down in the background).
pub async fn serve(
    listener: TcpListener,
    config: Config,
    shutdown: impl Future<Output = ()> + Send + 'static,
) -> std::io::Result<()> {
    let max_connections = config.max_connections;
    let state = AppState::new(config);
    let ready = state.ready.clone();
    let in_flight = state.in_flight.clone();
    let sessions = state.sessions.clone();
    let closing = sessions.clone();
    let (drain, drain_timeout) = (state.config.drain_delay, state.config.drain_timeout);
    let app = router(state);
    let stopping = Arc::new(tokio::sync::Notify::new());
    let signalled = stopping.clone();
    tracing::info!(addr = %listener.local_addr()?, "connctl listening");
    let listener = listener::Limited::new(listener, max_connections);
    let server = axum::serve(listener, app).with_graceful_shutdown(async move {
        shutdown.await;
        ready.store(false, Ordering::Release);
        tracing::info!("shutting down: readiness is false, draining");
        tokio::time::sleep(drain).await;
        // Sessions end with their `closed` message and 1001, once the
        // balancers have stopped sending new ones.
        closing.close_all();
        signalled.notify_one();
    });
    // An upgraded connection is no longer the server's to wait for.
    let server = async move {
        let r = server.await;
        session::drain(&sessions, drain_timeout).await;
        r
    };
    let give_up = async {
        stopping.notified().await;
        tokio::time::sleep(drain_timeout).await;
    };
    tokio::select! {
        r = server => r,
        () = give_up => {
            let abandoned = in_flight.describe();
            tracing::warn!(
                count = abandoned.len(),
                requests = %abandoned.join(", "),
                "drain timeout of {} ms passed: exiting, abandoned the requests still running",
                drain_timeout.as_millis()
            );
            Ok(())
        }
    }
}

/// Resolves on SIGINT or SIGTERM.
pub async fn shutdown_signal() {
    let ctrl_c = async {
        let _ = tokio::signal::ctrl_c().await;
    };
    #[cfg(unix)]
    let term = async {
        match tokio::signal::unix::signal(tokio::signal::unix::SignalKind::terminate()) {
            Ok(mut s) => {
                s.recv().await;
            }
            Err(_) => std::future::pending::<()>().await,
        }
    };
    #[cfg(not(unix))]
    let term = std::future::pending::<()>();
    tokio::select! {
        () = ctrl_c => {},
        () = term => {},
    }
}
