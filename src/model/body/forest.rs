//! A breadth-first spanning forest of a graph of segments joined by hinges, and the tree path
//! between two of its segments: how `mobility` finds the loops a body's hinges close.

/// For each hinge between segments `(base, moving)`, the segment that hangs from it in a
/// breadth-first spanning forest of the segments (each part's lowest-numbered segment its
/// root, the hinges tried in order), or None for a hinge that closes a loop.
pub fn spanning_tree(ends: &[(usize, usize)], segments: usize) -> Vec<Option<usize>> {
    Forest::spanning(ends, segments).child
}

pub struct Forest {
    pub child: Vec<Option<usize>>,
    /// For each segment, the link to its parent and the parent; None for a root.
    parent: Vec<Option<(usize, usize)>>,
    depth: Vec<usize>,
}

impl Forest {
    pub fn spanning(ends: &[(usize, usize)], segments: usize) -> Forest {
        let mut edges = vec![Vec::new(); segments];
        for (l, &(base, moving)) in ends.iter().enumerate() {
            edges[base].push((l, moving));
            edges[moving].push((l, base));
        }
        let mut forest = Forest {
            child: vec![None; ends.len()],
            parent: vec![None; segments],
            depth: vec![0; segments],
        };
        let mut seen = vec![false; segments];
        for root in 0..segments {
            if seen[root] {
                continue;
            }
            seen[root] = true;
            let mut queue = std::collections::VecDeque::from([root]);
            while let Some(s) = queue.pop_front() {
                for &(l, next) in &edges[s] {
                    if !seen[next] {
                        seen[next] = true;
                        forest.child[l] = Some(next);
                        forest.parent[next] = Some((l, s));
                        forest.depth[next] = forest.depth[s] + 1;
                        queue.push_back(next);
                    }
                }
            }
        }
        forest
    }

    /// The tree links from segment `from` to segment `to`, each with +1 when walked from its
    /// base to its moving side and -1 the other way.
    pub fn path(&self, mut from: usize, mut to: usize, ends: &[(usize, usize)]) -> Vec<(usize, f64)> {
        let (mut up, mut down) = (Vec::new(), Vec::new());
        while from != to {
            if self.depth[from] >= self.depth[to] {
                let (l, p) = self.parent[from].expect("a non-root has a parent");
                up.push((l, if ends[l].0 == from { 1.0 } else { -1.0 }));
                from = p;
            } else {
                let (l, p) = self.parent[to].expect("a non-root has a parent");
                down.push((l, if ends[l].0 == p { 1.0 } else { -1.0 }));
                to = p;
            }
        }
        up.extend(down.into_iter().rev());
        up
    }
}
