//! Service configuration: limits and budgets, each with a documented default.
//!
//! Every field can be set from the environment (`CONNCTL_*`, see
//! [`Config::from_env`]); `GET /version` reports the values in force.

use std::net::SocketAddr;
use std::time::Duration;

use crate::cost::Limits;
use crate::graph::GraphLimits;

/// Limits and budgets of one server instance.
#[derive(Debug, Clone, PartialEq)]
pub struct Config {
    /// Listen address. Default `127.0.0.1:8080` (`CONNCTL_BIND`).
    pub bind: SocketAddr,
    /// Node and edge limits of every graph. Defaults 100 000 / 2 000 000.
    pub graph: GraphLimits,
    /// Largest graph answered by the dense eigensolver (and chosen by `auto`). Default 2000.
    pub dense_max_nodes: usize,
    /// Largest graph `POST /v1/graph/laplacian` returns as dense matrices. Default 1000.
    pub matrix_max_nodes: usize,
    /// Largest framework whose rigidity matrix is factored densely (the SVD
    /// rank at given positions). Default 1000.
    pub rigidity_dense_max_nodes: usize,
    /// Most agents in one control request. Default 5000.
    pub max_agents: usize,
    /// Most agents in one decentralized safe-velocity request, whose work
    /// is linear in the team (one small program per agent). Default 100 000
    /// (`CONNCTL_MAX_FLEET_AGENTS`).
    pub max_fleet_agents: usize,
    /// Largest graph for the interior-point edge-weight SDP. Default 300.
    pub sdp_max_nodes: usize,
    /// Most control periods (horizon / dt) one simulated run may take.
    /// Default 100 000 (`CONNCTL_MAX_SIM_STEPS`).
    pub max_sim_steps: usize,
    /// Largest accepted request body. Default 32 MiB (`CONNCTL_MAX_BODY_BYTES`).
    pub max_body_bytes: usize,
    /// Request body bytes all requests may hold at once while they are read
    /// and parsed (`CONNCTL_MAX_BODY_IN_FLIGHT_MB`); past it a request
    /// waits a second for room, then gets a 503.
    pub max_body_in_flight: usize,
    /// Open connections at once (`CONNCTL_MAX_CONNECTIONS`); past it new
    /// connections wait in the kernel's backlog until one closes.
    pub max_connections: usize,
    /// Concurrent CPU-bound solves. Default: the number of cores.
    pub solve_workers: usize,
    /// Requests waiting for or holding a solve slot before new ones get 503.
    /// Default 64 per worker (`CONNCTL_MAX_PENDING`).
    pub max_pending: usize,
    /// Time budget of one request, passed into the solvers. Default 10 s
    /// (`CONNCTL_REQUEST_TIMEOUT_MS`).
    pub request_timeout: Duration,
    /// Longest time to receive a request body (slow clients). Default 10 s.
    pub body_timeout: Duration,
    /// After SIGTERM, how long `/readyz` reports 503 before the listener
    /// closes, so load balancers stop routing first. Default 0 (`CONNCTL_DRAIN_MS`).
    pub drain_delay: Duration,
    /// After SIGTERM, how long in-flight requests may run before the process
    /// exits anyway (logging what it abandoned). Default 20 s
    /// (`CONNCTL_DRAIN_TIMEOUT_MS`).
    pub drain_timeout: Duration,
    /// Control sessions open at once; past it an upgrade gets a 503.
    /// Default 64 (`CONNCTL_MAX_SESSIONS`): each holds its open request (at
    /// most `session_max_message` of JSON, parsed) and one message being
    /// read, so the default sessions hold at most a few hundred MiB.
    pub max_sessions: usize,
    /// How long a session may stay silent before it is closed (1008).
    /// Default 60 s (`CONNCTL_SESSION_IDLE_MS`).
    pub session_idle: Duration,
    /// Largest message a session reads; a larger one closes it (1009).
    /// Default 1 MiB (`CONNCTL_SESSION_MAX_MESSAGE_BYTES`).
    pub session_max_message: usize,
    /// Time budget of one tick, passed into the solvers as the request
    /// timeout is. Default 10 s (`CONNCTL_TICK_TIMEOUT_MS`).
    pub tick_timeout: Duration,
    /// How long a session's answer may wait for its client to read it: a
    /// client that stops reading is disconnected, not buffered for. Default
    /// 5 s (`CONNCTL_SESSION_SEND_TIMEOUT_MS`).
    pub session_send_timeout: Duration,
    /// Estimated peak memory of one request's work; above it a request is a
    /// 422 naming the field to change. Default 512 MiB
    /// (`CONNCTL_MAX_REQUEST_MEMORY_MB`).
    pub max_request_memory: u64,
    /// Estimated memory of all admitted requests together: a request waits
    /// (then gets a 503) while its estimate does not fit. Default 768 MiB,
    /// so the default service stays under about 1 GiB with every worker
    /// busy: two of the largest requests never run at once
    /// (`CONNCTL_MEMORY_BUDGET_MB`).
    pub memory_budget: u64,
    /// Estimated length of the longest step of a request that cannot poll
    /// its deadline (one factorisation, one dense eigensolve), at the rates
    /// of [`crate::cost`]. Default 700 ms, so a worker is free soon after
    /// a 504 (`CONNCTL_MAX_STEP_MS`).
    pub max_step: Duration,
    /// Bearer tokens every request but the probes must carry; empty: no
    /// authentication (`CONNCTL_TOKENS`, comma-separated, or
    /// `CONNCTL_TOKENS_FILE`, one per line; both may be given).
    pub tokens: Vec<String>,
    /// Host names the server answers besides the defaults of a loopback
    /// bind (`localhost`, `127.0.0.1`, `::1` and the bind address);
    /// `--allowed-host` or `CONNCTL_ALLOWED_HOSTS` (comma-separated). A
    /// non-loopback bind checks `Host` only when some are given.
    pub allowed_hosts: Vec<String>,
}

