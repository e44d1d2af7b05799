//! Symmetric eigensolvers from the LAPACK connctl already links (OpenBLAS,
//! for clarabel's PSD cone), beside faer's.
//!
//! Two routines, each the one numpy and SciPy call for the same question,
//! so the comparison with them is like for like:
//! - [`eigh`]: all eigenpairs by divide and conquer (`dsyevd`, numpy's `eigh`).
//! - [`values_and_one_vector`]: all eigenvalues plus one eigenvector for the
//!   price of the eigenvalues (`dsyevd` without vectors costs the same
//!   tridiagonal reduction): `dsytrd` reduces once, `dsterf` gives every
//!   eigenvalue, `dstebz` and `dstein` find the one tridiagonal eigenvector
//!   by bisection and inverse iteration, and `dormtr` maps it back.
//!
//! Which backend answers which size is measured, not assumed: see
//! [`super::dense`] and `examples/eigensolvers.rs`.
//!
//! # Threads
//! OpenBLAS's thread count is one process-wide setting, and its threads spin
//! at barriers: with both cores of this machine busy elsewhere, a two-thread
//! `dsyevd` at n = 1000 took 1.35 s against 0.16 s single-threaded (and
//! 0.10 s with two threads on idle cores). The server already runs one solve
//! per core, so by default every call runs single-threaded. An operator
//! whose machine is otherwise idle may set `CONNCTL_LAPACK_THREADS` (say, to
//! the core count): then one large call at a time takes that many threads,
//! when no other call here is running ([`with_threads`]).

use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::{Once, RwLock};

use faer::Mat;

use super::SpectralError;

extern "C" {
    fn openblas_set_num_threads(n: std::ffi::c_int);
}

/// How many threads OpenBLAS may use in each call (a process-wide setting).
pub fn set_threads(n: i32) {
    // SAFETY: OpenBLAS's documented entry point; it only stores the count.
    unsafe { openblas_set_num_threads(n.max(1)) }
}

/// From this order on, two threads beat one on idle cores (measured: 1.1x at
/// n = 200, 1.7x at n = 1000).
const PARALLEL_FROM: usize = 400;

/// Readers run single-threaded side by side; the one writer owns the thread
/// count while it runs with all cores.
static THREADS: RwLock<()> = RwLock::new(());
static SINGLE_BY_DEFAULT: Once = Once::new();
/// The thread cap; 0 until read from `CONNCTL_LAPACK_THREADS`.
static CAP: AtomicUsize = AtomicUsize::new(0);

/// Caps the threads one large call may take (1: always single-threaded),
/// overriding `CONNCTL_LAPACK_THREADS`; at most the core count counts.
pub fn set_max_threads(k: usize) {
    CAP.store(k.max(1), Ordering::Relaxed);
}

fn max_threads() -> usize {
    let cores = std::thread::available_parallelism().map_or(1, |c| c.get());
    let cap = match CAP.load(Ordering::Relaxed) {
        0 => {
            let k = std::env::var("CONNCTL_LAPACK_THREADS")
                .ok()
                .and_then(|v| v.parse::<usize>().ok())
                .unwrap_or(1)
                .max(1);
            CAP.store(k, Ordering::Relaxed);
            k
        }
        k => k,
    };
    cap.min(cores)
}

/// Runs `f` (LAPACK work on an order-n matrix) single-threaded, or with
/// `CONNCTL_LAPACK_THREADS` threads (at most the core count) when that is
/// set, n is large and no other call here is running.
pub fn with_threads<T>(n: usize, f: impl FnOnce() -> T) -> T {
    SINGLE_BY_DEFAULT.call_once(|| set_threads(1));
    let cap = max_threads();
    if n >= PARALLEL_FROM && cap > 1 {
        if let Ok(_owner) = THREADS.try_write() {
            set_threads(i32::try_from(cap).unwrap_or(1));
            let out = f();
            set_threads(1);
            return out;
        }
    }
    // A panic inside LAPACK work poisons nothing we rely on: the guard holds no data.
    let _shared = THREADS.read().unwrap_or_else(|p| p.into_inner());
    f()
}

/// A LAPACK routine reported `info != 0`.
fn failed(routine: &str, info: i32) -> SpectralError {
    SpectralError::NoConvergence(format!("LAPACK {routine} returned info = {info}"))
}

/// LAPACK's integer dimension; Graph limits keep n far below i32::MAX.
fn dim(n: usize) -> i32 {
    i32::try_from(n).expect("dense spectra are limited to a few thousand nodes")
}

