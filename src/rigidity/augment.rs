//! Rigidity augmentation: the fewest edges to add so a graph becomes rigid.
//!
//! The independent edge sets of the rigidity matroid form a matroid, so the
//! greedy algorithm over candidates sorted by cost (add an edge when it is
//! independent of what is there) reaches a basis with the fewest added edges
//! (max_rank - rank) and the least total cost among such completions.

use std::cmp::Ordering;

use super::{max_rank, modular, pebble::PebbleGame};
use crate::deadline::Deadline;

/// Which non-edges may be added, and how they are ranked.
#[derive(Debug, Clone, Default)]
pub struct Candidates<'a> {
    /// Only these pairs (default: every non-edge).
    pub edges: Option<&'a [[usize; 2]]>,
    /// Rank by length (shortest first) at these positions; lexicographic otherwise.
    pub positions: Option<&'a [Vec<f64>]>,
    /// Only pairs at most this far apart (needs positions).
    pub max_length: Option<f64>,
}

/// The augmentation found, and whether it completes rigidity.
#[derive(Debug, Clone, PartialEq)]
pub struct Augmentation {
    /// The edges to add, in the order chosen.
    pub added: Vec<[usize; 2]>,
    /// True when graph plus `added` is rigid; false when the candidates
    /// cannot make it rigid (then `added` raises the rank as far as possible).
    pub complete: bool,
    /// Generic rank after adding.
    pub rank_after: usize,
    /// max_rank - rank_after.
    pub deficit: usize,
    /// Candidate pairs considered.
    pub candidates: usize,
}

/// Greedy augmentation of the graph (n nodes, `edges`) in dimension d.
pub fn augment(n: usize, d: usize, edges: &[[usize; 2]], cand: &Candidates) -> Augmentation {
    augment_until(n, d, edges, cand, &Deadline::never()).expect("no deadline")
}

/// [`augment`] that gives up (None) when `deadline` passes.
pub fn augment_until(
    n: usize,
    d: usize,
    edges: &[[usize; 2]],
    cand: &Candidates,
    deadline: &Deadline,
) -> Option<Augmentation> {
    let present: std::collections::HashSet<[usize; 2]> =
        edges.iter().map(|&[i, j]| [i.min(j), i.max(j)]).collect();
    let length = |[i, j]: [usize; 2]| -> Option<f64> {
        cand.positions.map(|p| {
            p[i].iter()
                .zip(&p[j])
                .map(|(a, b)| (a - b).powi(2))
                .sum::<f64>()
                .sqrt()
        })
    };
    let mut pool: Vec<[usize; 2]> = match cand.edges {
        Some(list) => list.iter().map(|&[i, j]| [i.min(j), i.max(j)]).collect(),
        None => (0..n)
            .flat_map(|i| (i + 1..n).map(move |j| [i, j]))
            .collect(),
    };
    pool.retain(|e| !present.contains(e));
    pool.sort_unstable();
    pool.dedup();
    if let Some(r) = cand.max_length {
        pool.retain(|&e| length(e).is_none_or(|l| l <= r));
    }
    let mut keyed: Vec<(f64, [usize; 2])> = pool
        .into_iter()
        .map(|e| (length(e).unwrap_or(0.0), e))
        .collect();
    keyed.sort_by(|a, b| {
        a.0.partial_cmp(&b.0)
            .unwrap_or(Ordering::Equal)
            .then(a.1.cmp(&b.1))
    });
    let target = max_rank(n, d);
    let candidates = keyed.len();
    let mut added = Vec::new();
    let rank_after = if d == 2 {
        let mut game = PebbleGame::new(n);
        for &[u, v] in edges {
            game.add(u, v);
        }
        for (k, &(_, [u, v])) in keyed.iter().enumerate() {
            if game.rank() == target {
                break;
            }
            if k % 1024 == 1023 && deadline.expired() {
                return None;
            }
            if game.add(u, v) {
                added.push([u, v]);
            }
        }
        game.rank()
    } else {
        let mut basis = modular::generic_basis(n, d, edges, deadline)?.0;
        for (k, &(_, e)) in keyed.iter().enumerate() {
            if basis.rank() == target {
                break;
            }
            if k % 64 == 63 && deadline.expired() {
                return None;
            }
            if basis.try_add(e) {
                added.push(e);
            }
        }
        basis.rank()
    };
    Some(Augmentation {
        added,
        complete: rank_after == target,
        rank_after,
        deficit: target - rank_after,
        candidates,
    })
}

/// Above this many nodes, all non-edges are too many to rank as candidates.
pub const MAX_ALL_PAIRS_NODES: usize = 2000;

/// The candidate strategy: which pairs to rank for a framework that is not
/// rigid, or why none are searched (a reason every other answer can stand
/// beside). `max_pairs` bounds the pairs a ranged search may build.
pub enum Plan<'a> {
    /// Already rigid: nothing to add.
    Rigid,
    /// Too many non-edges to rank; the reason says what to give instead.
    Skip(String),
    /// Rank these candidates.
    Search(Candidates<'a>, Option<Vec<[usize; 2]>>),
}

impl<'a> Plan<'a> {
    /// The plan for `n` nodes: the caller's candidates, else the pairs within
    /// `max_length` of each other (a spatial grid, not all pairs), else every
    /// non-edge when there are few enough nodes.
    pub fn new(
        rigid: bool,
        n: usize,
        cand: Candidates<'a>,
        max_pairs: usize,
    ) -> Result<Self, crate::validate::Invalids> {
        if rigid {
            return Ok(Self::Rigid);
        }
        let ranged = match (cand.edges, cand.positions, cand.max_length) {
            (None, Some(p), Some(r)) => Some(
                crate::graph::builders::grid_pairs(p, r, max_pairs)?
                    .into_iter()
                    .map(|(i, j, _)| [i, j])
                    .collect::<Vec<_>>(),
            ),
            _ => None,
        };
        if cand.edges.is_none() && ranged.is_none() && n > MAX_ALL_PAIRS_NODES {
            return Ok(Self::Skip(format!(
                "a graph above {MAX_ALL_PAIRS_NODES} nodes has too many non-edges to rank: give `candidate_edges`, or `positions` with `max_length`"
            )));
        }
        Ok(Self::Search(cand, ranged))
    }

    /// Runs the plan; `None` when the deadline passed. The reason is `Some`
    /// when no search was made.
    pub fn run(
        self,
        (n, d, edges): (usize, usize, &[[usize; 2]]),
        report: &super::Report,
        deadline: &Deadline,
    ) -> Option<(Augmentation, Option<String>)> {
        let unsearched = |reason| {
            let aug = Augmentation {
                added: Vec::new(),
                complete: report.rigid,
                rank_after: report.rank,
                deficit: report.max_rank - report.rank,
                candidates: 0,
            };
            Some((aug, reason))
        };
        match self {
            Self::Rigid => unsearched(None),
            Self::Skip(reason) => unsearched(Some(reason)),
            Self::Search(cand, ranged) => {
                let cand = Candidates {
                    edges: cand.edges.or(ranged.as_deref()),
                    ..cand
                };
                augment_until(n, d, edges, &cand, deadline).map(|a| (a, None))
            }
        }
    }
}
