//! A union-find over `0..n`, for the bonds' connectivity.

/// Disjoint sets over `0..n`: `0[x]` is `x`'s parent, a root is its own parent.
pub struct UnionFind(Vec<usize>);

impl UnionFind {
    /// `n` singletons.
    pub fn new(n: usize) -> Self {
        Self((0..n).collect())
    }

    /// The root of `x`'s set (halving the path on the way).
    pub fn find(&mut self, mut x: usize) -> usize {
        while self.0[x] != x {
            self.0[x] = self.0[self.0[x]];
            x = self.0[x];
        }
        x
    }

    /// Merges the sets of `a` and `b`; `false` if they were already one.
    pub fn union(&mut self, a: usize, b: usize) -> bool {
        let (a, b) = (self.find(a), self.find(b));
        self.0[a] = b;
        a != b
    }

    /// The root of `x`'s set, without changing the paths.
    pub fn clone_find(&self, mut x: usize) -> usize {
        while self.0[x] != x {
            x = self.0[x];
        }
        x
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn unions_merge_sets_once() {
        let mut u = UnionFind::new(4);
        assert!(u.union(0, 1));
        assert!(u.union(2, 1));
        assert!(!u.union(0, 2));
        assert_eq!(u.find(0), u.find(2));
        assert_eq!(u.clone_find(0), u.find(2));
        assert_ne!(u.clone_find(3), u.clone_find(0));
    }
}
