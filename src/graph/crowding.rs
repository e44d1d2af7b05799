//! How crowded a set of points is at a radius, in O(n) and without building
//! the pairs: an upper bound on the pairs within the radius, and the largest
//! number of points in a strip of that width (the separator a sparse
//! factorisation of a proximity-coupled system cannot avoid). The cost model
//! ([`crate::cost`]) sizes pair rows, proximity graphs and fill from these.

use std::collections::HashMap;

/// Up to this many candidate pairs (the cell bound) are checked one by
/// one for the exact count; above it the bound stands (such requests are
/// far over any budget anyway).
pub const EXACT_BELOW: f64 = 2e7;

/// Up to this many points the pairs are counted one by one.
const SMALL: usize = 32;

/// Crowding of points at one radius.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Crowding {
    /// Points counted.
    pub n: usize,
    /// The number of pairs within the radius: exact when the pairs in the
    /// same or neighbouring cells of side `radius` number at most
    /// [`EXACT_BELOW`], else that upper bound.
    pub pairs: f64,
    /// Points in the fullest strip of width `radius`, along the better axis.
    pub strip: f64,
}

impl Crowding {
    /// Every pair: the radius does not prune.
    pub fn all(n: usize) -> Self {
        let m = n as f64;
        Self {
            n,
            pairs: m * (m - 1.0).max(0.0) / 2.0,
            strip: m,
        }
    }

    /// The crowding of `points` (their first two coordinates) at `radius`;
    /// an infinite or non-positive radius, or non-finite coordinates, count
    /// as "every pair".
    pub fn of<P: AsRef<[f64]>>(points: &[P], radius: f64) -> Self {
        // The count uses the first two coordinates: in 3-D it counts the
        // pairs of the top view, an upper bound.
        let n = points.len();
        if !(radius.is_finite() && radius > 0.0) {
            return Self::all(n);
        }
        if n <= SMALL {
            return Self::of_all_pairs(points, radius);
        }
        Self::of_cells(points, radius)
    }

    /// A small team, pair by pair: hashing cells costs more than the pairs
    /// (a control step at n = 10 spent 5 % of its server time in SipHash).
    fn of_all_pairs<P: AsRef<[f64]>>(points: &[P], radius: f64) -> Self {
        let n = points.len();
        let xy = |p: &P| {
            let p = p.as_ref();
            (
                p.first().copied().unwrap_or(0.0),
                p.get(1).copied().unwrap_or(0.0),
            )
        };
        let (mut cols, mut rows) = (Vec::with_capacity(n), Vec::with_capacity(n));
        for p in points {
            let (x, y) = xy(p);
            let (cx, cy) = ((x / radius).floor(), (y / radius).floor());
            if !(cx.abs() < 1e15 && cy.abs() < 1e15) {
                return Self::all(n);
            }
            cols.push(cx as i64);
            rows.push(cy as i64);
        }
        let r2 = radius * radius;
        let mut pairs = 0usize;
        for i in 0..n {
            let (xi, yi) = xy(&points[i]);
            pairs += points[i + 1..]
                .iter()
                .filter(|q| {
                    let (xj, yj) = xy(q);
                    (xi - xj).powi(2) + (yi - yj).powi(2) <= r2
                })
                .count();
        }
        let fullest = |mut v: Vec<i64>| -> f64 {
            v.sort_unstable();
            v.chunk_by(|a, b| a == b)
                .map(<[i64]>::len)
                .max()
                .unwrap_or(0) as f64
        };
        Self {
            n,
            pairs: pairs as f64,
            strip: fullest(cols).min(fullest(rows)),
        }
    }

