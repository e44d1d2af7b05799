//! Rigidity of frameworks in the plane and in space.
//!
//! - [`matrix`]: the rigidity matrix R(p), numeric rank (SVD, tolerance
//!   `max(m, dn) eps sigma_max`), the rigidity eigenvalue;
//! - [`modular`]: the exact generic rank, by sparse elimination over F_p at
//!   seeded random positions, and which edges are redundant;
//! - [`pebble`]: the (2,3) pebble game, exact generic rigidity in 2-D,
//!   redundant edges and rigid components;
//! - [`augment`]: the fewest (and cheapest) edges that make a graph rigid.
//!
//! Any dimension d from 1 to [`MAX_DIM`]:
//! - d = 1: rigid means connected; the rank is n minus the component count
//!   and the rigid components are the connected ones (exact, union-find).
//! - d = 2: every combinatorial answer comes from the pebble game (exact, by
//!   Laman's theorem).
//! - d >= 3: no combinatorial characterisation is known (the double banana
//!   satisfies every count and is flexible), so the generic answers come
//!   from the rank over F_p at random positions, with redundancy decided by
//!   incremental elimination of the rows. That rank equals the generic rank
//!   except with probability at most (rank) / p ~ 1e-15 per run
//!   (Schwartz-Zippel), and it is never above it. Rigid components are not
//!   reported there: without a counting characterisation they would need an
//!   implied-distance test per vertex pair, and overlapping bodies (hinges)
//!   make them more than a partition of the edges.

pub mod augment;
pub mod implied;
pub mod matrix;
pub mod modular;
pub mod pebble;
mod regions;

use crate::deadline::Deadline;
use crate::validate::Invalids;

/// The largest dimension accepted (the F_p rank works in any; beyond this a
/// framework of a team is not a question anyone asks).
pub const MAX_DIM: usize = 12;

/// Maximum rank of a rigidity matrix on n nodes in dimension d: the rank of
/// the complete graph, n(n-1)/2 when n <= d + 1 and dn - d(d+1)/2 above.
pub fn max_rank(n: usize, d: usize) -> usize {
    if n <= d + 1 {
        n * n.saturating_sub(1) / 2
    } else {
        d * n - d * (d + 1) / 2
    }
}

/// Which algorithm decided the generic answers.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Method {
    /// Connected components (exact on the line).
    Components,
    /// The (2,3) pebble game (exact in the plane).
    PebbleGame,
    /// The rigidity matrix's rank over F_p at random positions.
    GenericRankModP,
}

impl Method {
    /// The API name.
    pub fn name(self) -> &'static str {
        match self {
            Self::Components => "connected_components",
            Self::PebbleGame => "pebble_game",
            Self::GenericRankModP => "generic_rank_mod_p",
        }
    }
}

/// Everything the rigidity endpoint reports.
#[derive(Debug, Clone, PartialEq)]
pub struct Report {
    /// The dimension d.
    pub dim: usize,
    /// Generic rank of the rigidity matrix.
    pub rank: usize,
    /// The rank of a rigid framework: dn - d(d+1)/2 (fewer for small n).
    pub max_rank: usize,
    /// Generically rigid.
    pub rigid: bool,
    /// Rigid with no redundant edge (exactly max_rank edges).
    pub minimally_rigid: bool,
    /// No edge is redundant.
    pub independent: bool,
    /// Edges dependent on the ones before them, in input order.
    pub redundant_edges: Vec<[usize; 2]>,
    /// Maximal rigid vertex sets covering every edge: exact by counting up
    /// to 2-D, from implied distances above ([`implied`]; None there when
    /// over its work limits).
    pub rigid_components: Option<Vec<Vec<usize>>>,
    /// At the given positions, if any.
    pub at_positions: Option<AtPositions>,
    /// How the generic rank was found.
    pub method: Method,
}

type Generic = (usize, Vec<[usize; 2]>, Option<Vec<Vec<usize>>>, Method);

/// On the line a row e_i - e_j is dependent exactly when i and j are already
/// connected, so a spanning forest is a basis and the rest is redundant.
fn line(n: usize, edges: &[[usize; 2]]) -> Generic {
    let mut sets = crate::graph::components::UnionFind::new(n);
    let redundant: Vec<[usize; 2]> = edges
        .iter()
        .copied()
        .filter(|&[u, v]| !sets.union(u, v))
        .collect();
    let (labels, count) = sets.labels();
    // Labels follow each component's smallest node, so the list is sorted.
    let mut comps = vec![Vec::new(); count];
    for (v, &c) in labels.iter().enumerate() {
        comps[c].push(v);
    }
    (
        edges.len() - redundant.len(),
        redundant,
        Some(comps),
        Method::Components,
    )
}

