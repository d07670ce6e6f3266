//! A disjoint-set forest over `0..n` with path halving, for grouping the parts of a body
//! plan into rigid segments.

pub struct UnionFind(Vec<usize>);

impl UnionFind {
    pub fn new(n: usize) -> Self {
        UnionFind((0..n).collect())
    }

    pub fn find(&mut self, mut x: usize) -> usize {
        while self.0[x] != x {
            self.0[x] = self.0[self.0[x]];
            x = self.0[x];
        }
        x
    }

    pub fn union(&mut self, a: usize, b: usize) {
        let (ra, rb) = (self.find(a), self.find(b));
        // The smaller root wins, so a segment's root never depends on union order.
        self.0[ra.max(rb)] = ra.min(rb);
    }
}
