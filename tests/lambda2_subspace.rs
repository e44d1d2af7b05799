//! The `lambda2_max` step solved on a subspace against the full
//! interior-point SDP (the reference), on connected random teams in 2-D and
//! 3-D and over consecutive periods.
//!
//! Both answers are scored the same way, independently of either program:
//! f(dx) = lambda_2(L_lin(dx)) - (mu/2) ||dx||^2 with L_lin the linearised
//! smooth-proximity Laplacian rebuilt here from laws.md (a' by central
//! differences) and lambda_2 from nalgebra. The objective is mu-strongly
//! concave, so f* - f(dx) >= (mu/2) ||dx - dx*||^2: the certified gaps bound
//! how far apart the two steps may be.

use nalgebra::{DMatrix, SymmetricEigen};
use rand::{Rng, SeedableRng};

use connctl::control::kim_mesbahi::{solve_by, StepSdp, PROXIMAL};
use connctl::control::laws::Lambda2Max;
use connctl::control::P3;
use connctl::deadline::Deadline;
use connctl::optimize::lambda2_subspace::{Method, Strategy};

const R: f64 = 1.0;

/// The smooth proximity weight of laws.md: exp((R^2 - d^2)^2 / sigma) - 1,
/// sigma = R^4 / ln 2, zero beyond R.
fn smooth(d2: f64) -> f64 {
    if d2 >= R * R {
        return 0.0;
    }
    let sigma = R.powi(4) / std::f64::consts::LN_2;
    ((R * R - d2).powi(2) / sigma).exp() - 1.0
}

