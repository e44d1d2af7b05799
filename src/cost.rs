//! What a request will cost, estimated from its size before anything large
//! is built: the peak memory of its work, and the longest step that cannot
//! poll a deadline (one factorisation, one dense eigensolve).
//!
//! Admission compares a [`Cost`] with [`Limits`] (configuration) before any
//! allocation, so a request that would hold gigabytes or run a step of
//! minutes gets a 422 naming the field to change, instead of a 504 after the
//! damage. The models are upper estimates in the order of magnitude that
//! matters, calibrated on the hostile-input suite (`tests/hostile/`); the
//! rates below are declared once, for a single modern core.

use std::fmt;
use std::sync::atomic::{AtomicU64, Ordering};
use std::time::Instant;

/// Dense BLAS-3 style kernels (faer's eigensolvers, LAPACK): floating-point
/// operations per second on one core (faer's `self_adjoint_eigen` reaches
/// about twice this on the 2-core CI machine).
pub const DENSE_FLOPS: f64 = 1.5e10;
/// Sparse LDL^T factorisation (clarabel's QDLDL) and other scalar loops.
pub const SPARSE_FLOPS: f64 = 8e8;
/// Bytes a JSON number takes in a response: shortest round-trip digits and
/// a separator (about 20), twice for the buffer's growth by doubling (the
/// conformance suite measured 54 bytes a number with the typed value).
pub const JSON_NUMBER_BYTES: f64 = 56.0;

/// The estimated cost of one request's work.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Cost {
    /// Peak memory (bytes) beyond the parsed request.
    pub bytes: f64,
    /// Seconds of the longest step that cannot observe its deadline.
    pub step_seconds: f64,
}

impl Cost {
    /// Memory only.
    pub fn memory(bytes: f64) -> Self {
        Self {
            bytes,
            step_seconds: 0.0,
        }
    }

    /// A dense factorisation of `flops` holding `bytes` (BLAS-3 kernels).
    pub fn dense(bytes: f64, flops: f64) -> Self {
        Self {
            bytes,
            step_seconds: flops / DENSE_FLOPS,
        }
    }

    /// A sparse factorisation of `flops` holding `bytes`.
    pub fn sparse(bytes: f64, flops: f64) -> Self {
        Self {
            bytes,
            step_seconds: flops / SPARSE_FLOPS,
        }
    }

    /// Both at once: memory adds, the longest step is the longer one.
    pub fn and(self, o: Self) -> Self {
        Self {
            bytes: self.bytes + o.bytes,
            step_seconds: self.step_seconds.max(o.step_seconds),
        }
    }

    /// Both at once and in one uninterruptible run (the laws of one
    /// evaluation): memory and step time add.
    pub fn plus(self, o: Self) -> Self {
        Self {
            bytes: self.bytes + o.bytes,
            step_seconds: self.step_seconds + o.step_seconds,
        }
    }

    /// `ops` scalar operations that do not poll the deadline.
    pub fn scalar(ops: f64) -> Self {
        Self {
            bytes: 0.0,
            step_seconds: ops / SPARSE_FLOPS,
        }
    }

    /// One after the other: the larger of each.
    pub fn then(self, o: Self) -> Self {
        Self {
            bytes: self.bytes.max(o.bytes),
            step_seconds: self.step_seconds.max(o.step_seconds),
        }
    }

    /// Small enough in memory to run on the async thread that parsed it: no
    /// solver step and at most [`INLINE_BYTES`]. Necessary, not sufficient:
    /// the request must also bound its whole work by construction
    /// (`UseCase::inline_work`, at most [`INLINE_WORK`]), since an estimate
    /// can read 0 for work it does not know.
    pub fn is_trivial(&self) -> bool {
        self.step_seconds == 0.0 && self.bytes <= INLINE_BYTES
    }

    /// Memory in whole MiB, rounded up (at least 1): the unit of the budget.
    pub fn mebibytes(&self) -> u32 {
        (self.bytes / MIB).ceil().clamp(1.0, u32::MAX as f64) as u32
    }
}

const MIB: f64 = (1u64 << 20) as f64;

/// The largest estimate [`Cost::is_trivial`] accepts.
pub const INLINE_BYTES: f64 = 64.0 * 1024.0;

/// The most scalar operations a request may take to run on the async thread
/// that parsed it (`UseCase::inline_work`), outside the solve budget and
/// its deadline: about a millisecond at [`SPARSE_FLOPS`], so a burst of them
/// cannot keep `/healthz` waiting.
pub const INLINE_WORK: f64 = 1e6;

