//! Who stands near whom: a uniform grid of the actors' places, rebuilt
//! once a tick, so keeping walkers apart costs each walker its neighbours
//! rather than everyone.

use std::collections::HashMap;

use glam::Vec2;

use super::id::ActorId;

/// The actors by grid cell, as they stood when the tick began.
#[derive(Clone, Debug, Default)]
pub(crate) struct Crowd {
    /// Cell side: two of the widest radii plus two of the longest steps,
    /// so anyone who could touch a walker this tick (both having moved a
    /// step since the grid was built) is in its cell or the eight around.
    cell: f32,
    /// The largest radius; 0 when no one keeps a distance.
    pub max_radius: f32,
    cells: HashMap<(i32, i32), Vec<ActorId>>,
}

/// Where an actor stands, as the crowd files it.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Standing {
    pub pos: Vec2,
    pub radius: f32,
    /// The longest step it takes in a tick.
    pub step: f32,
}

impl Crowd {
    /// Files every actor under its cell (reusing last tick's lists), each
    /// given by where it stands, its radius and its longest step a tick,
    /// in actor order (the crowd knows nothing else of actors).
    pub fn rebuild(&mut self, actors: impl Iterator<Item = Standing> + Clone) {
        self.max_radius = actors.clone().map(|a| a.radius).fold(0.0, f32::max);
        for list in self.cells.values_mut() {
            list.clear();
        }
        if self.max_radius <= 0.0 || !self.max_radius.is_finite() {
            return;
        }
        let step = actors.clone().map(|a| a.step).fold(0.0, f32::max);
        self.cell = (2.0 * self.max_radius + 2.0 * step).max(1.0);
        if !self.cell.is_finite() {
            self.cell = f32::MAX;
        }
        for (id, a) in actors.enumerate() {
            self.cells
                .entry(self.cell_of(a.pos))
                .or_default()
                .push(ActorId::at(id));
        }
        // Forget cells no one has stood in for a tick: a crowd that
        // wanders does not grow the map.
        self.cells.retain(|_, list| !list.is_empty());
    }

    fn cell_of(&self, p: Vec2) -> (i32, i32) {
        let c = (p / self.cell).floor();
        // Saturating casts: a far-off or non-finite place files at the edge.
        (c.x as i32, c.y as i32)
    }

    /// The actors filed in `p`'s cell and the eight around it (none when
    /// no one keeps a distance: then every list is empty).
    pub fn near(&self, p: Vec2) -> impl Iterator<Item = ActorId> + '_ {
        let (cx, cy) = self.cell_of(p);
        (-1..=1)
            .flat_map(move |dy| {
                (-1..=1).map(move |dx| (cx.saturating_add(dx), cy.saturating_add(dy)))
            })
            .filter_map(|k| self.cells.get(&k))
            .flatten()
            .copied()
    }
}
