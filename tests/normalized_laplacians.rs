//! The normalized and random-walk Laplacians, checked by closed forms and
//! defining properties; and the LAPACK path against faer's eigensolver.

use connctl::deadline::Deadline;
use connctl::graph::builders::{complete, cycle, random_geometric, star};
use connctl::graph::matrices::Normalization;
use connctl::graph::{Graph, GraphLimits};
use connctl::spectral::{spectrum, Method, Spectrum, SpectrumOptions};
use std::f64::consts::PI;

fn solve(g: &Graph, normalization: Normalization, vectors: bool) -> Spectrum {
    let opts = SpectrumOptions {
        eigenvectors: vectors,
        method: Method::Dense,
        normalization,
        ..Default::default()
    };
    spectrum(g, &opts, &Deadline::never()).unwrap()
}

fn graph(n: usize, edges: &[[usize; 2]], weights: Option<Vec<f64>>, directed: bool) -> Graph {
    Graph::new(
        n,
        edges.to_vec(),
        weights,
        directed,
        &GraphLimits::UNLIMITED,
    )
    .unwrap()
}

/// Degrees and adjacency from the edge list, written here, not taken from the library.
fn dense_adjacency(g: &Graph) -> Vec<Vec<f64>> {
    let mut a = vec![vec![0.0; g.n()]; g.n()];
    for (&[i, j], &w) in g.edges().iter().zip(g.weights()) {
        a[i][j] += w;
        if !g.is_directed() {
            a[j][i] += w;
        }
    }
    a
}

/// `M v` for `M = I - D^{-1} A` (random walk) or `I - D^{-1/2} A D^{-1/2}`,
/// a zero row where the degree is 0.
fn apply(g: &Graph, normalization: Normalization, v: &[f64]) -> Vec<f64> {
    let a = dense_adjacency(g);
    let d: Vec<f64> = a.iter().map(|r| r.iter().sum()).collect();
    (0..g.n())
        .map(|i| {
            if d[i] == 0.0 {
                return 0.0;
            }
            let s: f64 = (0..g.n())
                .map(|j| match normalization {
                    Normalization::Symmetric if d[j] > 0.0 => a[i][j] * v[j] / (d[i] * d[j]).sqrt(),
                    Normalization::RandomWalk => a[i][j] * v[j] / d[i],
                    _ => 0.0,
                })
                .sum();
            v[i] - s
        })
        .collect()
}

fn sorted(mut x: Vec<f64>) -> Vec<f64> {
    x.sort_by(f64::total_cmp);
    x
}

fn assert_values(got: &[f64], want: &[f64], tol: f64) {
    assert_eq!(got.len(), want.len());
    for (k, (a, b)) in got.iter().zip(want).enumerate() {
        assert!((a - b).abs() <= tol, "eigenvalue {k}: {a} vs {b}");
    }
}

#[test]
fn complete_graph_has_n_over_n_minus_1() {
    for n in [2, 5, 9] {
        let want: Vec<f64> = (0..n)
            .map(|k| {
                if k == 0 {
                    0.0
                } else {
                    n as f64 / (n as f64 - 1.0)
                }
            })
            .collect();
        for norm in [Normalization::Symmetric, Normalization::RandomWalk] {
            let s = solve(&complete(n), norm, false);
            assert_values(&s.eigenvalues, &want, 1e-13);
            assert_eq!(s.zero_multiplicity, 1);
        }
    }
}

#[test]
fn regular_cycle_is_the_laplacian_over_its_degree() {
    let n = 11;
    let want = sorted(
        (0..n)
            .map(|k| 1.0 - (2.0 * PI * k as f64 / n as f64).cos())
            .collect(),
    );
    let s = solve(&cycle(n), Normalization::Symmetric, false);
    assert_values(&s.eigenvalues, &want, 1e-13);
    // lambda_2 has multiplicity 2 on a cycle: any unit vector of the plane is right.
    let f = s.fiedler.unwrap();
    assert_eq!(f.multiplicity, Some(2));
    let r = apply(&cycle(n), Normalization::Symmetric, &f.vector);
    let res: f64 = r
        .iter()
        .zip(&f.vector)
        .map(|(a, b)| (a - f.lambda2 * b).powi(2))
        .sum::<f64>()
        .sqrt();
    assert!(res < 1e-13, "{res}");
    assert!((f.residual - res).abs() < 1e-13);
}

#[test]
fn star_is_bipartite_so_two_is_an_eigenvalue() {
    let n = 7;
    let mut want = vec![1.0; n];
    want[0] = 0.0;
    want[n - 1] = 2.0;
    let s = solve(&star(n), Normalization::Symmetric, false);
    assert_values(&s.eigenvalues, &want, 1e-13);
}

