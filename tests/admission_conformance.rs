//! Prices against real costs, for every endpoint (issue 28).
//!
//! Each family below grows one size field of one endpoint geometrically
//! (agents, edges, obstacles, terms, periods, candidates, radii against the
//! area), and every sample is run the way the server runs it: parsed by the
//! service's own decoder, priced by the use case (`estimate_price`, then
//! `cost`), run, and encoded. A counting allocator, this binary's global
//! allocator, measures the heap the work really holds at its peak, above
//! what was live when it started (the parsed request); the price must cover
//! it on every sample. The budget reserves whole MiB with at least one per
//! request, and a request it runs inline must be priced within the inline
//! allowance and finish within the time its work bound allows at a rate
//! measured at the start of the run.
//!
//! A new endpoint, law, model or method that forgets its price fails here:
//! the families are listed from the service's own lists (every endpoint,
//! every law kind), so a new one without a family fails the coverage check.
//! The worst estimate-to-measured ratios are printed per endpoint (run with
//! `--nocapture`) and recorded in `docs/bounded-work.md`.

use std::alloc::{GlobalAlloc, Layout, System};
use std::collections::BTreeMap;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::time::{Duration, Instant};

use connctl::app::{self, UseCase, VisitUseCases};
use connctl::config::Config;
use connctl::deadline::Deadline;
use serde_json::{json, Value};

struct Counting;

static LIVE: AtomicUsize = AtomicUsize::new(0);
static PEAK: AtomicUsize = AtomicUsize::new(0);

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, l: Layout) -> *mut u8 {
        let p = unsafe { System.alloc(l) };
        if !p.is_null() {
            let now = LIVE.fetch_add(l.size(), Ordering::Relaxed) + l.size();
            PEAK.fetch_max(now, Ordering::Relaxed);
        }
        p
    }
    unsafe fn dealloc(&self, p: *mut u8, l: Layout) {
        unsafe { System.dealloc(p, l) };
        LIVE.fetch_sub(l.size(), Ordering::Relaxed);
    }
    unsafe fn alloc_zeroed(&self, l: Layout) -> *mut u8 {
        let p = unsafe { System.alloc_zeroed(l) };
        if !p.is_null() {
            let now = LIVE.fetch_add(l.size(), Ordering::Relaxed) + l.size();
            PEAK.fetch_max(now, Ordering::Relaxed);
        }
        p
    }
    unsafe fn realloc(&self, p: *mut u8, l: Layout, new: usize) -> *mut u8 {
        let q = unsafe { System.realloc(p, l, new) };
        if !q.is_null() {
            if new >= l.size() {
                let now = LIVE.fetch_add(new - l.size(), Ordering::Relaxed) + new - l.size();
                PEAK.fetch_max(now, Ordering::Relaxed);
            } else {
                LIVE.fetch_sub(l.size() - new, Ordering::Relaxed);
            }
        }
        q
    }
}

#[global_allocator]
static ALLOC: Counting = Counting;

const MIB: f64 = (1u64 << 20) as f64;

/// One sample's outcome.
struct Measured {
    /// Bytes the price reserves (the budget's whole MiB, at least one).
    priced: f64,
    /// Peak heap above the parsed request.
    used: f64,

    /// Whether the server would run it inline.
    inline: Option<f64>,
    /// The priced longest uninterruptible step (seconds at the declared rate).
    step: f64,
    seconds: f64,
    status: &'static str,
}

