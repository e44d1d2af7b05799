//! Exact generic rank of the rigidity matrix: sparse Gaussian elimination
//! over the prime field F_p, p = 2^61 - 1, at uniformly random positions.
//!
//! Why not floating point: a numeric rank needs a tolerance and a
//! rank-revealing factorisation (a dense SVD or pivoted QR, O(n^3)). Over F_p
//! the arithmetic is exact, so plain sparse elimination reveals the rank, and
//! the only error is an unlucky draw. Every r x r minor of R(p) is a
//! polynomial of degree r in the coordinates, so by Schwartz–Zippel a minor
//! that is nonzero generically vanishes at a uniform random point of F_p with
//! probability at most r/p < 1.4e-15 for r <= 3000 (n = 1000 in 3-D). The
//! rank over F_p never exceeds the generic rank, so a wrong answer can only
//! be too low, and only with that probability.
//!
//! Columns are grouped per vertex and ordered by reverse Cuthill–McKee, so
//! the pivot rows of graphs with small bandwidth stay short.

use std::cmp::Reverse;
use std::collections::BinaryHeap;

use rand::{Rng, SeedableRng};

use crate::deadline::Deadline;

/// The Mersenne prime 2^61 - 1.
pub const P: u64 = (1 << 61) - 1;

fn add(a: u64, b: u64) -> u64 {
    let s = a + b;
    if s >= P {
        s - P
    } else {
        s
    }
}

fn sub(a: u64, b: u64) -> u64 {
    if a >= b {
        a - b
    } else {
        a + P - b
    }
}

fn mul(a: u64, b: u64) -> u64 {
    let z = a as u128 * b as u128;
    // 2^61 = 1 (mod p): fold the high bits onto the low ones.
    add((z as u64) & P, (z >> 61) as u64)
}

fn inv(a: u64) -> u64 {
    // Fermat: a^(p-2).
    let (mut base, mut e, mut acc) = (a, P - 2, 1);
    while e > 0 {
        if e & 1 == 1 {
            acc = mul(acc, base);
        }
        base = mul(base, base);
        e >>= 1;
    }
    acc
}

/// A pivot row in echelon form: leading entry 1 at `cols[0]`, ascending columns.
#[derive(Debug, Clone)]
struct Row {
    cols: Vec<u32>,
    vals: Vec<u64>,
}

/// Rows of R(p) at a random point of F_p^{dn}, kept in row echelon form so
/// each new row is tested for independence of the ones accepted before it.
#[derive(Debug, Clone)]
pub struct GenericBasis {
    d: usize,
    /// Column block of each vertex after the bandwidth-reducing order.
    block: Vec<usize>,
    coords: Vec<u64>,
    pivot_of: Vec<u32>,
    rows: Vec<Row>,
    acc: Vec<u64>,
    queued: Vec<bool>,
}

const NONE: u32 = u32::MAX;

impl GenericBasis {
    /// A basis for rigidity rows on n vertices in dimension d. `edges` only
    /// guides the column order (any edges may be offered later); `seed`
    /// picks the random point.
    pub fn new(n: usize, d: usize, edges: &[[usize; 2]], seed: u64) -> Self {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
        let coords = (0..n * d).map(|_| rng.random_range(0..P)).collect();
        Self {
            d,
            block: crate::graph::ordering::rcm_of_edges(n, edges),
            coords,
            pivot_of: vec![NONE; n * d],
            rows: Vec::new(),
            acc: vec![0; n * d],
            queued: vec![false; n * d],
        }
    }

    /// Number of independent rows accepted: the rank over F_p.
    pub fn rank(&self) -> usize {
        self.rows.len()
    }

    /// Offers the row of edge {i, j}; true (and kept) when it is independent.
    pub fn try_add(&mut self, [i, j]: [usize; 2]) -> bool {
        let d = self.d;
        let mut heap = BinaryHeap::new();
        for c in 0..d {
            let diff = sub(self.coords[d * i + c], self.coords[d * j + c]);
            for (v, x) in [(i, diff), (j, sub(0, diff))] {
                let col = d * self.block[v] + c;
                self.acc[col] = x;
                self.queued[col] = true;
                heap.push(Reverse(col as u32));
            }
        }
        let mut touched = Vec::with_capacity(4 * d);
        let mut accepted = false;
        while let Some(Reverse(c)) = heap.pop() {
            let c = c as usize;
            touched.push(c);
            let a = self.acc[c];
            if a == 0 {
                continue;
            }
            let p = self.pivot_of[c];
            if p == NONE {
                accepted = true;
                let scale = inv(a);
                let mut cols = vec![c as u32];
                let mut vals = vec![1];
                while let Some(Reverse(k)) = heap.pop() {
                    let k = k as usize;
                    touched.push(k);
                    if self.acc[k] != 0 {
                        cols.push(k as u32);
                        vals.push(mul(self.acc[k], scale));
                    }
                }
                self.pivot_of[c] = self.rows.len() as u32;
                self.rows.push(Row { cols, vals });
                break;
            }
            let row = &self.rows[p as usize];
            for (&k, &v) in row.cols.iter().zip(&row.vals).skip(1) {
                let k = k as usize;
                self.acc[k] = sub(self.acc[k], mul(a, v));
                if !self.queued[k] {
                    self.queued[k] = true;
                    heap.push(Reverse(k as u32));
                }
            }
        }
        for c in touched {
            self.acc[c] = 0;
            self.queued[c] = false;
        }
        accepted
    }
}

