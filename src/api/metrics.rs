//! Prometheus metrics: request counts and latencies per route, solve budget use.

use std::time::Instant;

use axum::extract::{MatchedPath, Request, State};
use axum::middleware::Next;
use axum::response::Response;
use prometheus_client::encoding::EncodeLabelSet;
use prometheus_client::metrics::family::Family;
use prometheus_client::metrics::gauge::Gauge;
use prometheus_client::metrics::histogram::{exponential_buckets, Histogram};
use prometheus_client::registry::Registry;

use super::AppState;

/// Labels of the per-request counters.
#[derive(Debug, Clone, Hash, PartialEq, Eq, EncodeLabelSet)]
pub struct RouteLabels {
    /// HTTP method.
    pub method: String,
    /// Matched route (or `unmatched`).
    pub route: String,
    /// Response status.
    pub status: u16,
}

/// Labels of the per-route latency histogram.
#[derive(Debug, Clone, Hash, PartialEq, Eq, EncodeLabelSet)]
pub struct RouteOnly {
    /// Matched route (or `unmatched`).
    pub route: String,
}

/// The service's Prometheus metrics.
pub struct Metrics {
    registry: Registry,
    requests: Family<RouteLabels, prometheus_client::metrics::counter::Counter>,
    latency: Family<RouteOnly, Histogram>,
    /// Requests admitted to the solve budget and not yet answered.
    pending: Gauge<i64, std::sync::atomic::AtomicI64>,
    busy: Gauge<i64, std::sync::atomic::AtomicI64>,
    running: Gauge<i64, std::sync::atomic::AtomicI64>,
    sessions: Gauge<i64, std::sync::atomic::AtomicI64>,
    ticks: Family<TickLabels, prometheus_client::metrics::counter::Counter>,
}

/// Labels of the session tick counter.
#[derive(Debug, Clone, Hash, PartialEq, Eq, EncodeLabelSet)]
pub struct TickLabels {
    /// `controls`, `error` (a bad tick) or `overloaded` (the solve budget
    /// was full): a closed set.
    pub outcome: &'static str,
}

impl Default for Metrics {
    fn default() -> Self {
        let mut registry = Registry::with_prefix("connctl");
        let requests = Family::default();
        let latency = Family::<RouteOnly, Histogram>::new_with_constructor(|| {
            // 50 us .. ~26 s in factors of 2.
            Histogram::new(exponential_buckets(5e-5, 2.0, 20))
        });
        let (pending, busy, running) = (Gauge::default(), Gauge::default(), Gauge::default());
        registry.register(
            "http_requests",
            "HTTP requests by route and status",
            requests.clone(),
        );
        registry.register(
            "http_request_duration_seconds",
            "HTTP request latency by route",
            latency.clone(),
        );
        registry.register(
            "solves_pending",
            "Requests admitted to the solve budget",
            pending.clone(),
        );
        registry.register(
            "solve_workers_busy",
            "Solve workers whose blocking work has not returned",
            busy.clone(),
        );
        registry.register(
            "requests_running",
            "Requests between parsing and their answer",
            running.clone(),
        );
        let (sessions, ticks) = (Gauge::default(), Family::default());
        registry.register(
            "sessions_open",
            "Control sessions open now",
            sessions.clone(),
        );
        registry.register(
            "session_ticks",
            "Control session ticks answered, by outcome",
            ticks.clone(),
        );
        Self {
            sessions,
            ticks,
            registry,
            requests,
            latency,
            pending,
            busy,
            running,
        }
    }
}

impl Metrics {
    /// The metrics in the Prometheus text format, the gauges read from
    /// `state` now (an operator, or a test, sees a stuck worker at once).
    pub fn render(&self, state: &AppState) -> String {
        self.pending.set(state.budget.pending() as i64);
        self.busy.set(state.budget.busy_workers() as i64);
        self.running.set(state.in_flight.count() as i64);
        self.sessions.set(state.sessions.open() as i64);
        let mut out = String::new();
        prometheus_client::encoding::text::encode(&mut out, &self.registry)
            .expect("writing to a String cannot fail");
        out
    }
}

impl Metrics {
    /// Counts one tick answered with `outcome` (see [`TickLabels`]).
    pub fn tick(&self, outcome: &'static str) {
        self.ticks.get_or_create(&TickLabels { outcome }).inc();
    }
}

/// The method as a label from a closed set: any other name a client
/// invents is `other`, so no request can grow `/metrics` (the route is a
/// template of the router's, the status a number).
pub fn method_label(m: &axum::http::Method) -> &'static str {
    use axum::http::Method;
    const KNOWN: [(Method, &str); 9] = [
        (Method::GET, "GET"),
        (Method::POST, "POST"),
        (Method::HEAD, "HEAD"),
        (Method::PUT, "PUT"),
        (Method::DELETE, "DELETE"),
        (Method::OPTIONS, "OPTIONS"),
        (Method::PATCH, "PATCH"),
        (Method::TRACE, "TRACE"),
        (Method::CONNECT, "CONNECT"),
    ];
    KNOWN
        .iter()
        .find(|(k, _)| k == m)
        .map_or("other", |(_, name)| name)
}

/// Middleware: counts and times every request by its route template, and
/// tells the client its handling time in a `Server-Timing: app;dur=<ms>`
/// header (W3C), so a client can measure its own overhead against it.
pub async fn track(State(state): State<AppState>, req: Request, next: Next) -> Response {
    let start = Instant::now();
    let route = req
        .extensions()
        .get::<MatchedPath>()
        .map_or_else(|| "unmatched".to_string(), |p| p.as_str().to_string());
    let method = method_label(req.method()).to_string();
    let mut res = next.run(req).await;
    let took = start.elapsed();
    if let Ok(v) =
        axum::http::HeaderValue::from_str(&format!("app;dur={:.3}", took.as_secs_f64() * 1e3))
    {
        res.headers_mut().insert("server-timing", v);
    }
    let m = &state.metrics;
    m.requests
        .get_or_create(&RouteLabels {
            method,
            route: route.clone(),
            status: res.status().as_u16(),
        })
        .inc();
    m.latency
        .get_or_create(&RouteOnly { route })
        .observe(took.as_secs_f64());
    res
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn invented_methods_share_one_label() {
        let invented = axum::http::Method::from_bytes(b"XYZZY").unwrap();
        assert_eq!(method_label(&invented), "other");
        assert_eq!(method_label(&axum::http::Method::POST), "POST");
        assert_eq!(method_label(&axum::http::Method::PATCH), "PATCH");
    }
}
