//! Combinatorial connectivity: components, strongly connected components,
//! rooted out-branchings and balance. Computed from the edge list, never from
//! eigenvalues, so they independently check the spectral answers.

use super::{matrices, Graph};

/// Disjoint sets over nodes 0..n with path halving: components here, and
/// the spanning forest that is a basis of the rigidity matroid on the line.
pub(crate) struct UnionFind {
    parent: Vec<usize>,
}

impl UnionFind {
    pub(crate) fn new(n: usize) -> Self {
        Self {
            parent: (0..n).collect(),
        }
    }

    fn find(&mut self, mut x: usize) -> usize {
        while self.parent[x] != x {
            self.parent[x] = self.parent[self.parent[x]];
            x = self.parent[x];
        }
        x
    }

    /// Joins the sets of i and j; false when they were one set already.
    pub(crate) fn union(&mut self, i: usize, j: usize) -> bool {
        let (a, b) = (self.find(i), self.find(j));
        if a != b {
            self.parent[a.max(b)] = a.min(b);
        }
        a != b
    }

    /// A label per node, numbered 0, 1, ... in order of each set's smallest
    /// node, and the number of sets.
    pub(crate) fn labels(&mut self) -> (Vec<usize>, usize) {
        let n = self.parent.len();
        let mut label = vec![usize::MAX; n];
        let mut root_label = vec![usize::MAX; n];
        let mut count = 0;
        for (v, lab) in label.iter_mut().enumerate() {
            let r = self.find(v);
            if root_label[r] == usize::MAX {
                root_label[r] = count;
                count += 1;
            }
            *lab = root_label[r];
        }
        (label, count)
    }
}

/// Component label per node (weak components for digraphs), numbered 0, 1, ...
/// in order of each component's smallest node, and the component count.
pub fn components(g: &Graph) -> (Vec<usize>, usize) {
    let mut sets = UnionFind::new(g.n());
    for &[i, j] in g.edges() {
        sets.union(i, j);
    }
    sets.labels()
}

/// Strongly connected components of the pursuit digraph (edge `[i, j]`: i -> j),
/// by an iterative Tarjan (no recursion, so 10^5-node paths do not overflow the stack).
pub fn strong_components(g: &Graph) -> (Vec<usize>, usize) {
    let n = g.n();
    let adj = out_lists(g);
    let mut index = vec![usize::MAX; n];
    let mut low = vec![0; n];
    let mut on_stack = vec![false; n];
    let mut comp = vec![usize::MAX; n];
    let mut stack = Vec::new();
    let mut call: Vec<(usize, usize)> = Vec::new();
    let (mut next, mut ncomp) = (0, 0);
    for s in 0..n {
        if index[s] != usize::MAX {
            continue;
        }
        call.push((s, 0));
        while let Some(&(v, k)) = call.last() {
            if k == 0 && index[v] == usize::MAX {
                index[v] = next;
                low[v] = next;
                next += 1;
                stack.push(v);
                on_stack[v] = true;
            }
            if let Some(&w) = adj[v].get(k) {
                call.last_mut().expect("loop guard saw an entry").1 = k + 1;
                if index[w] == usize::MAX {
                    call.push((w, 0));
                } else if on_stack[w] {
                    low[v] = low[v].min(index[w]);
                }
                continue;
            }
            call.pop();
            if let Some(&(u, _)) = call.last() {
                low[u] = low[u].min(low[v]);
            }
            if low[v] == index[v] {
                while let Some(w) = stack.pop() {
                    on_stack[w] = false;
                    comp[w] = ncomp;
                    if w == v {
                        break;
                    }
                }
                ncomp += 1;
            }
        }
    }
    (comp, ncomp)
}

