//! Metallic-roughness materials, their textures and samplers.

use glam::{Mat3, Vec2, Vec3, Vec4};

/// How a material's alpha is used.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum AlphaMode {
    /// Alpha ignored: fully opaque.
    Opaque,
    /// Cut out where alpha is below the cutoff.
    Mask(f32),
    /// Blended over what is behind (drawn after the opaque, back to
    /// front).
    Blend,
}

/// Texture wrapping along one axis.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Wrap {
    /// Repeats.
    Repeat,
    /// Repeats, mirrored every other time.
    MirroredRepeat,
    /// The edge texel continues.
    ClampToEdge,
}

/// Texel filtering.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Filter {
    /// The nearest texel.
    Nearest,
    /// Bilinear.
    Linear,
}

/// How a texture is sampled.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct Sampler {
    /// Wrapping across (u).
    pub wrap_u: Wrap,
    /// Wrapping down (v).
    pub wrap_v: Wrap,
    /// Filter when magnified.
    pub mag: Filter,
    /// Filter when minified.
    pub min: Filter,
    /// Whether minification uses mipmaps (generated on upload).
    pub mipmaps: bool,
}

impl Default for Sampler {
    /// glTF's default: repeat, linear, mipmapped.
    fn default() -> Self {
        Sampler {
            wrap_u: Wrap::Repeat,
            wrap_v: Wrap::Repeat,
            mag: Filter::Linear,
            min: Filter::Linear,
            mipmaps: true,
        }
    }
}

/// `KHR_texture_transform`: texture coordinates scaled, then rotated,
/// then offset.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct UvTransform {
    /// Added last.
    pub offset: Vec2,
    /// Radians, counter-clockwise in uv space.
    pub rotation: f32,
    /// Applied first.
    pub scale: Vec2,
}

impl Default for UvTransform {
    fn default() -> Self {
        UvTransform {
            offset: Vec2::ZERO,
            rotation: 0.0,
            scale: Vec2::ONE,
        }
    }
}

impl UvTransform {
    /// The transform as a matrix on `(u, v, 1)`, as the extension
    /// defines it (translation · rotation · scale).
    pub fn matrix(&self) -> Mat3 {
        let (s, c) = self.rotation.sin_cos();
        let t = Mat3::from_cols(Vec3::X, Vec3::Y, self.offset.extend(1.0));
        let r = Mat3::from_cols(Vec3::new(c, -s, 0.0), Vec3::new(s, c, 0.0), Vec3::Z);
        t * r * Mat3::from_diagonal(self.scale.extend(1.0))
    }
}

/// A texture a material uses.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TextureRef {
    /// Index into [`Model::images`](super::Model::images).
    pub image: usize,
    /// The texture coordinate set it samples: 0 ([`MeshPart::uvs`]) or 1
    /// ([`MeshPart::uvs1`]), glTF's `texCoord`.
    ///
    /// [`MeshPart::uvs`]: super::MeshPart::uvs
    /// [`MeshPart::uvs1`]: super::MeshPart::uvs1
    pub tex_coord: u32,
    /// How it is sampled.
    pub sampler: Sampler,
    /// Its uv transform.
    pub transform: UvTransform,
}

