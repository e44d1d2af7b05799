//! Standard graph families and proximity (disk) graphs from positions.

use super::cells;
use super::Graph;
use crate::validate::Invalids;

/// Complete graph K_n.
pub fn complete(n: usize) -> Graph {
    let edges: Vec<_> = (0..n)
        .flat_map(|i| (i + 1..n).map(move |j| [i, j]))
        .collect();
    unit(n, edges, false)
}

/// Path 0 - 1 - ... - (n-1).
pub fn path(n: usize) -> Graph {
    unit(n, (1..n).map(|i| [i - 1, i]).collect(), false)
}

/// Cycle 0 - 1 - ... - (n-1) - 0 (needs n >= 3 to be a simple graph).
pub fn cycle(n: usize) -> Graph {
    assert!(n >= 3, "a simple cycle needs at least 3 nodes");
    let mut edges: Vec<_> = (1..n).map(|i| [i - 1, i]).collect();
    edges.push([n - 1, 0]);
    unit(n, edges, false)
}

/// Star with centre 0 and `n - 1` leaves.
pub fn star(n: usize) -> Graph {
    unit(n, (1..n).map(|i| [0, i]).collect(), false)
}

/// Cyclic pursuit: agent i pursues agent i + 1 (mod n), edges `[i, i+1]`.
pub fn directed_cycle(n: usize) -> Graph {
    assert!(n >= 2, "cyclic pursuit needs at least 2 agents");
    unit(n, (0..n).map(|i| [i, (i + 1) % n]).collect(), true)
}

fn unit(n: usize, edges: Vec<[usize; 2]>, directed: bool) -> Graph {
    assert!(n > 0, "a graph needs at least one node");
    let m = edges.len();
    Graph::from_parts_unchecked(n, edges, vec![1.0; m], directed)
}

/// How a proximity graph weighs a link of length d within range R.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum ProximityWeight {
    /// a(d) = 1 for d <= R.
    #[default]
    Constant,
    /// a(d) = exp((R^2 - d^2)^2 / sigma) - 1 with sigma = R^4 / ln 2: a(0) = 1,
    /// a(R) = 0, and a is C^1 at R, so lambda_2 is differentiable in positions
    /// when links enter or leave the range.
    Smooth,
}

impl ProximityWeight {
    /// Weight of a link with squared length `d2` in range `r` (0 outside).
    pub fn weight(self, d2: f64, r: f64) -> f64 {
        let r2 = r * r;
        if d2 > r2 {
            return 0.0;
        }
        match self {
            Self::Constant => 1.0,
            Self::Smooth => {
                let sigma = r2 * r2 / std::f64::consts::LN_2;
                ((r2 - d2).powi(2) / sigma).exp_m1()
            }
        }
    }

    /// d a / d (d^2): the chain rule then gives d a / d x_i = 2 (x_i - x_j) times this.
    pub fn dweight_dd2(self, d2: f64, r: f64) -> f64 {
        let r2 = r * r;
        if d2 > r2 {
            return 0.0;
        }
        match self {
            Self::Constant => 0.0,
            Self::Smooth => {
                let sigma = r2 * r2 / std::f64::consts::LN_2;
                let e = ((r2 - d2).powi(2) / sigma).exp();
                -2.0 * (r2 - d2) / sigma * e
            }
        }
    }
}

/// Disk graph: nodes i < j are linked when ||p_i - p_j|| <= radius and the
/// weight is positive (the smooth weight vanishes at exactly R, so such a
/// pair is not a link). Positions may have any dimension d >= 1, all equal.
///
/// Pairs are found with a uniform grid of cell size R, so the cost is
/// O(n + number of links) for spread-out points, not O(n^2).
/// Fails (pointer `/positions`) when the graph would exceed `max_edges`.
pub fn proximity(
    positions: &[Vec<f64>],
    radius: f64,
    weight: ProximityWeight,
    max_edges: usize,
) -> Result<Graph, Invalids> {
    let n = positions.len();
    if n == 0 {
        return Err(Invalids::one("/positions", "needs at least one position"));
    }
    if !(radius.is_finite() && radius > 0.0) {
        return Err(Invalids::one(
            "/radius",
            format!("must be positive and finite, got {radius}"),
        ));
    }
    let pairs = grid_pairs(positions, radius, max_edges)?;
    let mut edges = Vec::with_capacity(pairs.len());
    let mut weights = Vec::with_capacity(pairs.len());
    for (i, j, d2) in pairs {
        let w = weight.weight(d2, radius);
        if w > 0.0 {
            edges.push([i, j]);
            weights.push(w);
        }
    }
    Ok(Graph::from_parts_unchecked(n, edges, weights, false))
}

