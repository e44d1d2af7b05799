//! The (2,3) pebble game (Jacobs & Hendrickson 1997): exact generic rigidity
//! in the plane by Laman's condition.
//!
//! Every vertex starts with 2 pebbles. An edge is independent when 4
//! pebbles can be gathered on its endpoints (by reversing directed paths to
//! free pebbles); it is then covered by one of them and directed away from
//! the vertex that paid. Accepted edges form a maximal independent set of
//! the rigidity matroid, so their count is the generic rank.
//!
//! Why it stays fast past rigidity percolation: a giant rigid cluster holds
//! most vertices but at most 3 free pebbles, so plain searches inside it
//! cost O(n) each and the game turns quadratic (256 s at n = 10^5 on random
//! graphs with 2n edges). Two devices remove that. Every failed search
//! proves its closure rigid; closures sharing two vertices merge
//! ([`super::regions`]), and an edge inside one class is rejected without
//! a search. When a class doubles, its internal edges are swapped for a
//! cone over two hubs (an equivalent basis, see `PebbleGame::rebase`),
//! so every search inside reaches a free pebble in a step or two.

use super::regions::Regions;
use crate::deadline::Deadline;

/// Edges between two polls of the deadline (each is one pebble search).
pub const POLL_EVERY: usize = 1024;

/// Pebble-game state over a growing edge set.
#[derive(Debug, Clone)]
pub struct PebbleGame {
    pebbles: Vec<u8>,
    out: Vec<Vec<usize>>,
    /// Undirected adjacency of every edge offered (accepted or not), for components.
    adj: Vec<Vec<usize>>,
    stamp: Vec<u32>,
    epoch: u32,
    parent: Vec<usize>,
    accepted: usize,
    /// Rigid regions proven so far: an edge with both ends in one is
    /// redundant without a search.
    regions: Regions,
    /// Scratch membership flags for re-basing.
    in_set: Vec<bool>,
    /// Classes re-based so far.
    rebases: usize,
}

impl PebbleGame {
    /// A game on n vertices with no edges (two pebbles each).
    pub fn new(n: usize) -> Self {
        Self {
            pebbles: vec![2; n],
            out: vec![Vec::new(); n],
            adj: vec![Vec::new(); n],
            stamp: vec![0; n],
            epoch: 0,
            parent: vec![usize::MAX; n],
            accepted: 0,
            regions: Regions::new(n),
            in_set: vec![false; n],
            rebases: 0,
        }
    }

    /// Number of accepted (independent) edges: the generic rank in the plane.
    pub fn rank(&self) -> usize {
        self.accepted
    }

    /// Offers edge {u, v}; returns true when it is independent of the edges
    /// accepted so far (and accepts it), false when it is redundant.
    pub fn add(&mut self, u: usize, v: usize) -> bool {
        self.adj[u].push(v);
        self.adj[v].push(u);
        if !self.independent(u, v) {
            return false;
        }
        // Pay from the end outside the larger proven region, so the few
        // free pebbles of a big rigid cluster stay there.
        let (payer, other) = if self.regions.size_of(u) <= self.regions.size_of(v) {
            (u, v)
        } else {
            (v, u)
        };
        self.pebbles[payer] -= 1;
        self.out[payer].push(other);
        self.accepted += 1;
        true
    }

    /// Whether {u, v} would be independent, gathering 4 pebbles on u and v.
    /// Rearranges pebbles (a valid state either way) but adds nothing.
    pub fn independent(&mut self, u: usize, v: usize) -> bool {
        if self.regions.same(u, v) {
            return false;
        }
        while self.pebbles[u] < 2 && self.fetch(u, &[v]) {}
        while self.pebbles[v] < 2 && self.fetch(v, &[u]) {}
        if self.pebbles[u] + self.pebbles[v] == 4 {
            return true;
        }
        self.label_closure(u, v);
        false
    }

    /// After a failed gathering, the directed closure of {u, v} holds exactly
    /// 3 free pebbles, so it spans 2k - 3 independent edges: it is rigid, and
    /// stays rigid as edges are added. Record it; re-base its class when
    /// the class has doubled.
    fn label_closure(&mut self, u: usize, v: usize) {
        self.next_epoch();
        let e = self.epoch;
        let mut closure = vec![u, v];
        self.stamp[u] = e;
        self.stamp[v] = e;
        let mut head = 0;
        while head < closure.len() {
            let x = closure[head];
            head += 1;
            for k in 0..self.out[x].len() {
                let y = self.out[x][k];
                if self.stamp[y] != e {
                    self.stamp[y] = e;
                    closure.push(y);
                }
            }
        }
        let root = self.regions.add_rigid(&closure);
        if self.regions.due(root) {
            self.rebase(root);
        }
    }

