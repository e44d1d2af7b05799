//! Random placement of a team in a box with a smallest separation: random
//! sequential addition (uniform draws, each kept when it is at least the
//! separation from every agent placed so far).
//!
//! Its cost is bounded by construction, because it runs while a request is
//! being priced: at most [`DRAWS_PER_AGENT`] draws per agent, and each draw
//! is checked against the agents in the neighbouring cells of a grid whose
//! cells are as wide as the separation (a cell holds at most a handful of
//! agents that far apart), so the whole placement is O(n) work and memory.
//! A team denser than random sequential addition can ever pack is refused
//! before the first draw.

use std::collections::HashMap;

use crate::control::{norm, sub, P3};

/// Draws per agent before the placement gives up.
pub const DRAWS_PER_AGENT: usize = 1000;

/// The saturation coverage of random sequential addition of equal balls in
/// 1, 2 and 3 dimensions (Rényi's 0.7476; Feder's 0.5472; Torquato et al.'s
/// 0.3841): the fraction of space the balls of diameter `min_separation`
/// cover when no further ball fits, which no run of the method exceeds
/// beyond finite-size noise. A 5 % margin is that noise's allowance.
const SATURATION: [f64; 3] = [0.7476, 0.5472, 0.3841];
const MARGIN: f64 = 1.05;

/// Why a team could not be placed.
#[derive(Debug, Clone, PartialEq)]
pub enum Unplaceable {
    /// The balls would cover more of the (padded) box than the method can fill.
    TooDense {
        /// The fraction the team's balls would cover.
        coverage: f64,
        /// The method's saturation coverage in this many dimensions.
        limit: f64,
    },
    /// The draws ran out.
    DrawsExhausted,
}

/// `n` points uniform in `[min, max]` (the first `dim` coordinates; the
/// rest 0), each `draw` giving one point, pairwise at least `sep` apart.
pub fn place(
    n: usize,
    min: P3,
    max: P3,
    dim: usize,
    sep: f64,
    mut draw: impl FnMut() -> P3,
) -> Result<Vec<P3>, Unplaceable> {
    if sep > 0.0 && n > 1 {
        check_density(n, min, max, dim, sep)?;
    }
    let mut pts: Vec<P3> = Vec::with_capacity(n);
    let mut grid: HashMap<[i64; 3], Vec<usize>> = HashMap::new();
    let cell = |p: &P3| -> [i64; 3] {
        std::array::from_fn(|k| {
            if k < dim && sep > 0.0 {
                ((p[k] - min[k]) / sep).floor() as i64
            } else {
                0
            }
        })
    };
    let mut draws = 0usize;
    while pts.len() < n {
        draws += 1;
        if draws > DRAWS_PER_AGENT * n.max(1) {
            return Err(Unplaceable::DrawsExhausted);
        }
        let p = draw();
        let c = cell(&p);
        let clear = sep <= 0.0
            || neighbours(c, dim).all(|nc| {
                grid.get(&nc)
                    .is_none_or(|ids| ids.iter().all(|&i| norm(sub(p, pts[i])) >= sep))
            });
        if clear {
            grid.entry(c).or_default().push(pts.len());
            pts.push(p);
        }
    }
    Ok(pts)
}

/// The cells within one of `c` in the first `dim` axes.
fn neighbours(c: [i64; 3], dim: usize) -> impl Iterator<Item = [i64; 3]> {
    let span = move |k: usize| if k < dim { -1..=1 } else { 0..=0 };
    span(0).flat_map(move |a| {
        span(1).flat_map(move |b| span(2).map(move |d| [c[0] + a, c[1] + b, c[2] + d]))
    })
}