/// Prices and runs `body` as the server does; admission's reason when it
/// refuses it (then nothing ran, which is the price doing its job).
fn measure<U: UseCase>(config: &Config, body: &Value) -> Result<Measured, String> {
    let bytes = serde_json::to_vec(body).unwrap();
    let req = match app::decode::parse::<U::Request>(&bytes) {
        Ok(r) => r,
        Err(e) => panic!("{}: the sample does not parse: {e}", U::PATH),
    };
    drop(bytes);
    let start_live = LIVE.load(Ordering::Relaxed);
    PEAK.store(start_live, Ordering::Relaxed);
    let estimate = U::estimate_price(config, &req);
    let cost = U::cost(config, &req);
    let reserved = |c: &connctl::cost::Cost| f64::from(c.mebibytes()) * MIB;
    // An estimate that is work of its own runs in the budget holding only
    // its own price, refused or not.
    if let Some(e) = &estimate {
        let used = PEAK.load(Ordering::Relaxed).saturating_sub(start_live) as f64;
        assert!(
            used <= reserved(e),
            "{}: its estimate used {:.3} MiB, priced {:.3} MiB",
            U::PATH,
            used / MIB,
            reserved(e) / MIB
        );
    }
    let cost = cost.map_err(|e| e.to_string())?;
    let inline = if cost.is_trivial() {
        U::inline_work(config, &req).filter(|&w| w <= connctl::cost::INLINE_WORK)
    } else {
        None
    };
    let priced = if inline.is_some() {
        connctl::cost::INLINE_BYTES
    } else {
        reserved(&cost).max(estimate.as_ref().map_or(0.0, reserved))
    };
    let t0 = Instant::now();
    let out = U::run(config, req, &Deadline::after(config.request_timeout));
    let encoded = out.as_ref().ok().map(|r| serde_json::to_vec(r).unwrap());
    let seconds = t0.elapsed().as_secs_f64();
    let used = PEAK.load(Ordering::Relaxed).saturating_sub(start_live) as f64;
    drop(encoded);
    let status = match out {
        Ok(_) => "ok",
        Err(app::ServiceError::Invalid(_)) => "invalid",
        Err(app::ServiceError::Timeout(_)) => "timeout",
        Err(app::ServiceError::Malformed(_)) => "malformed",
        Err(app::ServiceError::Internal(_)) => "internal",
    };
    Ok(Measured {
        priced,
        used,
        inline,
        step: cost.step_seconds,
        seconds,
        status,
    })
}

fn uniform(n: usize, side: f64, seed: u64, dim: usize) -> Vec<Vec<f64>> {
    // A small LCG: the samples need spread, not statistical quality.
    let mut s = seed
        .wrapping_mul(6364136223846793005)
        .wrapping_add(1442695040888963407);
    let mut next = move || {
        s = s
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (s >> 11) as f64 / (1u64 << 53) as f64
    };
    (0..n)
        .map(|_| (0..dim).map(|_| side * next()).collect())
        .collect()
}

/// A side that gives n agents about `deg` neighbours within radius r.
fn side_for(n: usize, r: f64, deg: f64) -> f64 {
    (n as f64 * std::f64::consts::PI * r * r / deg).sqrt()
}

fn random_edges(n: usize, m: usize, seed: u64) -> Vec<[usize; 2]> {
    let pts = uniform(m, 1.0, seed, 2);
    let mut set = std::collections::BTreeSet::new();
    for i in 0..n - 1 {
        set.insert([i, i + 1]);
    }
    for p in pts {
        let (a, b) = ((p[0] * n as f64) as usize, (p[1] * n as f64) as usize);
        if a != b && set.len() < m {
            set.insert([a.min(b), a.max(b)]);
        }
    }
    set.into_iter().collect()
}

fn path(n: usize) -> Vec<[usize; 2]> {
    (0..n - 1).map(|i| [i, i + 1]).collect()
}

/// A law's request at n agents, with what it needs.
fn step_of(kind: &str, n: usize, seed: u64) -> Value {
    let r = 1.0;
    let side = side_for(n, r, 6.0);
    let mut req = json!({
        "positions": uniform(n, side, seed, 2),
        "law": kind,
        "graph": {"communication_radius": r},
        "u_max": 0.5,
        "goal": [side + 2.0, side + 2.0],
        "formation": uniform(n, side, seed + 1, 2),
        "obstacles": uniform(n.min(16), side, seed + 2, 2)
            .into_iter()
            .map(|c| json!({"center": c, "radius": 0.1}))
            .collect::<Vec<_>>(),
    });
    if kind == "sum" {
        req["law"] = json!({"kind": "sum", "terms": ["consensus", "goal", "obstacle_repulsion"]});
    }
    if kind == "lambda2_max" {
        // Its separation needs agents at least 0.15 m apart.
        req["positions"] = json!((0..n)
            .map(|i| vec![0.4 * (i % 10) as f64, 0.4 * (i / 10) as f64])
            .collect::<Vec<_>>());
    }
    req
}

