//! The (2,3) pebble game (Jacobs & Hendrickson 1997): exact generic rigidity
//! in the plane by Laman's condition, in O(n m) worst case and near-linear
//! time on typical graphs.
//!
//! Every vertex starts with 2 pebbles. An edge is independent when 4
//! pebbles can be gathered on its endpoints (by reversing directed paths to
//! free pebbles); it is then covered by one of them and directed away from
//! the vertex that paid. Accepted edges form a maximal independent set of
//! the rigidity matroid, so their count is the generic rank.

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
    /// Label of a rigid (Laman-tight) region each vertex was last found in;
    /// an edge with both ends in one region is redundant without a search.
    region: Vec<u32>,
    regions: u32,
}

impl PebbleGame {
    pub fn new(n: usize) -> Self {
        Self {
            pebbles: vec![2; n],
            out: vec![Vec::new(); n],
            adj: vec![Vec::new(); n],
            stamp: vec![0; n],
            epoch: 0,
            parent: vec![usize::MAX; n],
            accepted: 0,
            region: vec![0; n],
            regions: 0,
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
        self.pebbles[u] -= 1;
        self.out[u].push(v);
        self.accepted += 1;
        true
    }

    /// Whether {u, v} would be independent, gathering 4 pebbles on u and v.
    /// Rearranges pebbles (a valid state either way) but adds nothing.
    pub fn independent(&mut self, u: usize, v: usize) -> bool {
        if self.region[u] != 0 && self.region[u] == self.region[v] {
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
    /// stays rigid as edges are added. Label it (overwriting older labels
    /// keeps this sound: every label ever given names a rigid set).
    fn label_closure(&mut self, u: usize, v: usize) {
        self.regions += 1;
        let id = self.regions;
        self.next_epoch();
        let e = self.epoch;
        let mut stack = vec![u, v];
        self.stamp[u] = e;
        self.stamp[v] = e;
        while let Some(x) = stack.pop() {
            self.region[x] = id;
            for k in 0..self.out[x].len() {
                let y = self.out[x][k];
                if self.stamp[y] != e {
                    self.stamp[y] = e;
                    stack.push(y);
                }
            }
        }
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
        out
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
