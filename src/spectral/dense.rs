//! Full dense spectra.
//!
//! Symmetric matrices (every undirected Laplacian, normalized or not) go to
//! LAPACK ([`super::lapack`]): `dsyevd` when eigenvectors are asked for, and
//! otherwise every eigenvalue plus the Fiedler vector for the price of the
//! eigenvalues. Measured on 2 cores (`examples/eigensolvers.rs`, one run),
//! LAPACK is ahead of faer at every n from 100 to 2000, with and without
//! vectors, so there is one dispatch: faer answers only should LAPACK report
//! a failure. Digraph Laplacians use faer's real Schur eigensolver, so complex
//! eigenvalues stay complex.

use faer::{c64, Mat, Side};

use super::{
    combinatorial, disconnected_fiedler, lapack, normalize_with_sign, residual, zero_tolerance,
    Eigenvectors, Fiedler, Method, SpectralError, Spectrum,
};
use crate::deadline::Deadline;
use crate::graph::matrices::{self, Normalization};
use crate::graph::Graph;

/// Full spectrum of the combinatorial Laplacian; eigenvectors returned when
/// `want_vectors`.
pub fn spectrum(
    g: &Graph,
    want_vectors: bool,
    deadline: &Deadline,
) -> Result<Spectrum, SpectralError> {
    spectrum_of(g, Normalization::Combinatorial, want_vectors, deadline)
}

/// Full spectrum of `g`'s Laplacian with the given normalization (the
/// symmetric one for undirected graphs only; [`super::spectrum`] checks).
pub fn spectrum_of(
    g: &Graph,
    normalization: Normalization,
    want_vectors: bool,
    deadline: &Deadline,
) -> Result<Spectrum, SpectralError> {
    let seconds = crate::cost::dense_eigen_seconds(g.n(), want_vectors, g.is_directed());
    if !deadline.allows(seconds) {
        return Err(SpectralError::TimedOut);
    }
    let comb = combinatorial(g);
    let flops = crate::cost::dense_eigen_flops(g.n(), want_vectors, g.is_directed());
    let (values, values_imag, vectors, fiedler, tol) = crate::cost::observed_dense(flops, || {
        if g.is_directed() {
            let l = matrices::laplacian_of(g, normalization);
            let tol = tolerance(g, normalization, &l);
            let (re, im, vecs) = general(&l, want_vectors)?;
            Ok((re, im, vecs, None, tol))
        } else {
            undirected(
                g,
                normalization,
                want_vectors,
                comb.components,
                &comb.labels,
            )
        }
    })?;
    let zero_multiplicity = values
        .iter()
        .zip(&values_imag)
        .filter(|(re, im)| re.hypot(**im) <= tol)
        .count();
    let convergence_rate = values
        .iter()
        .zip(&values_imag)
        .filter(|(re, im)| re.hypot(**im) > tol)
        .map(|(re, _)| *re)
        .reduce(f64::min);
    Ok(Spectrum {
        method: Method::Dense,
        eigenvalues: values,
        eigenvalues_imag: values_imag,
        complete: true,
        eigenvectors: vectors,
        zero_tolerance: tol,
        zero_multiplicity,
        components: comb.components,
        connected: comb.components == 1,
        component_labels: comb.labels,
        fiedler,
        convergence_rate,
        balanced: comb.balanced,
        roots: comb.roots,
    })
}

/// The zero tolerance (module docs of [`super`]): the graph's for `L`, and
/// `1000 n eps ||M||_inf` of the scaled matrix otherwise.
fn tolerance(g: &Graph, normalization: Normalization, m: &Mat<f64>) -> f64 {
    if normalization == Normalization::Combinatorial {
        return zero_tolerance(g);
    }
    let norm = (0..m.nrows())
        .map(|i| m.row(i).iter().map(|x| x.abs()).sum::<f64>())
        .fold(0.0, f64::max);
    super::ZERO_TOL_FACTOR * g.n() as f64 * f64::EPSILON * norm.max(f64::MIN_POSITIVE)
}

type Undirected = (
    Vec<f64>,
    Vec<f64>,
    Option<Eigenvectors>,
    Option<Fiedler>,
    f64,
);