    fn of_cells<P: AsRef<[f64]>>(points: &[P], radius: f64) -> Self {
        let n = points.len();
        let cell = |x: f64| (x / radius).floor();
        let xy = |p: &P| {
            let p = p.as_ref();
            (
                p.first().copied().unwrap_or(0.0),
                p.get(1).copied().unwrap_or(0.0),
            )
        };
        let mut cells: HashMap<(i64, i64), Vec<usize>> = HashMap::new();
        let (mut cols, mut rows): (HashMap<i64, f64>, HashMap<i64, f64>) = Default::default();
        for (i, p) in points.iter().enumerate() {
            let (x, y) = xy(p);
            let (cx, cy) = (cell(x), cell(y));
            if !(cx.abs() < 1e15 && cy.abs() < 1e15) {
                return Self::all(n);
            }
            let (cx, cy) = (cx as i64, cy as i64);
            cells.entry((cx, cy)).or_default().push(i);
            *cols.entry(cx).or_default() += 1.0;
            *rows.entry(cy).or_default() += 1.0;
        }
        // Each unordered pair of neighbouring cells once.
        const FORWARD: [(i64, i64); 4] = [(1, -1), (1, 0), (1, 1), (0, 1)];
        let mut bound = 0.0;
        for (&(cx, cy), a) in &cells {
            let c = a.len() as f64;
            bound += c * (c - 1.0) / 2.0;
            for (dx, dy) in FORWARD {
                if let Some(b) = cells.get(&(cx + dx, cy + dy)) {
                    bound += c * b.len() as f64;
                }
            }
        }
        let pairs = if bound <= EXACT_BELOW {
            let r2 = radius * radius;
            let near = |i: usize, j: usize| {
                let ((xi, yi), (xj, yj)) = (xy(&points[i]), xy(&points[j]));
                (xi - xj).powi(2) + (yi - yj).powi(2) <= r2
            };
            let mut exact = 0usize;
            for (&(cx, cy), a) in &cells {
                for (k, &i) in a.iter().enumerate() {
                    exact += a[k + 1..].iter().filter(|&&j| near(i, j)).count();
                }
                for (dx, dy) in FORWARD {
                    if let Some(b) = cells.get(&(cx + dx, cy + dy)) {
                        for &i in a {
                            exact += b.iter().filter(|&&j| near(i, j)).count();
                        }
                    }
                }
            }
            exact as f64
        } else {
            bound
        };
        let fullest = |m: &HashMap<i64, f64>| m.values().copied().fold(0.0, f64::max);
        Self {
            n,
            pairs: pairs.min(Self::all(n).pairs),
            strip: fullest(&cols).min(fullest(&rows)),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn small_teams_count_as_the_cells_do() {
        use rand::{Rng, SeedableRng};
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(5);
        for case in 0..200 {
            let n = rng.random_range(0..=SMALL);
            let d = 2 + case % 2;
            let pts: Vec<Vec<f64>> = (0..n)
                .map(|_| (0..d).map(|_| rng.random_range(-2.0..2.0)).collect())
                .collect();
            let r = rng.random_range(0.05..1.5);
            assert_eq!(
                Crowding::of_all_pairs(&pts, r),
                Crowding::of_cells(&pts, r),
                "case {case}"
            );
        }
    }

    /// Brute force: the pairs within `r`.
    fn within(points: &[[f64; 2]], r: f64) -> f64 {
        let mut k = 0.0;
        for (i, a) in points.iter().enumerate() {
            for b in &points[i + 1..] {
                if (a[0] - b[0]).hypot(a[1] - b[1]) <= r {
                    k += 1.0;
                }
            }
        }
        k
    }

    #[test]
    fn the_pair_count_is_the_brute_force_count() {
        let mut s = 1u64;
        let mut rnd = || {
            s = s
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (s >> 11) as f64 / (1u64 << 53) as f64
        };
        let pts: Vec<[f64; 2]> = (0..400).map(|_| [10.0 * rnd(), 10.0 * rnd()]).collect();
        for r in [0.3, 1.0, 2.5] {
            let c = Crowding::of(&pts, r);
            assert_eq!(c.pairs, within(&pts, r), "r={r}");
        }
        let tight: Vec<[f64; 2]> = (0..10).map(|i| [0.01 * i as f64, 0.0]).collect();
        assert_eq!(Crowding::of(&tight, 1.0).pairs, 45.0);
        assert_eq!(Crowding::of(&tight, 1.0).strip, 10.0);
        assert_eq!(Crowding::of(&tight, f64::INFINITY), Crowding::all(10));
    }

    #[test]
    fn a_line_of_points_has_a_thin_strip_across_it() {
        // 100 points 1 m apart on the x axis: strips of width 1 across the
        // line hold one point (two at a cell boundary), along it all 100.
        let line: Vec<[f64; 2]> = (0..100).map(|i| [i as f64 + 0.5, 0.5]).collect();
        assert_eq!(Crowding::of(&line, 1.0).strip, 1.0);
    }
}