/// Every family: the endpoint's path, the family's name, its samples.
fn families() -> Vec<(&'static str, String, Vec<Value>)> {
    let mut f: Vec<(&'static str, String, Vec<Value>)> = Vec::new();
    let grow = |xs: &[usize], g: &dyn Fn(usize) -> Value| xs.iter().map(|&x| g(x)).collect();
    f.push((
        "/v1/graph/laplacian",
        "random graph, nodes".into(),
        grow(
            &[10, 40, 160, 640],
            &|n| json!({"n": n, "edges": random_edges(n, 3 * n, 1)}),
        ),
    ));
    f.push((
        "/v1/graph/spectrum",
        "dense with eigenvectors, nodes".into(),
        grow(
            &[20, 80, 320, 1000],
            &|n| json!({"n": n, "edges": random_edges(n, 3 * n, 2), "eigenvectors": true}),
        ),
    ));
    f.push((
        "/v1/graph/spectrum",
        "sparse path, nodes".into(),
        grow(
            &[3000, 12000, 48000],
            &|n| json!({"n": n, "edges": path(n)}),
        ),
    ));
    // A random graph's factor fills in far past its edges, so there the
    // numeric factor is the sample's largest phase; a path's is not.
    f.push((
        "/v1/graph/spectrum",
        "sparse random graph, nodes".into(),
        grow(
            &[2500, 5000],
            &|n| json!({"n": n, "edges": random_edges(n, 4 * n, 12), "method": "sparse"}),
        ),
    ));
    f.push((
        "/v1/graph/spectrum",
        "proximity, radius against the area".into(),
        grow(
            &[1, 2, 4, 8],
            &|k| json!({"proximity": {"positions": uniform(400, 20.0, 3, 2), "radius": k as f64}}),
        ),
    ));
    f.push((
        "/v1/graph/rigidity",
        "2-D generic, nodes".into(),
        grow(
            &[100, 400, 1600, 6400],
            &|n| json!({"n": n, "edges": random_edges(n, 2 * n, 4)}),
        ),
    ));
    f.push((
        "/v1/graph/rigidity",
        "3-D at positions, nodes".into(),
        grow(&[10, 40, 160], &|n| {
            json!({"n": n, "dim": 3, "edges": random_edges(n, 3 * n, 5), "positions": uniform(n, 5.0, 6, 3)})
        }),
    ));
    f.push((
        "/v1/control/safe-velocity",
        "planar crowd, agents".into(),
        grow(&[10, 40, 160, 640], &|n| {
            let side = side_for(n, 0.5, 4.0);
            json!({"positions": uniform(n, side, 7, 2), "nominal": vec![[0.1, 0.0]; n], "u_max": 0.3})
        }),
    ));
    // The Robotarium's octagon: eight more rows per agent, pruned at its
    // farthest vertex.
    f.push((
        "/v1/control/safe-velocity",
        "planar crowd under a speed polygon, agents".into(),
        grow(&[10, 40, 160, 640], &|n| {
            let side = side_for(n, 0.5, 4.0);
            let rows: Vec<[f64; 3]> = (0..8)
                .map(|k| {
                    let t = k as f64 * std::f64::consts::FRAC_PI_4;
                    [t.cos(), t.sin(), 0.3 * std::f64::consts::FRAC_PI_8.cos()]
                })
                .collect();
            json!({"positions": uniform(n, side, 7, 2), "nominal": vec![[0.1, 0.0]; n], "speed_polygon": rows})
        }),
    ));
    f.push((
        "/v1/control/safe-velocity",
        "obstacles".into(),
        grow(&[1, 16, 256, 2048], &|o| {
            json!({"positions": uniform(40, 6.0, 8, 2), "nominal": vec![[0.1, 0.0]; 40], "u_max": 0.3,
                   "obstacles": uniform(o, 6.0, 9, 2).into_iter().map(|c| json!({"center": c, "radius": 0.05})).collect::<Vec<_>>()})
        }),
    ));
    f.push((
        "/v1/control/safe-velocity",
        "unicycles, agents".into(),
        grow(&[5, 20, 80], &|n| {
            let side = side_for(n, 0.5, 4.0);
            let poses: Vec<Vec<f64>> = uniform(n, side, 10, 2).into_iter().map(|p| vec![p[0], p[1], 0.3]).collect();
            json!({"model": {"kind": "unicycle"}, "poses": poses, "nominal": vec![[0.1, 0.0]; n], "safety_distance": 0.12})
        }),
    ));
    f.push((
        "/v1/control/safe-velocity",
        "double integrators, agents".into(),
        grow(&[5, 20, 80], &|n| {
            let side = side_for(n, 0.5, 4.0);
            json!({"model": {"kind": "double_integrator", "a_max": 1.0}, "positions": uniform(n, side, 11, 2),
                   "velocities": vec![[0.1, 0.0]; n], "nominal": vec![[0.5, 0.0]; n], "safety_distance": 0.2})
        }),
    ));
    f.push((
        "/v1/control/safe-velocity",
        "decentralized, agents".into(),
        grow(&[10, 100, 1000, 10_000, 100_000], &|n| {
            let side = side_for(n, 0.5, 4.0);
            json!({"mode": "decentralized", "positions": uniform(n, side, 12, 2), "nominal": vec![[0.1, 0.0]; n], "u_max": 0.3})
        }),
    ));
    // A 3-D fleet with about as many neighbours per agent as the planar one.
    f.push((
        "/v1/control/safe-velocity",
        "decentralized 3-D, agents".into(),
        grow(&[10, 1000, 100_000], &|n| {
            let side = (n as f64 * 4.0 / 3.0 * std::f64::consts::PI * 0.125 / 4.0).cbrt();
            json!({"mode": "decentralized", "positions": uniform(n, side, 13, 3), "nominal": vec![[0.1, 0.0, 0.05]; n], "u_max": 0.3})
        }),
    ));
    // One coupled program over a stacked team: its pair rows are counted in
    // the filter's metric, where a vertical gap counts a third.
    f.push((
        "/v1/control/safe-velocity",
        "3-D stacked crowd, agents".into(),
        grow(&[100, 400, 1600], &|n| {
            let side = (n as f64 * 4.0 / 3.0 * std::f64::consts::PI * 0.125 / 4.0).cbrt();
            json!({"positions": uniform(n, side, 15, 3), "nominal": vec![[0.1, 0.0, 0.05]; n],
                   "u_max": 0.3, "vertical_scale": 3.0})
        }),
    ));
    // Stacked: a vertical gap counts a third, so thrice the neighbours.
    f.push((
        "/v1/control/safe-velocity",
        "decentralized 3-D stacked, agents".into(),
        grow(&[1000, 10_000], &|n| {
            let side = (n as f64 * 4.0 / 3.0 * std::f64::consts::PI * 0.125 / 4.0).cbrt();
            json!({"mode": "decentralized", "positions": uniform(n, side, 14, 3), "nominal": vec![[0.1, 0.0, 0.05]; n],
                   "u_max": 0.3, "vertical_scale": 3.0})
        }),
    ));
    for kind in connctl::control::KINDS {
        let sizes: &[usize] = match *kind {
            "lambda2_max" => &[4, 8, 16],
            "lambda2_barrier" | "connectivity_potential" | "lambda2_ascent" => &[8, 32, 128],
            _ => &[8, 32, 128, 512],
        };
        f.push((
            "/v1/control/step",
            format!("{kind}, agents"),
            grow(sizes, &|n| step_of(kind, n, 13)),
        ));
    }
    f.push((
        "/v1/control/step",
        "obstacle_repulsion, obstacles".into(),
        grow(&[16, 256, 4096, 65536], &|o| {
            json!({"positions": uniform(200, 20.0, 14, 2), "law": "obstacle_repulsion",
                   "obstacles": uniform(o, 20.0, 15, 2).into_iter().map(|c| json!({"center": c, "radius": 0})).collect::<Vec<_>>()})
        }),
    ));
    f.push((
        "/v1/control/step",
        "sum, terms".into(),
        grow(&[1, 8, 64, 512], &|t| {
            json!({"positions": uniform(50, 10.0, 16, 2), "law": {"kind": "sum", "terms": vec!["consensus"; t]},
                   "graph": {"communication_radius": 2.0}})
        }),
    ));
    f.push((
        "/v1/control/step",
        "unicycles under the filter, agents".into(),
        grow(&[5, 20, 80], &|n| {
            let side = side_for(n, 0.5, 4.0);
            let poses: Vec<Vec<f64>> = uniform(n, side, 17, 2).into_iter().map(|p| vec![p[0], p[1], 0.1]).collect();
            json!({"model": {"kind": "unicycle"}, "poses": poses, "goal": [side + 1.0, side], "law": "goal",
                   "filter": {"safety_distance": 0.15}})
        }),
    ));
    // The deadlock rule's neighbour search on top of the filter's rows, in
    // a crowd whose every agent has neighbours within its reach.
    f.push((
        "/v1/control/step",
        "goal under the filter with the keep-right rule, agents".into(),
        grow(&[10, 40, 160, 640], &|n| {
            let side = side_for(n, 0.5, 4.0);
            json!({"positions": uniform(n, side, 22, 2), "goal": [side + 1.0, side / 2.0], "law": "goal",
                   "u_max": 0.3, "filter": {"safety_distance": 0.15, "deadlock": {"rule": "keep_right", "reach": 4}}})
        }),
    ));
    f.push((
        "/v1/control/step",
        "double integrators, agents".into(),
        grow(&[5, 20, 80, 320], &|n| {
            json!({"model": {"kind": "double_integrator", "a_max": 1.0}, "positions": uniform(n, 10.0, 18, 2),
                   "velocities": vec![[0.0, 0.1]; n], "law": "consensus", "graph": {"communication_radius": 2.0}})
        }),
    ));
    f.push((
        "/v1/control/step",
        "3-D consensus, communication radius against the volume".into(),
        grow(&[1, 2, 4, 8], &|k| {
            json!({"positions": uniform(300, 8.0, 19, 3), "law": "consensus", "graph": {"communication_radius": k as f64}})
        }),
    ));
    f.push((
        "/v1/optimize/edge-weights",
        "interior point, nodes".into(),
        grow(
            &[8, 16, 32, 48],
            &|n| json!({"n": n, "edges": random_edges(n, 3 * n, 20), "method": "interior_point"}),
        ),
    ));
    f.push((
        "/v1/optimize/edge-weights",
        "dual_embedding, nodes".into(),
        grow(
            &[100, 400, 1600],
            &|n| json!({"n": n, "edges": random_edges(n, 3 * n, 21), "method": "dual_embedding"}),
        ),
    ));
    f.push((
        "/v1/optimize/edge-weights",
        "dual_embedding, complete graphs".into(),
        grow(&[100, 400], &|n| {
            let k: Vec<[usize; 2]> = (0..n)
                .flat_map(|i| (i + 1..n).map(move |j| [i, j]))
                .collect();
            json!({"n": n, "edges": k, "method": "dual_embedding"})
        }),
    ));
    f.push((
        "/v1/optimize/add-edges",
        "path with every non-edge a candidate, nodes".into(),
        grow(&[6, 12, 24, 40], &|n| {
            let cand: Vec<[usize; 2]> = (0..n)
                .flat_map(|i| (i + 2..n).map(move |j| [i, j]))
                .collect();
            json!({"n": n, "edges": path(n), "candidate_edges": cand, "k": 2})
        }),
    ));
    let scenario = |n: usize, horizon: f64| {
        json!({"initial": {"kind": "random", "n": n, "min": [0, 0], "max": [side_for(n, 1.5, 6.0), side_for(n, 1.5, 6.0)]},
               "law": "consensus", "graph": {"communication_radius": 1.5}, "horizon": horizon, "dt": 0.05})
    };
    f.push((
        "/v1/simulate",
        "agents".into(),
        grow(
            &[10, 40, 160, 640],
            &|n| json!({"scenario": scenario(n, 2.0)}),
        ),
    ));
    f.push((
        "/v1/simulate",
        "periods".into(),
        grow(
            &[10, 100, 1000, 10000],
            &|p| json!({"scenario": scenario(20, 0.05 * p as f64), "sample_every": 1}),
        ),
    ));
    // One agent: the per-sample constants (time, lambda_2, the distance)
    // are most of what a trajectory keeps.
    f.push((
        "/v1/simulate",
        "one agent, periods".into(),
        grow(
            &[100, 1000, 10000, 100000],
            &|p| json!({"scenario": scenario(1, 0.05 * p as f64), "sample_every": 1}),
        ),
    ));
    // A unicycle's heading and a double integrator's velocity are kept
    // with every sample besides its position.
    for model in [
        json!({"kind": "unicycle"}),
        json!({"kind": "double_integrator", "a_max": 1.0}),
    ] {
        let name = format!("{}, periods", model["kind"].as_str().unwrap_or_default());
        f.push((
            "/v1/simulate",
            name,
            grow(&[10, 100, 1000, 10000], &|p| {
                let mut s = scenario(20, 0.05 * p as f64);
                s["model"] = model.clone();
                json!({"scenario": s, "sample_every": 1})
            }),
        ));
    }
    f.push((
        "/v1/simulate",
        "safety distance against the area".into(),
        grow(&[1, 4, 16], &|k| {
            let mut s = scenario(200, 1.0);
            s["safety_distance"] = json!(k as f64);
            json!({"scenario": s})
        }),
    ));
    // Building the scenario to price it copies it: the estimate's own price
    // must hold a scenario whose obstacles fill the body.
    f.push((
        "/v1/simulate",
        "obstacles".into(),
        grow(&[1000, 10_000, 100_000], &|m| {
            let mut s = scenario(20, 0.2);
            s["obstacles"] = json!((0..m)
                .map(|k| json!({"center": [1000.0 + (k % 1000) as f64, (k / 1000) as f64], "radius": 0.1}))
                .collect::<Vec<_>>());
            json!({"scenario": s})
        }),
    ));
    f.push((
        "/v1/compare",
        "agents, four laws".into(),
        grow(&[10, 40, 80], &|n| {
            let mut s = scenario(n, 1.0);
            s["goal"] = json!([50.0, 50.0]);
            json!({"scenario": s, "laws": ["consensus", "goal", "hybrid_links", "lambda2_barrier"]})
        }),
    ));
    f
}

/// Scalar operations per second of this machine now, for the inline bound.
fn rate() -> f64 {
    let x: Vec<f64> = (0..1 << 16).map(|i| i as f64 * 1e-3).collect();
    let t0 = Instant::now();
    let mut acc = 0.0;
    let mut ops = 0.0;
    while t0.elapsed() < Duration::from_millis(100) {
        for w in x.windows(2) {
            acc += (w[1] - w[0]).abs().sqrt();
        }
        ops += 3.0 * x.len() as f64;
    }
    std::hint::black_box(acc);
    ops / t0.elapsed().as_secs_f64()
}

struct Runner<'a> {
    config: &'a Config,
    families: &'a [(&'static str, String, Vec<Value>)],
    rows: Vec<String>,
    failures: Vec<String>,
    worst: BTreeMap<&'static str, (f64, String)>,
    covered: Vec<&'static str>,
    rate: f64,
}