/// Scalar operations per agent-obstacle or agent-agent pair of a law's
/// evaluation (a difference, a norm, a falloff, an add): 67 s measured for
/// 5e9 agent-obstacle pairs of `obstacle_repulsion` is 13 ns a pair, about
/// ten operations at [`SPARSE_FLOPS`].
pub const PAIR_OPS: f64 = 12.0;

/// How much one request may cost.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Limits {
    /// Peak memory of one request's work (bytes).
    pub request_bytes: f64,
    /// Longest step that cannot observe its deadline (seconds).
    pub step_seconds: f64,
}

/// Why a request costs too much: what it would take, against the limit.
#[derive(Debug, Clone, PartialEq)]
pub struct OverBudget {
    /// The estimate.
    pub cost: Cost,
    /// The limits it breaks.
    pub limits: Limits,
}

impl fmt::Display for OverBudget {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let mut parts = Vec::new();
        if self.cost.bytes > self.limits.request_bytes {
            parts.push(format!(
                "about {} of memory (limit {})",
                human_bytes(self.cost.bytes),
                human_bytes(self.limits.request_bytes)
            ));
        }
        if self.cost.step_seconds > self.limits.step_seconds {
            parts.push(format!(
                "one uninterruptible step of about {} (limit {})",
                human_seconds(self.cost.step_seconds),
                human_seconds(self.limits.step_seconds)
            ));
        }
        write!(f, "{}", parts.join(" and "))
    }
}

impl Limits {
    /// `Ok` when `cost` fits, else what it breaks.
    pub fn admit(&self, cost: Cost) -> Result<Cost, OverBudget> {
        if cost.bytes <= self.request_bytes && cost.step_seconds <= self.step_seconds {
            Ok(cost)
        } else {
            Err(OverBudget {
                cost,
                limits: *self,
            })
        }
    }
}

/// `1.5 GiB`, `12 MiB`, `512 KiB`.
pub fn human_bytes(b: f64) -> String {
    const UNITS: [&str; 4] = ["B", "KiB", "MiB", "GiB"];
    let mut v = b.max(0.0);
    let mut u = 0;
    while v >= 1024.0 && u + 1 < UNITS.len() {
        v /= 1024.0;
        u += 1;
    }
    if v >= 100.0 || u == 0 {
        format!("{v:.0} {}", UNITS[u])
    } else {
        format!("{v:.1} {}", UNITS[u])
    }
}

/// `850 ms`, `12 s`, `3.2 h`.
pub fn human_seconds(s: f64) -> String {
    if s < 1.0 {
        format!("{:.0} ms", s * 1e3)
    } else if s < 3600.0 {
        format!("{s:.0} s")
    } else {
        format!("{:.1} h", s / 3600.0)
    }
}

/// `12.5M`, `40k`, `950`: counts in messages.
pub fn human_count(x: f64) -> String {
    if x.is_infinite() {
        "over 1e308".into()
    } else if x >= 1e9 {
        format!("{x:.1e}")
    } else if x >= 1e6 {
        format!("{:.1}M", x / 1e6)
    } else if x >= 1e4 {
        format!("{:.0}k", x / 1e3)
    } else {
        format!("{x:.0}")
    }
}

/// A dense symmetric eigensolve of order `n`: the matrix and the tridiagonal
/// reduction's reflectors; with eigenvectors, the matrix, the vectors and
/// `dsyevd`'s 2 n^2 workspace. Memory only: a dense solve checks that
/// its [`dense_eigen_seconds`] fit in the time left before it starts, so it
/// is not an uninterruptible step.
pub fn dense_eigen(n: usize, vectors: bool) -> Cost {
    let n = n as f64;
    Cost::memory(if vectors { 4.0 } else { 2.0 } * 8.0 * n * n)
}

/// Flops of a dense eigensolve of order `n` (Golub & Van Loan: about
/// 4/3 n^3 for the values, 9 n^3 with vectors; a nonsymmetric one about
/// 25 n^3).
pub fn dense_eigen_flops(n: usize, vectors: bool, nonsymmetric: bool) -> f64 {
    let n = n as f64;
    let per = match (nonsymmetric, vectors) {
        (true, _) => 25.0,
        (false, true) => 9.0,
        (false, false) => 4.0 / 3.0,
    };
    per * n * n * n
}

/// Seconds of a dense eigensolve of order `n` at the rate this machine
/// has shown ([`dense_rate`]): what a kernel that cannot poll checks against
/// the time left before it starts.
pub fn dense_eigen_seconds(n: usize, vectors: bool, nonsymmetric: bool) -> f64 {
    dense_eigen_flops(n, vectors, nonsymmetric) / dense_rate()
}

