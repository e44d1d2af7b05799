//! Property tests: the defining identities of Laplacians and their spectra.
#![allow(clippy::needless_range_loop)] // index loops read like the matrix formulas they check

use connctl::deadline::Deadline;
use connctl::graph::{components, matrices, Graph, GraphLimits};
use connctl::spectral::{self, spectrum, Method, SpectrumOptions};
use proptest::prelude::*;

fn arb_graph(directed: bool) -> impl Strategy<Value = Graph> {
    (1usize..24).prop_flat_map(move |n| {
        let pairs: Vec<[usize; 2]> = (0..n)
            .flat_map(|i| (0..n).map(move |j| [i, j]))
            .filter(|&[i, j]| if directed { i != j } else { i < j })
            .collect();
        let k = pairs.len();
        (
            Just(n),
            proptest::sample::subsequence(pairs, 0..=k),
            proptest::collection::vec(0.1f64..10.0, k),
        )
            .prop_map(move |(n, edges, w)| {
                let w = w[..edges.len()].to_vec();
                Graph::new(n, edges, Some(w), directed, &GraphLimits::default()).unwrap()
            })
    })
}

fn dense(g: &Graph, vectors: bool) -> spectral::Spectrum {
    let opts = SpectrumOptions {
        eigenvectors: vectors,
        method: Method::Dense,
        ..Default::default()
    };
    spectrum(g, &opts, &Deadline::never()).unwrap()
}

/// Backward-error scale of an n x n eigenproblem: n eps ||L||.
fn scale(g: &Graph) -> f64 {
    let norm = 2.0 * g.max_degree().max(1.0);
    64.0 * g.n() as f64 * f64::EPSILON * norm
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(96))]

    #[test]
    fn laplacian_kills_ones_and_is_symmetric_psd(g in arb_graph(false)) {
        let l = matrices::laplacian(&g);
        let n = g.n();
        for i in 0..n {
            let row: f64 = (0..n).map(|j| l[(i, j)]).sum();
            prop_assert!(row.abs() <= scale(&g));
            for j in 0..n {
                prop_assert_eq!(l[(i, j)], l[(j, i)]);
            }
        }
        let s = dense(&g, false);
        prop_assert!(s.eigenvalues[0] >= -scale(&g));
        let trace: f64 = 2.0 * g.weights().iter().sum::<f64>();
        let sum: f64 = s.eigenvalues.iter().sum();
        prop_assert!((trace - sum).abs() <= scale(&g) * n as f64);
    }

    #[test]
    fn eigendecomposition_reconstructs_l(g in arb_graph(false)) {
        let s = dense(&g, true);
        let v = s.eigenvectors.unwrap().re;
        let l = matrices::laplacian(&g);
        let n = g.n();
        for i in 0..n {
            for j in 0..n {
                let vlv: f64 = (0..n).map(|k| v[i][k] * s.eigenvalues[k] * v[j][k]).sum();
                prop_assert!((vlv - l[(i, j)]).abs() <= scale(&g) * 4.0, "entry ({i},{j})");
                let vtv: f64 = (0..n).map(|k| v[k][i] * v[k][j]).sum();
                let id = if i == j { 1.0 } else { 0.0 };
                prop_assert!((vtv - id).abs() <= 64.0 * n as f64 * f64::EPSILON);
            }
        }
    }

    #[test]
    fn zero_multiplicity_counts_components(g in arb_graph(false)) {
        let s = dense(&g, false);
        prop_assert_eq!(s.zero_multiplicity, components::components(&g).1);
        prop_assert_eq!(s.zero_multiplicity, s.components);
    }

    #[test]
    fn fiedler_vector_is_a_unit_eigenvector_orthogonal_to_ones(g in arb_graph(false)) {
        prop_assume!(g.n() >= 2);
        let s = dense(&g, false);
        let f = s.fiedler.unwrap();
        let norm: f64 = f.vector.iter().map(|x| x * x).sum::<f64>().sqrt();
        let sum: f64 = f.vector.iter().sum();
        prop_assert!((norm - 1.0).abs() < 1e-12);
        prop_assert!(sum.abs() < 1e-9);
        prop_assert!(f.residual <= scale(&g) * 16.0, "residual {}", f.residual);
        let big = f.vector.iter().fold(0.0f64, |a, x| a.max(x.abs()));
        let first = f.vector.iter().find(|x| x.abs() > 1e-8 * big).unwrap();
        prop_assert!(*first > 0.0, "sign convention");
    }

    #[test]
    fn spectrum_is_invariant_under_relabelling(g in arb_graph(false), seed in any::<u64>()) {
        use rand::{seq::SliceRandom, SeedableRng};
        let mut perm: Vec<usize> = (0..g.n()).collect();
        perm.shuffle(&mut rand_chacha::ChaCha8Rng::seed_from_u64(seed));
        let (a, b) = (dense(&g, false), dense(&g.permuted(&perm), false));
        for (x, y) in a.eigenvalues.iter().zip(&b.eigenvalues) {
            prop_assert!((x - y).abs() <= scale(&g) * 8.0);
        }
        prop_assert_eq!(a.components, b.components);
    }

    #[test]
    fn directed_zero_multiplicity_counts_sink_components(g in arb_graph(true)) {
        let s = dense(&g, false);
        prop_assert_eq!(s.zero_multiplicity, components::sink_components(&g).len());
        prop_assert_eq!(s.roots.clone().unwrap().is_some(), s.zero_multiplicity == 1);
        // Real matrix: the spectrum is closed under conjugation, the trace is the degree sum.
        let im_sum: f64 = s.eigenvalues_imag.iter().sum();
        prop_assert!(im_sum.abs() <= scale(&g) * g.n() as f64);
        let trace: f64 = g.weights().iter().sum();
        let re_sum: f64 = s.eigenvalues.iter().sum();
        prop_assert!((trace - re_sum).abs() <= scale(&g) * g.n() as f64 * 4.0);
    }

    #[test]
    fn directed_eigenvectors_satisfy_l_v_eq_lambda_v(g in arb_graph(true)) {
        let s = dense(&g, true);
        let e = s.eigenvectors.unwrap();
        let im = e.im.unwrap();
        let l = matrices::laplacian(&g);
        let n = g.n();
        for k in 0..n {
            let (lr, li) = (s.eigenvalues[k], s.eigenvalues_imag[k]);
            let mut res = 0.0f64;
            for i in 0..n {
                let (mut ar, mut ai) = (0.0, 0.0);
                for j in 0..n {
                    ar += l[(i, j)] * e.re[j][k];
                    ai += l[(i, j)] * im[j][k];
                }
                let br = lr * e.re[i][k] - li * im[i][k];
                let bi = lr * im[i][k] + li * e.re[i][k];
                res = res.max((ar - br).abs()).max((ai - bi).abs());
            }
            prop_assert!(res <= 1e-9 * (1.0 + g.max_degree()), "pair {k}: residual {res}");
        }
    }
}
