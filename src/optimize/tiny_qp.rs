//! An exact solver for the per-agent programs of a decentralized filter:
//! min ||x - t||^2 over x in R^d (d <= 3) subject to a few rows a^T x <= b
//! and at most one ball ||x|| <= r, by enumerating active sets.
//!
//! For a set S of at most d rows, the candidate is the projection of t onto
//! {A_S x = b_S} (and, if t's projection leaves the ball, onto that affine
//! set's intersection with the ball: with x0 its least-norm point and V an
//! orthonormal basis of its directions, x = x0 + V z with z the projection
//! of V^T t onto the disc of radius sqrt(r^2 - ||x0||^2)). The first
//! candidate that is feasible and has nonnegative multipliers satisfies the
//! KKT conditions of a strictly convex program, so it is the optimum.
//! Anything else (more rows than the enumeration affords, non-unit weights,
//! an infeasible program that needs the relaxation) returns None and the
//! caller solves with clarabel.

use nalgebra::{Matrix3, Vector3};

use super::barrier_qp::{Constraint, Program, ACTIVE_TOL};

/// Most rows the enumeration takes (sum_{s <= 3} C(14, s) = 470 sets).
pub const MAX_ROWS: usize = 14;

const FEAS_TOL: f64 = 1e-10;

fn rows<L>(p: &Program<L>) -> Vec<&Constraint<L>> {
    p.barriers.iter().chain(&p.limits).collect()
}

/// A row in three coordinates (a planar program's third is 0, and so stays
/// its answer's).
fn dense(row: &[(usize, f64)]) -> Vector3<f64> {
    let mut v = Vector3::zeros();
    for &(c, x) in row {
        v[c] += x;
    }
    v
}

/// The candidate for active set `set` (indices into `a`, `b`). Everything
/// is 3 x 3 on the stack: A_S is padded with zero rows, and its Gram matrix
/// with ones on the padded diagonal, which keeps it positive definite and
/// gives the padded rows zero multipliers. Millions of candidates a second
/// is what a fleet needs; a heap matrix per candidate was half its time.
fn candidate(
    a: &[Vector3<f64>],
    b: &[f64],
    set: &[usize],
    t: &Vector3<f64>,
    radius: Option<f64>,
) -> Option<(Vector3<f64>, Vector3<f64>, f64)> {
    let mut am = Matrix3::zeros();
    let mut bs = Vector3::zeros();
    for (r, &k) in set.iter().enumerate() {
        am.set_row(r, &a[k].transpose());
        bs[r] = b[k];
    }
    let mut gram = am * am.transpose();
    for r in set.len()..3 {
        gram[(r, r)] = 1.0;
    }
    let chol = gram.cholesky()?;
    // Projection of t onto the affine set, and its least-norm point x0.
    let proj =
        |y: &Vector3<f64>| -> Vector3<f64> { y - am.transpose() * chol.solve(&(am * y - bs)) };
    let mut x = proj(t);
    let mut mu = 0.0;
    if let Some(r) = radius {
        if x.norm() > r * (1.0 + FEAS_TOL) {
            let x0 = proj(&Vector3::zeros());
            let rho2 = r * r - x0.norm_squared();
            if rho2 < 0.0 {
                return None;
            }
            let along = x - x0; // V z with z the free part of t
            let len = along.norm();
            if len <= 0.0 {
                return None;
            }
            let rho = rho2.sqrt();
            x = x0 + along * (rho / len);
            // Stationarity: t - (1 + mu) x in the row space of A_S.
            mu = (len / rho - 1.0).max(0.0);
        }
    }
    let resid = t - x * (1.0 + mu);
    let lambda = chol.solve(&(am * resid));
    let back = am.transpose() * lambda;
    if (back - resid).norm() > 1e-9 * (1.0 + resid.norm()) {
        return None;
    }
    Some((x, lambda, mu))
}

fn subsets(m: usize, d: usize, mut visit: impl FnMut(&[usize]) -> bool) {
    let mut set = Vec::with_capacity(d);
    fn rec(
        start: usize,
        m: usize,
        left: usize,
        set: &mut Vec<usize>,
        visit: &mut dyn FnMut(&[usize]) -> bool,
    ) -> bool {
        if visit(set) {
            return true;
        }
        if left == 0 {
            return false;
        }
        for k in start..m {
            set.push(k);
            if rec(k + 1, m, left - 1, set, visit) {
                return true;
            }
            set.pop();
        }
        false
    }
    rec(0, m, d, &mut set, &mut visit);
}

