//! Reverse Cuthill-McKee: a node order with small bandwidth, so matrices
//! indexed by nodes (the edge-weight SDP's PSD block) are banded and their
//! chordal decomposition has small cliques.

use super::Graph;

/// `pos[i]` is node i's place in the order; components follow each other.
pub fn reverse_cuthill_mckee(g: &Graph) -> Vec<usize> {
    rcm_of_edges(g.n(), g.edges())
}

/// [`reverse_cuthill_mckee`] of an edge list on n nodes (edges in range).
pub fn rcm_of_edges(n: usize, edges: &[[usize; 2]]) -> Vec<usize> {
    let mut adj = vec![Vec::new(); n];
    for &[i, j] in edges {
        adj[i].push(j);
        adj[j].push(i);
    }
    let deg: Vec<usize> = adj.iter().map(Vec::len).collect();
    for a in &mut adj {
        a.sort_by_key(|&v| (deg[v], v));
    }
    let mut order = Vec::with_capacity(n);
    let mut seen = vec![false; n];
    let mut starts: Vec<usize> = (0..n).collect();
    starts.sort_by_key(|&v| (deg[v], v));
    for s in starts {
        if seen[s] {
            continue;
        }
        seen[s] = true;
        let first = order.len();
        order.push(s);
        let mut head = first;
        while head < order.len() {
            let x = order[head];
            head += 1;
            for &y in &adj[x] {
                if !seen[y] {
                    seen[y] = true;
                    order.push(y);
                }
            }
        }
    }
    order.reverse();
    let mut pos = vec![0; n];
    for (k, &v) in order.iter().enumerate() {
        pos[v] = k;
    }
    pos
}

/// max |pos[i] - pos[j]| over edges.
pub fn bandwidth(g: &Graph, pos: &[usize]) -> usize {
    g.edges()
        .iter()
        .map(|&[i, j]| pos[i].abs_diff(pos[j]))
        .max()
        .unwrap_or(0)
}

/// The envelope (profile) of the order `pos`, diagonal included: the sum
/// over rows of how far left the row's first nonzero lies. A Cholesky factor
/// in this order has no entry outside the envelope (George & Liu), so this
/// bounds its nonzeros, in O(edges).
pub fn envelope(g: &Graph, pos: &[usize]) -> f64 {
    let mut first: Vec<usize> = pos.to_vec();
    for &[i, j] in g.edges() {
        let (a, b) = if pos[i] < pos[j] { (i, j) } else { (j, i) };
        first[b] = first[b].min(pos[a]);
    }
    (0..g.n()).map(|v| (pos[v] - first[v] + 1) as f64).sum()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::graph::builders;

    #[test]
    fn the_envelope_of_a_path_and_of_a_complete_graph() {
        // A path in order has one subdiagonal: 2n - 1 entries; a complete
        // graph has the whole lower triangle, n (n + 1) / 2.
        let path = builders::path(6);
        let id: Vec<usize> = (0..6).collect();
        assert_eq!(envelope(&path, &id), 11.0);
        assert_eq!(envelope(&builders::complete(6), &id), 21.0);
    }

    #[test]
    fn rcm_is_a_permutation_that_shrinks_a_scrambled_path() {
        let n = 50;
        let perm: Vec<usize> = (0..n).map(|i| (i * 17) % n).collect();
        let g = builders::path(n).permuted(&perm);
        let pos = reverse_cuthill_mckee(&g);
        let mut sorted = pos.clone();
        sorted.sort_unstable();
        assert_eq!(sorted, (0..n).collect::<Vec<_>>());
        assert!(bandwidth(&g, &(0..n).collect::<Vec<_>>()) > 10);
        assert_eq!(bandwidth(&g, &pos), 1);
    }
}