/// The strongly connected components with no edge leaving them: agents that
/// listen to nobody outside their group. Their count is the multiplicity of
/// the zero eigenvalue of the directed Laplacian D_out - A.
pub fn sink_components(g: &Graph) -> Vec<Vec<usize>> {
    let (comp, c) = strong_components(g);
    let mut leaves = vec![true; c];
    for &[i, j] in g.edges() {
        if comp[i] != comp[j] {
            leaves[comp[i]] = false;
        }
    }
    let mut out: Vec<Vec<usize>> = vec![Vec::new(); c];
    for (v, &k) in comp.iter().enumerate() {
        out[k].push(v);
    }
    let mut sinks: Vec<Vec<usize>> = out
        .into_iter()
        .enumerate()
        .filter(|(k, _)| leaves[*k])
        .map(|(_, v)| v)
        .collect();
    sinks.sort();
    sinks
}

/// Root set of a rooted out-branching of the information-flow graph, if one
/// exists: the agents whose state reaches every other agent. Information
/// flows j -> i along the edge `[i, j]`, so a root is reached by every agent
/// following pursuit edges; that happens exactly when there is one sink
/// component, and the roots are its members. Undirected graphs: all nodes
/// when connected.
pub fn out_branching_roots(g: &Graph) -> Option<Vec<usize>> {
    if !g.is_directed() {
        return (components(g).1 == 1).then(|| (0..g.n()).collect());
    }
    let mut sinks = sink_components(g);
    (sinks.len() == 1).then(|| sinks.pop().expect("one sink"))
}

/// Whether every node's weighted in-degree equals its out-degree (1^T L = 0),
/// to a tolerance relative to the degrees. Undirected graphs are balanced.
pub fn is_balanced(g: &Graph) -> bool {
    if !g.is_directed() {
        return true;
    }
    let (dout, din) = (matrices::degrees(g), matrices::in_degrees(g));
    dout.iter()
        .zip(&din)
        .all(|(a, b)| (a - b).abs() <= 16.0 * f64::EPSILON * a.max(*b).max(1.0))
}

fn out_lists(g: &Graph) -> Vec<Vec<usize>> {
    let mut adj = vec![Vec::new(); g.n()];
    for &[i, j] in g.edges() {
        adj[i].push(j);
        if !g.is_directed() {
            adj[j].push(i);
        }
    }
    adj
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::graph::{builders, GraphLimits};

    fn digraph(n: usize, e: &[[usize; 2]]) -> Graph {
        Graph::new(n, e.to_vec(), None, true, &GraphLimits::default()).unwrap()
    }

    #[test]
    fn components_of_two_triangles_and_an_isolated_node() {
        let e = vec![[0, 1], [1, 2], [2, 0], [3, 4], [4, 5], [5, 3]];
        let g = Graph::new(7, e, None, false, &GraphLimits::default()).unwrap();
        assert_eq!(components(&g), (vec![0, 0, 0, 1, 1, 1, 2], 3));
    }

    #[test]
    fn cyclic_pursuit_is_balanced_and_rooted_everywhere() {
        let g = builders::directed_cycle(4);
        assert!(is_balanced(&g));
        assert_eq!(out_branching_roots(&g), Some(vec![0, 1, 2, 3]));
        let g2 = digraph(4, &[[0, 1], [1, 2], [2, 3], [3, 0], [0, 2]]);
        assert!(!is_balanced(&g2));
    }

    #[test]
    fn leader_follower_chain_has_the_leader_as_root() {
        // 1 follows 0, 2 follows 1: node 0's state reaches everyone.
        let g = digraph(3, &[[1, 0], [2, 1]]);
        assert_eq!(out_branching_roots(&g), Some(vec![0]));
        // Two leaders nobody connects: no out-branching.
        let g = digraph(3, &[[2, 0], [2, 1]]);
        assert_eq!(out_branching_roots(&g), None);
        assert_eq!(sink_components(&g), vec![vec![0], vec![1]]);
    }

    #[test]
    fn long_path_does_not_overflow_the_stack() {
        let n = 100_000;
        let e: Vec<_> = (1..n).map(|i| [i - 1, i]).collect();
        let g = digraph(n, &e);
        assert_eq!(strong_components(&g).1, n);
        assert_eq!(out_branching_roots(&g), Some(vec![n - 1]));
    }
}
