//! Every gradient-based law against central finite differences of the
//! function it descends (or ascends), on teams in space: the laws are
//! written once for R^3, and a planar team is the special case z = 0.

use connctl::control::ascent;
use connctl::control::hybrid;
use connctl::control::laws::{EdgeTension, HybridLinks};
use connctl::control::potential::value_and_gradient;
use connctl::control::task;
use connctl::control::tension;
use connctl::control::{disk_graph, PotentialVariant, P3};
use connctl::deadline::Deadline;
use connctl::graph::builders::ProximityWeight;
use proptest::prelude::*;
use proptest::test_runner::RngSeed;

/// Central differences of f at x, agent by agent and axis by axis.
fn fd(f: &dyn Fn(&[P3]) -> f64, x: &[P3], h: f64) -> Vec<P3> {
    (0..x.len())
        .map(|i| {
            let mut g = [0.0; 3];
            for (k, gk) in g.iter_mut().enumerate() {
                let (mut a, mut b) = (x.to_vec(), x.to_vec());
                a[i][k] += h;
                b[i][k] -= h;
                *gk = (f(&a) - f(&b)) / (2.0 * h);
            }
            g
        })
        .collect()
}

fn close(analytic: &[P3], numeric: &[P3], rel: f64) {
    let scale = numeric
        .iter()
        .flatten()
        .fold(1e-12_f64, |a, v| a.max(v.abs()));
    for (a, n) in analytic.iter().flatten().zip(numeric.iter().flatten()) {
        assert!(
            (a - n).abs() <= rel * scale,
            "analytic {a} vs numeric {n} (scale {scale})"
        );
    }
}

fn team() -> impl Strategy<Value = Vec<P3>> {
    // Six agents in a 1.2 m x 1.2 m x 0.5 m box: a connected team at range 1.
    prop::collection::vec(
        (0.0..1.2f64, 0.0..1.2f64, 0.0..0.5f64).prop_map(|(a, b, c)| [a, b, c]),
        6,
    )
}