/// The lower triangle of `a`, column-major and contiguous (what LAPACK reads).
fn packed(a: &Mat<f64>) -> Vec<f64> {
    let n = a.nrows();
    let mut out = Vec::with_capacity(n * n);
    for j in 0..n {
        out.extend(a.col(j).iter().copied());
    }
    out
}

/// A workspace size from a LAPACK `lwork = -1` query.
fn query_len(x: f64) -> usize {
    // LAPACK reports the optimal size as a float; it is an exact integer.
    x.max(1.0) as usize
}

/// All eigenvalues (ascending) and orthonormal eigenvectors of the symmetric
/// matrix `a`, column-major (entry i of vector k at `i + k n`), as LAPACK
/// leaves them: a big answer is not copied again.
pub fn eigh(a: &Mat<f64>) -> Result<(Vec<f64>, Vec<f64>), SpectralError> {
    with_threads(a.nrows(), || eigh_here(a))
}

fn eigh_here(a: &Mat<f64>) -> Result<(Vec<f64>, Vec<f64>), SpectralError> {
    let n = a.nrows();
    let ni = dim(n);
    let mut z = packed(a);
    let mut w = vec![0.0; n];
    let (mut wq, mut iwq, mut info) = ([0.0], [0], 0);
    // SAFETY: every slice has the length LAPACK reads for n x n with lda = n;
    // the workspace comes from LAPACK's own size query.
    unsafe {
        lapack::dsyevd(
            b'V', b'L', ni, &mut z, ni, &mut w, &mut wq, -1, &mut iwq, -1, &mut info,
        );
    }
    if info != 0 {
        return Err(failed("dsyevd (query)", info));
    }
    let mut work = vec![0.0; query_len(wq[0])];
    let mut iwork = vec![0; iwq[0].max(1) as usize];
    let (lw, liw) = (dim(work.len()), dim(iwork.len()));
    // SAFETY: as above, with the queried workspace.
    unsafe {
        lapack::dsyevd(
            b'V', b'L', ni, &mut z, ni, &mut w, &mut work, lw, &mut iwork, liw, &mut info,
        );
    }
    if info != 0 {
        return Err(failed("dsyevd", info));
    }
    Ok((w, z))
}

/// All eigenvalues (ascending) of the symmetric `a`, and a unit eigenvector
/// of the eigenvalue at `index` (0-based, in ascending order).
pub fn values_and_one_vector(
    a: &Mat<f64>,
    index: usize,
) -> Result<(Vec<f64>, Vec<f64>), SpectralError> {
    with_threads(a.nrows(), || values_and_one_vector_here(a, index))
}

