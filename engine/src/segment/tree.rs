//! A dynamic bounding-box tree: the spatial index behind picking and
//! view queries.
//!
//! Each leaf holds one item's box grown by a margin (its *fat* box), so
//! an item that moves a little stays in its leaf and costs one
//! containment test; only one that leaves its fat box is taken out and
//! put back (O(log n)), its new fat box stretched four moves ahead along
//! the way it went (Box2D's displacement prediction; not for a jump, which
//! is a teleport), so a steady walker is put back once in several moves,
//! not every one. Inserting walks down to the sibling that grows
//! least (the surface-area heuristic), and the way back up is kept
//! balanced by AVL-style rotations, so items created in order (a tile
//! map row by row) do not make a list of it.

/// A box the tree can hold: 2D rectangles here, 3D boxes alike.
pub(crate) trait TreeBox: Copy + PartialEq {
    /// Both boxes.
    fn union(&self, other: &Self) -> Self;
    /// The cost of visiting a node with this box (perimeter in 2D,
    /// surface area in 3D).
    fn cost(&self) -> f32;
    /// True when `other` lies wholly inside.
    fn encloses(&self, other: &Self) -> bool;
    /// The box grown by a share of its size on every side.
    fn fattened(&self) -> Self;
    /// The box and where it will be after `times` more moves like the
    /// one from `was` (the box it was) to it.
    fn ahead(&self, was: &Self, times: f32) -> Self;
}

const NONE: u32 = u32::MAX;

#[derive(Clone, Debug)]
struct Node<B> {
    bounds: B,
    parent: u32,
    /// Children (`NONE` for a leaf).
    left: u32,
    right: u32,
    /// Leaves are 0; `-1` marks a free node.
    height: i32,
    /// A leaf's item.
    item: u32,
}

/// The tree; leaves are named by the `u32` [`insert`](Self::insert)
/// returns.
#[derive(Clone, Debug)]
pub(crate) struct Tree<B> {
    nodes: Vec<Node<B>>,
    free: Vec<u32>,
    root: u32,
}

impl<B> Default for Tree<B> {
    fn default() -> Self {
        Tree {
            nodes: Vec::new(),
            free: Vec::new(),
            root: NONE,
        }
    }
}

impl<B: TreeBox> Tree<B> {
    /// Adds `item` with its tight box; returns its leaf.
    pub fn insert(&mut self, item: u32, tight: B) -> u32 {
        let leaf = self.alloc(Node {
            bounds: tight.fattened(),
            parent: NONE,
            left: NONE,
            right: NONE,
            height: 0,
            item,
        });
        self.insert_leaf(leaf);
        leaf
    }

    /// Takes a leaf out.
    pub fn remove(&mut self, leaf: u32) {
        self.remove_leaf(leaf);
        self.nodes[leaf as usize].height = -1;
        self.free.push(leaf);
    }

    /// Gives a leaf its item's new tight box (`was` the one before):
    /// nothing to do while it stays inside the fat one.
    pub fn update(&mut self, leaf: u32, tight: B, was: &B) {
        if self.nodes[leaf as usize].bounds.encloses(&tight) {
            return;
        }
        self.remove_leaf(leaf);
        self.nodes[leaf as usize].bounds = tight.ahead(was, 4.0).fattened();
        self.insert_leaf(leaf);
    }

