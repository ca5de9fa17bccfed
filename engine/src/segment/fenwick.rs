//! A Fenwick (binary indexed) tree of segment sizes in table order.
//!
//! It answers "where does row i start" in O(log n) after any size change,
//! which is how the table reports textbook starts without moving anything
//! when a segment in the middle grows, shrinks or is deleted.

#[derive(Clone, Debug, Default)]
pub(crate) struct Fenwick {
    // 1-based: tree[i - 1] holds the sum of rows (i - lowbit(i), i].
    tree: Vec<usize>,
}

fn lowbit(i: usize) -> usize {
    i & i.wrapping_neg()
}

impl Fenwick {
    /// Sum of rows `0..row`.
    pub(crate) fn prefix(&self, row: usize) -> usize {
        let mut i = row.min(self.tree.len());
        let mut sum = 0;
        while i > 0 {
            sum += self.tree[i - 1];
            i -= lowbit(i);
        }
        sum
    }

    /// Appends a row holding `value`.
    pub(crate) fn push(&mut self, value: usize) {
        let i = self.tree.len() + 1;
        // The new node covers (i - lowbit(i), i]: its own value plus the
        // rows before it in that range, which are already in the tree.
        let covered = self.prefix(i - 1) - self.prefix(i - lowbit(i));
        self.tree.push(value + covered);
    }

    /// Removes the last row (whose value must already be known to the caller).
    pub(crate) fn pop(&mut self) {
        self.tree.pop();
    }

    /// Adds `delta` (which may be negative) to `row`.
    pub(crate) fn add(&mut self, row: usize, delta: isize) {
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

    /// Prefix sums stay right through pushes, adds, pops and rebuilds.
    #[test]
    fn prefix_sums() {
        let values = [5usize, 3, 5, 6, 0, 7, 1, 2, 9];
        let mut f = Fenwick::default();
        for v in values {
            f.push(v);
        }
        let check = |f: &Fenwick, vals: &[usize]| {
            for i in 0..=vals.len() {
                assert_eq!(f.prefix(i), vals[..i].iter().sum::<usize>(), "prefix {i}");
            }
        };
        check(&f, &values);
        let mut vals = values.to_vec();
        f.add(1, -3);
        vals[1] = 0;
        f.add(6, 10);
        vals[6] = 11;
        check(&f, &vals);
        f.pop();
        vals.pop();
        check(&f, &vals);
        f.push(4);
        vals.push(4);
        check(&f, &vals);
        let mut g = Fenwick::default();
        g.rebuild(vals.iter().copied());
        check(&g, &vals);
    }
}