/// The largest connected component of a random geometric graph: `n` points
/// uniform in the unit square (seeded ChaCha8, reproducible), linked within
/// the radius that gives about `avg_degree` neighbours, relabelled 0.. in
/// order. The benchmark and test workload for spectra.
pub fn random_geometric(n: usize, avg_degree: f64, seed: u64) -> (Vec<Vec<f64>>, Graph) {
    use rand::{Rng, SeedableRng};
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
    let pts: Vec<Vec<f64>> = (0..n)
        .map(|_| vec![rng.random::<f64>(), rng.random::<f64>()])
        .collect();
    let r = (avg_degree / (std::f64::consts::PI * n as f64)).sqrt();
    let g = proximity(&pts, r, ProximityWeight::Constant, usize::MAX)
        .expect("positions are finite and the radius positive");
    let (labels, c) = super::components::components(&g);
    let mut size = vec![0usize; c];
    labels.iter().for_each(|&l| size[l] += 1);
    let big = (0..c)
        .max_by_key(|&l| (size[l], usize::MAX - l))
        .unwrap_or(0);
    let mut new = vec![usize::MAX; n];
    let mut kept = Vec::new();
    for v in 0..n {
        if labels[v] == big {
            new[v] = kept.len();
            kept.push(pts[v].clone());
        }
    }
    let edges: Vec<_> = g
        .edges()
        .iter()
        .filter(|&&[i, _]| labels[i] == big)
        .map(|&[i, j]| [new[i], new[j]])
        .collect();
    let m = edges.len();
    let sub = Graph::from_parts_unchecked(kept.len(), edges, vec![1.0; m], false);
    (kept, sub)
}

/// Up to this many points [`grid_pairs`] checks every pair: hashing cells
/// costs more than the pairs (5 % of a 10-agent control step's server time).
const SMALL_TEAM: usize = 32;

fn too_many(max_pairs: usize) -> Invalids {
    Invalids::one(
        "/positions",
        format!("the proximity graph has more than {max_pairs} links (the edge limit): reduce the radius"),
    )
}

/// [`grid_pairs`] pair by pair, already in (i, j) order.
fn all_pairs(
    positions: &[Vec<f64>],
    radius: f64,
    max_pairs: usize,
) -> Result<Vec<(usize, usize, f64)>, Invalids> {
    let r2 = radius * radius;
    let mut out = Vec::new();
    for (i, p) in positions.iter().enumerate() {
        for (j, q) in positions.iter().enumerate().skip(i + 1) {
            let d2: f64 = p.iter().zip(q).map(|(a, b)| (a - b) * (a - b)).sum();
            if d2 <= r2 {
                if out.len() >= max_pairs {
                    return Err(too_many(max_pairs));
                }
                out.push((i, j, d2));
            }
        }
    }
    Ok(out)
}

