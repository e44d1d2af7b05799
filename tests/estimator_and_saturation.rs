//! The estimator's documented initial state and its stiffness bound, and the
//! speed saturation's count, by defining properties (mutants that survived
//! the first cargo-mutants shard, docs/mutants.md).

use connctl::control::estimator::{derivative, stiffness, EstimatorState, Gains};
use connctl::control::saturate;
use connctl::graph::builders::complete;
use connctl::graph::{Graph, GraphLimits};

#[test]
fn initial_state_spreads_over_minus_one_to_one() {
    let n = 2000;
    let s = EstimatorState::initial(n);
    assert_eq!(s.n(), n);
    assert!(s.y.iter().all(|y| (-1.0..=1.0).contains(y)));
    // A uniform spread: both ends reached, the mean near 0 (sd 1/sqrt(3n)).
    let (lo, hi) =
        s.y.iter()
            .fold((1.0f64, -1.0f64), |(a, b), &y| (a.min(y), b.max(y)));
    assert!(lo < -0.99 && hi > 0.99, "{lo} {hi}");
    let mean = s.y.iter().sum::<f64>() / n as f64;
    assert!(mean.abs() < 4.0 / (3.0 * n as f64).sqrt(), "{mean}");
    for i in 0..n {
        assert_eq!(s.z1[i], s.y[i]);
        assert_eq!(s.z2[i], s.y[i] * s.y[i]);
        assert_eq!((s.w1[i], s.w2[i]), (0.0, 0.0));
    }
}

/// The Jacobian of the estimator's vector field by central differences, and
/// its spectral radius: what the stiffness must bound for a stable step.
fn spectral_radius(g: &Graph, gains: &Gains, s: &EstimatorState) -> f64 {
    let x = s.to_vec();
    let m = x.len();
    let h = 1e-6;
    let f = |x: &[f64]| derivative(g, gains, &EstimatorState::from_slice(x)).to_vec();
    let jac = faer::Mat::from_fn(m, m, |i, j| {
        let (mut p, mut q) = (x.clone(), x.clone());
        p[j] += h;
        q[j] -= h;
        (f(&p)[i] - f(&q)[i]) / (2.0 * h)
    });
    jac.eigenvalues()
        .unwrap()
        .iter()
        .map(|z| z.norm())
        .fold(0.0, f64::max)
}

#[test]
fn stiffness_bounds_the_fastest_rate_on_a_dense_graph() {
    // K_20: the PI-consensus block reaches kI * lambda_max(L) = 200 * 20.
    let g = complete(20);
    let gains = Gains::default();
    let s = EstimatorState::initial(20);
    let rho = spectral_radius(&g, &gains, &s);
    assert!(rho > 3000.0, "{rho}");
    assert!(
        stiffness(&g, &gains, &s) >= rho,
        "{} < {rho}",
        stiffness(&g, &gains, &s)
    );
}

/// Only the named gains, the others zero.
fn only(f: impl FnOnce(&mut Gains)) -> Gains {
    let mut g = Gains {
        k1: 0.0,
        k2: 0.0,
        k3: 0.0,
        gamma: 0.0,
        kp: 0.0,
        ki: 0.0,
    };
    f(&mut g);
    g
}

#[test]
fn stiffness_bounds_the_cubic_term() {
    // Only the normalisation term: dy_i/dy_i = -k3 (z2_i - 1) = -180.
    let g = complete(2);
    let gains = only(|g| g.k3 = 20.0);
    let mut s = EstimatorState::initial(2);
    s.y = vec![3.0, -3.0];
    s.z2 = vec![10.0, 10.0];
    let rho = spectral_radius(&g, &gains, &s);
    assert!((rho - 180.0).abs() < 1e-4, "{rho}");
    assert!(stiffness(&g, &gains, &s) >= rho);
}