/// Inline work runs with no deadline: it must finish within this factor of
/// its bound's time at the measured rate (the bound counts operations
/// generously; a cache miss or a page fault is not one of them).
const INLINE_TIME_FACTOR: f64 = 20.0;

/// Families whose work is one pass with no deadline poll (a law over every
/// agent-obstacle pair), so their priced step is their time.
const UNINTERRUPTIBLE: [&str; 1] = ["obstacle_repulsion, obstacles"];

/// How far past its priced step such a pass may run (the rest of the step:
/// the graph, the report's lambda_2).
const STEP_TIME_FACTOR: f64 = 2.0;

/// Below this a step's time is the rest of the request (the default complete
/// graph of 200 agents, the report), not the pass.
const STEP_TIME_FLOOR: f64 = 0.03;

impl VisitUseCases for Runner<'_> {
    fn visit<U: UseCase>(&mut self) {
        for (path, name, samples) in self.families.iter().filter(|f| f.0 == U::PATH) {
            self.covered.push(path);
            for (k, body) in samples.iter().enumerate() {
                let m = match measure::<U>(self.config, body) {
                    Ok(m) => m,
                    Err(why) => {
                        self.rows
                            .push(format!("{path} {name} #{k}: refused by admission: {why}"));
                        continue;
                    }
                };
                let ratio = m.priced / m.used.max(1.0);
                self.rows.push(format!(
                    "{path} {name} #{k}: {} priced {:.2} MiB, used {:.3} MiB (x{ratio:.1}), {:.1} ms{}",
                    m.status,
                    m.priced / MIB,
                    m.used / MIB,
                    m.seconds * 1e3,
                    if m.inline.is_some() { ", inline" } else { "" }
                ));
                if m.status == "internal" {
                    self.failures
                        .push(format!("{path} {name} #{k}: an internal error"));
                }
                if m.used > m.priced {
                    self.failures.push(format!(
                        "{path} {name} #{k}: used {:.3} MiB, priced {:.3} MiB",
                        m.used / MIB,
                        m.priced / MIB
                    ));
                }
                if let Some(w) = m.inline {
                    let allowed = INLINE_TIME_FACTOR * w / self.rate;
                    if m.seconds > allowed.max(2e-3) {
                        self.failures.push(format!(
                            "{path} {name} #{k}: inline work bound {w:.0} ops allows {:.2} ms, took {:.2} ms",
                            allowed * 1e3,
                            m.seconds * 1e3
                        ));
                    }
                }
                // Families whose whole work is one uninterruptible pass: its
                // priced time, at this machine's rate, bounds the run.
                if UNINTERRUPTIBLE.iter().any(|f| name.starts_with(f)) {
                    let priced = m.step * connctl::cost::SPARSE_FLOPS / self.rate;
                    let r = m.seconds / priced;
                    self.rows.push(format!(
                        "  time: {:.1} ms priced, x{r:.2} of it taken",
                        priced * 1e3
                    ));
                    if m.seconds > (STEP_TIME_FACTOR * priced).max(STEP_TIME_FLOOR) {
                        self.failures.push(format!(
                            "{path} {name} #{k}: took {:.1} ms, {r:.1} times its priced step",
                            m.seconds * 1e3
                        ));
                    }
                }
                let w = self
                    .worst
                    .entry(path)
                    .or_insert((f64::INFINITY, String::new()));
                if m.used >= 64.0 * 1024.0 && ratio < w.0 {
                    *w = (ratio, format!("{name} #{k}"));
                }
            }
        }
    }
}

