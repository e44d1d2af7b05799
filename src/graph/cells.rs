//! A uniform grid of cubic cells of one side over points in the plane or in
//! space: each point's cell, and the neighbouring cells to visit so that
//! every pair of points closer than the side is seen exactly once (the
//! cell's own points, and the 4 planar or 13 spatial cells "after" it).
//!
//! The buckets are a dense cell list over the points' bounding box when it
//! has at most [`DENSE_CELLS_PER_POINT`] cells a point (points sorted by
//! cell, neighbours found by index: a fleet's lookups stay in cache), and a
//! hash map of the occupied cells otherwise (a few far-flung points).

use std::collections::HashMap;
use std::ops::ControlFlow;

/// A cell: floor(x / side) per coordinate, 0 past the points' dimension.
pub type Cell = [i64; 3];

/// The 13 lexicographically positive offsets of a cell's 26 neighbours.
const FORWARD: [Cell; 13] = {
    let mut out = [[0; 3]; 13];
    let mut k = 0;
    let mut i = 0;
    while i < 27 {
        let d = [i / 9 - 1, (i / 3) % 3 - 1, i % 3 - 1];
        if d[0] > 0 || (d[0] == 0 && (d[1] > 0 || (d[1] == 0 && d[2] > 0))) {
            out[k] = d;
            k += 1;
        }
        i += 1;
    }
    out
};

/// The forward offsets for points of `dim` coordinates (planar points
/// share one layer, so only the offsets within it can hold any).
pub fn forward(dim: usize) -> impl Iterator<Item = Cell> {
    FORWARD.into_iter().filter(move |d| dim >= 3 || d[2] == 0)
}

/// The cell at `d` from `c` (wrapping: a far cell's neighbours are far).
pub fn beside(c: Cell, d: Cell) -> Cell {
    [
        c[0].wrapping_add(d[0]),
        c[1].wrapping_add(d[1]),
        c[2].wrapping_add(d[2]),
    ]
}

/// The cell of `x` (up to three coordinates) for cells of `side`; None when
/// a coordinate is too far out for an integer cell (non-finite included).
pub fn of(x: &[f64], side: f64) -> Option<Cell> {
    let mut c = [0; 3];
    for (k, v) in x.iter().take(3).enumerate() {
        let f = (v / side).floor();
        // NaN fails the comparison too.
        if f.is_nan() || f.abs() >= 1e15 {
            return None;
        }
        c[k] = f as i64;
    }
    Some(c)
}

/// Most cells a point the dense cell list may take (4 bytes each).
pub const DENSE_CELLS_PER_POINT: u64 = 8;

/// Visits every pair of buckets (a, b) of points in the same (`a == b`,
/// passed once as `same`) or neighbouring cells, each unordered pair of
/// cells once, until `visit` breaks. `keys[i]` is point i's cell; points of
/// `dim` coordinates.
pub fn neighbouring<B>(
    keys: &[Cell],
    dim: usize,
    mut visit: impl FnMut(&[usize], &[usize], bool) -> ControlFlow<B>,
) -> ControlFlow<B> {
    let Some((&first, _)) = keys.split_first() else {
        return ControlFlow::Continue(());
    };
    let (mut lo, mut hi) = (first, first);
    for c in keys {
        for k in 0..3 {
            lo[k] = lo[k].min(c[k]);
            hi[k] = hi[k].max(c[k]);
        }
    }
    let ext: Vec<u64> = (0..3)
        .map(|k| (hi[k] as i128 - lo[k] as i128 + 1).min(u64::MAX as i128) as u64)
        .collect();
    let cells = ext
        .iter()
        .try_fold(1u64, |acc, &e| acc.checked_mul(e))
        .filter(|&c| c <= DENSE_CELLS_PER_POINT * keys.len() as u64 + 64);
    match cells {
        Some(cells) => dense(
            keys,
            dim,
            lo,
            [ext[0], ext[1], ext[2]],
            cells as usize,
            visit,
        ),
        None => {
            let mut buckets: HashMap<Cell, Vec<usize>> = HashMap::new();
            for (i, &c) in keys.iter().enumerate() {
                buckets.entry(c).or_default().push(i);
            }
            for (&c, a) in &buckets {
                visit(a, a, true)?;
                for d in forward(dim) {
                    if let Some(b) = buckets.get(&beside(c, d)) {
                        visit(a, b, false)?;
                    }
                }
            }
            ControlFlow::Continue(())
        }
    }
}