/// Rigidity of the framework at the caller's positions.
#[derive(Debug, Clone, PartialEq)]
pub struct AtPositions {
    /// Numeric rank of the rigidity matrix there.
    pub rank: usize,
    /// True when that rank is the rigid one.
    pub infinitesimally_rigid: bool,
    /// The smallest nontrivial eigenvalue of R^T R.
    pub rigidity_eigenvalue: f64,
}

/// Checks edges (in range, no self loops or duplicates) and positions
/// (n x d, distinct endpoints on every edge).
pub fn validate(
    n: usize,
    d: usize,
    edges: &[[usize; 2]],
    positions: Option<&[Vec<f64>]>,
) -> Result<(), Invalids> {
    let mut errs = Invalids::default();
    if !(1..=MAX_DIM).contains(&d) {
        errs.push("/dim", format!("must be 1 to {MAX_DIM}, got {d}"));
        return Err(errs);
    }
    crate::graph::Graph::new(
        n,
        edges.to_vec(),
        None,
        false,
        &crate::graph::GraphLimits::UNLIMITED,
    )?;
    if let Some(p) = positions {
        if p.len() != n {
            errs.push(
                "/positions",
                format!("has {} rows, expected n = {n}", p.len()),
            );
        }
        for (i, row) in p.iter().enumerate() {
            if row.len() != d {
                errs.push(
                    format!("/positions/{i}"),
                    format!("has {} coordinates, expected dim = {d}", row.len()),
                );
            }
        }
        if !errs.is_empty() {
            return Err(errs);
        }
        for (k, &[i, j]) in edges.iter().enumerate() {
            if p[i] == p[j] {
                errs.push(
                    format!("/edges/{k}"),
                    format!(
                        "nodes {i} and {j} are at the same position: the edge has no direction"
                    ),
                );
            }
        }
    }
    errs.into_result()
}

/// Analyses a validated framework (see [`validate`]).
pub fn analyze(n: usize, d: usize, edges: &[[usize; 2]], positions: Option<&[Vec<f64>]>) -> Report {
    analyze_until(n, d, edges, positions, &Deadline::never()).expect("no deadline")
}

/// [`analyze`] that gives up (None) when `deadline` passes: the pebble
/// game polls between edges, the 3-D elimination between rows.
pub fn analyze_until(
    n: usize,
    d: usize,
    edges: &[[usize; 2]],
    positions: Option<&[Vec<f64>]>,
    deadline: &Deadline,
) -> Option<Report> {
    let max = max_rank(n, d);
    let (rank, redundant, components, method) = if d == 1 {
        line(n, edges)
    } else if d == 2 {
        let mut game = pebble::PebbleGame::new(n);
        let mut redundant: Vec<[usize; 2]> = Vec::new();
        for (k, &[u, v]) in edges.iter().enumerate() {
            if k % pebble::POLL_EVERY == 0 && deadline.expired() {
                return None;
            }
            if !game.add(u, v) {
                redundant.push([u, v]);
            }
        }
        let mut comps = game.rigid_components_until(edges, deadline)?;
        // A vertex is a rigid set by itself: every vertex lies in a
        // component, an isolated one in its own (as PyRigi reports it).
        let mut covered = vec![false; n];
        comps.iter().flatten().for_each(|&v| covered[v] = true);
        comps.extend((0..n).filter(|&v| !covered[v]).map(|v| vec![v]));
        comps.sort_by_key(|c| c.iter().min().copied());
        (game.rank(), redundant, Some(comps), Method::PebbleGame)
    } else {
        let (basis, redundant) = modular::generic_basis(n, d, edges, deadline)?;
        let comps = implied::rigid_components(&basis, n, d, deadline);
        (basis.rank(), redundant, comps, Method::GenericRankModP)
    };
    // The SVD cannot poll the deadline: it starts only if it fits.
    if positions.is_some() && !deadline.allows(matrix::svd_seconds(edges.len(), n, d)) {
        return None;
    }
    let at_positions = positions.map(|p| {
        let r = matrix::rigidity_matrix(p, edges);
        let (rank, rigidity_eigenvalue) = matrix::rank_and_eigenvalue(&r, max);
        AtPositions {
            rank,
            infinitesimally_rigid: rank == max,
            rigidity_eigenvalue,
        }
    });
    let rigid = rank == max;
    Some(Report {
        dim: d,
        rank,
        max_rank: max,
        rigid,
        minimally_rigid: rigid && edges.len() == max,
        independent: redundant.is_empty(),
        redundant_edges: redundant,
        rigid_components: components,
        at_positions,
        method,
    })
}
