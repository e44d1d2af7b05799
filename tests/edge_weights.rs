//! The lambda_2-maximising edge-weight SDP against closed-form optima.

use connctl::deadline::Deadline;
use connctl::graph::{builders, Graph, GraphLimits};
use connctl::optimize::edge_weights::{solve, Problem};
use connctl::optimize::{Settings, SolveStatus};

fn optimum(g: Graph) -> (f64, Vec<f64>, f64) {
    let p = Problem {
        graph: g,
        budget: 1.0,
        costs: None,
        max_weight: None,
    };
    let out = solve(&p, &Settings::default(), &Deadline::never());
    assert_eq!(out.info.status, SolveStatus::Solved, "{:?}", out.info);
    let w = out.weights.unwrap();
    let sum: f64 = w.iter().sum();
    assert!((sum - 1.0).abs() < 1e-7, "budget: {sum}");
    assert!(w.iter().all(|&x| x >= 0.0));
    // The SDP value is certified by the spectral module and by the dual.
    let (t, check) = (out.lambda2.unwrap(), out.lambda2_check.unwrap());
    assert!((t - check).abs() < 1e-6, "sdp {t} vs spectral {check}");
    assert!(out.duality_gap.unwrap() < 1e-6);
    (t, w, check)
}

#[test]
fn complete_graph_k5_optimum_is_one_half() {
    let (t, w, _) = optimum(builders::complete(5));
    assert!((t - 0.5).abs() < 1e-6, "{t}");
    assert!(w.iter().all(|&x| (x - 0.1).abs() < 1e-4), "{w:?}");
}

#[test]
fn cycle_c6_optimum_is_one_sixth() {
    let (t, _, _) = optimum(builders::cycle(6));
    assert!((t - 1.0 / 6.0).abs() < 1e-6, "{t}");
}

#[test]
fn star_with_five_leaves_optimum_is_one_fifth() {
    let (t, w, _) = optimum(builders::star(6));
    assert!((t - 0.2).abs() < 1e-6, "{t}");
    assert!(w.iter().all(|&x| (x - 0.2).abs() < 1e-4));
}

#[test]
fn optimum_beats_uniform_weights_on_a_random_geometric_graph() {
    let (_, g) = builders::random_geometric(40, 6.0, 11);
    let m = g.m();
    let uniform = g.with_weights(vec![1.0 / m as f64; m]).unwrap();
    let base = connctl::spectral::fiedler(&uniform, &Deadline::never())
        .unwrap()
        .lambda2;
    let (t, _, _) = optimum(g);
    assert!(t >= base - 1e-9, "optimum {t} below uniform {base}");
}

#[test]
fn costs_and_weight_caps_are_respected() {
    let g = Graph::new(
        4,
        vec![[0, 1], [1, 2], [2, 3], [0, 3], [0, 2]],
        None,
        false,
        &GraphLimits::default(),
    )
    .unwrap();
    let costs = vec![1.0, 2.0, 1.0, 2.0, 5.0];
    let p = Problem {
        graph: g,
        budget: 2.0,
        costs: Some(costs.clone()),
        max_weight: Some(0.4),
    };
    let out = solve(&p, &Settings::default(), &Deadline::never());
    assert_eq!(out.info.status, SolveStatus::Solved);
    let w = out.weights.unwrap();
    let spent: f64 = w.iter().zip(&costs).map(|(a, b)| a * b).sum();
    assert!(spent <= 2.0 + 1e-6);
    assert!(w.iter().all(|&x| x <= 0.4 + 1e-7));
    assert!((out.lambda2.unwrap() - out.lambda2_check.unwrap()).abs() < 1e-6);
}

#[test]
fn supergradient_brackets_the_interior_point_optimum() {
    use connctl::optimize::supergradient;
    for (seed, n) in [(3u64, 30usize), (4, 50)] {
        let (_, g) = builders::random_geometric(n, 8.0, seed);
        let p = Problem {
            graph: g,
            budget: 1.0,
            costs: None,
            max_weight: None,
        };
        let exact = solve(&p, &Settings::default(), &Deadline::never())
            .lambda2
            .unwrap();
        let out = supergradient::solve(
            &p,
            &supergradient::Options {
                rel_tol: 1e-2,
                max_iter: 1500,
            },
            &Deadline::never(),
        )
        .unwrap();
        assert!(
            out.lower_bound <= exact + 1e-7 && exact <= out.upper_bound + 1e-7,
            "n={n}: [{}, {}] does not bracket {exact}",
            out.lower_bound,
            out.upper_bound
        );
        // A bracket must also say something: [0, inf] brackets everything.
        // The baseline's upper bound is a rank-one dual (one Fiedler
        // vector) and its ascent slow: after 1500 steps on these graphs it
        // is within 10x either way (measured 0.37x and 9.4x at n = 50).
        assert!(
            out.lower_bound >= 0.1 * exact && out.upper_bound <= 10.0 * exact,
            "n={n}: [{}, {}] is no bracket of {exact}",
            out.lower_bound,
            out.upper_bound
        );
        let sum: f64 = out.weights.iter().sum();
        assert!((sum - 1.0).abs() < 1e-9);
        if out.status == SolveStatus::Solved {
            assert!(out.upper_bound - out.lower_bound <= 1e-2 * out.upper_bound + 1e-12);
        }
    }
}