/// The dense cell list: a counting sort of the points by cell index.
fn dense<B>(
    keys: &[Cell],
    dim: usize,
    lo: Cell,
    ext: [u64; 3],
    cells: usize,
    mut visit: impl FnMut(&[usize], &[usize], bool) -> ControlFlow<B>,
) -> ControlFlow<B> {
    let at = |c: [i64; 3]| -> usize {
        let r = |k: usize| (c[k] - lo[k]) as usize;
        (r(0) * ext[1] as usize + r(1)) * ext[2] as usize + r(2)
    };
    let mut start = vec![0u32; cells + 1];
    for &c in keys {
        start[at(c) + 1] += 1;
    }
    for k in 0..cells {
        start[k + 1] += start[k];
    }
    let mut fill = start.clone();
    let mut order = vec![0usize; keys.len()];
    for (i, &c) in keys.iter().enumerate() {
        let slot = &mut fill[at(c)];
        order[*slot as usize] = i;
        *slot += 1;
    }
    let bucket = |k: usize| &order[start[k] as usize..start[k + 1] as usize];
    let inside = |c: Cell| (0..3).all(|k| c[k] >= lo[k] && ((c[k] - lo[k]) as u64) < ext[k]);
    for k in 0..cells {
        let a = bucket(k);
        let Some(&i) = a.first() else { continue };
        visit(a, a, true)?;
        let c = keys[i];
        for d in forward(dim) {
            let n = beside(c, d);
            if inside(n) {
                let b = bucket(at(n));
                if !b.is_empty() {
                    visit(a, b, false)?;
                }
            }
        }
    }
    ControlFlow::Continue(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_forward_cells_and_their_mirrors_are_the_26_neighbours() {
        let mut all: Vec<Cell> = forward(3)
            .chain(forward(3).map(|d| d.map(|v| -v)))
            .collect();
        all.sort_unstable();
        all.dedup();
        assert_eq!(all.len(), 26);
        assert!(!all.contains(&[0, 0, 0]));
        let planar: Vec<Cell> = forward(2).collect();
        assert_eq!(planar.len(), 4);
        assert!(planar.iter().all(|d| d[2] == 0));
    }

    /// Both bucketings visit the same pairs of points: a compact cloud takes
    /// the dense list, the same cloud with one far point the hash map.
    #[test]
    fn the_dense_list_and_the_hash_map_visit_the_same_pairs() {
        let mut s = 9u64;
        let mut rnd = || {
            s = s
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            ((s >> 11) % 12) as i64
        };
        for dim in [2, 3] {
            let mut keys: Vec<Cell> = (0..300)
                .map(|_| [rnd(), rnd(), if dim == 3 { rnd() } else { 0 }])
                .collect();
            let pairs = |keys: &[Cell]| {
                let mut out = Vec::new();
                let _ = neighbouring::<()>(keys, dim, |a, b, same| {
                    for (k, &i) in a.iter().enumerate() {
                        let rest = if same { &a[k + 1..] } else { b };
                        out.extend(rest.iter().map(|&j| (i.min(j), i.max(j))));
                    }
                    ControlFlow::Continue(())
                });
                out.sort_unstable();
                out
            };
            let near = pairs(&keys);
            // Brute force: cells at most one apart in every coordinate.
            let mut brute = Vec::new();
            for i in 0..keys.len() {
                for j in i + 1..keys.len() {
                    if (0..3).all(|k| (keys[i][k] - keys[j][k]).abs() <= 1) {
                        brute.push((i, j));
                    }
                }
            }
            assert_eq!(near, brute, "dense, dim {dim}");
            keys.push([1 << 40, 0, 0]);
            assert_eq!(pairs(&keys), brute, "hashed, dim {dim}");
        }
    }
}