fn diff(a: P3, b: P3) -> P3 {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

fn dot(a: P3, b: P3) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

fn lambda2(l: DMatrix<f64>) -> f64 {
    let mut v: Vec<f64> = SymmetricEigen::new(l).eigenvalues.iter().copied().collect();
    v.sort_by(f64::total_cmp);
    v[1]
}

/// lambda_2 of a_ij + 2 a'(d_ij^2) x_ij^T (dx_i - dx_j).
fn linearised_lambda2(x: &[P3], dx: &[P3]) -> f64 {
    let n = x.len();
    let mut l = DMatrix::zeros(n, n);
    for i in 0..n {
        for j in i + 1..n {
            let xij = diff(x[i], x[j]);
            let d2 = dot(xij, xij);
            let h = 1e-7;
            let da = (smooth(d2 + h) - smooth(d2 - h)) / (2.0 * h);
            let a = smooth(d2) + 2.0 * da * dot(xij, diff(dx[i], dx[j]));
            l[(i, j)] -= a;
            l[(j, i)] -= a;
            l[(i, i)] += a;
            l[(j, j)] += a;
        }
    }
    lambda2(l)
}

fn score(x: &[P3], dx: &[P3]) -> f64 {
    let norm2: f64 = dx.iter().map(|d| dot(*d, *d)).sum();
    linearised_lambda2(x, dx) - 0.5 * PROXIMAL * norm2
}

/// A connected team of n at about six neighbours within R, at least 0.2 m
/// apart (`dim` = 3 spreads it in a cube).
fn team(n: usize, dim: usize, seed: u64) -> Vec<P3> {
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
    loop {
        let side = if dim == 2 {
            (n as f64 * std::f64::consts::PI / 6.0).sqrt()
        } else {
            (n as f64 * 4.0 * std::f64::consts::PI / 3.0 / 6.0).cbrt()
        };
        let mut x: Vec<P3> = Vec::new();
        while x.len() < n {
            let mut p = [0.0; 3];
            for c in p.iter_mut().take(dim) {
                *c = rng.random_range(0.0..side);
            }
            if x.iter().all(|q| dot(diff(p, *q), diff(p, *q)) > 0.04) {
                x.push(p);
            }
        }
        let zero = vec![[0.0; 3]; n];
        if linearised_lambda2(&x, &zero) > 1e-4 {
            return x;
        }
    }
}

fn dx(s: &StepSdp) -> &[P3] {
    s.dx.as_deref().expect("the step solves")
}

#[test]
fn the_subspace_step_solves_the_full_sdp() {
    let law = Lambda2Max {
        range: Some(R),
        ..Lambda2Max::default()
    };
    let (rho, s) = (law.trust_region, law.min_separation);
    let mut subspace_answers = 0;
    let mut cases = 0;
    for (n, dim, seed) in [(12, 2, 1), (25, 2, 2), (40, 2, 3), (14, 3, 4), (30, 3, 5)] {
        let mut x = team(n, dim, seed);
        for _period in 0..3 {
            let sub = solve_by(&law, &x, dim, R, Strategy::Subspace, &Deadline::never());
            let full = solve_by(&law, &x, dim, R, Strategy::Full, &Deadline::never());
            assert_eq!(sub.info.status.name(), "solved");
            assert_eq!(full.info.status.name(), "solved");
            cases += 1;
            // The subspace path reports the exact lambda_2 at its step; the
            // interior-point fallback its t, feasible to the solver tolerance.
            let t_tol = match sub.method {
                Method::Subspace { order, rounds } => {
                    assert!(order >= 1 && rounds >= 1);
                    subspace_answers += 1;
                    1e-9
                }
                Method::InteriorPoint => 1e-6,
            };
            let (a, b) = (dx(&sub), dx(&full));
            // The reported t is lambda_2 of the linearised Laplacian at the step.
            let t = sub.lambda2_linearized.unwrap();
            let exact = linearised_lambda2(&x, a);
            assert!(
                (t - exact).abs() <= t_tol * (1.0 + exact.abs()),
                "t {t}, lambda_2 {exact}"
            );
            // Feasible: trust regions and the linearised separation rows.
            for (i, d) in a.iter().enumerate() {
                assert!(dot(*d, *d).sqrt() <= rho * (1.0 + 1e-7), "agent {i}: {d:?}");
                for j in i + 1..n {
                    let xij = diff(x[i], x[j]);
                    if dot(xij, xij).sqrt() < s + 2.0 * rho {
                        let row = dot(xij, xij) + 2.0 * dot(xij, diff(*d, a[j]));
                        assert!(row >= s * s - 1e-7, "pair ({i}, {j}): {row}");
                    }
                }
            }
            // As good as the reference (both scored here), and no better
            // than the reference's dual bound.
            let (fa, fb) = (score(&x, a), score(&x, b));
            let tol = 1e-8 + 1e-8 * fa.abs();
            assert!(fa >= fb - 2.0 * tol, "n {n}: subspace {fa}, full {fb}");
            assert!(
                fa <= full.info.objective_dual + 2.0 * tol,
                "n {n}: {fa} above the dual bound {}",
                full.info.objective_dual
            );
            // The subspace certificate holds: its bound is above the value.
            let gap_a = sub.info.objective_dual - fa;
            assert!(gap_a >= -tol && gap_a <= 2.0 * tol, "gap {gap_a}");
            // Strong concavity: both steps lie within sqrt(2 gap / mu) of dx*.
            let gap_b = (full.info.objective_dual - fb).max(0.0);
            let reach = (2.0 * (gap_a.max(0.0) + tol) / PROXIMAL).sqrt()
                + (2.0 * (gap_b + tol) / PROXIMAL).sqrt();
            let apart = a
                .iter()
                .zip(b)
                .map(|(p, q)| dot(diff(*p, *q), diff(*p, *q)))
                .sum::<f64>()
                .sqrt();
            assert!(apart <= reach, "n {n}: steps {apart} apart, bound {reach}");
            for (xi, d) in x.iter_mut().zip(a) {
                *xi = [xi[0] + d[0], xi[1] + d[1], xi[2] + d[2]];
            }
        }
    }
    // The fast path answered (the fallback would pass the checks above).
    assert!(
        subspace_answers * 5 >= cases * 4,
        "{subspace_answers} of {cases}"
    );
}
