//! How crowded a set of points is at a radius, in O(n) and without building
//! the pairs: an upper bound on the pairs within the radius, and the largest
//! number of points in a strip of that width (the separator a sparse
//! factorisation of a proximity-coupled system cannot avoid). The cost model
//! ([`crate::cost`]) sizes pair rows, proximity graphs and fill from these.

use std::ops::ControlFlow;

use super::cells::{self, Cell};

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
    /// Points in the fullest strip (a slab in 3-D) of width `radius`, along
    /// the better axis.
    pub strip: f64,
}

/// Up to three coordinates of a point, the third divided by `vertical`
/// (absent ones are 0, so planar points lie in one layer).
fn coords<P: AsRef<[f64]>>(p: &P, vertical: f64) -> [f64; 3] {
    let p = p.as_ref();
    let at = |k: usize| p.get(k).copied().unwrap_or(0.0);
    [at(0), at(1), at(2) / vertical]
}

fn near(a: [f64; 3], b: [f64; 3], r2: f64) -> bool {
    (a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2) + (a[2] - b[2]).powi(2) <= r2
}

/// Points in the fullest slab of one cell's width, along the better axis.
fn fullest_slab(cells: &[Cell]) -> f64 {
    (0..3)
        .map(|axis| {
            let mut v: Vec<i64> = cells.iter().map(|c| c[axis]).collect();
            v.sort_unstable();
            v.chunk_by(|a, b| a == b)
                .map(<[i64]>::len)
                .max()
                .unwrap_or(0) as f64
        })
        .fold(f64::INFINITY, f64::min)
        .min(cells.len() as f64)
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

    /// The crowding of `points` (up to three coordinates, Euclidean) at
    /// `radius`; an infinite or non-positive radius, or non-finite
    /// coordinates, count as "every pair".
    pub fn of<P: AsRef<[f64]>>(points: &[P], radius: f64) -> Self {
        Self::of_scaled(points, radius, 1.0)
    }

    /// As [`Crowding::of`] in the metric where the third coordinate counts
    /// `1 / vertical` as much (a filter's `vertical_scale`: agents stacked
    /// closer than they stand side by side); an infinite `vertical` counts
    /// the top view, an upper bound for every scale.
    pub fn of_scaled<P: AsRef<[f64]>>(points: &[P], radius: f64, vertical: f64) -> Self {
        let n = points.len();
        if !(radius.is_finite() && radius > 0.0 && vertical > 0.0) {
            return Self::all(n);
        }
        let mut xs = Vec::with_capacity(n);
        let mut keys = Vec::with_capacity(n);
        for p in points {
            let x = coords(p, vertical);
            let Some(c) = cells::of(&x, radius) else {
                return Self::all(n);
            };
            xs.push(x);
            keys.push(c);
        }
        let dim = points.first().map_or(2, |p| p.as_ref().len());
        let strip = fullest_slab(&keys);
        let pairs = if n <= SMALL {
            Self::all_pairs(&xs, radius)
        } else {
            Self::by_cells(&xs, &keys, dim, radius)
        };
        Self {
            n,
            pairs: pairs.min(Self::all(n).pairs),
            strip,
        }
    }

    /// A small team, pair by pair: hashing cells costs more than the pairs
    /// (a control step at n = 10 spent 5 % of its server time in SipHash).
    fn all_pairs(xs: &[[f64; 3]], radius: f64) -> f64 {
        let r2 = radius * radius;
        let mut pairs = 0usize;
        for (i, &a) in xs.iter().enumerate() {
            pairs += xs[i + 1..].iter().filter(|&&b| near(a, b, r2)).count();
        }
        pairs as f64
    }

    fn by_cells(xs: &[[f64; 3]], keys: &[Cell], dim: usize, radius: f64) -> f64 {
        let mut bound = 0.0;
        let _ = cells::neighbouring::<()>(keys, dim, |a, b, same| {
            let k = a.len() as f64;
            bound += if same {
                k * (k - 1.0) / 2.0
            } else {
                k * b.len() as f64
            };
            ControlFlow::Continue(())
        });
        if bound > EXACT_BELOW {
            return bound;
        }
        let r2 = radius * radius;
        let mut exact = 0usize;
        let _ = cells::neighbouring::<()>(keys, dim, |a, b, same| {
            for (k, &i) in a.iter().enumerate() {
                let rest = if same { &a[k + 1..] } else { b };
                exact += rest.iter().filter(|&&j| near(xs[i], xs[j], r2)).count();
            }
            ControlFlow::Continue(())
        });
        exact as f64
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
            let xs: Vec<[f64; 3]> = pts.iter().map(|p| coords(p, 1.0)).collect();
            let keys: Vec<[i64; 3]> = xs
                .iter()
                .map(|x| x.map(|v| (v / r).floor() as i64))
                .collect();
            assert_eq!(
                Crowding::all_pairs(&xs, r),
                Crowding::by_cells(&xs, &keys, 3, r),
                "case {case}"
            );
        }
    }

    #[test]
    fn in_space_the_pairs_are_the_brute_force_count_in_the_scaled_metric() {
        let mut s = 3u64;
        let mut rnd = || {
            s = s
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (s >> 11) as f64 / (1u64 << 53) as f64
        };
        let pts: Vec<[f64; 3]> = (0..600)
            .map(|_| [6.0 * rnd(), 6.0 * rnd(), 6.0 * rnd()])
            .collect();
        for (r, c) in [(0.5, 1.0), (1.0, 1.0), (0.7, 2.5)] {
            let mut brute = 0.0;
            for (i, a) in pts.iter().enumerate() {
                for b in &pts[i + 1..] {
                    let dz = (a[2] - b[2]) / c;
                    if (a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2) + dz * dz <= r * r {
                        brute += 1.0;
                    }
                }
            }
            assert_eq!(Crowding::of_scaled(&pts, r, c).pairs, brute, "r={r} c={c}");
        }
        // An infinite scale is the top view: the planar count of the shadows.
        let shadows: Vec<[f64; 2]> = pts.iter().map(|p| [p[0], p[1]]).collect();
        assert_eq!(
            Crowding::of_scaled(&pts, 0.5, f64::INFINITY),
            Crowding::of(&shadows, 0.5)
        );
        // A column 0.25 m apart: the next point is within 0.3; with c = 4
        // the gaps count 0.0625 m and the next four are.
        let column: Vec<[f64; 3]> = (0..40).map(|k| [0.0, 0.0, 0.25 * k as f64]).collect();
        assert_eq!(Crowding::of(&column, 0.3).pairs, 39.0);
        assert_eq!(
            Crowding::of_scaled(&column, 0.3, 4.0).pairs,
            39.0 + 38.0 + 37.0 + 36.0
        );
        // A slab across the column holds one or two of its points.
        assert!(Crowding::of(&column, 0.3).strip <= 2.0);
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