    /// Replaces the accepted edges inside a rigid class S by a cone over two
    /// hubs a, b (edge ab, and xa, xb for every other x). Both are bases of
    /// the complete graph on S in the rigidity matroid, so every later
    /// answer is unchanged; but in the cone every x reaches a hub's free
    /// pebble in one step, where in the original a search could cross all
    /// of S. Skipped unless S induces exactly 2|S| - 3 accepted edges
    /// (a class can lose hinge vertices and be rigid only through the rest).
    fn rebase(&mut self, root: u32) {
        let set = self.regions.take_for_rebase(root, &mut self.in_set);
        set.iter().for_each(|&x| self.in_set[x] = true);
        let inside: usize = set
            .iter()
            .map(|&x| self.out[x].iter().filter(|&&y| self.in_set[y]).count())
            .sum();
        if inside + 3 == 2 * set.len() {
            for &x in &set {
                let before = self.out[x].len();
                let in_set = &self.in_set;
                self.out[x].retain(|&y| !in_set[y]);
                self.pebbles[x] += (before - self.out[x].len()) as u8;
            }
        }
        set.iter().for_each(|&x| self.in_set[x] = false);
        if inside + 3 != 2 * set.len() {
            return;
        }
        // Hubs without outside obligations hold the cluster's free pebbles.
        let mut hubs: Vec<usize> = set
            .iter()
            .copied()
            .filter(|&x| self.pebbles[x] == 2)
            .take(2)
            .collect();
        for &x in &set {
            if hubs.len() == 2 {
                break;
            }
            if !hubs.contains(&x) {
                hubs.push(x);
            }
        }
        let (a, b) = (hubs[0], hubs[1]);
        self.rebases += 1;
        self.cover(a, b);
        for &x in &set {
            if x != a && x != b {
                self.cover(x, a);
                self.cover(x, b);
            }
        }
    }

    /// Orients an edge known to be independent of the accepted ones with a
    /// pebble from either end, moving one there if neither has any.
    fn cover(&mut self, p: usize, q: usize) {
        if self.pebbles[p] == 0 && self.pebbles[q] == 0 && !self.fetch(p, &[q]) {
            let found = self.fetch(q, &[p]);
            debug_assert!(found, "an independent edge always finds a pebble");
        }
        let (payer, other) = if self.pebbles[p] > 0 { (p, q) } else { (q, p) };
        self.pebbles[payer] -= 1;
        self.out[payer].push(other);
    }

    /// Moves one free pebble to `root` along a directed path avoiding `pinned`;
    /// false when no free pebble is reachable.
    fn fetch(&mut self, root: usize, pinned: &[usize]) -> bool {
        match self.search(root, pinned) {
            Some(w) => {
                // Reverse the path root -> ... -> w so the pebble at w moves to root.
                let mut x = w;
                while x != root {
                    let p = self.parent[x];
                    let k = self.out[p].iter().position(|&y| y == x).expect("path edge");
                    self.out[p].swap_remove(k);
                    self.out[x].push(p);
                    x = p;
                }
                self.pebbles[w] -= 1;
                self.pebbles[root] += 1;
                true
            }
            None => false,
        }
    }

    /// Depth-first search from `root` for a vertex other than root (and the
    /// pinned ones) holding a free pebble; records parents for the path.
    fn search(&mut self, root: usize, pinned: &[usize]) -> Option<usize> {
        self.next_epoch();
        let e = self.epoch;
        self.stamp[root] = e;
        for &p in pinned {
            self.stamp[p] = e;
        }
        let mut stack = vec![root];
        while let Some(x) = stack.pop() {
            for k in 0..self.out[x].len() {
                let y = self.out[x][k];
                if self.stamp[y] == e {
                    continue;
                }
                self.stamp[y] = e;
                self.parent[y] = x;
                if self.pebbles[y] > 0 {
                    return Some(y);
                }
                stack.push(y);
            }
        }
        None
    }

    /// Searches from `w` (not entering vertices stamped with the current
    /// epoch, which hold the pinned pebbles) for a free pebble. Found: the
    /// path's vertices are floppy (marked in `floppy`) and it returns None.
    /// Not found: every visited vertex is rigidly attached; returns them.
    fn rigid_reach(
        &mut self,
        w: usize,
        members: (&[usize], usize),
        s: &mut Scratch,
    ) -> Option<Vec<usize>> {
        s.tick += 1;
        let t = s.tick;
        s.tmp[w] = t;
        s.par[w] = usize::MAX;
        let mut visited = vec![w];
        let mut stack = vec![w];
        while let Some(x) = stack.pop() {
            if self.pebbles[x] > 0 || s.floppy[x] == s.mark {
                // Reaching a known floppy vertex means reaching its free pebble.
                let mut y = x;
                while y != usize::MAX {
                    s.floppy[y] = s.mark;
                    y = s.par[y];
                }
                return None;
            }
            for &y in &self.out[x] {
                // Members already found reach no free pebble: nothing to search there.
                if s.tmp[y] == t || self.stamp[y] == self.epoch || members.0[y] == members.1 {
                    continue;
                }
                s.tmp[y] = t;
                s.par[y] = x;
                visited.push(y);
                stack.push(y);
            }
        }
        Some(visited)
    }