impl Default for Config {
    fn default() -> Self {
        let cores = std::thread::available_parallelism().map_or(2, |n| n.get());
        Self {
            bind: SocketAddr::from(([127, 0, 0, 1], 8080)),
            graph: GraphLimits::default(),
            dense_max_nodes: 2000,
            matrix_max_nodes: 1000,
            rigidity_dense_max_nodes: 1000,
            max_agents: 5000,
            max_fleet_agents: 100_000,
            sdp_max_nodes: 300,
            max_sim_steps: 100_000,
            max_body_bytes: 32 << 20,
            max_body_in_flight: 64 << 20,
            max_connections: 1024,
            solve_workers: cores,
            max_pending: 64 * cores,
            request_timeout: Duration::from_secs(10),
            body_timeout: Duration::from_secs(10),
            drain_delay: Duration::ZERO,
            drain_timeout: Duration::from_secs(20),
            max_sessions: 64,
            session_idle: Duration::from_secs(60),
            session_max_message: 1 << 20,
            tick_timeout: Duration::from_secs(10),
            session_send_timeout: Duration::from_secs(5),
            max_request_memory: 512 << 20,
            memory_budget: 768 << 20,
            max_step: Duration::from_millis(700),
            tokens: Vec::new(),
            allowed_hosts: Vec::new(),
        }
    }
}

impl Config {
    /// Why serving on `bind` would be unsafe: a non-loopback address with
    /// no tokens, unless the operator said `--insecure`.
    pub fn check_exposure(&self, insecure: bool) -> anyhow::Result<()> {
        anyhow::ensure!(
            self.bind.ip().is_loopback() || !self.tokens.is_empty() || insecure,
            "refusing to serve {} without tokens: anyone who can reach it could command the robots. \
             Set CONNCTL_TOKENS or CONNCTL_TOKENS_FILE, or pass --insecure to serve it open anyway",
            self.bind
        );
        Ok(())
    }

    /// The `Host` names this server answers, or `None` for any: on by
    /// default for a loopback bind, so a web page the operator visits cannot
    /// reach it through DNS rebinding (its requests carry the attacker's
    /// host name); names are lowercase, IPv6 without brackets.
    pub fn host_allow_list(&self) -> Option<Vec<String>> {
        let loopback = self.bind.ip().is_loopback();
        if !loopback && self.allowed_hosts.is_empty() {
            return None;
        }
        let mut list: Vec<String> = self
            .allowed_hosts
            .iter()
            .map(|h| h.to_ascii_lowercase())
            .collect();
        list.push(self.bind.ip().to_string());
        if loopback {
            list.extend(["localhost", "127.0.0.1", "::1"].map(String::from));
        }
        Some(list)
    }

    /// What one request may cost.
    pub fn cost_limits(&self) -> Limits {
        Limits {
            request_bytes: self.max_request_memory as f64,
            step_seconds: self.max_step.as_secs_f64(),
        }
    }