fn values_and_one_vector_here(
    a: &Mat<f64>,
    index: usize,
) -> Result<(Vec<f64>, Vec<f64>), SpectralError> {
    let n = a.nrows();
    assert!(index < n, "the eigenvalue index is within the matrix");
    let ni = dim(n);
    let mut q = packed(a);
    let (mut d, mut e, mut tau) = (
        vec![0.0; n],
        vec![0.0; n.max(2) - 1],
        vec![0.0; n.max(2) - 1],
    );
    let (mut wq, mut info) = ([0.0], 0);
    // SAFETY: n x n with lda = n; d has n entries, e and tau n - 1 (at least 1).
    unsafe {
        lapack::dsytrd(
            b'L', ni, &mut q, ni, &mut d, &mut e, &mut tau, &mut wq, -1, &mut info,
        );
    }
    let mut work = vec![0.0; query_len(wq[0])];
    let lw = dim(work.len());
    // SAFETY: as above, with the queried workspace.
    unsafe {
        lapack::dsytrd(
            b'L', ni, &mut q, ni, &mut d, &mut e, &mut tau, &mut work, lw, &mut info,
        );
    }
    if info != 0 {
        return Err(failed("dsytrd", info));
    }
    let mut values = d.clone();
    let mut scratch = e.clone();
    // SAFETY: d has n entries and e n - 1, the tridiagonal dsytrd produced.
    unsafe { lapack::dsterf(ni, &mut values, &mut scratch, &mut info) };
    if info != 0 {
        return Err(failed("dsterf", info));
    }
    let k = dim(index + 1);
    let (mut m, mut nsplit) = (0, [0]);
    let (mut w, mut iblock, mut isplit) = (vec![0.0; n], vec![0; n], vec![0; n]);
    let (mut bwork, mut biwork) = (vec![0.0; 4 * n], vec![0; 3 * n]);
    // SAFETY: the lengths dstebz documents for order n (w, iblock, isplit: n;
    // work: 4n; iwork: 3n). abstol = 0 asks for full accuracy (2 * safe min).
    unsafe {
        lapack::dstebz(
            b'I',
            b'E',
            ni,
            0.0,
            0.0,
            k,
            k,
            0.0,
            &d,
            &e,
            &mut m,
            &mut nsplit,
            &mut w,
            &mut iblock,
            &mut isplit,
            &mut bwork,
            &mut biwork,
            &mut info,
        );
    }
    if info != 0 || m != 1 {
        return Err(failed("dstebz", info));
    }
    let mut z = vec![0.0; n];
    let (mut swork, mut siwork, mut ifail) = (vec![0.0; 5 * n], vec![0; n], [0]);
    // SAFETY: one vector of order n (ldz = n); work 5n and iwork n as documented.
    unsafe {
        lapack::dstein(
            ni,
            &d,
            &e,
            1,
            &w[..1],
            &iblock[..1],
            &isplit,
            &mut z,
            ni,
            &mut swork,
            &mut siwork,
            &mut ifail,
            &mut info,
        );
    }
    if info != 0 {
        return Err(failed("dstein", info));
    }
    // SAFETY: C is n x 1 (ldc = n); q and tau are dsytrd's reflectors.
    unsafe {
        lapack::dormtr(
            b'L', b'L', b'N', ni, 1, &q, ni, &tau, &mut z, ni, &mut wq, -1, &mut info,
        );
    }
    let mut work = vec![0.0; query_len(wq[0])];
    let lw = dim(work.len());
    // SAFETY: as above, with the queried workspace.
    unsafe {
        lapack::dormtr(
            b'L', b'L', b'N', ni, 1, &q, ni, &tau, &mut z, ni, &mut work, lw, &mut info,
        );
    }
    if info != 0 {
        return Err(failed("dormtr", info));
    }
    Ok((values, z))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The path P_n: eigenvalues 2 - 2 cos(pi k / n), eigenvectors
    /// cos(pi k (i + 1/2) / n), a closed form independent of both solvers.
    fn path(n: usize) -> Mat<f64> {
        Mat::from_fn(n, n, |i, j| {
            let deg = [i > 0, i + 1 < n].iter().filter(|&&b| b).count() as f64;
            match i.abs_diff(j) {
                0 => deg,
                1 => -1.0,
                _ => 0.0,
            }
        })
    }

    fn closed_value(n: usize, k: usize) -> f64 {
        2.0 - 2.0 * (std::f64::consts::PI * k as f64 / n as f64).cos()
    }

    #[test]
    fn eigh_reconstructs_the_path() {
        let n = 40;
        let (w, z) = eigh(&path(n)).unwrap();
        let u = Mat::from_fn(n, n, |i, j| z[i + j * n]);
        for (k, wk) in w.iter().enumerate() {
            assert!((wk - closed_value(n, k)).abs() < 1e-13, "{k}: {wk}");
        }
        let l = path(n);
        let r = &l * &u - &u * faer::Mat::from_fn(n, n, |i, j| if i == j { w[i] } else { 0.0 });
        assert!(r.norm_max() < 1e-13 * 4.0 * n as f64);
        let g = u.transpose() * &u - Mat::<f64>::identity(n, n);
        assert!(g.norm_max() < 1e-13 * n as f64);
    }

    #[test]
    fn one_vector_is_the_cosine() {
        let n = 37;
        let (w, v) = values_and_one_vector(&path(n), 1).unwrap();
        for (k, wk) in w.iter().enumerate() {
            assert!((wk - closed_value(n, k)).abs() < 1e-13, "{k}: {wk}");
        }
        let c: Vec<f64> = (0..n)
            .map(|i| (std::f64::consts::PI * (i as f64 + 0.5) / n as f64).cos())
            .collect();
        let (cn, vn) = (c.iter().map(|x| x * x).sum::<f64>().sqrt(), 1.0);
        let dot: f64 = c.iter().zip(&v).map(|(a, b)| a * b).sum::<f64>() / (cn * vn);
        assert!((dot.abs() - 1.0).abs() < 1e-12, "{dot}");
        let norm = v.iter().map(|x| x * x).sum::<f64>().sqrt();
        assert!((norm - 1.0).abs() < 1e-12);
    }

    #[test]
    fn one_vector_at_any_index() {
        let n = 12;
        for k in [0, 5, 11] {
            let (w, v) = values_and_one_vector(&path(n), k).unwrap();
            let lv = &path(n) * Mat::from_fn(n, 1, |i, _| v[i]);
            let r: f64 = (0..n)
                .map(|i| (lv[(i, 0)] - w[k] * v[i]).powi(2))
                .sum::<f64>()
                .sqrt();
            assert!(r < 1e-13, "{k}: {r}");
        }
    }
}
