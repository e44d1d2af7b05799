//! Validated graphs: the one type every other module takes.
//!
//! A [`Graph`] has `n` nodes (0-based), a list of edges with positive finite
//! weights, and a `directed` flag. A directed edge `[i, j]` means "agent i uses
//! agent j's state" (i pursues j), so it contributes `-w` at `L[i][j]`.
//! Construction validates everything once, so the numerics never re-check.
//!
//! - [`builders`]: complete, path, cycle, star, directed cycle, proximity graphs;
//! - [`matrices`]: incidence, adjacency, degree and Laplacian (dense and sparse);
//! - [`components`]: connected components, strongly connected components,
//!   rooted out-branchings, balance.

pub mod builders;
pub mod cells;
pub mod components;
pub mod crowding;
pub mod matrices;
pub mod ordering;

use crate::validate::Invalids;

/// Size limits enforced at construction. The defaults bound memory and time
/// of every algorithm in the crate on a 2-core, 24 GiB machine.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct GraphLimits {
    /// Largest accepted node count. Default 100 000.
    pub max_nodes: usize,
    /// Largest accepted edge count. Default 2 000 000.
    pub max_edges: usize,
}

impl GraphLimits {
    /// No limit: for graphs built internally from already validated ones.
    pub const UNLIMITED: Self = Self {
        max_nodes: usize::MAX,
        max_edges: usize::MAX,
    };
}

impl Default for GraphLimits {
    fn default() -> Self {
        Self {
            max_nodes: 100_000,
            max_edges: 2_000_000,
        }
    }
}

/// Weights above this are rejected: sums of a million of them stay finite
/// and far from overflow, and no physical link is 10^12 times another.
pub const MAX_WEIGHT: f64 = 1e12;

/// A validated graph. Fields are private so every instance went through [`Graph::new`].
#[derive(Debug, Clone, PartialEq)]
pub struct Graph {
    n: usize,
    edges: Vec<[usize; 2]>,
    weights: Vec<f64>,
    directed: bool,
}

impl Graph {
    /// Validates and builds a graph. `weights`, when given, runs parallel to
    /// `edges`; absent weights are 1. Every problem found is reported, with
    /// pointers `/n`, `/edges/k/s` and `/weights/k`.
    pub fn new(
        n: usize,
        edges: Vec<[usize; 2]>,
        weights: Option<Vec<f64>>,
        directed: bool,
        limits: &GraphLimits,
    ) -> Result<Self, Invalids> {
        let mut errs = Invalids::default();
        if n == 0 {
            errs.push("/n", "a graph needs at least one node");
        }
        if n > limits.max_nodes {
            errs.push(
                "/n",
                format!("{n} nodes exceed the limit of {}", limits.max_nodes),
            );
        }
        if edges.len() > limits.max_edges {
            errs.push(
                "/edges",
                format!(
                    "{} edges exceed the limit of {}",
                    edges.len(),
                    limits.max_edges
                ),
            );
        }
        if let Some(w) = &weights {
            if w.len() != edges.len() {
                errs.push(
                    "/weights",
                    format!(
                        "has {} entries but there are {} edges",
                        w.len(),
                        edges.len()
                    ),
                );
            }
            for (k, &x) in w.iter().enumerate() {
                if !(x.is_finite() && x > 0.0 && x <= MAX_WEIGHT) {
                    errs.push(
                        format!("/weights/{k}"),
                        format!(
                            "weight must be positive, finite and at most {MAX_WEIGHT:e}, got {x}"
                        ),
                    );
                }
            }
        }
        if !errs.is_empty() {
            return Err(errs);
        }
        let duplicates = duplicate_indices(n, &edges, directed);
        let mut next_duplicate = duplicates.iter().peekable();
        for (k, &[i, j]) in edges.iter().enumerate() {
            if errs.is_full() {
                break;
            }
            let mut ok = true;
            for (s, v) in [i, j].into_iter().enumerate() {
                if v >= n {
                    errs.push(
                        format!("/edges/{k}/{s}"),
                        format!("node {v} is out of range 0..{n}"),
                    );
                    ok = false;
                }
            }
            if !ok {
                continue;
            }
            if i == j {
                errs.push(format!("/edges/{k}"), format!("self loop at node {i}"));
                continue;
            }
            if next_duplicate.next_if_eq(&&k).is_some() {
                let what = if directed { "directed edge" } else { "edge" };
                errs.push(
                    format!("/edges/{k}"),
                    format!("duplicate {what} [{i}, {j}]"),
                );
            }
        }
        errs.into_result()?;
        let m = edges.len();
        Ok(Self {
            n,
            edges,
            weights: weights.unwrap_or_else(|| vec![1.0; m]),
            directed,
        })
    }