#[test]
fn stiffness_bounds_the_pi_consensus_on_a_complete_bipartite_graph() {
    // With only kI, each Laplacian eigenvalue mu gives the block
    // [[0, kI mu], [-kI mu, 0]] in (z, w): rates +-i kI mu, so the fastest is
    // kI lambda_max(L) = kI * 6 on K_{3,3}, more than 2 + the degree (5).
    let edges = (0..3).flat_map(|i| (3..6).map(move |j| [i, j])).collect();
    let g = Graph::new(6, edges, None, false, &GraphLimits::UNLIMITED).unwrap();
    let gains = only(|g| g.ki = 7.0);
    let s = EstimatorState::initial(6);
    let rho = spectral_radius(&g, &gains, &s);
    assert!((rho - 42.0).abs() < 1e-5, "{rho}");
    assert!(stiffness(&g, &gains, &s) >= 42.0);
}

#[test]
fn stiffness_bounds_the_coupling_of_y_and_its_square_average() {
    // With only gamma and k3, at z2 = 1 agent i's (y, z2) block is
    // [[0, -k3 y], [2 gamma y, -gamma]]: s^2 + gamma s + 2 gamma k3 y^2 = 0, so
    // |s| = sqrt(2 gamma k3) |y| (complex roots); the z1 rows add -gamma.
    let g = complete(2);
    let gains = only(|g| {
        g.gamma = 1.5;
        g.k3 = 2.0;
    });
    let mut s = EstimatorState::initial(2);
    s.y = vec![1.0, -1.0];
    s.z2 = vec![1.0, 1.0];
    let rate = (2.0f64 * 1.5 * 2.0).sqrt();
    let rho = spectral_radius(&g, &gains, &s);
    assert!((rho - rate).abs() < 1e-6, "{rho} against {rate}");
    assert!(stiffness(&g, &gains, &s) >= rate);
}

#[test]
fn stiffness_bounds_each_term_alone_at_small_y() {
    // With only gamma, z relaxes to its input at rate gamma and y is still:
    // the rates are -gamma and 0, whatever y is.
    let g = complete(2);
    let mut s = EstimatorState::initial(2);
    s.y = vec![0.1, -0.1];
    s.z2 = vec![3.0, 3.0];
    let gains = only(|g| g.gamma = 4.0);
    assert!((spectral_radius(&g, &gains, &s) - 4.0).abs() < 1e-6);
    assert!(stiffness(&g, &gains, &s) >= 4.0);
    // With only k3, z2 is frozen and dy_i/dy_i = -k3 (z2_i - 1): rate 2 k3.
    let gains = only(|g| g.k3 = 5.0);
    assert!((spectral_radius(&g, &gains, &s) - 10.0).abs() < 1e-6);
    assert!(stiffness(&g, &gains, &s) >= 10.0);
}

#[test]
fn saturation_counts_only_the_agents_it_scales() {
    // A 3-4-5 vector exactly at the limit is left alone and not counted.
    let mut u = vec![[0.3, 0.4, 0.0], [0.6, 0.8, 0.0], [0.0, 0.0, 0.1]];
    assert_eq!(saturate(&mut u, Some(0.5)), 1);
    assert_eq!(u[0], [0.3, 0.4, 0.0]);
    assert!((u[1][0] - 0.3).abs() < 1e-15 && (u[1][1] - 0.4).abs() < 1e-15);
    assert!(u[1][0].hypot(u[1][1]) <= 0.5);
    assert_eq!(u[2], [0.0, 0.0, 0.1]);
    assert_eq!(saturate(&mut u, None), 0);
}