    /// Defaults overridden by `CONNCTL_*` environment variables; a variable
    /// that does not parse is an error naming it.
    pub fn from_env() -> anyhow::Result<Self> {
        let mut c = Self::default();
        fn var<T: std::str::FromStr>(name: &str) -> anyhow::Result<Option<T>> {
            match std::env::var(name) {
                Ok(s) => s
                    .parse()
                    .map(Some)
                    .map_err(|_| anyhow::anyhow!("{name}={s:?} does not parse")),
                Err(_) => Ok(None),
            }
        }
        if let Some(v) = var("CONNCTL_BIND")? {
            c.bind = v;
        }
        if let Some(v) = var("CONNCTL_MAX_NODES")? {
            c.graph.max_nodes = v;
        }
        if let Some(v) = var("CONNCTL_MAX_EDGES")? {
            c.graph.max_edges = v;
        }
        if let Some(v) = var("CONNCTL_MAX_AGENTS")? {
            c.max_agents = v;
        }
        if let Some(v) = var("CONNCTL_MAX_FLEET_AGENTS")? {
            c.max_fleet_agents = v;
        }
        if let Some(v) = var("CONNCTL_MAX_SIM_STEPS")? {
            c.max_sim_steps = v;
        }
        if let Some(v) = var("CONNCTL_MAX_BODY_BYTES")? {
            c.max_body_bytes = v;
        }
        if let Some(v) = var::<usize>("CONNCTL_MAX_BODY_IN_FLIGHT_MB")? {
            c.max_body_in_flight = v << 20;
        }
        if let Some(v) = var("CONNCTL_MAX_CONNECTIONS")? {
            c.max_connections = v;
        }
        if let Some(v) = var("CONNCTL_SOLVE_WORKERS")? {
            c.solve_workers = v;
        }
        if let Some(v) = var("CONNCTL_MAX_PENDING")? {
            c.max_pending = v;
        }
        if let Some(v) = var::<u64>("CONNCTL_REQUEST_TIMEOUT_MS")? {
            c.request_timeout = Duration::from_millis(v);
        }
        if let Some(v) = var::<u64>("CONNCTL_DRAIN_MS")? {
            c.drain_delay = Duration::from_millis(v);
        }
        if let Some(v) = var::<u64>("CONNCTL_DRAIN_TIMEOUT_MS")? {
            c.drain_timeout = Duration::from_millis(v);
        }
        if let Some(v) = var("CONNCTL_MAX_SESSIONS")? {
            c.max_sessions = v;
        }
        if let Some(v) = var::<u64>("CONNCTL_SESSION_IDLE_MS")? {
            c.session_idle = Duration::from_millis(v);
        }
        if let Some(v) = var("CONNCTL_SESSION_MAX_MESSAGE_BYTES")? {
            c.session_max_message = v;
        }
        if let Some(v) = var::<u64>("CONNCTL_TICK_TIMEOUT_MS")? {
            c.tick_timeout = Duration::from_millis(v);
        }
        if let Some(v) = var::<u64>("CONNCTL_SESSION_SEND_TIMEOUT_MS")? {
            c.session_send_timeout = Duration::from_millis(v);
        }
        if let Some(v) = var::<u64>("CONNCTL_MAX_REQUEST_MEMORY_MB")? {
            c.max_request_memory = v << 20;
        }
        if let Some(v) = var::<u64>("CONNCTL_MEMORY_BUDGET_MB")? {
            c.memory_budget = v << 20;
        }
        if let Some(v) = var::<u64>("CONNCTL_MAX_STEP_MS")? {
            c.max_step = Duration::from_millis(v);
        }
        // Comma-separated lists; blank entries are ignored.
        let list = |name: &str| -> Vec<String> {
            std::env::var(name).map_or_else(
                |_| Vec::new(),
                |v| {
                    v.split(',')
                        .map(str::trim)
                        .filter(|t| !t.is_empty())
                        .map(String::from)
                        .collect()
                },
            )
        };
        c.tokens.extend(list("CONNCTL_TOKENS"));
        c.allowed_hosts.extend(list("CONNCTL_ALLOWED_HOSTS"));
        if let Ok(path) = std::env::var("CONNCTL_TOKENS_FILE") {
            let text = std::fs::read_to_string(&path)
                .map_err(|e| anyhow::anyhow!("CONNCTL_TOKENS_FILE={path:?}: {e}"))?;
            c.tokens.extend(
                text.lines()
                    .map(str::trim)
                    .filter(|t| !t.is_empty())
                    .map(String::from),
            );
        }
        anyhow::ensure!(
            c.tokens.iter().all(|t| t.len() >= 16),
            "every token must be at least 16 characters"
        );
        anyhow::ensure!(
            c.max_request_memory <= c.memory_budget,
            "CONNCTL_MAX_REQUEST_MEMORY_MB must not exceed CONNCTL_MEMORY_BUDGET_MB"
        );
        anyhow::ensure!(
            c.max_body_bytes <= c.max_body_in_flight,
            "CONNCTL_MAX_BODY_BYTES must not exceed CONNCTL_MAX_BODY_IN_FLIGHT_MB"
        );
        anyhow::ensure!(
            c.max_connections > 0,
            "CONNCTL_MAX_CONNECTIONS must be positive"
        );
        anyhow::ensure!(
            c.solve_workers > 0,
            "CONNCTL_SOLVE_WORKERS must be positive"
        );
        Ok(c)
    }
}