/// The dense rate the pre-checks use, as f64 bits; 0 until a kernel was
/// timed. Admission's limits keep the declared [`DENSE_FLOPS`] (a request
/// is accepted or refused the same way on every machine and under any
/// load); the checks that decide whether a kernel may start in the time
/// left follow what kernels really took here, so a loaded machine stops
/// them early instead of overrunning the deadline.
static DENSE_RATE: AtomicU64 = AtomicU64::new(0);

/// Kernels smaller than this many estimated flops (a symmetric eigensolve
/// with vectors of order ~500) are not timed: a small kernel runs below the
/// BLAS-3 rate of a large one and its clock noise is its size, so it would
/// teach a rate that refuses large kernels the machine runs well.
const TIMED_AT_LEAST_FLOPS: f64 = 1e9;

/// Dense flops per second as observed on large kernels: each measurement
/// moves it halfway down to a slower one and a quarter of the way up to a
/// faster one, within [`DENSE_FLOPS`] / 4 and 4 [`DENSE_FLOPS`].
pub fn dense_rate() -> f64 {
    match DENSE_RATE.load(Ordering::Relaxed) {
        0 => DENSE_FLOPS,
        bits => f64::from_bits(bits),
    }
}

/// Runs a dense kernel of about `flops` and learns the machine's rate from it.
pub fn observed_dense<T>(flops: f64, kernel: impl FnOnce() -> T) -> T {
    let t0 = Instant::now();
    let out = kernel();
    learn_dense(flops, t0.elapsed().as_secs_f64());
    out
}

fn learn_dense(flops: f64, seconds: f64) {
    if flops.is_nan() || flops < TIMED_AT_LEAST_FLOPS || seconds <= 0.0 {
        return;
    }
    let measured = flops / seconds;
    let now = dense_rate();
    let step = if measured < now { 0.5 } else { 0.25 };
    let next = (now + step * (measured - now)).clamp(DENSE_FLOPS / 4.0, 4.0 * DENSE_FLOPS);
    DENSE_RATE.store(next.to_bits(), Ordering::Relaxed);
}

/// A JSON response of `numbers` numbers: the typed answer and its text.
pub fn json_numbers(numbers: f64) -> Cost {
    Cost::memory(numbers * (8.0 + JSON_NUMBER_BYTES))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn admission_names_what_is_exceeded() {
        let limits = Limits {
            request_bytes: 100.0 * MIB,
            step_seconds: 0.5,
        };
        assert!(limits.admit(Cost::sparse(10.0 * MIB, 1e8)).is_ok());
        let e = limits.admit(Cost::sparse(200.0 * MIB, 1e8)).unwrap_err();
        assert_eq!(e.to_string(), "about 200 MiB of memory (limit 100 MiB)");
        let e = limits
            .admit(Cost::sparse(10.0 * MIB, 10.0 * SPARSE_FLOPS))
            .unwrap_err();
        assert_eq!(
            e.to_string(),
            "one uninterruptible step of about 10 s (limit 500 ms)"
        );
    }

    #[test]
    fn the_dense_rate_falls_halfway_to_a_slow_kernel_and_recovers_slowly() {
        // One test owns the global rate: the order of the steps matters.
        learn_dense(1e8, 10.0);
        assert_eq!(
            dense_rate(),
            DENSE_FLOPS,
            "too small a kernel to learn from"
        );
        // A large kernel at half the declared rate: halfway down.
        learn_dense(1e10, 2e10 / DENSE_FLOPS);
        assert_eq!(dense_rate(), 0.75 * DENSE_FLOPS);
        let slow = dense_eigen_seconds(1000, true, false);
        assert!((slow - 9e9 / (0.75 * DENSE_FLOPS)).abs() < 1e-9, "{slow}");
        // One at twice the declared rate: a quarter of the way up.
        learn_dense(1e10, 0.5e10 / DENSE_FLOPS);
        assert_eq!(dense_rate(), 0.75 * DENSE_FLOPS + 0.25 * 1.25 * DENSE_FLOPS);
        for _ in 0..20 {
            learn_dense(1e10, 1e3);
        }
        assert_eq!(dense_rate(), DENSE_FLOPS / 4.0, "floored");
        DENSE_RATE.store(0, Ordering::Relaxed);
    }

    #[test]
    fn memory_adds_in_parallel_and_not_in_sequence() {
        let a = Cost::sparse(3.0, 1.0 * SPARSE_FLOPS);
        let b = Cost::sparse(5.0, 2.0 * SPARSE_FLOPS);
        assert_eq!(a.and(b).bytes, 8.0);
        assert_eq!(a.then(b).bytes, 5.0);
        assert_eq!(a.and(b).step_seconds, 2.0);
        assert_eq!(Cost::memory(1.5 * MIB).mebibytes(), 2);
        assert_eq!(Cost::memory(0.0).mebibytes(), 1);
    }
}