impl GenericBasis {
    /// The column order's index of coordinate c of vertex v.
    fn col(&self, v: usize, c: usize) -> usize {
        self.d * self.block[v] + c
    }

    /// The kernel of R(p): the infinitesimal motions at the random point,
    /// dn - rank of them, laid out motion-major by column index (entry of
    /// column `col` of motion z at `col * k + z`). None when the dense
    /// kernel or its back substitution (k products per echelon entry)
    /// would exceed `max_work` entries or products.
    pub fn motions(&self, max_work: usize) -> Option<(usize, Vec<u64>)> {
        let cols = self.pivot_of.len();
        let k = cols - self.rows.len();
        let entries: usize = self.rows.iter().map(|r| r.cols.len()).sum();
        if cols.max(entries).checked_mul(k)? > max_work {
            return None;
        }
        let mut x = vec![0u64; cols * k];
        // Free columns get the unit vectors; pivot columns, in decreasing
        // order, solve their echelon row (leading 1, later columns known).
        for (z, c) in (0..cols).filter(|&c| self.pivot_of[c] == NONE).enumerate() {
            x[c * k + z] = 1;
        }
        for c in (0..cols).rev() {
            let p = self.pivot_of[c];
            if p == NONE {
                continue;
            }
            let row = &self.rows[p as usize];
            for (&t, &v) in row.cols.iter().zip(&row.vals).skip(1) {
                let t = t as usize;
                for z in 0..k {
                    x[c * k + z] = sub(x[c * k + z], mul(v, x[t * k + z]));
                }
            }
        }
        Some((k, x))
    }

    /// Whether every motion keeps the distance of i and j (to first
    /// order): the row of {i, j} is in the row space, so the distance is
    /// implied by the framework. `motions` is [`GenericBasis::motions`].
    pub fn implied(&self, (k, x): (usize, &[u64]), i: usize, j: usize) -> bool {
        (0..k).all(|z| {
            let mut s = 0;
            for c in 0..self.d {
                let diff = sub(self.coords[self.d * i + c], self.coords[self.d * j + c]);
                let dz = sub(x[self.col(i, c) * k + z], x[self.col(j, c) * k + z]);
                s = add(s, mul(diff, dz));
            }
            s == 0
        })
    }
}

/// Independent seeded draws. A draw can only under-report the rank, so the
/// highest rank over the draws is the generic rank unless every draw is
/// unlucky: probability below (r/p)^2 < 2e-30 for two draws. One draw would
/// already do; the second costs little and makes the answer independent of
/// any single seed.
pub const GENERIC_DRAWS: u64 = 2;

/// Offers `edges` in order to each seeded draw and keeps the draw of highest
/// rank, with the edges that were dependent on the ones before them there.
/// None when `deadline` passes first (fill can make elimination cubic).
pub fn generic_basis(
    n: usize,
    d: usize,
    edges: &[[usize; 2]],
    deadline: &Deadline,
) -> Option<(GenericBasis, Vec<[usize; 2]>)> {
    let mut best: Option<(GenericBasis, Vec<[usize; 2]>)> = None;
    for draw in 0..GENERIC_DRAWS {
        let mut basis = GenericBasis::new(n, d, edges, 0x7219 + draw);
        let mut redundant = Vec::new();
        for (k, &e) in edges.iter().enumerate() {
            if k % 64 == 63 && deadline.expired() {
                return None;
            }
            if !basis.try_add(e) {
                redundant.push(e);
            }
        }
        if best.as_ref().is_none_or(|b| basis.rank() > b.0.rank()) {
            best = Some((basis, redundant));
        }
    }
    best
}

/// Generic rank of the rigidity matrix of `edges` on n nodes in dimension d.
pub fn generic_rank(n: usize, d: usize, edges: &[[usize; 2]]) -> usize {
    generic_basis(n, d, edges, &Deadline::never()).map_or(0, |(basis, _)| basis.rank())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn field_arithmetic_inverts() {
        for a in [1, 2, 12345, P - 1, 1 << 60] {
            assert_eq!(mul(a, inv(a)), 1);
            assert_eq!(add(sub(a, 7), 7), a);
        }
    }
}
