//! A Fenwick (binary indexed) tree of segment sizes in table order.
//!
//! It answers "where does row i start" in O(log n) after any size change,
//! which is how the table reports textbook starts without moving anything
//! when a segment in the middle grows, shrinks or is deleted.
//!
//! The tree is kept at a power-of-two capacity with the rows past the end
//! at zero, so appending an empty row (what `create` does) is free, and
//! doubling the capacity is a copy: the new nodes cover only new, empty
//! rows, except the last, which covers everything.

#[derive(Clone, Debug, Default)]
pub(crate) struct Fenwick {
    // 1-based: tree[i - 1] holds the sum of rows (i - lowbit(i), i].
    tree: Vec<usize>,
    len: usize,
}

fn lowbit(i: usize) -> usize {
    i & i.wrapping_neg()
}

impl Fenwick {
    /// Sum of rows `0..row`.
    pub(crate) fn prefix(&self, row: usize) -> usize {
        let mut i = row.min(self.len);
        let mut sum = 0;
        while i > 0 {
            sum += self.tree[i - 1];
            i -= lowbit(i);
        }
        sum
    }

    /// Appends an empty row.
    pub(crate) fn push_zero(&mut self) {
        if self.len == self.tree.len() {
            let total = self.prefix(self.len);
            let cap = (self.tree.len() * 2).max(16);
            self.tree.resize(cap, 0);
            self.tree[cap - 1] = total;
        }
        self.len += 1;
    }

    /// Removes the last row, which must be empty.
    pub(crate) fn pop_zero(&mut self) {
        debug_assert_eq!(self.prefix(self.len) - self.prefix(self.len - 1), 0);
        self.len -= 1;
    }

    /// Adds `delta` (which may be negative) to `row`.
    pub(crate) fn add(&mut self, row: usize, delta: isize) {
        debug_assert!(row < self.len);
        if delta == 0 {
            // A replacement of the same size, the common case for a moving
            // object: no start changes.
            return;
        }
        let mut i = row + 1;
        while i <= self.tree.len() {
            self.tree[i - 1] = self.tree[i - 1].wrapping_add_signed(delta);
            i += lowbit(i);
        }
    }

    /// Rebuilds from a list of values in O(n).
    pub(crate) fn rebuild(&mut self, values: impl IntoIterator<Item = usize>) {
        self.tree.clear();
        self.tree.extend(values);
        self.len = self.tree.len();
        self.tree.resize(self.len.next_power_of_two().max(16), 0);
        for i in 1..=self.tree.len() {
            let parent = i + lowbit(i);
            if parent <= self.tree.len() {
                self.tree[parent - 1] += self.tree[i - 1];
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::Fenwick;

    fn check(f: &Fenwick, vals: &[usize]) {
        for i in 0..=vals.len() {
            assert_eq!(f.prefix(i), vals[..i].iter().sum::<usize>(), "prefix {i}");
        }
    }

    /// Prefix sums stay right through pushes past the capacity, adds, pops
    /// and rebuilds.
    #[test]
    fn prefix_sums() {
        let mut f = Fenwick::default();
        let mut vals = Vec::new();
        for i in 0..100usize {
            f.push_zero();
            vals.push(0);
            let v = (i * 7) % 11;
            f.add(i, v as isize);
            vals[i] = v;
            check(&f, &vals);
        }
        f.add(1, -(vals[1] as isize));
        vals[1] = 0;
        f.add(60, 10);
        vals[60] += 10;
        check(&f, &vals);
        f.add(99, -(vals[99] as isize));
        f.pop_zero();
        vals.pop();
        check(&f, &vals);
        let mut g = Fenwick::default();
        g.rebuild(vals.iter().copied());
        check(&g, &vals);
        g.push_zero();
        g.add(99, 5);
        vals.push(5);
        check(&g, &vals);
    }
}
