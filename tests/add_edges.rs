//! Edge addition (Ghosh & Boyd): the relaxation bounds every choice, the
//! returned choice is the best of rounding and greedy, and small cases
//! match brute force.

use connctl::deadline::Deadline;
use connctl::graph::{builders, Graph, GraphLimits};
use connctl::optimize::add_edges::{solve, Problem};
use connctl::optimize::Settings;
use connctl::spectral::fiedler;

fn lambda2_with(base: &Graph, add: &[[usize; 2]]) -> f64 {
    let mut e = base.edges().to_vec();
    e.extend_from_slice(add);
    let g = Graph::new(base.n(), e, None, false, &GraphLimits::default()).unwrap();
    fiedler(&g, &Deadline::never()).unwrap().lambda2
}

#[test]
fn path_plus_one_edge_matches_brute_force_and_the_bound() {
    let base = builders::path(8);
    let candidates: Vec<[usize; 2]> = (0..8)
        .flat_map(|i| (i + 2..8).map(move |j| [i, j]))
        .collect();
    for k in [1, 2] {
        let p = Problem {
            base: base.clone(),
            candidates: candidates.clone(),
            k,
        };
        let out = solve(&p, &Settings::default(), &Deadline::never()).unwrap();
        let bound = out.upper_bound.unwrap();
        // Brute force over all k-subsets.
        let mut best = 0.0f64;
        let c = candidates.len();
        for a in 0..c {
            if k == 1 {
                best = best.max(lambda2_with(&base, &[candidates[a]]));
            } else {
                for b in a + 1..c {
                    best = best.max(lambda2_with(&base, &[candidates[a], candidates[b]]));
                }
            }
        }
        assert!(
            bound >= best - 1e-6,
            "k={k}: bound {bound} below the optimum {best}"
        );
        assert!(out.chosen.lambda2 <= best + 1e-9);
        assert!(out.chosen.lambda2 >= out.greedy.lambda2 - 1e-12);
        assert!(out.chosen.lambda2 > out.lambda2_before);
        assert_eq!(out.chosen.edges.len(), k);
        assert!((lambda2_with(&base, &out.chosen.edges) - out.chosen.lambda2).abs() < 1e-9);
        // k = 1 on a path: closing it into a cycle is optimal.
        if k == 1 {
            assert!(
                (out.chosen.lambda2 - best).abs() < 1e-9,
                "{} vs {best}",
                out.chosen.lambda2
            );
        }
    }
}