    /// Every item, in no order (the leaves, read straight off the node
    /// list).
    pub fn items(&self) -> impl Iterator<Item = u32> + '_ {
        self.nodes.iter().filter(|n| n.height == 0).map(|n| n.item)
    }

    /// Calls `visit` with every item whose fat box `hits` accepts, where
    /// `hits` also decides which branches to enter.
    pub fn query(&self, hits: impl Fn(&B) -> bool, mut visit: impl FnMut(u32)) {
        if self.root == NONE {
            return;
        }
        let mut stack: smallvec::SmallVec<[u32; 64]> = smallvec::smallvec![self.root];
        while let Some(i) = stack.pop() {
            let node = &self.nodes[i as usize];
            if !hits(&node.bounds) {
                continue;
            }
            if node.left == NONE {
                visit(node.item);
            } else {
                stack.push(node.left);
                stack.push(node.right);
            }
        }
    }

    /// Visits items nearest first by `key`, a lower bound of an item's
    /// own distance computed from a box (along a ray, from a point;
    /// `None` for a box that cannot hold a hit), until the next box is
    /// farther than the best hit so far (or than `limit`, a hit found
    /// elsewhere): `visit` gives an item's exact distance, or `None` when
    /// it does not count.
    pub fn nearest_first(
        &self,
        limit: f32,
        key: impl Fn(&B) -> Option<f32>,
        mut visit: impl FnMut(u32) -> Option<f32>,
    ) {
        /// A node to visit, ordered so the heap pops the nearest.
        #[derive(PartialEq)]
        struct Next(f32, u32);
        impl Eq for Next {}
        impl PartialOrd for Next {
            fn partial_cmp(&self, o: &Self) -> Option<std::cmp::Ordering> {
                Some(self.cmp(o))
            }
        }
        impl Ord for Next {
            fn cmp(&self, o: &Self) -> std::cmp::Ordering {
                o.0.total_cmp(&self.0)
            }
        }
        if self.root == NONE {
            return;
        }
        let mut best = limit;
        let mut heap = std::collections::BinaryHeap::new();
        if let Some(k) = key(&self.nodes[self.root as usize].bounds) {
            heap.push(Next(k, self.root));
        }
        while let Some(Next(k, i)) = heap.pop() {
            if k > best {
                break;
            }
            let node = &self.nodes[i as usize];
            if node.left == NONE {
                if let Some(d) = visit(node.item) {
                    best = best.min(d);
                }
                continue;
            }
            for c in [node.left, node.right] {
                if let Some(k) = key(&self.nodes[c as usize].bounds)
                    && k <= best
                {
                    heap.push(Next(k, c));
                }
            }
        }
    }

    fn alloc(&mut self, node: Node<B>) -> u32 {
        match self.free.pop() {
            Some(i) => {
                self.nodes[i as usize] = node;
                i
            }
            None => {
                self.nodes.push(node);
                (self.nodes.len() - 1) as u32
            }
        }
    }

    fn insert_leaf(&mut self, leaf: u32) {
        if self.root == NONE {
            self.root = leaf;
            self.nodes[leaf as usize].parent = NONE;
            return;
        }
        let bounds = self.nodes[leaf as usize].bounds;
        // Down to the sibling that the leaf would grow least.
        let mut at = self.root;
        while self.nodes[at as usize].left != NONE {
            let node = &self.nodes[at as usize];
            let (l, r) = (node.left, node.right);
            let combined = node.bounds.union(&bounds).cost();
            // Making a new parent here costs the combined box twice
            // (itself and its share pushed to every ancestor).
            let here = 2.0 * combined;
            let inherited = 2.0 * (combined - node.bounds.cost());
            let descend = |c: u32| {
                let child = &self.nodes[c as usize].bounds;
                let grown = child.union(&bounds).cost();
                let extra = if self.nodes[c as usize].left == NONE {
                    grown
                } else {
                    grown - child.cost()
                };
                extra + inherited
            };
            let (cost_l, cost_r) = (descend(l), descend(r));
            if here < cost_l && here < cost_r {
                break;
            }
            at = if cost_l < cost_r { l } else { r };
        }
        let sibling = at;
        let old_parent = self.nodes[sibling as usize].parent;
        let new_parent = self.alloc(Node {
            bounds: self.nodes[sibling as usize].bounds.union(&bounds),
            parent: old_parent,
            left: sibling,
            right: leaf,
            height: self.nodes[sibling as usize].height + 1,
            item: NONE,
        });
        self.nodes[sibling as usize].parent = new_parent;
        self.nodes[leaf as usize].parent = new_parent;
        self.replace_child(old_parent, sibling, new_parent);
        self.refit_from(new_parent);
    }

    fn remove_leaf(&mut self, leaf: u32) {
        if leaf == self.root {
            self.root = NONE;
            return;
        }
        let parent = self.nodes[leaf as usize].parent;
        let grand = self.nodes[parent as usize].parent;
        let sibling = {
            let p = &self.nodes[parent as usize];
            if p.left == leaf { p.right } else { p.left }
        };
        self.replace_child(grand, parent, sibling);
        self.nodes[sibling as usize].parent = grand;
        if grand != NONE {
            self.refit_from(grand);
        }
        self.nodes[parent as usize].height = -1;
        self.free.push(parent);
    }

    /// Puts `new` where `old` was among `parent`'s children (at the root
    /// when `parent` is `NONE`); `new`'s parent is the caller's to set.
    fn replace_child(&mut self, parent: u32, old: u32, new: u32) {
        if parent == NONE {
            self.root = new;
            return;
        }
        let p = &mut self.nodes[parent as usize];
        if p.left == old {
            p.left = new;
        } else {
            p.right = new;
        }
    }

    /// Balances and refits every node from `at` to the root.
    ///
    /// `at` is always refitted; above it the walk stops at the first
    /// ancestor that neither turns nor changes (then none above it can):
    /// a move deep in a big tree rarely changes more than a few levels,
    /// and each level is a cache miss.
    fn refit_from(&mut self, mut at: u32) {
        let mut first = true;
        while at != NONE {
            let balanced = self.balance(at);
            let turned = balanced != at;
            at = balanced;
            let (l, r) = (self.nodes[at as usize].left, self.nodes[at as usize].right);
            let (bl, br) = (&self.nodes[l as usize], &self.nodes[r as usize]);
            let (height, bounds) = (1 + bl.height.max(br.height), bl.bounds.union(&br.bounds));
            let node = &mut self.nodes[at as usize];
            if !first && !turned && node.height == height && node.bounds == bounds {
                return;
            }
            first = false;
            node.height = height;
            node.bounds = bounds;
            at = node.parent;
        }
    }

    /// Rotates the taller grandchild up where `a`'s children differ in
    /// height by more than one; returns the node now where `a` was.
    fn balance(&mut self, a: u32) -> u32 {
        let (l, r) = (self.nodes[a as usize].left, self.nodes[a as usize].right);
        if self.nodes[a as usize].height < 2 {
            return a;
        }
        let diff = self.nodes[r as usize].height - self.nodes[l as usize].height;
        if diff > 1 {
            self.rotate_up(a, r, l)
        } else if diff < -1 {
            self.rotate_up(a, l, r)
        } else {
            a
        }
    }

    /// `tall` (a child of `a`) takes `a`'s place; `a` keeps `short` and
    /// the shorter of `tall`'s children, `tall` keeps the taller.
    fn rotate_up(&mut self, a: u32, tall: u32, short: u32) -> u32 {
        let (f, g) = (
            self.nodes[tall as usize].left,
            self.nodes[tall as usize].right,
        );
        let a_parent = self.nodes[a as usize].parent;
        self.nodes[tall as usize].parent = a_parent;
        self.nodes[a as usize].parent = tall;
        self.replace_child(a_parent, a, tall);
        let (keep, give) = if self.nodes[f as usize].height > self.nodes[g as usize].height {
            (f, g)
        } else {
            (g, f)
        };
        self.nodes[tall as usize].left = a;
        self.nodes[tall as usize].right = keep;
        self.nodes[a as usize].left = short;
        self.nodes[a as usize].right = give;
        self.nodes[give as usize].parent = a;
        let (bs, bg) = (&self.nodes[short as usize], &self.nodes[give as usize]);
        let (a_bounds, a_height) = (bs.bounds.union(&bg.bounds), 1 + bs.height.max(bg.height));
        let node = &mut self.nodes[a as usize];
        node.bounds = a_bounds;
        node.height = a_height;
        let bk = &self.nodes[keep as usize];
        let (t_bounds, t_height) = (a_bounds.union(&bk.bounds), 1 + a_height.max(bk.height));
        let node = &mut self.nodes[tall as usize];
        node.bounds = t_bounds;
        node.height = t_height;
        tall
    }

    /// The tree's height (a leaf alone is 0), for tests of its balance.
    #[cfg(test)]
    fn height(&self) -> i32 {
        if self.root == NONE {
            -1
        } else {
            self.nodes[self.root as usize].height
        }
    }
}