/// All pairs i < j with squared distance <= radius^2, sorted by (i, j), with
/// their squared distances. Points are bucketed in cells of side `radius`
/// in every coordinate (up to three), each pair of neighbouring cells
/// visited once: a column of stacked agents is not one bucket.
pub fn grid_pairs(
    positions: &[Vec<f64>],
    radius: f64,
    max_pairs: usize,
) -> Result<Vec<(usize, usize, f64)>, Invalids> {
    if positions.len() <= SMALL_TEAM {
        return all_pairs(positions, radius, max_pairs);
    }
    let r2 = radius * radius;
    let dim = positions.first().map_or(2, Vec::len);
    // Callers pass finite positions; a coordinate past the integer cells
    // lands in one far cell, still paired by distance.
    let keys: Vec<cells::Cell> = positions
        .iter()
        .map(|p| cells::of(p, radius).unwrap_or([i64::MAX; 3]))
        .collect();
    let mut out = Vec::new();
    let full = cells::neighbouring(&keys, dim, |a, b, same| {
        for (k, &i) in a.iter().enumerate() {
            let rest = if same { &a[k + 1..] } else { b };
            for &j in rest {
                let d2: f64 = positions[i]
                    .iter()
                    .zip(&positions[j])
                    .map(|(a, b)| (a - b) * (a - b))
                    .sum();
                if d2 <= r2 {
                    if out.len() >= max_pairs {
                        return std::ops::ControlFlow::Break(());
                    }
                    out.push((i.min(j), i.max(j), d2));
                }
            }
        }
        std::ops::ControlFlow::Continue(())
    });
    if full.is_break() {
        return Err(too_many(max_pairs));
    }
    out.sort_unstable_by_key(|&(i, j, _)| (i, j));
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The cell path of [`grid_pairs`], forced by padding the team with far
    /// points (indices after the team's, so the team's pairs are unchanged).
    #[test]
    fn small_teams_pair_as_the_cells_do() {
        use rand::{Rng, SeedableRng};
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(8);
        for case in 0..200 {
            let n = rng.random_range(0..=SMALL_TEAM);
            let d = 2 + case % 2;
            let pts: Vec<Vec<f64>> = (0..n)
                .map(|_| (0..d).map(|_| rng.random_range(-2.0..2.0)).collect())
                .collect();
            let r = rng.random_range(0.05..1.5);
            let mut padded = pts.clone();
            padded.extend((0..SMALL_TEAM).map(|k| {
                let mut p = vec![0.0; d];
                p[0] = 1e3 * (k + 1) as f64;
                p
            }));
            let cells = grid_pairs(&padded, r, usize::MAX).unwrap();
            assert_eq!(
                all_pairs(&pts, r, usize::MAX).unwrap(),
                cells,
                "case {case}"
            );
            let few = all_pairs(&pts, r, usize::MAX).unwrap().len();
            if few > 0 {
                assert!(grid_pairs(&pts, r, few - 1).is_err());
                assert_eq!(grid_pairs(&pts, r, few).unwrap().len(), few);
            }
        }
    }

    #[test]
    fn family_edge_counts() {
        assert_eq!(complete(5).m(), 10);
        assert_eq!(path(5).m(), 4);
        assert_eq!(cycle(6).m(), 6);
        assert_eq!(star(6).m(), 5);
        assert_eq!(directed_cycle(4).edges(), &[[0, 1], [1, 2], [2, 3], [3, 0]]);
    }

    #[test]
    fn smooth_weight_has_its_defining_values() {
        let w = ProximityWeight::Smooth;
        assert!((w.weight(0.0, 2.0) - 1.0).abs() < 1e-15);
        assert_eq!(w.weight(4.0, 2.0), 0.0);
        // C^1 at R: the derivative vanishes there.
        assert_eq!(w.dweight_dd2(4.0, 2.0), 0.0);
        let (d2, h) = (1.3, 1e-6);
        let fd = (w.weight(d2 + h, 2.0) - w.weight(d2 - h, 2.0)) / (2.0 * h);
        assert!((fd - w.dweight_dd2(d2, 2.0)).abs() < 1e-8);
    }

    #[test]
    fn grid_matches_all_pairs() {
        use rand::{Rng, SeedableRng};
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(7);
        let pts: Vec<Vec<f64>> = (0..300)
            .map(|_| vec![rng.random_range(-5.0..5.0), rng.random_range(-5.0..5.0)])
            .collect();
        let g = proximity(&pts, 0.8, ProximityWeight::Constant, usize::MAX).unwrap();
        let mut brute = Vec::new();
        for i in 0..pts.len() {
            for j in i + 1..pts.len() {
                let d2 = (pts[i][0] - pts[j][0]).powi(2) + (pts[i][1] - pts[j][1]).powi(2);
                if d2 <= 0.64 {
                    brute.push([i, j]);
                }
            }
        }
        assert_eq!(g.edges(), brute.as_slice());
    }

    #[test]
    fn proximity_respects_edge_limit() {
        let pts = vec![vec![0.0, 0.0]; 10];
        let err = proximity(&pts, 1.0, ProximityWeight::Constant, 20).unwrap_err();
        assert_eq!(err.0[0].pointer, "/positions");
    }
}