/// The pairs far enough from the range boundary that the link set is
/// locally constant (finite differences must not cross it).
fn clear_of(x: &[P3], r: f64, margin: f64) -> bool {
    x.iter().enumerate().all(|(i, a)| {
        x[i + 1..].iter().all(|b| {
            let d = (a[0] - b[0]).hypot(a[1] - b[1]).hypot(a[2] - b[2]);
            (d - r).abs() > margin && d > margin
        })
    })
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 48, rng_seed: RngSeed::Fixed(20261216), ..ProptestConfig::default() })]

    #[test]
    fn edge_tension_descends_its_potential(x in team()) {
        let p = EdgeTension::default();
        let mut links = Vec::new();
        tension::update(&p, &x, None, &mut links);
        let links: Vec<_> = links.into_iter().filter(|&[i, j]| {
            (x[i][0] - x[j][0]).hypot(x[i][1] - x[j][1]) < 0.85
        }).collect();
        let mut u = vec![[0.0; 3]; x.len()];
        tension::velocity(&p, &x, None, &links, &mut u);
        let neg: Vec<P3> = u.iter().map(|v| [-v[0], -v[1], -v[2]]).collect();
        close(&neg, &fd(&|y| tension::potential(&p, y, None, &links), &x, 1e-6), 1e-6);
    }

    #[test]
    fn the_formation_tension_variant_descends_its_potential(x in team()) {
        let p = EdgeTension { delta: 3.0, formation: true, ..EdgeTension::default() };
        let f: Vec<P3> = (0..6).map(|i| [0.3 * i as f64, 0.1 * (i % 2) as f64, 0.05 * i as f64]).collect();
        let mut links = Vec::new();
        tension::update(&p, &x, Some(&f), &mut links);
        prop_assume!(!links.is_empty());
        let mut u = vec![[0.0; 3]; x.len()];
        tension::velocity(&p, &x, Some(&f), &links, &mut u);
        let neg: Vec<P3> = u.iter().map(|v| [-v[0], -v[1], -v[2]]).collect();
        close(&neg, &fd(&|y| tension::potential(&p, y, Some(&f), &links), &x, 1e-6), 1e-6);
    }

    #[test]
    fn hybrid_links_descend_their_link_potentials(x in team()) {
        let p = HybridLinks { range: Some(1.0), gain: 1.0, ..HybridLinks::default() };
        let links = hybrid::initial_links(&x, 0.98);
        let mut u = vec![[0.0; 3]; x.len()];
        hybrid::velocity(p.gain, &x, (1.0, p.add_radius(1.0)), &links, &mut u);
        let neg: Vec<P3> = u.iter().map(|v| [-v[0], -v[1], -v[2]]).collect();
        close(&neg, &fd(&|y| hybrid::potential(y, 1.0, 0.8, &links), &x, 1e-7), 1e-5);
    }

    #[test]
    fn zavlanos_pappas_gradients_match_their_potentials(x in team()) {
        prop_assume!(clear_of(&x, 1.0, 0.02));
        for variant in [PotentialVariant::Determinant, PotentialVariant::Lambda2] {
            let Ok((_, g)) = value_and_gradient(variant, &x, 1.0) else { continue };
            if variant == PotentialVariant::Lambda2 {
                // Only where lambda_2 is simple is 1/lambda_2 differentiable.
                let s = connctl::spectral::spectrum(
                    &disk_graph(&x, 1.0, ProximityWeight::Smooth), &Default::default(), &Deadline::never()).unwrap();
                prop_assume!(s.eigenvalues[2] - s.eigenvalues[1] > 1e-3);
            }
            let phi = |y: &[P3]| value_and_gradient(variant, y, 1.0).map(|v| v.0).unwrap_or(f64::NAN);
            close(&g, &fd(&phi, &x, 1e-7), 1e-4);
        }
    }

    #[test]
    fn the_ascent_direction_is_the_lambda2_gradient(x in team()) {
        prop_assume!(clear_of(&x, 1.0, 0.02));
        let sigma = 1.0 / 3.0;
        let l2 = |y: &[P3]| {
            let g = ascent::gaussian_graph(y, 1.0, sigma);
            connctl::spectral::fiedler(&g, &Deadline::never()).unwrap()
        };
        let f = l2(&x);
        let s = connctl::spectral::spectrum(&ascent::gaussian_graph(&x, 1.0, sigma), &Default::default(), &Deadline::never()).unwrap();
        prop_assume!(f.lambda2 > 1e-6 && s.eigenvalues[2] - s.eigenvalues[1] > 1e-3);
        let g = ascent::gaussian_graph(&x, 1.0, sigma);
        let grad = ascent::lambda2_gradient(&g, &x, sigma, &f.vector);
        close(&grad, &fd(&|y| l2(y).lambda2, &x, 1e-7), 1e-4);
    }

    #[test]
    fn distance_formation_descends_the_squared_distance_error(x in team()) {
        let g = connctl::graph::builders::complete(6);
        let f: Vec<P3> = (0..6).map(|i| [(i as f64).cos(), (i as f64).sin(), 0.2 * (i % 3) as f64]).collect();
        let mut u = vec![[0.0; 3]; 6];
        task::formation_distance(&g, &x, &f, 1.0, &mut u);
        let v = |y: &[P3]| -> f64 {
            g.edges().iter().map(|&[i, j]| {
                let d2: f64 = (0..3).map(|k| (y[i][k] - y[j][k]).powi(2)).sum();
                let t2: f64 = (0..3).map(|k| (f[i][k] - f[j][k]).powi(2)).sum();
                (d2 - t2).powi(2) / 4.0
            }).sum()
        };
        let neg: Vec<P3> = u.iter().map(|w| [-w[0], -w[1], -w[2]]).collect();
        close(&neg, &fd(&v, &x, 1e-6), 1e-6);
    }
}