/// A box type's `TreeBox`: `$cost` is the cost of visiting a box of
/// extent `d` (its perimeter's or surface's share).
macro_rules! tree_box {
    ($box:ty, |$d:ident| $cost:expr) => {
        impl TreeBox for $box {
            fn union(&self, other: &Self) -> Self {
                <$box>::union(*self, *other)
            }

            fn cost(&self) -> f32 {
                let $d = self.max - self.min;
                $cost
            }

            fn encloses(&self, other: &Self) -> bool {
                self.min.cmple(other.min).all() && self.max.cmpge(other.max).all()
            }

            fn fattened(&self) -> Self {
                let margin = 0.125 * (self.max - self.min).max_element();
                Self {
                    min: self.min - margin,
                    max: self.max + margin,
                }
            }

            fn ahead(&self, was: &Self, times: f32) -> Self {
                let step = (self.min + self.max - was.min - was.max) * 0.5;
                let size = (self.max - self.min).max_element();
                // A jump further than twice its size is a teleport, not a
                // walk: predicting it would stretch the box over half the
                // world.
                if !step.is_finite() || step.abs().max_element() > 2.0 * size {
                    return *self;
                }
                let step = step * times;
                let moved = Self {
                    min: self.min + step,
                    max: self.max + step,
                };
                <$box>::union(*self, moved)
            }
        }
    };
}