/// A metallic-roughness PBR material.
#[derive(Clone, Debug, PartialEq)]
pub struct Material {
    /// Its name, or `material{index}`.
    pub name: String,
    /// Base colour, linear RGBA, multiplied into the texture.
    pub base_color: Vec4,
    /// Base colour texture (sRGB).
    pub base_color_texture: Option<TextureRef>,
    /// Metalness, 0..1, multiplied into the texture's blue.
    pub metallic: f32,
    /// Roughness, 0..1, multiplied into the texture's green.
    pub roughness: f32,
    /// Metallic (blue) and roughness (green) texture, linear.
    pub metallic_roughness_texture: Option<TextureRef>,
    /// Tangent-space normal map.
    pub normal_texture: Option<TextureRef>,
    /// Scales the normal map's x and y.
    pub normal_scale: f32,
    /// Ambient occlusion in red.
    pub occlusion_texture: Option<TextureRef>,
    /// How much occlusion applies, 0..1.
    pub occlusion_strength: f32,
    /// Emitted light, linear RGB, multiplied into the texture: the
    /// emissive factor times `KHR_materials_emissive_strength`'s strength.
    pub emissive: Vec3,
    /// Emissive texture (sRGB).
    pub emissive_texture: Option<TextureRef>,
    /// How alpha is used.
    pub alpha: AlphaMode,
    /// Whether back faces are drawn (lit from their side).
    pub double_sided: bool,
    /// `KHR_materials_unlit`: base colour as it is, no lighting.
    pub unlit: bool,
}

impl Material {
    /// A plain, non-metallic material of `color` (sRGB, as a paint
    /// program shows it), rough as unpolished wood or painted plaster
    /// (roughness 0.8), for shapes made in code.
    pub fn color(color: crate::primitive::Color) -> Material {
        Material {
            name: "color".into(),
            base_color: color.to_linear(),
            metallic: 0.0,
            roughness: 0.8,
            ..Material::default()
        }
    }
}

impl From<crate::primitive::Color> for Material {
    /// [`Material::color`].
    fn from(color: crate::primitive::Color) -> Material {
        Material::color(color)
    }
}

impl Default for Material {
    /// glTF's default material: white, fully metallic, fully rough.
    fn default() -> Self {
        Material {
            name: "default".into(),
            base_color: Vec4::ONE,
            base_color_texture: None,
            metallic: 1.0,
            roughness: 1.0,
            metallic_roughness_texture: None,
            normal_texture: None,
            normal_scale: 1.0,
            occlusion_texture: None,
            occlusion_strength: 1.0,
            emissive: Vec3::ZERO,
            emissive_texture: None,
            alpha: AlphaMode::Opaque,
            double_sided: false,
            unlit: false,
        }
    }
}

fn wrap(w: gltf::texture::WrappingMode) -> Wrap {
    use gltf::texture::WrappingMode as W;
    match w {
        W::Repeat => Wrap::Repeat,
        W::MirroredRepeat => Wrap::MirroredRepeat,
        W::ClampToEdge => Wrap::ClampToEdge,
    }
}

fn sampler(s: gltf::texture::Sampler<'_>) -> Sampler {
    use gltf::texture::{MagFilter, MinFilter};
    let mag = match s.mag_filter() {
        Some(MagFilter::Nearest) => Filter::Nearest,
        _ => Filter::Linear,
    };
    let (min, mipmaps) = match s.min_filter() {
        Some(MinFilter::Nearest) => (Filter::Nearest, false),
        Some(MinFilter::Linear) => (Filter::Linear, false),
        Some(MinFilter::NearestMipmapNearest | MinFilter::NearestMipmapLinear) => {
            (Filter::Nearest, true)
        }
        _ => (Filter::Linear, true),
    };
    Sampler {
        wrap_u: wrap(s.wrap_s()),
        wrap_v: wrap(s.wrap_t()),
        mag,
        min,
        mipmaps,
    }
}

/// A texture reference reading texture coordinate set `set`, or the one
/// its transform names in its place (`KHR_texture_transform`). Sets 0
/// and 1 are read; a texture asking for a later one samples set 0.
fn texture(
    texture: gltf::Texture<'_>,
    set: u32,
    transform: Option<gltf::texture::TextureTransform<'_>>,
) -> TextureRef {
    let set = transform
        .as_ref()
        .and_then(|t| t.tex_coord())
        .unwrap_or(set);
    if set > 1 {
        log::warn!(
            "zoetrope: texture {} reads TEXCOORD_{set}; only sets 0 and 1 are read, so it samples set 0",
            texture.index()
        );
    }
    TextureRef {
        image: texture.source().index(),
        tex_coord: u32::from(set == 1),
        sampler: sampler(texture.sampler()),
        transform: transform.map_or_else(UvTransform::default, |t| UvTransform {
            offset: Vec2::from(t.offset()),
            rotation: t.rotation(),
            scale: Vec2::from(t.scale()),
        }),
    }
}

