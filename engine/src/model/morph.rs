//! Morph targets applied on the CPU: a part's vertices moved by its
//! targets' changes at animated weights (for picking, and where the GPU
//! cannot morph).

use glam::Vec3;

use super::MeshPart;

/// The morph targets (of `count`) that `weights` move from the
/// `defaults` the vertices were read at, and by how much each: `(target,
/// weight - default)`, those that do not move (or whose change is not a
/// number) left out, and none past the targets there are.
pub(crate) fn morph_steps<'a>(
    count: usize,
    weights: &'a [f32],
    defaults: &'a [f32],
) -> impl Iterator<Item = (usize, f32)> + 'a {
    weights
        .iter()
        .take(count)
        .enumerate()
        .map(|(k, w)| (k, w - defaults.get(k).copied().unwrap_or(0.0)))
        .filter(|(_, by)| *by != 0.0 && by.is_finite())
}

impl MeshPart {
    /// This part at morph `weights` (one a target; missing ones at the
    /// file's), given the `defaults` its vertices were read at (the
    /// mesh's [`weights`](super::Mesh::weights)): each vertex moved by
    /// every target's change times how far its weight is from the
    /// default, normals and tangents turned alike and made unit again,
    /// the bounds made anew. A part without targets is itself.
    pub fn morphed(&self, weights: &[f32], defaults: &[f32]) -> MeshPart {
        let mut out = self.clone();
        let t = &self.targets;
        let n = self.positions.len();
        let mut changed = false;
        for (k, by) in morph_steps(t.count, weights, defaults) {
            changed = true;
            let add = |to: &mut [Vec3], from: &[Vec3]| {
                if let Some(delta) = from.get(k * n..(k + 1) * n) {
                    for (v, d) in to.iter_mut().zip(delta) {
                        *v += *d * by;
                    }
                }
            };
            add(&mut out.positions, &t.positions);
            if out.normals.len() == n {
                add(&mut out.normals, &t.normals);
            }
            if out.tangents.len() == n
                && let Some(delta) = t.tangents.get(k * n..(k + 1) * n)
            {
                for (v, d) in out.tangents.iter_mut().zip(delta) {
                    *v += (*d * by).extend(0.0);
                }
            }
        }
        if changed {
            for (v, was) in out.normals.iter_mut().zip(&self.normals) {
                *v = v.try_normalize().unwrap_or(*was);
            }
            for (v, was) in out.tangents.iter_mut().zip(&self.tangents) {
                *v = v
                    .truncate()
                    .try_normalize()
                    .map_or(*was, |d| d.extend(was.w));
            }
            out.bounds = super::Aabb::of(&out.positions);
        }
        out
    }
}