/// The dual embedding's bracket on instances with a known optimum.
fn embedding_bracket(p: &Problem) -> connctl::optimize::supergradient::Outcome {
    use connctl::optimize::embedding;
    let out = embedding::solve(p, &embedding::Options::default(), &Deadline::never()).unwrap();
    assert!(out.lower_bound <= out.upper_bound, "{out:?}");
    let c = |k: usize| p.costs.as_ref().map_or(1.0, |c| c[k]);
    let spent: f64 = out.weights.iter().enumerate().map(|(k, w)| w * c(k)).sum();
    assert!(spent <= p.budget * (1.0 + 1e-9), "budget: {spent}");
    if p.costs.is_none() {
        assert!(
            (spent - p.budget).abs() <= 1e-9 * p.budget,
            "budget: {spent}"
        );
    }
    let cap = p.max_weight.unwrap_or(f64::INFINITY);
    assert!(out.weights.iter().all(|&w| (0.0..=cap).contains(&w)));
    // Solved: the 1e-3 relative gap is certified by both bounds.
    assert_eq!(out.status, SolveStatus::Solved, "{out:?}");
    assert!(
        out.upper_bound - out.lower_bound <= 1e-3 * out.upper_bound,
        "{out:?}"
    );
    out
}

fn unit_budget(graph: Graph) -> Problem {
    Problem {
        graph,
        budget: 1.0,
        costs: None,
        max_weight: None,
    }
}

#[test]
fn dual_embedding_brackets_the_closed_forms() {
    for (g, opt) in [
        (builders::complete(5), 0.5),
        (builders::cycle(6), 1.0 / 6.0),
        (builders::star(6), 0.2),
    ] {
        let out = embedding_bracket(&unit_budget(g));
        assert!(
            out.lower_bound <= opt * (1.0 + 1e-12) && opt <= out.upper_bound * (1.0 + 1e-12),
            "[{}, {}] misses {opt}",
            out.lower_bound,
            out.upper_bound
        );
    }
}

/// The supergradient baseline on the same closed forms: its certified
/// weights reach the optimum of these symmetric graphs, and its upper bound
/// (a rank-one dual, loose where lambda_2 is multiple at the optimum, as on
/// K5 with multiplicity 4) stays within 3x of it.
#[test]
fn supergradient_brackets_the_closed_forms() {
    use connctl::optimize::supergradient;
    for (g, opt) in [
        (builders::complete(5), 0.5),
        (builders::cycle(6), 1.0 / 6.0),
        (builders::star(6), 0.2),
    ] {
        let opts = supergradient::Options {
            rel_tol: 1e-2,
            max_iter: 2000,
        };
        let out = supergradient::solve(&unit_budget(g), &opts, &Deadline::never()).unwrap();
        assert!(
            out.lower_bound <= opt * (1.0 + 1e-12) && opt <= out.upper_bound * (1.0 + 1e-12),
            "[{}, {}] misses {opt}",
            out.lower_bound,
            out.upper_bound
        );
        assert!(
            out.lower_bound >= (1.0 - 1e-2) * opt && out.upper_bound <= 3.0 * opt,
            "[{}, {}] says too little of {opt}",
            out.lower_bound,
            out.upper_bound
        );
    }
}

/// The interior point's weights are feasible, so their lambda_2 is at most
/// the optimum and the embedding's upper bound; its t is the optimum to
/// the solver's tolerance, so the embedding's lower bound cannot pass it.
#[test]
fn dual_embedding_brackets_the_interior_point_answer() {
    for (seed, n, costs, cap) in [
        (3u64, 30usize, false, None),
        (4, 60, false, None),
        (5, 40, true, None),
        (6, 40, false, Some(0.05)),
    ] {
        let (_, g) = builders::random_geometric(n, 8.0, seed);
        let m = g.m();
        let p = Problem {
            costs: costs.then(|| (0..m).map(|k| 1.0 + (k % 3) as f64).collect()),
            max_weight: cap,
            ..unit_budget(g)
        };
        let ipm = solve(&p, &Settings::default(), &Deadline::never());
        let (t, check) = (ipm.lambda2.unwrap(), ipm.lambda2_check.unwrap());
        let out = embedding_bracket(&p);
        assert!(
            check <= out.upper_bound * (1.0 + 1e-9),
            "n={n}: {check} above {out:?}"
        );
        assert!(
            out.lower_bound <= t * (1.0 + 1e-5),
            "n={n}: {t} below {out:?}"
        );
    }
}