/// faer's matrix products keep a scratch buffer per thread (private-gemm:
/// twice the L3 cache, allocated uninitialised, so only what a product
/// packs becomes resident, and that is priced with the product). It is made
/// once per thread, so it is made here first, on this thread and on the
/// pool's, and not charged to whichever sample happens to multiply first.
fn warm_up_dense_threads() {
    let warm = || {
        let a = faer::Mat::<f64>::from_fn(300, 300, |i, j| ((i * 7 + j * 3) % 11) as f64);
        let _ = a.singular_values();
        let _ = (&a * &a).self_adjoint_eigenvalues(faer::Side::Lower);
    };
    warm();
    rayon::broadcast(|_| warm());
}

#[test]
fn every_price_covers_what_its_request_really_takes() {
    warm_up_dense_threads();
    // Iterative methods reach their peak memory in their first iterations;
    // a shorter budget than the default keeps the suite quick.
    let config = Config {
        request_timeout: Duration::from_secs(3),
        ..Config::default()
    };
    let families = families();
    let mut runner = Runner {
        config: &config,
        families: &families,
        rows: Vec::new(),
        failures: Vec::new(),
        worst: BTreeMap::new(),
        covered: Vec::new(),
        rate: rate(),
    };
    app::visit_use_cases(&mut runner);
    for r in &runner.rows {
        println!("{r}");
    }
    println!("scalar rate {:.2e} ops/s", runner.rate);
    for (path, (ratio, at)) in &runner.worst {
        println!("worst price / use on {path}: x{ratio:.2} ({at})");
    }
    for e in app::endpoints() {
        assert!(
            runner.covered.contains(&e.path),
            "{} has no family here: add one",
            e.path
        );
    }
    for kind in connctl::control::KINDS {
        assert!(
            families
                .iter()
                .any(|f| f.1.starts_with(&format!("{kind},"))),
            "the law {kind} has no family here"
        );
    }
    assert!(
        runner.failures.is_empty(),
        "prices that do not cover their work:\n{}",
        runner.failures.join("\n")
    );
}
