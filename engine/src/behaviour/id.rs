//! Typed ids of what a stage and a floor hold, so an actor's id cannot be
//! passed where a box's is wanted: each is the position of its thing in
//! its list, and indexes that list (`stage.actors[hero]`,
//! `floor.boxes()[door]`) as a plain number still does.

/// A typed position in a list, and the `Index` of the list by it (the
/// list's type is named where the thing is defined, so this file imports
/// nothing of the stage or the floor).
macro_rules! typed_index {
    ($id:ident indexes $thing:ty) => {
        impl std::ops::Index<$id> for [$thing] {
            type Output = $thing;
            fn index(&self, id: $id) -> &$thing {
                &self[id.index()]
            }
        }
        impl std::ops::IndexMut<$id> for [$thing] {
            fn index_mut(&mut self, id: $id) -> &mut $thing {
                &mut self[id.index()]
            }
        }
        impl std::ops::Index<$id> for Vec<$thing> {
            type Output = $thing;
            fn index(&self, id: $id) -> &$thing {
                &self[id.index()]
            }
        }
        impl std::ops::IndexMut<$id> for Vec<$thing> {
            fn index_mut(&mut self, id: $id) -> &mut $thing {
                &mut self[id.index()]
            }
        }
    };
}
pub(crate) use typed_index;

macro_rules! id {
    ($(#[$doc:meta])* $id:ident) => {
        $(#[$doc])*
        #[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
        pub struct $id(u32);

        impl $id {
            /// Its position in its list.
            pub fn index(self) -> usize {
                self.0 as usize
            }

            /// The id of the thing at `index`, the `index`-th added
            /// (counting from 0): ids are positions, so a game that adds
            /// its hero first may name it `new(0)` in a constant.
            pub const fn new(index: u32) -> $id {
                $id(index)
            }

            /// The id of the thing at `index` (lists hold at most
            /// `u32::MAX` things).
            pub(crate) fn at(index: usize) -> $id {
                $id(index as u32)
            }
        }
    };
}

id!(
    /// An actor on a [`Stage`](super::Stage): what
    /// [`add_actor`](super::Stage::add_actor) returns, indexing
    /// [`Stage::actors`](super::Stage::actors).
    ActorId
);
id!(
    /// An item on a [`Stage`](super::Stage): what
    /// [`add_item`](super::Stage::add_item) returns, indexing
    /// [`Stage::items`](super::Stage::items).
    ItemId
);
id!(
    /// A walk box of a [`Floor`](super::Floor), indexing
    /// [`Floor::boxes`](super::Floor::boxes).
    BoxId
);