#[test]
fn estimator_substeps_are_capped_exactly_at_the_limit() {
    use connctl::control::{advance_estimator, MAX_ESTIMATOR_SUBSTEPS};
    let g = complete(3);
    let gains = Gains::default();
    let s0 = EstimatorState::initial(3);
    let rate = stiffness(&g, &gains, &s0);
    // steps = ceil(dt rate / 0.5): the limit itself is allowed, one more is not.
    let dt_at = |steps: f64| (steps - 0.5) * 0.5 / rate;
    let mut s = s0.clone();
    assert!(advance_estimator(&g, &gains, &mut s, dt_at(MAX_ESTIMATOR_SUBSTEPS as f64)).is_ok());
    let mut s = s0.clone();
    let err = advance_estimator(
        &g,
        &gains,
        &mut s,
        dt_at(MAX_ESTIMATOR_SUBSTEPS as f64 + 1.0),
    );
    assert!(err.unwrap_err().to_string().contains("estimator substeps"));
    assert_eq!(
        s.to_vec(),
        s0.to_vec(),
        "a refused step leaves the state alone"
    );
}

#[test]
fn an_unknown_law_is_named_with_the_ones_there_are() {
    let body = serde_json::json!({"positions": [[0, 0], [1, 0]], "law": "warp_drive"});
    let deadline = connctl::deadline::Deadline::after(std::time::Duration::from_secs(5));
    let err = connctl::app::handle(
        "/v1/control/step",
        body.to_string().as_bytes(),
        &connctl::config::Config::default(),
        &deadline,
    )
    .unwrap()
    .unwrap_err()
    .to_string();
    assert!(err.contains("unknown law `warp_drive`"), "{err}");
    for kind in ["consensus", "cyclic_pursuit", "lambda2_max", "tangent_cone"] {
        assert!(err.contains(kind), "{err}");
    }
}

/// Every number in a JSON value, in document order.
fn numbers(v: &serde_json::Value, out: &mut Vec<f64>) {
    match v {
        serde_json::Value::Number(x) => out.push(x.as_f64().unwrap()),
        serde_json::Value::Array(a) => a.iter().for_each(|x| numbers(x, out)),
        serde_json::Value::Object(o) => o.values().for_each(|x| numbers(x, out)),
        _ => {}
    }
}

/// The estimator moves at the rate of the law's own gains: with every gain
/// at 1e-9 a step of dt = 0.1 leaves its state where it was (to 1e-6),
/// while the default gains move it by far more. A step that advanced the
/// estimator with any gains but the law's fails one of the two.
#[test]
fn the_estimator_advances_with_the_laws_gains() {
    let step = |law: serde_json::Value, state: Option<&serde_json::Value>| {
        let mut body = serde_json::json!({
            "positions": [[0.0, 0.0], [0.6, 0.0], [0.6, 0.6], [0.0, 0.7]],
            "law": law, "graph": {"communication_radius": 1.5}, "dt": 0.1,
        });
        if let Some(s) = state {
            body["state"] = s.clone();
        }
        let out = connctl::app::handle(
            "/v1/control/step",
            body.to_string().as_bytes(),
            &connctl::config::Config::default(),
            &connctl::deadline::Deadline::never(),
        )
        .expect("the endpoint exists")
        .expect("the step answers");
        out["state"].clone()
    };
    let moved = |law: serde_json::Value| {
        let first = step(law.clone(), None);
        let second = step(law, Some(&first));
        let (mut a, mut b) = (Vec::new(), Vec::new());
        numbers(&first["estimator"], &mut a);
        numbers(&second["estimator"], &mut b);
        assert_eq!(a.len(), b.len());
        assert!(!a.is_empty());
        a.iter()
            .zip(&b)
            .map(|(x, y)| (x - y).abs())
            .fold(0.0, f64::max)
    };
    let tiny = 1e-9;
    let slow = moved(serde_json::json!({"kind": "lambda2_ascent",
        "k1": tiny, "k2": tiny, "k3": tiny, "gamma": tiny, "kp": tiny, "ki": tiny}));
    assert!(slow < 1e-6, "{slow}");
    let default = moved(serde_json::json!({"kind": "lambda2_ascent"}));
    assert!(default > 1e-3, "{default}");
}