/// The optimum and the labels of the rows active there, or None (see the
/// module docs for when).
pub fn solve<L: Copy>(p: &Program<L>) -> Option<(Vec<f64>, Vec<L>)> {
    let d = p.target.len();
    let all = rows(p);
    if d == 0
        || d > 3
        || all.len() > MAX_ROWS
        || p.balls.len() > 1
        || p.weights.iter().any(|&w| w != 1.0)
    {
        return None;
    }
    if p.balls.first().is_some_and(|b| b.first != 0 || b.len != d) {
        return None;
    }
    let radius = p.balls.first().map(|b| b.radius);
    let mut t = Vector3::zeros();
    t.as_mut_slice()[..d].copy_from_slice(&p.target);
    let a: Vec<Vector3<f64>> = all.iter().map(|r| dense(&r.a)).collect();
    let b: Vec<f64> = all.iter().map(|r| r.b).collect();
    let feasible = |x: &Vector3<f64>| {
        a.iter()
            .zip(&b)
            .all(|(ak, &bk)| ak.dot(x) <= bk + FEAS_TOL * (1.0 + bk.abs()))
            && radius.is_none_or(|r| x.norm() <= r * (1.0 + FEAS_TOL))
    };
    let mut best = None;
    subsets(a.len(), d, |set| {
        let Some((x, lambda, mu)) = candidate(&a, &b, set, &t, radius) else {
            return false;
        };
        if lambda.iter().all(|&l| l >= -1e-12) && mu >= 0.0 && feasible(&x) {
            best = Some(x);
            return true;
        }
        false
    });
    let x = best?;
    let active = all
        .iter()
        .zip(&a)
        .filter(|(row, ak)| ak.dot(&x) >= row.b - ACTIVE_TOL * (1.0 + row.b.abs()))
        .map(|(row, _)| row.label)
        .collect();
    Some((x.as_slice()[..d].to_vec(), active))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::deadline::Deadline;
    use crate::optimize::barrier_qp::{self as qp, Ball};
    use crate::optimize::Settings;
    use rand::{Rng, SeedableRng};

    #[test]
    fn agrees_with_clarabel_on_random_small_programs() {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(5);
        let mut compared = 0;
        for _ in 0..400 {
            let d = rng.random_range(2..=3);
            let mut p: Program<usize> =
                Program::new((0..d).map(|_| rng.random_range(-2.0..2.0)).collect());
            for k in 0..rng.random_range(0..8) {
                let a = (0..d).map(|c| (c, rng.random_range(-1.0..1.0))).collect();
                p.barriers.push(Constraint {
                    label: k,
                    a,
                    b: rng.random_range(-0.3..1.0),
                });
            }
            if rng.random_bool(0.6) {
                p.balls.push(Ball {
                    label: 99,
                    first: 0,
                    len: d,
                    radius: rng.random_range(0.2..1.5),
                });
            }
            let reference = qp::solve(&p, &Settings::default(), &Deadline::never());
            let exact = solve(&p);
            if reference.info.status != crate::optimize::SolveStatus::Solved {
                continue;
            }
            let (x, _) = exact.expect("a feasible program has a KKT point");
            let y = reference.x.unwrap();
            // Exact: feasible, and no worse than the interior point's answer
            // (which meets the rows only to its tolerance).
            assert!(qp::max_violation(&p.barriers, &x) <= 1e-9);
            if let Some(b) = p.balls.first() {
                assert!(x.iter().map(|v| v * v).sum::<f64>().sqrt() <= b.radius * (1.0 + 1e-10));
            }
            let obj = |z: &[f64]| {
                z.iter()
                    .zip(&p.target)
                    .map(|(a, b)| (a - b).powi(2))
                    .sum::<f64>()
            };
            assert!(obj(&x) <= obj(&y) + 1e-7, "{} > {}", obj(&x), obj(&y));
            for (a, b) in x.iter().zip(&y) {
                assert!((a - b).abs() < 1e-4, "{x:?} vs {y:?}");
            }
            compared += 1;
        }
        assert!(compared > 200, "{compared}");
    }
}