#[test]
fn weighted_directed_cycle_walk_ignores_the_weights() {
    // D^-1 L of a directed cycle is I - P for the cyclic shift P whatever the
    // weights: eigenvalues 1 - e^{2 pi i k / n}. The combinatorial Laplacian
    // scales with them.
    let n = 6;
    let edges: Vec<[usize; 2]> = (0..n).map(|i| [i, (i + 1) % n]).collect();
    let g = graph(n, &edges, Some(vec![3.0; n]), true);
    let s = solve(&g, Normalization::RandomWalk, false);
    let mut want: Vec<(f64, f64)> = (0..n)
        .map(|k| {
            let t = 2.0 * PI * k as f64 / n as f64;
            (1.0 - t.cos(), -t.sin())
        })
        .collect();
    want.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.total_cmp(&b.1)));
    for (k, (re, im)) in want.iter().enumerate() {
        assert!((s.eigenvalues[k] - re).abs() < 1e-12, "{k}");
        assert!((s.eigenvalues_imag[k] - im).abs() < 1e-12, "{k}");
    }
    let comb = solve(&g, Normalization::Combinatorial, false);
    assert!((comb.eigenvalues[n - 1] - 3.0 * 2.0).abs() < 1e-12);
}

#[test]
fn random_walk_shares_the_symmetric_spectrum_and_its_vectors_are_right() {
    let (_, g) = random_geometric(60, 6.0, 3);
    let sym = solve(&g, Normalization::Symmetric, true);
    let rw = solve(&g, Normalization::RandomWalk, true);
    assert_values(&rw.eigenvalues, &sym.eigenvalues, 1e-12);
    assert!(sym
        .eigenvalues
        .iter()
        .all(|&x| (-1e-12..=2.0 + 1e-12).contains(&x)));
    for (norm, s) in [
        (Normalization::Symmetric, &sym),
        (Normalization::RandomWalk, &rw),
    ] {
        let u = &s.eigenvectors.as_ref().unwrap().re;
        for k in [0, 1, 17, g.n() - 1] {
            let v: Vec<f64> = u.iter().map(|row| row[k]).collect();
            let mv = apply(&g, norm, &v);
            let r = mv
                .iter()
                .zip(&v)
                .map(|(a, b)| (a - s.eigenvalues[k] * b).abs())
                .fold(0.0, f64::max);
            assert!(r < 1e-12, "{norm:?} {k}: {r}");
            let norm2: f64 = v.iter().map(|x| x * x).sum();
            assert!((norm2 - 1.0).abs() < 1e-12);
        }
        let f = s.fiedler.as_ref().unwrap();
        let mv = apply(&g, norm, &f.vector);
        let r = mv
            .iter()
            .zip(&f.vector)
            .map(|(a, b)| (a - f.lambda2 * b).powi(2))
            .sum::<f64>()
            .sqrt();
        assert!(
            r < 1e-12 && (f.residual - r).abs() < 1e-12,
            "{norm:?}: {r} vs {}",
            f.residual
        );
    }
}

#[test]
fn an_isolated_node_adds_a_zero_eigenvalue() {
    // A triangle plus node 3 alone: spectrum {0, 0, 3/2, 3/2} for both.
    let g = graph(4, &[[0, 1], [1, 2], [0, 2]], None, false);
    for norm in [Normalization::Symmetric, Normalization::RandomWalk] {
        let s = solve(&g, norm, true);
        assert_values(&s.eigenvalues, &[0.0, 0.0, 1.5, 1.5], 1e-13);
        assert_eq!(s.zero_multiplicity, 2);
        let f = s.fiedler.unwrap();
        assert!(f.lambda2.abs() < 1e-13);
        let mv = apply(&g, norm, &f.vector);
        assert!(mv.iter().all(|x| x.abs() < 1e-13));
    }
}

/// faer's eigensolver as the independent reference of the LAPACK path:
/// eigenvalues agree to rounding, and the Fiedler vector spans the same line.
#[test]
fn lapack_path_agrees_with_faer() {
    for (n, seed) in [(50, 1), (300, 2), (450, 3)] {
        let (_, g) = random_geometric(n, 8.0, seed);
        let n = g.n();
        let l = connctl::graph::matrices::laplacian(&g);
        let evd = l.self_adjoint_eigen(faer::Side::Lower).unwrap();
        let reference: Vec<f64> = evd.S().column_vector().iter().copied().collect();
        let scale = g.max_degree() * n as f64 * f64::EPSILON * 100.0;
        for vectors in [false, true] {
            let s = solve(&g, Normalization::Combinatorial, vectors);
            assert_values(&s.eigenvalues, &reference, scale);
            let f = s.fiedler.unwrap();
            if s.connected && (reference[2] - reference[1]) > 1e-6 {
                let dot: f64 = (0..n).map(|i| evd.U()[(i, 1)] * f.vector[i]).sum();
                assert!((dot.abs() - 1.0).abs() < 1e-8, "n = {n}: {dot}");
            }
            assert!(f.residual < scale * 10.0, "{}", f.residual);
        }
    }
}
