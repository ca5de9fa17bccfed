//! What a frame's views take in, for view culling: the 2D camera's world
//! rectangle, and the meshes the 3D pass draws — those in the 3D
//! camera's frustum and, with shadow maps on, those that can throw a
//! shadow onto them: a caster matters only if its shadow lands on
//! something drawn, so a mesh is kept when, carried along a sun's light,
//! it meets the box round the receivers in view (cut to the distance sun
//! shadows reach), or when it is in the reach of a lamp that lights the
//! view.

use glam::{UVec2, Vec3};
use smallvec::SmallVec;

use super::Renderer;
use crate::DisplayFile;
use crate::mesh::Aabb;
use crate::primitive::{LightKind, Rect};
use crate::view::{Camera3d, Frustum};

/// Which meshes a frame draws.
#[derive(Clone, Debug, Default)]
pub(crate) struct Solids {
    /// Those whose world box meets it, or can shadow into it; `None`:
    /// all of them (no 3D camera, or a light whose shadows reach
    /// anywhere).
    frustum: Option<Frustum>,
    /// Directions sunlight travels in (the frustum is swept back against
    /// each).
    suns: SmallVec<[Vec3; 2]>,
    /// Boxes round lamps whose light reaches into the frustum.
    lamps: SmallVec<[Aabb; 4]>,
    /// Round what in view may take a sun's shadow.
    receivers: Aabb,
}

impl Solids {
    /// True when a mesh with world box `b` may show in the frame.
    pub(crate) fn accepts(&self, b: &Aabb) -> bool {
        let Some(frustum) = &self.frustum else {
            return true;
        };
        frustum.meets(b)
            || self.suns.iter().any(|&d| b.meets_swept(d, &self.receivers))
            || self.lamps.iter().any(|l| l.overlaps(b))
    }
}

/// A frame's view: what [`Frame::encode_at`](super::encode::Frame::encode_at)
/// takes in.
#[derive(Clone, Debug)]
pub(crate) struct ViewVolume {
    /// The 2D camera's view of the world, grown by what may reach in.
    pub rect: Rect,
    /// The meshes drawn.
    pub solids: Solids,
}

impl Renderer {
    /// The meshes a frame of `file` on a `target_size` surface draws: see
    /// the module's notes.
    pub(super) fn solids_in_view(&self, file: &DisplayFile, target_size: UVec2) -> Solids {
        let Some(camera) = self.camera_3d.as_ref() else {
            return Solids::default();
        };
        let frustum = camera.frustum(target_size);
        let (mut suns, mut lamps) = (SmallVec::new(), SmallVec::new());
        let mut receivers = Aabb::EMPTY;
        if let Some(reach) = self.sun_shadow_reach() {
            for (world, light) in file.lights_at(self.alpha) {
                let aim = world * light.aim();
                match light.kind {
                    LightKind::Directional => {
                        suns.push(aim.transform_vector3(Vec3::NEG_Z).normalize_or(Vec3::NEG_Z))
                    }
                    LightKind::Point | LightKind::Spot { .. } => {
                        let Some(range) = light.range.filter(|r| r.is_finite()) else {
                            return Solids::default();
                        };
                        let at: Vec3 = aim.translation.into();
                        let lit = Aabb {
                            min: at - range,
                            max: at + range,
                        };
                        if !lit.min.is_finite() || !lit.max.is_finite() {
                            return Solids::default();
                        }
                        if frustum.meets(&lit) {
                            lamps.push(lit);
                        }
                    }
                }
            }
            if !suns.is_empty() {
                // What the frame draws in view, or all the view as deep
                // as sun shadows reach where a mesh's place is not known.
                let (known, unknown) = file.meshes_within(|b| frustum.meets(b));
                let near = near_view(camera, target_size, reach);
                receivers = match known {
                    _ if unknown => near,
                    Some(known) => known.intersection(&near),
                    None => Aabb::EMPTY,
                };
            }
        }
        Solids {
            frustum: Some(frustum),
            suns,
            lamps,
            receivers,
        }
    }

    /// How deep into the view sun shadows reach, when 3D frames draw
    /// shadow maps (the `shadows` feature, on); `None` when they do not.
    fn sun_shadow_reach(&self) -> Option<f32> {
        #[cfg(feature = "shadows")]
        {
            let s = self.shadows_3d.clamped();
            s.enabled.then_some(s.distance)
        }
        #[cfg(not(feature = "shadows"))]
        {
            None
        }
    }
}

/// The box round the part of the view from the near plane to `depth`
/// along the view (where a sun's shadow maps reach): its eight corners,
/// found back through the clip matrix. Not finite (a degenerate camera):
/// everywhere.
fn near_view(camera: &Camera3d, size: UVec2, depth: f32) -> Aabb {
    let clip = camera.clip_from_world(size);
    let inv = clip.inverse();
    let ahead = (camera.target - camera.eye).normalize_or(Vec3::NEG_Z);
    let far = clip * (camera.eye + ahead * depth).extend(1.0);
    let far_z = far.z / far.w;
    let corners = [1.0, far_z].into_iter().flat_map(|z| {
        [(-1.0, -1.0), (1.0, -1.0), (-1.0, 1.0), (1.0, 1.0)]
            .map(|(x, y)| inv.project_point3(Vec3::new(x, y, z)))
    });
    let b = corners.fold(Aabb::EMPTY, Aabb::grow);
    if b.min.is_finite() && b.max.is_finite() {
        b
    } else {
        Aabb {
            min: Vec3::NEG_INFINITY,
            max: Vec3::INFINITY,
        }
    }
}