fn info(i: gltf::texture::Info<'_>) -> TextureRef {
    texture(i.texture(), i.tex_coord(), i.texture_transform())
}

/// A finite value clamped to `lo..=hi`, else `default`.
fn unit(v: f32, lo: f32, hi: f32, default: f32) -> f32 {
    if v.is_finite() {
        v.clamp(lo, hi)
    } else {
        default
    }
}

/// The material a glTF material describes, its factors clamped to their
/// ranges (a NaN factor takes the default).
pub(super) fn read(m: gltf::Material<'_>, index: usize) -> Material {
    let pbr = m.pbr_metallic_roughness();
    let base = Vec4::from(pbr.base_color_factor());
    let base = if base.is_finite() {
        base.clamp(Vec4::ZERO, Vec4::ONE)
    } else {
        Vec4::ONE
    };
    // KHR_materials_emissive_strength scales the factor past 1 (what
    // Blender writes for bright emission); a bad strength is ignored.
    let strength = m
        .emissive_strength()
        .filter(|s| s.is_finite() && *s >= 0.0)
        .unwrap_or(1.0);
    let emissive = Vec3::from(m.emissive_factor()) * strength;
    let alpha = match m.alpha_mode() {
        gltf::material::AlphaMode::Opaque => AlphaMode::Opaque,
        gltf::material::AlphaMode::Mask => {
            AlphaMode::Mask(unit(m.alpha_cutoff().unwrap_or(0.5), 0.0, 1.0, 0.5))
        }
        gltf::material::AlphaMode::Blend => AlphaMode::Blend,
    };
    Material {
        name: m
            .name()
            .map_or_else(|| format!("material{index}"), str::to_owned),
        base_color: base,
        base_color_texture: pbr.base_color_texture().map(info),
        metallic: unit(pbr.metallic_factor(), 0.0, 1.0, 1.0),
        roughness: unit(pbr.roughness_factor(), 0.0, 1.0, 1.0),
        metallic_roughness_texture: pbr.metallic_roughness_texture().map(info),
        normal_texture: m
            .normal_texture()
            .map(|n| texture(n.texture(), n.tex_coord(), None)),
        normal_scale: m
            .normal_texture()
            .map_or(1.0, |n| unit(n.scale(), -16.0, 16.0, 1.0)),
        occlusion_texture: m
            .occlusion_texture()
            .map(|o| texture(o.texture(), o.tex_coord(), None)),
        occlusion_strength: m
            .occlusion_texture()
            .map_or(1.0, |o| unit(o.strength(), 0.0, 1.0, 1.0)),
        emissive: if emissive.is_finite() {
            emissive.max(Vec3::ZERO)
        } else {
            Vec3::ZERO
        },
        emissive_texture: m.emissive_texture().map(info),
        alpha,
        double_sided: m.double_sided(),
        unlit: m.unlit(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The extension's order: scale, then rotate, then offset.
    #[test]
    fn uv_transform_order() {
        let t = UvTransform {
            offset: Vec2::new(0.5, 0.0),
            rotation: std::f32::consts::FRAC_PI_2,
            scale: Vec2::new(2.0, 1.0),
        };
        let p = t.matrix() * Vec3::new(1.0, 0.0, 1.0);
        // (1, 0) scaled to (2, 0), rotated a quarter turn to (0, -2) in
        // the extension's convention, offset to (0.5, -2).
        assert!((p - Vec3::new(0.5, -2.0, 1.0)).length() < 1e-6, "{p}");
    }
}