tree_box!(crate::primitive::Rect, |d| d.x + d.y);
tree_box!(crate::mesh::Aabb, |d| d.x * d.y + d.y * d.z + d.z * d.x);

#[cfg(test)]
mod tests {
    use super::*;
    use crate::primitive::Rect;
    use glam::Vec2;

    fn cell(i: u32) -> Rect {
        let at = Vec2::new((i % 100) as f32, (i / 100) as f32);
        Rect {
            min: at,
            max: at + Vec2::splat(1.0),
        }
    }

    fn found(tree: &Tree<Rect>, p: Vec2) -> Vec<u32> {
        let mut items = Vec::new();
        tree.query(|b| b.contains(p), |i| items.push(i));
        items.sort();
        items
    }

    #[test]
    fn items_made_in_order_make_a_balanced_tree() {
        let mut tree = Tree::default();
        for i in 0..10_000 {
            tree.insert(i, cell(i));
        }
        // A perfectly balanced tree of 10,000 leaves is 14 high; AVL
        // rotations keep it within 1.44 times that.
        assert!(tree.height() <= 20, "height {}", tree.height());
        // The cell (3, 2) and its fat neighbours, no others.
        let items = found(&tree, Vec2::new(3.5, 2.5));
        assert!(items.contains(&203), "{items:?}");
        assert!(
            items
                .iter()
                .all(|i| cell(*i).grow(0.125).contains(Vec2::new(3.5, 2.5)))
        );
    }

    #[test]
    fn removed_and_moved_items_are_found_where_they_are() {
        let mut tree = Tree::default();
        let leaves: Vec<u32> = (0..500).map(|i| tree.insert(i, cell(i))).collect();
        for i in (0..500).step_by(2) {
            tree.remove(leaves[i as usize]);
        }
        assert_eq!(found(&tree, Vec2::new(0.5, 0.5)), Vec::<u32>::new());
        assert_eq!(found(&tree, Vec2::new(1.5, 0.5)), [1]);
        // A small move stays in the fat box; a far one reinserts.
        tree.update(leaves[1], cell(1), &cell(1));
        let far = Rect {
            min: Vec2::new(500.0, 500.0),
            max: Vec2::new(501.0, 501.0),
        };
        tree.update(leaves[3], far, &cell(3));
        assert_eq!(found(&tree, Vec2::new(500.5, 500.5)), [3]);
        assert_eq!(found(&tree, Vec2::new(3.5, 0.5)), Vec::<u32>::new());
        assert!(tree.height() <= 12, "height {}", tree.height());
    }
}
