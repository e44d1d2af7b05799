//! The problem set's worked numbers and closed-form spectra of standard families.

use connctl::deadline::Deadline;
use connctl::graph::{builders, Graph, GraphLimits};
use connctl::spectral::{spectrum, Method, Spectrum, SpectrumOptions};

fn spec(g: &Graph) -> Spectrum {
    let opts = SpectrumOptions {
        method: Method::Dense,
        ..Default::default()
    };
    spectrum(g, &opts, &Deadline::never()).unwrap()
}

fn graph(n: usize, edges: &[[usize; 2]], directed: bool) -> Graph {
    Graph::new(n, edges.to_vec(), None, directed, &GraphLimits::default()).unwrap()
}

const TOL: f64 = 1e-12;

fn assert_spectrum(s: &Spectrum, re: &[f64], im: &[f64]) {
    assert_eq!(s.eigenvalues.len(), re.len());
    for (k, (a, b)) in s.eigenvalues.iter().zip(re).enumerate() {
        assert!((a - b).abs() < TOL, "re[{k}]: {a} vs {b}");
    }
    for (k, (a, b)) in s.eigenvalues_imag.iter().zip(im).enumerate() {
        assert!((a - b).abs() < TOL, "im[{k}]: {a} vs {b}");
    }
}

#[test]
fn fig1_spectrum_is_the_problem_sets() {
    // Edges 12, 23, 34, 24, 45, 15 (1-based). The problem set prints
    // [0, 1.3820, 2.3820, 3.6180, 4.6180]: these are (5 -+ sqrt 5)/2 and (7 -+ sqrt 5)/2.
    let g = graph(5, &[[0, 1], [1, 2], [2, 3], [1, 3], [3, 4], [0, 4]], false);
    let s = spec(&g);
    let r5 = 5f64.sqrt();
    assert_spectrum(
        &s,
        &[
            0.0,
            (5.0 - r5) / 2.0,
            (7.0 - r5) / 2.0,
            (5.0 + r5) / 2.0,
            (7.0 + r5) / 2.0,
        ],
        &[0.0; 5],
    );
    let printed = [0.0, 1.3820, 2.3820, 3.6180, 4.6180];
    for (a, b) in s.eigenvalues.iter().zip(printed) {
        assert!((a - b).abs() < 5e-5);
    }
    assert!(s.connected);
    assert_eq!(s.zero_multiplicity, 1);
    let f = s.fiedler.unwrap();
    assert!((f.lambda2 - 1.3820).abs() < 5e-5);
    assert_eq!(f.multiplicity, Some(1));
}

#[test]
fn cyclic_pursuit_spectrum_is_0_1pmi_2() {
    let s = spec(&builders::directed_cycle(4));
    assert_spectrum(&s, &[0.0, 1.0, 1.0, 2.0], &[0.0, -1.0, 1.0, 0.0]);
    assert_eq!(s.balanced, Some(true));
    assert_eq!(s.roots, Some(Some(vec![0, 1, 2, 3])));
    assert!((s.convergence_rate.unwrap() - 1.0).abs() < TOL);
    assert!(s.fiedler.is_none(), "lambda_2 is an undirected notion");
}

#[test]
fn added_edge_1_3_gives_1_5_pm_0_866i_and_faster_convergence() {
    let g = graph(4, &[[0, 1], [1, 2], [2, 3], [3, 0], [0, 2]], true);
    let s = spec(&g);
    let h = 3f64.sqrt() / 2.0;
    assert_spectrum(&s, &[0.0, 1.5, 1.5, 2.0], &[0.0, -h, h, 0.0]);
    assert!((h - 0.866).abs() < 5e-4);
    assert_eq!(
        s.balanced,
        Some(false),
        "the problem set: no longer balanced"
    );
    assert!(
        s.roots.clone().unwrap().is_some(),
        "still has a rooted out-branching"
    );
    let base = spec(&builders::directed_cycle(4)).convergence_rate.unwrap();
    assert!(s.convergence_rate.unwrap() > base);
}

#[test]
fn directed_cycle_eigenvalues_are_1_minus_roots_of_unity() {
    for n in [3, 5, 8, 13] {
        let s = spec(&builders::directed_cycle(n));
        // Conjugate pairs share one real part, as the real Schur form returns them.
        let mut want: Vec<(f64, f64)> = Vec::new();
        for k in 0..=n / 2 {
            let t = 2.0 * std::f64::consts::PI * k as f64 / n as f64;
            want.push((1.0 - t.cos(), -t.sin().abs()));
            if k > 0 && 2 * k != n {
                want.push((1.0 - t.cos(), t.sin().abs()));
            }
        }
        want.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.total_cmp(&b.1)));
        for (k, (re, im)) in want.iter().enumerate() {
            assert!((s.eigenvalues[k] - re).abs() < 1e-12, "n={n} k={k}");
            assert!((s.eigenvalues_imag[k] - im).abs() < 1e-12, "n={n} k={k}");
        }
    }
}

#[test]
fn standard_families_match_closed_forms() {
    let pi = std::f64::consts::PI;
    for n in [2usize, 3, 7, 20] {
        let mut path: Vec<f64> = (0..n)
            .map(|k| 2.0 - 2.0 * (pi * k as f64 / n as f64).cos())
            .collect();
        path.sort_by(f64::total_cmp);
        assert_spectrum(&spec(&builders::path(n)), &path, &vec![0.0; n]);

        let mut star = vec![0.0, n as f64];
        star.extend(std::iter::repeat_n(1.0, n - 2));
        star.sort_by(f64::total_cmp);
        assert_spectrum(&spec(&builders::star(n)), &star, &vec![0.0; n]);

        let mut k = vec![n as f64; n];
        k[0] = 0.0;
        let s = spec(&builders::complete(n));
        for (a, b) in s.eigenvalues.iter().zip(&k) {
            assert!((a - b).abs() < 1e-12 * n as f64);
        }
        assert_eq!(s.fiedler.unwrap().multiplicity, Some(n - 1));
        if n >= 3 {
            let mut c: Vec<f64> = (0..n)
                .map(|k| 2.0 - 2.0 * (2.0 * pi * k as f64 / n as f64).cos())
                .collect();
            c.sort_by(f64::total_cmp);
            assert_spectrum(&spec(&builders::cycle(n)), &c, &vec![0.0; n]);
        }
    }
}

#[test]
fn disconnected_graph_has_lambda2_zero_and_the_canonical_vector() {
    let g = graph(5, &[[0, 1], [2, 3], [3, 4]], false);
    let s = spec(&g);
    assert_eq!(s.components, 2);
    assert_eq!(s.zero_multiplicity, 2);
    let f = s.fiedler.unwrap();
    assert_eq!(f.lambda2, 0.0);
    // Indicator of {0, 1} minus its mean 2/5, normalised: entries 3/5 and -2/5.
    let norm = (2.0 * 0.36 + 3.0 * 0.16f64).sqrt();
    for (v, want) in f.vector.iter().zip([0.6, 0.6, -0.4, -0.4, -0.4]) {
        assert!((v - want / norm).abs() < 1e-15);
    }
    // Convergence rate: the smallest nonzero eigenvalue, min(2 from the edge, 1 from the path).
    assert!((s.convergence_rate.unwrap() - 1.0).abs() < 1e-12);
}

#[test]
fn single_node_graph_is_connected_with_no_lambda2() {
    let s = spec(&graph(1, &[], false));
    assert_eq!(s.eigenvalues, vec![0.0]);
    assert!(s.connected);
    assert!(s.fiedler.is_none());
    assert_eq!(s.convergence_rate, None);
}
