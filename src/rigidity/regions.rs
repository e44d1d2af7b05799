//! Rigid regions the pebble game has proven: vertex sets that are rigid in
//! the plane, merged by union-find whenever two share at least two vertices
//! (their union is then rigid too). Each vertex carries the label of the
//! last region found around it, so a vertex on a hinge may lose an older
//! membership: the classes under-approximate the rigid components, which
//! keeps "both ends in one class, so the edge is redundant" sound.

use std::collections::HashMap;

/// Classes smaller than this are never re-based: searches in them are short.
pub const REBASE_MIN: u32 = 64;

#[derive(Debug, Clone)]
pub struct Regions {
    /// Per vertex: its region label, 0 for none.
    label: Vec<u32>,
    /// Per label: union-find parent (label 0 unused).
    parent: Vec<u32>,
    /// Per root: live members (vertices whose label leads to it).
    size: Vec<u32>,
    /// Per root: members, possibly with stale or repeated entries.
    members: Vec<Vec<u32>>,
    /// Per root: its size when it was last re-based.
    rebased: Vec<u32>,
    /// Smallest class worth re-basing ([`REBASE_MIN`]).
    pub(super) min_size: u32,
}

impl Regions {
    pub fn new(n: usize) -> Self {
        Self {
            label: vec![0; n],
            parent: vec![0],
            size: vec![0],
            members: vec![Vec::new()],
            rebased: vec![0],
            min_size: REBASE_MIN,
        }
    }

    fn find(&mut self, mut id: u32) -> u32 {
        while self.parent[id as usize] != id {
            let up = self.parent[self.parent[id as usize] as usize];
            self.parent[id as usize] = up;
            id = up;
        }
        id
    }

    /// The root of v's class, if it has one.
    pub fn root(&mut self, v: usize) -> Option<u32> {
        match self.label[v] {
            0 => None,
            l => Some(self.find(l)),
        }
    }

    /// Whether u and v are proven to lie in one rigid set.
    pub fn same(&mut self, u: usize, v: usize) -> bool {
        matches!((self.root(u), self.root(v)), (Some(a), Some(b)) if a == b)
    }

    /// Live members of v's class (0 without one).
    pub fn size_of(&mut self, v: usize) -> u32 {
        self.root(v).map_or(0, |r| self.size[r as usize])
    }

    /// Records that `set` is rigid; returns the root of the class it joined.
    pub fn add_rigid(&mut self, set: &[usize]) -> u32 {
        let id = self.parent.len() as u32;
        self.parent.push(id);
        self.size.push(0);
        self.members.push(Vec::with_capacity(set.len()));
        self.rebased.push(0);
        let mut overlap: HashMap<u32, u32> = HashMap::new();
        for &x in set {
            if let Some(r) = self.root(x) {
                *overlap.entry(r).or_default() += 1;
                self.size[r as usize] -= 1;
            }
            self.label[x] = id;
            self.size[id as usize] += 1;
            self.members[id as usize].push(x as u32);
        }
        let mut root = id;
        for (r, shared) in overlap {
            if shared >= 2 {
                root = self.union(root, r);
            }
        }
        root
    }

    /// Merges two roots, the smaller member list into the larger.
    fn union(&mut self, a: u32, b: u32) -> u32 {
        let (big, small) = if self.members[a as usize].len() >= self.members[b as usize].len() {
            (a, b)
        } else {
            (b, a)
        };
        self.parent[small as usize] = big;
        self.size[big as usize] += self.size[small as usize];
        let moved = std::mem::take(&mut self.members[small as usize]);
        self.members[big as usize].extend(moved);
        self.rebased[big as usize] = self.rebased[big as usize].max(self.rebased[small as usize]);
        big
    }

    /// Whether root r has doubled since it was last re-based.
    pub fn due(&self, r: u32) -> bool {
        let s = self.size[r as usize];
        s >= self.min_size && s >= 2 * self.rebased[r as usize]
    }

    /// The live members of root r (compacting its list), marked re-based.
    pub fn take_for_rebase(&mut self, r: u32, seen: &mut [bool]) -> Vec<usize> {
        let list = std::mem::take(&mut self.members[r as usize]);
        let mut live = Vec::with_capacity(self.size[r as usize] as usize);
        for x in list {
            let x = x as usize;
            if !seen[x] && self.root(x) == Some(r) {
                seen[x] = true;
                live.push(x);
            }
        }
        live.iter().for_each(|&x| seen[x] = false);
        self.members[r as usize] = live.iter().map(|&x| x as u32).collect();
        self.rebased[r as usize] = live.len() as u32;
        live
    }
}
