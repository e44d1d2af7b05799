//! Rigid components in dimension 3 and above, from implied distances.
//!
//! No counting characterisation of generic rigidity exists from 3-D on
//! (the double banana meets every count and flexes), so there is no
//! pebble game. What stays exact is linear algebra at a generic point: the
//! distance of a pair {i, j} is implied by the framework when its
//! rigidity row lies in the row space of R(p), i.e. when every
//! infinitesimal motion (the kernel of R(p), [`GenericBasis::motions`])
//! keeps it. A vertex set is rigid exactly when all its pairs are implied
//! (the motions restrict to motions of a complete graph, which are
//! trivial), so the rigid components, the maximal rigid sets, are the
//! maximal cliques of the implied-pair graph. Over F_p at a random point
//! each pair test is a polynomial identity test (Schwartz–Zippel), wrong
//! with probability at most (rank + 1) / p.
//!
//! Unlike the plane, two components may share up to d - 1 vertices (two
//! bodies on a hinge share an edge), so an edge can lie in more than one.

use super::modular::GenericBasis;
use crate::deadline::Deadline;

/// The work limit, in products over F_p (about 3 ns each): the kernel's
/// back substitution, and the pair tests (n^2 / 2 pairs, d (dn - rank)
/// products each). Above it the components are not reported.
pub const MAX_WORK: usize = 100_000_000;

/// The rigid components (sorted sets, sorted by their least vertex; a
/// vertex in no rigid pair is a component by itself), or None when the
/// work is over the limits above or `deadline` passes.
pub fn rigid_components(
    basis: &GenericBasis,
    n: usize,
    d: usize,
    deadline: &Deadline,
) -> Option<Vec<Vec<usize>>> {
    let k = n * d - basis.rank();
    if (n * n) as f64 / 2.0 * (d * k.max(1)) as f64 > MAX_WORK as f64 {
        return None;
    }
    let (k, x) = basis.motions(MAX_WORK)?;
    let mut adj = vec![Vec::new(); n];
    for i in 0..n {
        if i % 16 == 15 && deadline.expired() {
            return None;
        }
        for j in i + 1..n {
            if basis.implied((k, &x), i, j) {
                adj[i].push(j);
                adj[j].push(i);
            }
        }
    }
    let mut cliques = Vec::new();
    let all: Vec<usize> = (0..n).collect();
    bron_kerbosch(&adj, Vec::new(), all, Vec::new(), &mut cliques, deadline)?;
    for c in cliques.iter_mut() {
        c.sort_unstable();
    }
    cliques.sort();
    Some(cliques)
}

/// Maximal cliques of `adj` extending `r` by vertices of `p` (none of `x`),
/// with Tomita's pivot: the branching skips the pivot's neighbours.
fn bron_kerbosch(
    adj: &[Vec<usize>],
    r: Vec<usize>,
    p: Vec<usize>,
    x: Vec<usize>,
    out: &mut Vec<Vec<usize>>,
    deadline: &Deadline,
) -> Option<()> {
    if p.is_empty() && x.is_empty() {
        out.push(r);
        return Some(());
    }
    if deadline.expired() {
        return None;
    }
    let neighbours = |v: usize, set: &[usize]| -> Vec<usize> {
        set.iter()
            .copied()
            .filter(|u| adj[v].binary_search(u).is_ok())
            .collect()
    };
    // A rigid body makes p one clique: finish it at once instead of
    // peeling it a vertex per level.
    let joined = |v: usize, set: &[usize]| {
        set.iter()
            .all(|&u| u == v || adj[v].binary_search(&u).is_ok())
    };
    if p.iter().all(|&v| joined(v, &p)) {
        if !x.iter().any(|&v| joined(v, &p)) {
            out.push(r.into_iter().chain(p).collect());
        }
        return Some(());
    }
    let pivot = p
        .iter()
        .chain(&x)
        .copied()
        .max_by_key(|&u| neighbours(u, &p).len())
        .expect("p or x is nonempty");
    let (mut p, mut x) = (p, x);
    let branch: Vec<usize> = p
        .iter()
        .copied()
        .filter(|v| adj[pivot].binary_search(v).is_err())
        .collect();
    for v in branch {
        let mut rv = r.clone();
        rv.push(v);
        bron_kerbosch(adj, rv, neighbours(v, &p), neighbours(v, &x), out, deadline)?;
        p.retain(|&u| u != v);
        x.push(v);
    }
    Some(())
}