/// Undirected graphs: one symmetric solve. The random-walk Laplacian is
/// similar to the symmetric one (`D^{-1} L = D^{-1/2} L_sym D^{1/2}`), so it
/// shares its real eigenvalues, and its eigenvectors are `D^{-1/2} u`.
fn undirected(
    g: &Graph,
    normalization: Normalization,
    want_vectors: bool,
    components: usize,
    labels: &[usize],
) -> Result<Undirected, SpectralError> {
    let solved = match normalization {
        Normalization::RandomWalk => Normalization::Symmetric,
        other => other,
    };
    let m = matrices::laplacian_of(g, solved);
    let tol = tolerance(g, solved, &m);
    let (values, u, second) = symmetric(&m, want_vectors)?;
    drop(m);
    let n = g.n();
    // For the random walk, v = D^-1/2 u; an isolated node's row is zero in
    // both matrices, so its entry stays.
    let scale: Option<Vec<f64>> = (normalization == Normalization::RandomWalk).then(|| {
        matrices::inverse_sqrt_degrees(g)
            .into_iter()
            .map(|s| if s > 0.0 { s } else { 1.0 })
            .collect()
    });
    let map = |v: &[f64]| -> Vec<f64> {
        match &scale {
            Some(s) => v.iter().zip(s).map(|(x, s)| x * s).collect(),
            None => v.to_vec(),
        }
    };
    let fiedler = if n < 2 {
        None
    } else {
        let mut f = if components > 1 && normalization == Normalization::Combinatorial {
            disconnected_fiedler(labels)
        } else {
            let raw = second
                .or_else(|| u.as_ref().map(|u| u[n..2 * n].to_vec()))
                .expect("n >= 2 gives the second eigenvector");
            let mut v = map(&raw);
            normalize_with_sign(&mut v);
            Fiedler {
                lambda2: values[1],
                residual: 0.0,
                vector: v,
                multiplicity: None,
                iterations: 0,
            }
        };
        f.residual = scaled_residual(g, normalization, &f.vector, f.lambda2);
        let count = values[1..]
            .iter()
            .filter(|&&x| (x - f.lambda2).abs() <= tol)
            .count();
        f.multiplicity = Some(count);
        Some(f)
    };
    let vectors = u.filter(|_| want_vectors).map(|u| {
        // Column k scaled by 1 / ||D^-1/2 u_k|| (random walk) or 1.
        let norms: Vec<f64> = match &scale {
            Some(s) => u
                .chunks_exact(n)
                .map(|c| {
                    1.0 / c
                        .iter()
                        .zip(s)
                        .map(|(x, s)| (x * s).powi(2))
                        .sum::<f64>()
                        .sqrt()
                })
                .collect(),
            None => vec![1.0; n],
        };
        let row_scale = scale.clone().unwrap_or_else(|| vec![1.0; n]);
        Eigenvectors {
            re: (0..n)
                .map(|i| {
                    (0..n)
                        .map(|k| u[i + k * n] * row_scale[i] * norms[k])
                        .collect()
                })
                .collect(),
            im: None,
        }
    });
    let zeros = vec![0.0; values.len()];
    Ok((values, zeros, vectors, fiedler, tol))
}

/// `||M v - lambda v||` for the matrix `normalization` names, without forming it.
fn scaled_residual(g: &Graph, normalization: Normalization, v: &[f64], lambda: f64) -> f64 {
    if normalization == Normalization::Combinatorial {
        return residual(g, v, lambda);
    }
    let s = match normalization {
        Normalization::Symmetric => matrices::inverse_sqrt_degrees(g),
        _ => vec![1.0; g.n()],
    };
    let scaled: Vec<f64> = v.iter().zip(&s).map(|(x, s)| x * s).collect();
    let mut lv = vec![0.0; g.n()];
    matrices::laplacian_apply(g, &scaled, &mut lv);
    let d = matrices::degrees(g);
    lv.iter()
        .zip(v)
        .zip(s.iter().zip(&d))
        .map(|((l, x), (s, d))| {
            let left = match normalization {
                Normalization::Symmetric => s * l,
                _ if *d > 0.0 => l / d,
                _ => 0.0,
            };
            (left - lambda * x).powi(2)
        })
        .sum::<f64>()
        .sqrt()
}

/// Eigenvalues; all eigenvectors column-major; or only the second one.
type Symmetric = (Vec<f64>, Option<Vec<f64>>, Option<Vec<f64>>);

/// Every eigenvalue, ascending, with either all eigenvectors (column-major,
/// `want_vectors`) or only the second one (what the Fiedler pair needs),
/// whichever solver answers: faer answers when LAPACK fails.
///
/// Every dense symmetric eigensolve of the service goes here: LAPACK runs
/// single-threaded by default and the server runs one solve per core, so a
/// kernel's time does not depend on how many others run beside it, and the
/// rate a pre-check learned from one holds for the next ([`crate::cost::dense_rate`]).
/// faer's solver takes every core through rayon: two of them at once each ran
/// at half the rate the first had taught (7.1 s where 4.8 s were predicted,
/// at n = 2000).
pub(crate) fn symmetric(m: &Mat<f64>, want_vectors: bool) -> Result<Symmetric, SpectralError> {
    let n = m.nrows();
    if n < 2 {
        let (values, all) = faer_full(m)?;
        return Ok((values, all.filter(|_| want_vectors), None));
    }
    let solved = if want_vectors {
        lapack::eigh(m).map(|(w, u)| (w, Some(u), None))
    } else {
        lapack::values_and_one_vector(m, 1).map(|(w, v)| (w, None, Some(v)))
    };
    solved.or_else(|lapack_error| {
        tracing::warn!(%lapack_error, "LAPACK failed; faer's eigensolver answers");
        let (values, all) = faer_full(m)?;
        Ok(second_only(values, all, want_vectors, n))
    })
}

