//! The 3D pass's pipelines, each compiled for exactly what one kind of
//! draw uses, made on first use and kept by their key.

#[allow(clippy::wildcard_imports)]
use super::*;

/// Which pipeline family a material is drawn by.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub(super) enum Pass {
    /// Depth-tested and written, no discard (early depth test).
    #[default]
    Opaque = 0,
    /// As opaque, cutting out below the material's alpha cutoff.
    Mask = 1,
    /// Blended, farthest first, depth tested but not written.
    Blend = 2,
}

/// What a pipeline is specialised for. On a software rasterizer both
/// sides of a branch run (under a mask), so a texture a material lacks
/// would still be sampled, and a shader that may discard loses the early
/// depth test: each material's pipeline is compiled with exactly what it
/// uses (override constants), so the driver drops the rest.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub(super) struct Pipeline {
    /// Blended ones sort last.
    pub(super) pass: Pass,
    /// The shader's `features` bits: textures used, unlit.
    pub(super) features: u32,
    /// Back faces drawn.
    pub(super) double_sided: bool,
    /// Every light of the frame is directional: the falloff and cone
    /// arithmetic is compiled out (most outdoor scenes have only a sun).
    pub(super) suns_only: bool,
    /// What the shadow code reads. Fixed per pipeline, as
    /// `features`: on a software rasterizer code behind a branch (or a
    /// loop of no turns) costs every pixel it is compiled for.
    pub(super) shadows: ShadowReads,
    /// The tile's light (its place plus one; 0 none) that is the frame's
    /// hard sun, where `shadows.hard_sun`: its shadow is placed by the
    /// vertex shader (mesh_shadow.wgsl's `sun_slot`).
    pub(super) sun: u8,
    /// How many lights the tile drawn has (see `tiles`): the shader's
    /// light loop is compiled for that count. A count in a uniform would
    /// be one too, by lavapipe, but afresh (and slowly) whenever it
    /// changes between draws.
    pub(super) lights: u8,
    /// Some instance drawn by it is tinted or highlighted: tint and
    /// highlight are handed to its fragments (else they are constants,
    /// one varying fewer at every vertex and fragment).
    pub(super) look: bool,
    /// Its instances' transforms mirror (a negative determinant): their
    /// triangles wind the other way round, so front faces are clockwise
    /// (as glTF asks).
    pub(super) mirrored: bool,
    /// The material's metallic factor is 0, so its specular colour is
    /// the same grey 0.04 for every pixel: the Fresnel term is worked out
    /// once, not per channel (a constant the compiler folds, as a
    /// hand-written shader for one material would).
    pub(super) dielectric: bool,
}

/// The `features` bits of a material's textures (one a slot).
pub(super) const TEXTURES: u32 = 31;
/// The textures that colour the surface or set its roughness: base
/// colour and metallic-roughness.
pub(super) const SURFACE_TEXTURES: u32 = 3;
/// The `features` bit of a mesh with vertex colours.
pub(super) const VERTEX_COLOURS: u32 = 64;
/// The `features` bit of a material with a normal map.
pub(super) const NORMAL_MAP: u32 = 4;
/// The `features` bit of a material with a texture on coordinate set 1;
/// bit 8 + k says texture slot k is one.
pub(super) const SECOND_UV: u32 = 128;
/// What a pipeline's shadow code reads: shadow maps, contact shadows,
/// and which kinds of maps the frame has. All false without the
/// `shadows` feature.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub(super) struct ShadowReads {
    /// Shadow maps are read.
    pub maps: bool,
    /// Contact shadows are marched.
    pub contact: bool,
    /// The frame has sun cascades.
    pub sun_maps: bool,
    /// The frame has spot light maps.
    pub spot_maps: bool,
    /// The frame has point light cube faces.
    pub point_maps: bool,
    /// The frame has a hard sun (see `shadow_plan::hard_sun`), read by
    /// its own path, not by `maps`.
    pub hard_sun: bool,
}