    /// Builds without the size limits, for builders whose output is valid by
    /// construction (distinct in-range pairs, positive weights).
    pub(crate) fn from_parts_unchecked(
        n: usize,
        edges: Vec<[usize; 2]>,
        weights: Vec<f64>,
        directed: bool,
    ) -> Self {
        debug_assert_eq!(edges.len(), weights.len());
        debug_assert!(n > 0);
        Self {
            n,
            edges,
            weights,
            directed,
        }
    }

    /// The number of nodes.
    pub fn n(&self) -> usize {
        self.n
    }

    /// The number of edges.
    pub fn m(&self) -> usize {
        self.edges.len()
    }

    /// The edges, in input order.
    pub fn edges(&self) -> &[[usize; 2]] {
        &self.edges
    }

    /// The weights, parallel to the edges.
    pub fn weights(&self) -> &[f64] {
        &self.weights
    }

    /// True for a digraph.
    pub fn is_directed(&self) -> bool {
        self.directed
    }

    /// The same edges with new weights (same validation as [`Graph::new`]).
    pub fn with_weights(&self, weights: Vec<f64>) -> Result<Self, Invalids> {
        Graph::new(
            self.n,
            self.edges.clone(),
            Some(weights),
            self.directed,
            &GraphLimits::UNLIMITED,
        )
    }

    /// Relabels node `i` as `perm[i]`; edge order and weights are kept.
    pub fn permuted(&self, perm: &[usize]) -> Self {
        assert_eq!(perm.len(), self.n, "permutation length must equal n");
        let edges = self
            .edges
            .iter()
            .map(|&[i, j]| [perm[i], perm[j]])
            .collect();
        Self::from_parts_unchecked(self.n, edges, self.weights.clone(), self.directed)
    }

    /// Largest weighted out-degree (undirected: degree); scales tolerances.
    pub fn max_degree(&self) -> f64 {
        matrices::degrees(self).into_iter().fold(0.0, f64::max)
    }
}

/// The positions (ascending) of the edges that repeat an earlier in-range,
/// loop-free edge. By sorting, not hashing: a hash set of millions of pairs
/// is several times their size and misses the cache on every insert.
fn duplicate_indices(n: usize, edges: &[[usize; 2]], directed: bool) -> Vec<usize> {
    let mut keyed: Vec<([usize; 2], usize)> = edges
        .iter()
        .enumerate()
        .filter(|(_, &[i, j])| i < n && j < n && i != j)
        .map(|(k, &[i, j])| (if directed || i < j { [i, j] } else { [j, i] }, k))
        .collect();
    keyed.sort_unstable();
    let mut out: Vec<usize> = keyed
        .windows(2)
        .filter(|w| w[0].0 == w[1].0)
        .map(|w| w[1].1)
        .collect();
    out.sort_unstable();
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn build(n: usize, edges: &[[usize; 2]], directed: bool) -> Result<Graph, Invalids> {
        Graph::new(n, edges.to_vec(), None, directed, &GraphLimits::default())
    }

    #[test]
    fn rejects_each_malformed_edge_with_its_pointer() {
        let err = build(3, &[[0, 1], [1, 1], [0, 5], [1, 0]], false).unwrap_err();
        let pointers: Vec<_> = err.0.iter().map(|e| e.pointer.as_str()).collect();
        assert_eq!(pointers, ["/edges/1", "/edges/2/1", "/edges/3"]);
    }

    #[test]
    fn reversed_edge_is_distinct_only_when_directed() {
        assert!(build(2, &[[0, 1], [1, 0]], false).is_err());
        assert!(build(2, &[[0, 1], [1, 0]], true).is_ok());
    }

    #[test]
    fn rejects_bad_weights_and_empty_graph() {
        let limits = GraphLimits::default();
        let err = Graph::new(2, vec![[0, 1]], Some(vec![0.0]), false, &limits).unwrap_err();
        assert_eq!(err.0[0].pointer, "/weights/0");
        let err = Graph::new(2, vec![[0, 1]], Some(vec![1.0, 2.0]), false, &limits).unwrap_err();
        assert_eq!(err.0[0].pointer, "/weights");
        assert_eq!(build(0, &[], false).unwrap_err().0[0].pointer, "/n");
    }

    #[test]
    fn enforces_limits() {
        let limits = GraphLimits {
            max_nodes: 3,
            max_edges: 1,
        };
        let err = Graph::new(4, vec![[0, 1], [1, 2]], None, false, &limits).unwrap_err();
        let pointers: Vec<_> = err.0.iter().map(|e| e.pointer.as_str()).collect();
        assert_eq!(pointers, ["/n", "/edges"]);
    }
}