    /// Rigid components: maximal vertex sets that are rigid in the plane,
    /// each listed once, sorted; every offered edge lies in exactly one.
    /// `edges` must be the edges offered with [`PebbleGame::add`].
    pub fn rigid_components(&mut self, edges: &[[usize; 2]]) -> Vec<Vec<usize>> {
        self.rigid_components_until(edges, &Deadline::never())
            .expect("no deadline")
    }

    /// [`PebbleGame::rigid_components`] that gives up (None) when
    /// `deadline` passes: it polls between edges, each a search bounded by
    /// the graph.
    pub fn rigid_components_until(
        &mut self,
        edges: &[[usize; 2]],
        deadline: &Deadline,
    ) -> Option<Vec<Vec<usize>>> {
        let n = self.pebbles.len();
        let mut comp_of_pair = std::collections::HashSet::new();
        let mut out = Vec::new();
        let mut scratch = Scratch {
            tmp: vec![0; n],
            par: vec![usize::MAX; n],
            floppy: vec![0; n],
            tick: 0,
            mark: 0,
        };
        let mut in_comp = vec![usize::MAX; n];
        for (idx, &[u, v]) in edges.iter().enumerate() {
            if idx % POLL_EVERY == 0 && deadline.expired() {
                return None;
            }
            let key = (u.min(v), u.max(v));
            if comp_of_pair.contains(&key) {
                continue;
            }
            // Pin three pebbles on {u, v}: then a vertex is rigidly attached
            // to the edge exactly when it cannot reach a free pebble.
            while self.pebbles[u] < 2 && self.fetch(u, &[v]) {}
            while self.pebbles[u] + self.pebbles[v] < 3 && self.fetch(v, &[u]) {}
            self.next_epoch();
            self.stamp[u] = self.epoch;
            self.stamp[v] = self.epoch;
            scratch.mark += 1;
            let mut members = vec![u, v];
            let mut frontier = vec![u, v];
            in_comp[u] = idx;
            in_comp[v] = idx;
            while let Some(x) = frontier.pop() {
                for k in 0..self.adj[x].len() {
                    let w = self.adj[x][k];
                    // An edge covered by an earlier component lies in no other,
                    // so it cannot lead into this one.
                    if in_comp[w] == idx
                        || scratch.floppy[w] == scratch.mark
                        || comp_of_pair.contains(&(x.min(w), x.max(w)))
                    {
                        continue;
                    }
                    if let Some(visited) = self.rigid_reach(w, (&in_comp, idx), &mut scratch) {
                        for &y in &visited {
                            if in_comp[y] != idx {
                                in_comp[y] = idx;
                                members.push(y);
                                frontier.push(y);
                            }
                        }
                    }
                }
            }
            members.sort_unstable();
            for &a in &members {
                for &b in &self.adj[a] {
                    if in_comp[b] == idx {
                        comp_of_pair.insert((a.min(b), a.max(b)));
                    }
                }
            }
            out.push(members);
        }
        out.sort();
        Some(out)
    }

    fn next_epoch(&mut self) {
        self.epoch = self.epoch.wrapping_add(1);
        if self.epoch == 0 {
            self.stamp.iter_mut().for_each(|s| *s = 0);
            self.epoch = 1;
        }
    }
}

/// Per-call buffers of the component search (stamps avoid clearing arrays).
struct Scratch {
    tmp: Vec<u32>,
    par: Vec<usize>,
    floppy: Vec<u32>,
    tick: u32,
    mark: u32,
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::workloads::random_2n;

    fn play(n: usize, edges: &[[usize; 2]], rebase: bool) -> (Vec<bool>, Vec<Vec<usize>>) {
        let mut g = PebbleGame::new(n);
        if !rebase {
            g.regions.min_size = u32::MAX;
        }
        let accepted = edges.iter().map(|&[u, v]| g.add(u, v)).collect();
        assert_eq!(g.rebases > 0, rebase, "rebases: {}", g.rebases);
        (accepted, g.rigid_components(edges))
    }

    /// Re-basing swaps one basis of a rigid class for another, so every
    /// answer must equal the plain game's, on graphs with big rigid clusters.
    #[test]
    fn rebasing_changes_no_answer() {
        for (n, edges) in [(3000, random_2n(3000, 7)), (5000, random_2n(5000, 8))] {
            let mut shuffled = edges.clone();
            shuffled.reverse();
            for e in [edges, shuffled] {
                assert_eq!(play(n, &e, true), play(n, &e, false));
            }
        }
    }
}
