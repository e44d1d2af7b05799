//! lambda_2 gradients against central finite differences.

use connctl::deadline::Deadline;
use connctl::graph::builders::{proximity, ProximityWeight};
use connctl::graph::{Graph, GraphLimits};
use connctl::spectral::fiedler;
use connctl::spectral::gradient::{lambda2_position_gradient, lambda2_weight_gradient};
use proptest::prelude::*;
use proptest::test_runner::RngSeed;

fn lambda2(g: &Graph) -> f64 {
    fiedler(g, &Deadline::never()).unwrap().lambda2
}

/// Central differences have O(h^2) truncation and O(eps/h) rounding error.
const H: f64 = 1e-6;

proptest! {
    #![proptest_config(ProptestConfig { cases: 48, rng_seed: RngSeed::Fixed(20261216), ..ProptestConfig::default() })]

    #[test]
    fn weight_gradient_matches_finite_differences(
        w in proptest::collection::vec(0.2f64..3.0, 10),
    ) {
        // A wheel-like graph on 6 nodes: connected for any positive weights.
        let edges = vec![[0, 1], [1, 2], [2, 3], [3, 4], [4, 0], [5, 0], [5, 1], [5, 2], [5, 3], [5, 4]];
        let g = Graph::new(6, edges, Some(w.clone()), false, &GraphLimits::default()).unwrap();
        let f = fiedler(&g, &Deadline::never()).unwrap();
        prop_assume!(f.multiplicity == Some(1));
        let grad = lambda2_weight_gradient(&g, &f.vector);
        for k in 0..w.len() {
            let (mut up, mut dn) = (w.clone(), w.clone());
            up[k] += H;
            dn[k] -= H;
            let fd = (lambda2(&g.with_weights(up).unwrap()) - lambda2(&g.with_weights(dn).unwrap())) / (2.0 * H);
            prop_assert!((fd - grad[k]).abs() < 1e-5 * (1.0 + grad[k].abs()), "edge {k}: fd {fd} vs {}", grad[k]);
        }
    }

    #[test]
    fn position_gradient_matches_finite_differences(
        pts in proptest::collection::vec((-1.0f64..1.0, -1.0f64..1.0), 4..9),
    ) {
        let positions: Vec<Vec<f64>> = pts.iter().map(|&(x, y)| vec![x, y]).collect();
        let (r, w) = (1.6, ProximityWeight::Smooth);
        let build = |p: &[Vec<f64>]| proximity(p, r, w, usize::MAX).unwrap();
        let g = build(&positions);
        let f = fiedler(&g, &Deadline::never()).unwrap();
        prop_assume!(connctl::graph::components::components(&g).1 == 1);
        prop_assume!(f.multiplicity == Some(1) && f.lambda2 > 1e-3);
        let grad = lambda2_position_gradient(&g, &positions, r, w, &f.vector);
        for i in 0..positions.len() {
            for k in 0..2 {
                let (mut up, mut dn) = (positions.clone(), positions.clone());
                up[i][k] += H;
                dn[i][k] -= H;
                let fd = (lambda2(&build(&up)) - lambda2(&build(&dn))) / (2.0 * H);
                prop_assert!((fd - grad[i][k]).abs() < 1e-5 * (1.0 + grad[i][k].abs()),
                    "agent {i} coord {k}: fd {fd} vs {}", grad[i][k]);
            }
        }
    }
}

#[test]
fn position_gradient_sums_to_zero() {
    // lambda_2 is translation invariant, so the gradients over agents cancel.
    let positions = vec![
        vec![0.0, 0.0],
        vec![1.0, 0.2],
        vec![0.4, 1.1],
        vec![1.5, 1.0],
    ];
    let g = proximity(&positions, 1.5, ProximityWeight::Smooth, usize::MAX).unwrap();
    let f = fiedler(&g, &Deadline::never()).unwrap();
    let grad = lambda2_position_gradient(&g, &positions, 1.5, ProximityWeight::Smooth, &f.vector);
    for k in 0..2 {
        let s: f64 = grad.iter().map(|gi| gi[k]).sum();
        assert!(s.abs() < 1e-14);
    }
}