impl ShadowReads {
    /// True when the pipeline reads any shadow.
    pub(super) fn any(self) -> bool {
        self != ShadowReads::default()
    }

    /// What a pipeline drawing where no shadow falls reads: contact
    /// shadows still (they are not bounded), no maps.
    pub(super) fn outside_shadows(self) -> ShadowReads {
        ShadowReads {
            contact: self.contact,
            ..ShadowReads::default()
        }
    }

    /// The kinds of maps as mesh_shadow.wgsl's `map_kinds` bits: 1 suns,
    /// 2 spots, 4 points.
    #[cfg(feature = "shadows")]
    pub(super) fn map_kinds(self) -> u32 {
        u32::from(self.sun_maps) | u32::from(self.spot_maps) << 1 | u32::from(self.point_maps) << 2
    }

    /// Marks the kind of map a shadowing light of glTF-style `kind` has
    /// (1 directional, 2 spot, 3 point: `shadow_plan`'s light index).
    #[cfg(feature = "shadows")]
    pub(super) fn with_kind(mut self, kind: u32) -> ShadowReads {
        match kind {
            1 => self.sun_maps = true,
            2 => self.spot_maps = true,
            3 => self.point_maps = true,
            _ => {}
        }
        self
    }
}

impl MeshPass {
    /// Makes the pipeline for `key` if it is not made yet.
    pub(super) fn make_pipeline(&mut self, device: &wgpu::Device, key: Pipeline) {
        if self.pipelines.contains_key(&key) {
            return;
        }
        let blend = key.pass == Pass::Blend;
        let label = format!(
            "mesh {:?} {:#x}{}",
            key.pass,
            key.features,
            if key.double_sided {
                " double-sided"
            } else {
                ""
            }
        );
        let extras = key.features & EXTRA_FEATURES != 0;
        // The entry points with tint and highlight varyings.
        let looked = key.look || extras;
        let constants = [
            ("cutout", f64::from(u8::from(key.pass == Pass::Mask))),
            ("blended", f64::from(u8::from(key.pass == Pass::Blend))),
            ("features", f64::from(key.features)),
            ("suns_only", f64::from(u8::from(key.suns_only))),
            ("tile_lights", f64::from(key.lights)),
            ("encode", f64::from(u8::from(!self.format.is_srgb()))),
            ("double_sided", f64::from(u8::from(key.double_sided))),
            ("dielectric", f64::from(u8::from(key.dielectric))),
            ("looked", f64::from(u8::from(looked))),
            (
                "fixed_surface",
                f64::from(u8::from(!looked && key.features & SURFACE_TEXTURES == 0)),
            ),
            // Finding which lights reach a pixel first pays only where a
            // tile has several, some of which may not shine there (every
            // loop runs at least once, under a mask if need be).
            (
                "reach_first",
                f64::from(u8::from(
                    key.lights > 1 && (key.shadows.any() || !key.suns_only),
                )),
            ),
            #[cfg(feature = "shadows")]
            ("shadow_maps_on", f64::from(u8::from(key.shadows.maps))),
            #[cfg(feature = "shadows")]
            ("contact_on", f64::from(u8::from(key.shadows.contact))),
            #[cfg(feature = "shadows")]
            ("map_kinds", f64::from(key.shadows.map_kinds())),
            #[cfg(feature = "shadows")]
            ("sun_slot", f64::from(key.sun)),
        ];
        // The vertex stage reads only the hard sun's place.
        #[cfg(feature = "shadows")]
        let vertex_constants = [("sun_slot", f64::from(key.sun))];
        #[cfg(not(feature = "shadows"))]
        let vertex_constants: [(&str, f64); 0] = [];
        // Each pipeline fetches and hands on only what its material and
        // instances use (see mesh.wgsl's BareIn): without vertex
        // colours, a normal map or a second uv set no colour, tangent or
        // second uv; untinted and unhighlighted, no tint or highlight;
        // without textures no uv either. A declared attribute is fetched,
        // read or not.
        // A tile with the hard sun hands on its places too
        // (mesh_shadow.wgsl's `_sun` entry points).
        let sun = key.sun > 0;
        let (vs, fs, attributes): (_, _, &[wgpu::VertexAttribute]) = match () {
            _ if extras && sun => ("mesh_sun_vs", "mesh_sun_fs", &VERTEX_ATTRIBUTES),
            _ if extras => ("mesh_vs", "mesh_fs", &VERTEX_ATTRIBUTES),
            _ if key.look && sun => (
                "mesh_plain_sun_vs",
                "mesh_plain_sun_fs",
                &VERTEX_ATTRIBUTES[..3],
            ),
            _ if key.look => ("mesh_plain_vs", "mesh_plain_fs", &VERTEX_ATTRIBUTES[..3]),
            _ if key.features & TEXTURES != 0 && sun => {
                ("mesh_uv_sun_vs", "mesh_uv_sun_fs", &VERTEX_ATTRIBUTES[..3])
            }
            _ if key.features & TEXTURES != 0 => {
                ("mesh_uv_vs", "mesh_uv_fs", &VERTEX_ATTRIBUTES[..3])
            }
            _ if sun => (
                "mesh_bare_sun_vs",
                "mesh_bare_sun_fs",
                &VERTEX_ATTRIBUTES[..2],
            ),
            _ => ("mesh_bare_vs", "mesh_bare_fs", &VERTEX_ATTRIBUTES[..2]),
        };
        // The rows, and the tint and highlight where they are read.
        let per_instance = &INSTANCE_ATTRIBUTES[..if looked { 5 } else { 3 }];
        let pipeline = device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
            label: Some(&label),
            layout: Some(&self.layout),
            vertex: wgpu::VertexState {
                module: &self.shader,
                entry_point: Some(vs),
                compilation_options: wgpu::PipelineCompilationOptions {
                    constants: &vertex_constants,
                    ..Default::default()
                },
                buffers: &[
                    Some(wgpu::VertexBufferLayout {
                        array_stride: std::mem::size_of::<Vertex>() as u64,
                        step_mode: wgpu::VertexStepMode::Vertex,
                        attributes,
                    }),
                    Some(wgpu::VertexBufferLayout {
                        array_stride: std::mem::size_of::<Instance>() as u64,
                        step_mode: wgpu::VertexStepMode::Instance,
                        attributes: per_instance,
                    }),
                    extras.then_some(wgpu::VertexBufferLayout {
                        array_stride: std::mem::size_of::<VertexExtra>() as u64,
                        step_mode: wgpu::VertexStepMode::Vertex,
                        attributes: &EXTRA_ATTRIBUTES,
                    }),
                ],
            },
            primitive: wgpu::PrimitiveState {
                topology: wgpu::PrimitiveTopology::TriangleList,
                front_face: if key.mirrored {
                    wgpu::FrontFace::Cw
                } else {
                    wgpu::FrontFace::Ccw
                },
                cull_mode: (!key.double_sided).then_some(wgpu::Face::Back),
                ..Default::default()
            },
            depth_stencil: Some(wgpu::DepthStencilState {
                format: DEPTH_FORMAT,
                depth_write_enabled: Some(!blend),
                // Reversed depth: nearer is greater.
                depth_compare: Some(wgpu::CompareFunction::Greater),
                stencil: Default::default(),
                bias: Default::default(),
            }),
            multisample: Default::default(),
            fragment: Some(wgpu::FragmentState {
                module: &self.shader,
                entry_point: Some(fs),
                compilation_options: wgpu::PipelineCompilationOptions {
                    constants: &constants,
                    ..Default::default()
                },
                targets: &[Some(wgpu::ColorTargetState {
                    format: self.format,
                    blend: blend.then_some(wgpu::BlendState::ALPHA_BLENDING),
                    write_mask: wgpu::ColorWrites::ALL,
                })],
            }),
            multiview_mask: None,
            cache: None,
        });
        self.pipelines.insert(key, pipeline);
    }
}