/// faer's eigenvalues, ascending, and every eigenvector, column-major.
fn faer_full(m: &Mat<f64>) -> Result<(Vec<f64>, Option<Vec<f64>>), SpectralError> {
    let evd = m
        .self_adjoint_eigen(Side::Lower)
        .map_err(|e| SpectralError::NoConvergence(format!("{e:?}")))?;
    let values = evd.S().column_vector().iter().copied().collect();
    let u = evd.U();
    let columns = (0..u.ncols()).flat_map(|k| u.col(k).iter().copied().collect::<Vec<_>>());
    Ok((values, Some(columns.collect())))
}

/// faer's every-eigenvector answer in the shape a caller asked for: all of
/// them, or the second column alone.
fn second_only(values: Vec<f64>, all: Option<Vec<f64>>, want_vectors: bool, n: usize) -> Symmetric {
    if want_vectors {
        return (values, all, None);
    }
    let second = all.map(|u| u[n..2 * n].to_vec());
    (values, None, second)
}

type General = (Vec<f64>, Vec<f64>, Option<Eigenvectors>);

/// Eigenvalues of a general real matrix, sorted by (real, imaginary).
fn general(l: &faer::Mat<f64>, want_vectors: bool) -> Result<General, SpectralError> {
    let fail = |e| SpectralError::NoConvergence(format!("{e:?}"));
    let (vals, vecs): (Vec<c64>, Option<faer::Mat<c64>>) = if want_vectors {
        let evd = l.eigen().map_err(fail)?;
        let vals = evd.S().column_vector().iter().copied().collect();
        (vals, Some(evd.U().to_owned()))
    } else {
        (l.eigenvalues().map_err(fail)?, None)
    };
    let mut order: Vec<usize> = (0..vals.len()).collect();
    // Real Schur returns conjugate pairs with bit-identical real parts, so a
    // lexicographic total order puts each pair together, -im first.
    order.sort_by(|&a, &b| {
        vals[a]
            .re
            .total_cmp(&vals[b].re)
            .then(vals[a].im.total_cmp(&vals[b].im))
    });
    let re = order.iter().map(|&k| vals[k].re).collect();
    let im = order.iter().map(|&k| vals[k].im).collect();
    let vectors = vecs.map(|u| {
        let n = u.nrows();
        let pick = |f: fn(&c64) -> f64| -> Vec<Vec<f64>> {
            (0..n)
                .map(|i| order.iter().map(|&k| f(&u[(i, k)])).collect())
                .collect()
        };
        Eigenvectors {
            re: pick(|z| z.re),
            im: Some(pick(|z| z.im)),
        }
    });
    Ok((re, im, vectors))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The path P_n's Laplacian: its Fiedler vector is cos(pi (i + 1/2) / n).
    fn path(n: usize) -> Mat<f64> {
        Mat::from_fn(n, n, |i, j| match i.abs_diff(j) {
            0 => [i, n - 1 - i].iter().filter(|&&e| e > 0).count() as f64,
            1 => -1.0,
            _ => 0.0,
        })
    }

    fn aligned(v: &[f64], n: usize) -> f64 {
        let want: Vec<f64> = (0..n)
            .map(|i| (std::f64::consts::PI * (i as f64 + 0.5) / n as f64).cos())
            .collect();
        let dot: f64 = v.iter().zip(&want).map(|(a, b)| a * b).sum();
        let norm = |x: &[f64]| x.iter().map(|a| a * a).sum::<f64>().sqrt();
        dot.abs() / (norm(v) * norm(&want))
    }

    #[test]
    fn every_solver_answers_the_fiedler_vector_in_the_shape_asked_for() {
        let n = 7;
        let m = path(n);
        let (values, all) = faer_full(&m).unwrap();
        let (_, none, second) = second_only(values.clone(), all.clone(), false, n);
        assert!(none.is_none());
        assert!((aligned(&second.unwrap(), n) - 1.0).abs() < 1e-12);
        let (_, every, none) = second_only(values, all, true, n);
        assert!(none.is_none() && every.unwrap().len() == n * n);
        let (w, _, lapack_second) = symmetric(&m, false).unwrap();
        // lambda_2 of P_n is 2 - 2 cos(pi / n).
        let l2 = 2.0 - 2.0 * (std::f64::consts::PI / n as f64).cos();
        assert!((w[1] - l2).abs() < 1e-12 * n as f64);
        assert!((aligned(&lapack_second.unwrap(), n) - 1.0).abs() < 1e-12);
    }
}
