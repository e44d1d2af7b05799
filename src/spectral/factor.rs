//! The sparse Cholesky factor of shift-invert Lanczos, in its two phases.
//!
//! The numeric factorisation cannot poll a deadline, and on a dense graph it
//! is most of a second. faer's one-call `sp_cholesky` gives no chance to look
//! between the phases, so this runs them apart: the symbolic analysis counts
//! the factor's nonzeros, and the numeric phase starts only when their flops
//! ([`super::cost::sparse_factor_flops`]) fit the time left at the rate this
//! machine has shown ([`crate::cost::dense_rate`]).

use faer::dyn_stack::{MemBuffer, MemStack};
use faer::sparse::linalg::cholesky::{factorize_symbolic_cholesky, LltRef, SymbolicCholesky};
use faer::sparse::SparseColMatRef;
use faer::{Conj, MatMut, Par, Side};

use super::SpectralError;
use crate::deadline::Deadline;

/// L L^T of a symmetric positive definite sparse matrix.
pub struct Factor {
    symbolic: SymbolicCholesky<usize>,
    values: Vec<f64>,
    scratch: MemBuffer,
}

impl Factor {
    /// Factors `a` (its lower triangle is read), or `TimedOut` when the
    /// numeric phase would not fit in the time left.
    pub fn new(
        a: SparseColMatRef<'_, usize, f64>,
        deadline: &Deadline,
    ) -> Result<Self, SpectralError> {
        let failed = |e: &dyn std::fmt::Debug| {
            SpectralError::NoConvergence(format!("sparse Cholesky failed: {e:?}"))
        };
        let symbolic = factorize_symbolic_cholesky(
            a.symbolic(),
            Side::Lower,
            Default::default(),
            Default::default(),
        )
        .map_err(|e| failed(&e))?;
        let z = symbolic.len_val();
        if !deadline.allows(super::cost::sparse_factor_flops(z) / crate::cost::dense_rate()) {
            return Err(SpectralError::TimedOut);
        }
        let par = faer::get_global_parallelism();
        let mut values = vec![0.0; z];
        let mut work = MemBuffer::try_new(
            symbolic.factorize_numeric_llt_scratch::<f64>(par, Default::default()),
        )
        .map_err(|e| failed(&e))?;
        symbolic
            .factorize_numeric_llt(
                &mut values,
                a,
                Side::Lower,
                Default::default(),
                par,
                MemStack::new(&mut work),
                Default::default(),
            )
            .map_err(|e| failed(&e))?;
        let scratch = MemBuffer::try_new(symbolic.solve_in_place_scratch::<f64>(1, Par::Seq))
            .map_err(|e| failed(&e))?;
        Ok(Self {
            symbolic,
            values,
            scratch,
        })
    }

    /// x <- A^-1 x.
    pub fn solve_in_place(&mut self, x: &mut [f64]) {
        let n = x.len();
        LltRef::new(&self.symbolic, &self.values).solve_in_place_with_conj(
            Conj::No,
            MatMut::from_column_major_slice_mut(x, n, 1),
            Par::Seq,
            MemStack::new(&mut self.scratch),
        );
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::graph::builders;
    use crate::graph::matrices::{laplacian, laplacian_sparse};
    use std::time::Duration;

    #[test]
    fn a_solve_reconstructs_its_right_hand_side() {
        let (_, g) = builders::random_geometric(40, 5.0, 7);
        let (n, shift) = (g.n(), 0.3);
        let a = laplacian_sparse(&g, shift);
        let mut f = Factor::new(a.as_ref(), &Deadline::never()).unwrap();
        let b: Vec<f64> = (0..n).map(|i| (i as f64 * 0.7).sin()).collect();
        let mut x = b.clone();
        f.solve_in_place(&mut x);
        // (L + shift I) x = b, with L built densely from its definition.
        let l = laplacian(&g);
        for i in 0..n {
            let ax: f64 = (0..n).map(|j| l[(i, j)] * x[j]).sum::<f64>() + shift * x[i];
            assert!((ax - b[i]).abs() <= 1e-12, "row {i}: {ax} vs {}", b[i]);
        }
    }

    /// A random graph of n nodes and about 4n edges (a path plus chords):
    /// its factor fills in to millions of nonzeros at n = 8000.
    fn filling(n: usize) -> crate::graph::Graph {
        let mut edges: std::collections::BTreeSet<[usize; 2]> =
            (0..n - 1).map(|i| [i, i + 1]).collect();
        let mut x: u64 = 0x9e37_79b9_7f4a_7c15;
        while edges.len() < 4 * n {
            x ^= x << 13;
            x ^= x >> 7;
            x ^= x << 17;
            let (a, b) = ((x % n as u64) as usize, ((x >> 32) % n as u64) as usize);
            if a != b {
                edges.insert([a.min(b), a.max(b)]);
            }
        }
        let limits = crate::graph::GraphLimits::UNLIMITED;
        crate::graph::Graph::new(n, edges.into_iter().collect(), None, false, &limits).unwrap()
    }

    #[test]
    fn a_numeric_phase_longer_than_the_time_left_does_not_start() {
        // The fill's flops at the fastest rate the checks learn take more
        // than twice the 250 ms left.
        let a = laplacian_sparse(&filling(8000), 1.0);
        let symbolic = factorize_symbolic_cholesky(
            a.as_ref().symbolic(),
            Side::Lower,
            Default::default(),
            Default::default(),
        )
        .unwrap();
        let flops = crate::spectral::cost::sparse_factor_flops(symbolic.len_val());
        assert!(
            flops / (4.0 * crate::cost::DENSE_FLOPS) > 0.5,
            "{flops} flops"
        );
        let short = Deadline::after(Duration::from_millis(250));
        assert!(matches!(
            Factor::new(a.as_ref(), &short),
            Err(SpectralError::TimedOut)
        ));
    }

    #[test]
    fn the_numeric_phase_does_not_start_past_the_deadline() {
        let (_, g) = builders::random_geometric(40, 5.0, 7);
        let a = laplacian_sparse(&g, 1.0);
        let gone = Deadline::after(Duration::ZERO);
        assert!(matches!(
            Factor::new(a.as_ref(), &gone),
            Err(SpectralError::TimedOut)
        ));
    }
}
