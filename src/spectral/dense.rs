//! Full dense spectra with faer.

use faer::{c64, Side};

use super::{
    combinatorial, disconnected_fiedler, normalize_with_sign, residual, zero_tolerance,
    Eigenvectors, Fiedler, Method, SpectralError, Spectrum,
};
use crate::deadline::Deadline;
use crate::graph::{matrices, Graph};

/// Full spectrum; eigenvectors returned when `want_vectors` (undirected graphs
/// compute them anyway, for the Fiedler vector).
pub fn spectrum(
    g: &Graph,
    want_vectors: bool,
    deadline: &Deadline,
) -> Result<Spectrum, SpectralError> {
    let full = want_vectors || g.n() <= FULL_BELOW;
    let seconds = crate::cost::dense_eigen_seconds(g.n(), full, g.is_directed());
    if !deadline.allows(seconds) {
        return Err(SpectralError::TimedOut);
    }
    let l = matrices::laplacian(g);
    let tol = zero_tolerance(g);
    let comb = combinatorial(g);
    let (values, values_imag, vectors, fiedler) = if g.is_directed() {
        let (re, im, vecs) = general(&l, want_vectors)?;
        (re, im, vecs, None)
    } else {
        let (values, u) = if want_vectors || g.n() <= FULL_BELOW {
            let evd = l
                .self_adjoint_eigen(Side::Lower)
                .map_err(|e| SpectralError::NoConvergence(format!("{e:?}")))?;
            let values: Vec<f64> = evd.S().column_vector().iter().copied().collect();
            (values, Some(evd.U().to_owned()))
        } else {
            let values = l
                .self_adjoint_eigenvalues(Side::Lower)
                .map_err(|e| SpectralError::NoConvergence(format!("{e:?}")))?;
            (values, None)
        };
        let fiedler = if g.n() < 2 {
            None
        } else {
            let mut f = if comb.components > 1 {
                disconnected_fiedler(&comb.labels)
            } else {
                connected_fiedler(g, &l, &values, u.as_ref(), deadline)?
            };
            let count = values[1..]
                .iter()
                .filter(|&&x| (x - f.lambda2).abs() <= tol)
                .count();
            f.multiplicity = Some(count);
            Some(f)
        };
        let vectors = u.filter(|_| want_vectors).map(|u| Eigenvectors {
            re: matrices::to_rows(&u),
            im: None,
        });
        let zeros = vec![0.0; values.len()];
        (values, zeros, vectors, fiedler)
    };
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

/// Below this size the full decomposition costs under a few milliseconds
/// and gives a Fiedler vector with a residual at rounding level, so the
/// eigenvalues-only shortcut is not worth its 1e-10 Lanczos tolerance.
const FULL_BELOW: usize = 256;

/// The Fiedler pair of a connected graph. With all eigenvectors at hand it
/// is column 1; otherwise (eigenvalues only, about half the cost of a full
/// decomposition) the vector comes from the sparse shift-invert Lanczos,
/// whose own Rayleigh quotient agrees with `values[1]` to rounding.
/// Should Lanczos not converge, the full decomposition answers instead.
fn connected_fiedler(
    g: &Graph,
    l: &faer::Mat<f64>,
    values: &[f64],
    u: Option<&faer::Mat<f64>>,
    deadline: &Deadline,
) -> Result<Fiedler, SpectralError> {
    let column1 = |u: &faer::Mat<f64>| u.col(1).iter().copied().collect::<Vec<f64>>();
    let mut v: Vec<f64> = match u {
        Some(u) => column1(u),
        None => match super::sparse::lanczos_fiedler(g, deadline) {
            Ok(f) => f.vector,
            Err(SpectralError::NoConvergence(_)) => {
                let evd = l
                    .self_adjoint_eigen(Side::Lower)
                    .map_err(|e| SpectralError::NoConvergence(format!("{e:?}")))?;
                column1(&evd.U().to_owned())
            }
            Err(e) => return Err(e),
        },
    };
    normalize_with_sign(&mut v);
    Ok(Fiedler {
        lambda2: values[1],
        residual: residual(g, &v, values[1]),
        vector: v,
        multiplicity: None,
        iterations: 0,
    })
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