/// Refuses a team whose balls of diameter `sep` would cover more of the box
/// padded by `sep` (where every ball lies) than the method can fill.
fn check_density(n: usize, min: P3, max: P3, dim: usize, sep: f64) -> Result<(), Unplaceable> {
    let spread: Vec<f64> = (0..dim.min(3))
        .map(|k| max[k] - min[k])
        .filter(|&e| e > 0.0)
        .collect();
    let d = spread.len();
    if d == 0 {
        // Every draw is the same point.
        return Err(Unplaceable::TooDense {
            coverage: f64::INFINITY,
            limit: 0.0,
        });
    }
    let r = sep / 2.0;
    let ball = match d {
        1 => 2.0 * r,
        2 => std::f64::consts::PI * r * r,
        _ => 4.0 / 3.0 * std::f64::consts::PI * r * r * r,
    };
    let volume: f64 = spread.iter().map(|e| e + sep).product();
    let coverage = n as f64 * ball / volume;
    let limit = SATURATION[d - 1];
    if coverage > limit * MARGIN {
        return Err(Unplaceable::TooDense { coverage, limit });
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{Rng, SeedableRng};

    fn uniform(seed: u64, side: f64) -> impl FnMut() -> P3 {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
        move || {
            [
                rng.random_range(0.0..=side),
                rng.random_range(0.0..=side),
                0.0,
            ]
        }
    }

    #[test]
    fn every_pair_is_at_least_the_separation_apart() {
        let pts = place(400, [0.0; 3], [10.0, 10.0, 0.0], 2, 0.3, uniform(7, 10.0)).unwrap();
        assert_eq!(pts.len(), 400);
        for i in 0..pts.len() {
            for j in 0..i {
                assert!(norm(sub(pts[i], pts[j])) >= 0.3, "{i} {j}");
            }
        }
    }

    #[test]
    fn the_grid_keeps_exactly_what_the_all_pairs_test_keeps() {
        // The same draws through an all-pairs check: the grid only skips
        // pairs farther apart than one cell, which can never be too close.
        let (n, sep) = (300, 0.35);
        let got = place(n, [0.0; 3], [8.0, 8.0, 0.0], 2, sep, uniform(3, 8.0)).unwrap();
        let mut draw = uniform(3, 8.0);
        let mut want: Vec<P3> = Vec::new();
        while want.len() < n {
            let p = draw();
            if want.iter().all(|&q| norm(sub(p, q)) >= sep) {
                want.push(p);
            }
        }
        assert_eq!(got, want);
    }

    #[test]
    fn a_team_denser_than_saturation_is_refused_before_any_draw() {
        // 5000 discs of diameter 0.0125 cover 61 % of the padded unit
        // square, beyond the 54.7 % at which no further disc fits.
        let mut draws = 0;
        let r = place(5000, [0.0; 3], [1.0, 1.0, 0.0], 2, 0.0125, || {
            draws += 1;
            [0.5; 3]
        });
        match r {
            Err(Unplaceable::TooDense { coverage, limit }) => {
                let want = 5000.0 * std::f64::consts::PI * 0.00625f64.powi(2) / 1.0125f64.powi(2);
                assert!(
                    (coverage - want).abs() < 1e-12 && limit == 0.5472,
                    "{coverage}"
                );
            }
            other => panic!("{other:?}"),
        }
        assert_eq!(draws, 0);
    }

    #[test]
    fn three_dimensional_teams_keep_the_separation_across_layers() {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(11);
        let draw = || -> P3 { std::array::from_fn(|_| rng.random_range(0.0..=3.0)) };
        let pts = place(300, [0.0; 3], [3.0; 3], 3, 0.3, draw).unwrap();
        for i in 0..pts.len() {
            for j in 0..i {
                assert!(norm(sub(pts[i], pts[j])) >= 0.3, "{i} {j}");
            }
        }
    }

    #[test]
    fn coverage_is_the_balls_volume_over_the_padded_box_in_each_dimension() {
        let dense = |n, max: P3, dim, sep| match check_density(n, [0.0; 3], max, dim, sep) {
            Err(Unplaceable::TooDense { coverage, limit }) => (coverage, limit),
            other => panic!("{other:?}"),
        };
        // A segment of 10 with 10 points 0.9 apart: 9 / 10.9 of it, past
        // Renyi's 0.7476 (a 3-D box flat in two axes is a segment).
        let (c, l) = dense(10, [10.0, 0.0, 0.0], 3, 0.9);
        assert!((c - 9.0 / 10.9).abs() < 1e-12 && l == 0.7476, "{c} {l}");
        // A cube of side 2 with 100 balls of diameter 0.4: 100 (pi/6) 0.4^3
        // over 2.4^3 = 0.2424, below 3-D saturation; 200 are above it.
        assert!(check_density(100, [0.0; 3], [2.0; 3], 3, 0.4).is_ok());
        let (c, l) = dense(200, [2.0; 3], 3, 0.4);
        let want = 200.0 * std::f64::consts::PI / 6.0 * 0.064 / 2.4f64.powi(3);
        assert!((c - want).abs() < 1e-12 && l == 0.3841, "{c} {l}");
        // A box that is a point holds one agent, never two.
        assert!(matches!(
            check_density(2, [1.0; 3], [1.0; 3], 2, 0.1),
            Err(Unplaceable::TooDense { .. })
        ));
    }

    #[test]
    fn draws_are_bounded_when_the_box_cannot_hold_the_team() {
        // Sparse enough to pass the density check, but every draw lands on
        // one of two points.
        let mut draws = 0;
        let mut flip = false;
        let r = place(3, [0.0; 3], [100.0, 100.0, 0.0], 2, 1.0, || {
            draws += 1;
            flip = !flip;
            [if flip { 0.0 } else { 50.0 }, 0.0, 0.0]
        });
        assert_eq!(r, Err(Unplaceable::DrawsExhausted));
        assert_eq!(draws, 3 * DRAWS_PER_AGENT);
    }
}
