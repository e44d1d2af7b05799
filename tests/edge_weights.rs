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
        let sum: f64 = out.weights.iter().sum();
        assert!((sum - 1.0).abs() < 1e-9);
        if out.status == SolveStatus::Solved {
            assert!(out.upper_bound - out.lower_bound <= 1e-2 * out.upper_bound + 1e-12);
        }
    }
}
