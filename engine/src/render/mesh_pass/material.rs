//! Materials and their textures on the GPU: a uniform block and a bind
//! group a material, textures uploaded once per image and colour space
//! with box-filtered mipmaps, samplers shared by their settings.

use std::collections::HashMap;

use bytemuck::{Pod, Zeroable};
use glam::{Mat3, UVec2, Vec3};

use super::MeshPass;
use crate::model::{AlphaMode, Material, Model, ModelImage, Sampler, TextureRef};

#[repr(C)]
#[derive(Clone, Copy, Debug, Default, Pod, Zeroable)]
pub(super) struct MaterialGpu {
    base: [f32; 4],
    emissive: [f32; 4],
    params: [f32; 4],
    reflect: [f32; 4],
    ambient: [f32; 4],
    colors: [u32; 4],
    uv: [[f32; 4]; 10],
}

/// Where `colors` lies in [`MaterialGpu`] (bytes).
const COLORS_OFFSET: u64 = std::mem::offset_of!(MaterialGpu, colors) as u64;

pub(super) struct GpuMaterial {
    pub(super) bind_group: wgpu::BindGroup,
    uniform: wgpu::Buffer,
    /// The diffuse colour over pi, how much ambient light the surface
    /// returns, and its emission (linear RGB): what its `colors` are
    /// made of (read by the shader only where no texture varies them).
    diffuse: Vec3,
    reflectance: Vec3,
    emissive: Vec3,
}

impl GpuMaterial {
    /// Writes the material's `colors` for `lighting`: the diffuse colour
    /// and the glow, the ambient light it returns plus its emission,
    /// both exposed. The shader reads the glow instead of multiplying
    /// four uniforms together at every pixel: llvmpipe fetches each word
    /// of a uniform a fragment shader reads lane by lane (bounds-checked,
    /// about 25 instructions a word), so a number worked out here saves
    /// more than its arithmetic, and half floats halve the fetches.
    pub(super) fn light(&self, queue: &wgpu::Queue, lighting: &super::Lighting) {
        let glow = (lighting.ambient * self.reflectance + self.emissive) * lighting.exposure;
        queue.write_buffer(
            &self.uniform,
            COLORS_OFFSET,
            bytemuck::bytes_of(&super::half_words([
                self.diffuse.x,
                self.diffuse.y,
                self.diffuse.z,
                glow.x,
                glow.y,
                glow.z,
                0.0,
                0.0,
            ])),
        );
    }
}

/// The `features` bit of an unlit material (below it, one bit a
/// texture slot).
const UNLIT: u32 = 32;

/// mesh.wgsl's `reflect` and `ambient` of `m`'s factors, worked out as
/// its shader would, and the diffuse colour over pi.
fn surface(m: &Material) -> (MaterialGpu, Vec3) {
    let base = m.base_color.truncate();
    let a = (m.roughness * m.roughness).max(0.002);
    let f0 = Vec3::splat(0.04).lerp(base, m.metallic);
    let dielectric = base * (1.0 - m.metallic);
    let gpu = MaterialGpu {
        reflect: f0.extend(a * a).to_array(),
        ambient: (dielectric + f0 * 0.25).extend(0.0).to_array(),
        ..MaterialGpu::default()
    };
    (gpu, dielectric / std::f32::consts::PI)
}

impl MeshPass {
    fn sampler(&mut self, device: &wgpu::Device, s: Sampler) -> &wgpu::Sampler {
        use crate::model::{Filter, Wrap};
        self.samplers.entry(s).or_insert_with(|| {
            let wrap = |w| match w {
                Wrap::Repeat => wgpu::AddressMode::Repeat,
                Wrap::MirroredRepeat => wgpu::AddressMode::MirrorRepeat,
                Wrap::ClampToEdge => wgpu::AddressMode::ClampToEdge,
            };
            let filter = |f| match f {
                Filter::Nearest => wgpu::FilterMode::Nearest,
                Filter::Linear => wgpu::FilterMode::Linear,
            };
            device.create_sampler(&wgpu::SamplerDescriptor {
                label: Some("mesh texture"),
                address_mode_u: wrap(s.wrap_u),
                address_mode_v: wrap(s.wrap_v),
                mag_filter: filter(s.mag),
                min_filter: filter(s.min),
                mipmap_filter: wgpu::MipmapFilterMode::Linear,
                lod_max_clamp: if s.mipmaps { 32.0 } else { 0.0 },
                ..Default::default()
            })
        })
    }

    pub(super) fn material(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        m: &Material,
        textures: &HashMap<(usize, bool), wgpu::TextureView>,
    ) -> GpuMaterial {
        let slots = slots(m);
        let mut uv = [[0.0f32; 4]; 10];
        let mut views: Vec<wgpu::TextureView> = Vec::new();
        let mut samplers: Vec<wgpu::Sampler> = Vec::new();
        for (k, (tex, srgb)) in slots.iter().enumerate() {
            let view = tex.and_then(|t| Some((t, textures.get(&(t.image, *srgb))?)));
            let (view, sampler, matrix) = match view {
                Some((t, view)) => (
                    view.clone(),
                    self.sampler(device, t.sampler).clone(),
                    t.transform.matrix(),
                ),
                None => {
                    let view = if k == 2 {
                        self.flat_normal.clone()
                    } else {
                        self.white.clone()
                    };
                    (
                        view,
                        self.sampler(device, Sampler::default()).clone(),
                        Mat3::IDENTITY,
                    )
                }
            };
            // Rows of the 3x3 uv matrix, the last row (0 0 1) implied.
            let rows = matrix.transpose();
            uv[2 * k] = rows.x_axis.extend(0.0).to_array();
            uv[2 * k + 1] = rows.y_axis.extend(0.0).to_array();
            views.push(view);
            samplers.push(sampler);
        }
        let cutoff = match m.alpha {
            AlphaMode::Mask(c) => c,
            _ => -1.0,
        };
        let (surface, diffuse) = surface(m);
        let gpu = MaterialGpu {
            base: m.base_color.to_array(),
            emissive: m.emissive.extend(m.normal_scale).to_array(),
            params: [m.metallic, m.roughness, m.occlusion_strength, cutoff],
            uv,
            ..surface
        };
        let uniform = super::buffer_with(
            device,
            queue,
            "material",
            bytemuck::bytes_of(&gpu),
            wgpu::BufferUsages::UNIFORM,
        );
        let mut entries = vec![wgpu::BindGroupEntry {
            binding: 0,
            resource: uniform.as_entire_binding(),
        }];
        for (k, v) in views.iter().enumerate() {
            entries.push(wgpu::BindGroupEntry {
                binding: 1 + k as u32,
                resource: wgpu::BindingResource::TextureView(v),
            });
        }
        for (k, s) in samplers.iter().enumerate() {
            entries.push(wgpu::BindGroupEntry {
                binding: 6 + k as u32,
                resource: wgpu::BindingResource::Sampler(s),
            });
        }
        let bind_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some(&m.name),
            layout: &self.material_layout,
            entries: &entries,
        });
        GpuMaterial {
            bind_group,
            uniform,
            diffuse,
            reflectance: Vec3::from_slice(&gpu.ambient[..3]),
            emissive: m.emissive,
        }
    }
}

/// A material's texture slots in the shader's bit order, each with
/// whether it holds colours (sRGB) rather than data.
fn slots(m: &Material) -> [(Option<TextureRef>, bool); 5] {
    [
        (m.base_color_texture, true),
        (m.metallic_roughness_texture, false),
        (m.normal_texture, false),
        (m.occlusion_texture, false),
        (m.emissive_texture, true),
    ]
}

/// The textures `materials` use, uploaded once per image and colour
/// space, by (image, sRGB).
pub(crate) fn upload_textures(
    device: &wgpu::Device,
    queue: &wgpu::Queue,
    model: &Model,
) -> HashMap<(usize, bool), wgpu::TextureView> {
    let mut textures = HashMap::new();
    for m in &model.materials {
        for (t, srgb) in slots(m) {
            let Some((t, img)) = t.and_then(|t| Some((t, model.images.get(t.image)?))) else {
                continue;
            };
            textures
                .entry((t.image, srgb))
                .or_insert_with(|| upload_image(device, queue, img, srgb, t.sampler.mipmaps));
        }
    }
    textures
}

/// The pipeline a material is drawn by: its pass, the textures it has
/// (an index past the model's images counts as none), unlit, sides.
pub(super) fn pipeline_of(m: &Material, images: usize) -> super::Pipeline {
    let bits = slots(m)
        .iter()
        .enumerate()
        .filter_map(|(k, (t, _))| t.filter(|t| t.image < images).map(|t| (k, t)))
        .fold(0, |bits, (k, t)| {
            let second = if t.tex_coord == 1 {
                super::SECOND_UV | 1 << (8 + k)
            } else {
                0
            };
            bits | 1 << k | second
        });
    super::Pipeline {
        pass: match m.alpha {
            AlphaMode::Opaque => super::Pass::Opaque,
            AlphaMode::Mask(_) => super::Pass::Mask,
            AlphaMode::Blend => super::Pass::Blend,
        },
        features: bits | if m.unlit { UNLIT } else { 0 },
        double_sided: m.double_sided,
        suns_only: false,
        shadows: super::ShadowReads::default(),
        sun: 0,
        lights: 0,
        look: false,
        mirrored: false,
        // A metallic-roughness texture only scales the factor.
        dielectric: m.metallic == 0.0,
    }
}

/// An image as a mipmapped texture (each level a box-filtered half of
/// the one above), sRGB for colours, linear for data.
fn upload_image(
    device: &wgpu::Device,
    queue: &wgpu::Queue,
    img: &ModelImage,
    srgb: bool,
    mipmaps: bool,
) -> wgpu::TextureView {
    let size = img.size.max(UVec2::ONE);
    let levels = if mipmaps {
        32 - size.max_element().leading_zeros()
    } else {
        1
    };
    let texture = device.create_texture(&wgpu::TextureDescriptor {
        label: Some("model image"),
        size: wgpu::Extent3d {
            width: size.x,
            height: size.y,
            depth_or_array_layers: 1,
        },
        mip_level_count: levels,
        sample_count: 1,
        dimension: wgpu::TextureDimension::D2,
        format: if srgb {
            wgpu::TextureFormat::Rgba8UnormSrgb
        } else {
            wgpu::TextureFormat::Rgba8Unorm
        },
        usage: wgpu::TextureUsages::TEXTURE_BINDING | wgpu::TextureUsages::COPY_DST,
        view_formats: &[],
    });
    if img.rgba.len() as u64 == u64::from(size.x) * u64::from(size.y) * 4 {
        write_level(queue, &texture, 0, size, &img.rgba);
        let mut chain: Vec<(UVec2, Vec<u8>)> = Vec::new();
        for _ in 1..levels {
            let (at, above) = chain
                .last()
                .map_or((size, &img.rgba[..]), |(at, texels)| (*at, &texels[..]));
            let next = (at / 2).max(UVec2::ONE);
            let half = halve(above, at, next);
            chain.push((next, half));
        }
        write_chain(device, queue, &texture, &chain);
    }
    texture.create_view(&Default::default())
}

/// Mip levels 1 and below through one staging buffer and one command
/// buffer: a `write_texture` a level made a staging buffer and a copy
/// each, and the ten small levels of a 1024² image cost more than the
/// big one.
fn write_chain(
    device: &wgpu::Device,
    queue: &wgpu::Queue,
    texture: &wgpu::Texture,
    chain: &[(UVec2, Vec<u8>)],
) {
    let row = |at: UVec2| u64::from(crate::render::offscreen::padded_row(at.x));
    let total: u64 = chain.iter().map(|(at, _)| row(*at) * u64::from(at.y)).sum();
    if total == 0 {
        return;
    }
    let staging = device.create_buffer(&wgpu::BufferDescriptor {
        label: Some("mip chain"),
        size: total,
        usage: wgpu::BufferUsages::COPY_SRC | wgpu::BufferUsages::MAP_WRITE,
        mapped_at_creation: true,
    });
    {
        let Ok(mut view) = staging.slice(..).get_mapped_range_mut() else {
            log::error!("a mip chain's staging buffer could not be mapped");
            return;
        };
        let mut out = view.slice(..);
        for (at, texels) in chain {
            let (stride, width) = (row(*at) as usize, at.x as usize * 4);
            for src in texels.chunks_exact(width) {
                let Some(mut dst) = out.split_off(..stride) else {
                    return;
                };
                dst.slice(..width).copy_from_slice(src);
            }
        }
    }
    staging.unmap();
    let mut encoder = device.create_command_encoder(&Default::default());
    let mut offset = 0;
    for (l, (at, _)) in chain.iter().enumerate() {
        encoder.copy_buffer_to_texture(
            wgpu::TexelCopyBufferInfo {
                buffer: &staging,
                layout: wgpu::TexelCopyBufferLayout {
                    offset,
                    bytes_per_row: Some(row(*at) as u32),
                    rows_per_image: Some(at.y),
                },
            },
            wgpu::TexelCopyTextureInfo {
                texture,
                mip_level: l as u32 + 1,
                origin: wgpu::Origin3d::ZERO,
                aspect: wgpu::TextureAspect::All,
            },
            wgpu::Extent3d {
                width: at.x,
                height: at.y,
                depth_or_array_layers: 1,
            },
        );
        offset += row(*at) * u64::from(at.y);
    }
    queue.submit([encoder.finish()]);
}

/// A 2x2 box filter down to `to` (an odd side keeps its last texel).
fn halve(rgba: &[u8], from: UVec2, to: UVec2) -> Vec<u8> {
    let (w, h) = (from.x as usize, from.y as usize);
    let mut out = vec![0u8; (to.x * to.y * 4) as usize];
    if w == 2 * to.x as usize && h == 2 * to.y as usize {
        // Both sides even, the common case: whole 2x2 blocks, in a form
        // the compiler vectorises (a mip chain is most of an upload).
        let rows = rgba.chunks_exact(w * 4);
        for ((dst, r0), r1) in out
            .chunks_exact_mut(to.x as usize * 4)
            .zip(rows.clone().step_by(2))
            .zip(rows.skip(1).step_by(2))
        {
            for ((t, a), b) in dst
                .chunks_exact_mut(4)
                .zip(r0.chunks_exact(8))
                .zip(r1.chunks_exact(8))
            {
                for c in 0..4 {
                    let sum = u16::from(a[c])
                        + u16::from(a[c + 4])
                        + u16::from(b[c])
                        + u16::from(b[c + 4]);
                    t[c] = ((sum + 2) / 4) as u8;
                }
            }
        }
        return out;
    }
    // Row by row, each destination texel the mean of its 2x2 source
    // block (the last row or column repeated where the side is odd).
    for (y, dst) in out.chunks_exact_mut(to.x as usize * 4).enumerate() {
        let (y0, y1) = ((2 * y).min(h - 1), (2 * y + 1).min(h - 1));
        let (r0, r1) = (
            &rgba[y0 * w * 4..(y0 + 1) * w * 4],
            &rgba[y1 * w * 4..(y1 + 1) * w * 4],
        );
        for (x, texel) in dst.chunks_exact_mut(4).enumerate() {
            let (a, b) = ((2 * x).min(w - 1) * 4, (2 * x + 1).min(w - 1) * 4);
            for c in 0..4 {
                let sum = u16::from(r0[a + c])
                    + u16::from(r0[b + c])
                    + u16::from(r1[a + c])
                    + u16::from(r1[b + c]);
                texel[c] = ((sum + 2) / 4) as u8;
            }
        }
    }
    out
}

pub(super) fn write_level(
    queue: &wgpu::Queue,
    texture: &wgpu::Texture,
    level: u32,
    size: UVec2,
    rgba: &[u8],
) {
    queue.write_texture(
        wgpu::TexelCopyTextureInfo {
            texture,
            mip_level: level,
            origin: wgpu::Origin3d::ZERO,
            aspect: wgpu::TextureAspect::All,
        },
        rgba,
        wgpu::TexelCopyBufferLayout {
            offset: 0,
            bytes_per_row: Some(size.x * 4),
            rows_per_image: Some(size.y),
        },
        wgpu::Extent3d {
            width: size.x,
            height: size.y,
            depth_or_array_layers: 1,
        },
    );
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Each texel of the half is the rounded mean of its 2x2 block; an
    /// odd side repeats its last row or column.
    #[test]
    fn halving() {
        let rgba: Vec<u8> = (0..3 * 2 * 4).map(|i| (i * 10) as u8).collect();
        let half = halve(&rgba, UVec2::new(3, 2), UVec2::new(1, 1));
        // Texels 0, 1 (row 0) and 3, 4 (row 1), channel 0: 0, 40, 120, 160.
        assert_eq!(half[0], 80);
        let half = halve(&rgba, UVec2::new(3, 2), UVec2::new(2, 1));
        // The second column: texel 2 twice in each row, 80 and 200.
        assert_eq!(half[4], 140);
        // Even sides take the whole-block path: the same means.
        let rgba: Vec<u8> = (0..4 * 2 * 4).map(|i| (i * 7) as u8).collect();
        let half = halve(&rgba, UVec2::new(4, 2), UVec2::new(2, 1));
        // Channel 0 of texels 0, 1, 4, 5: 0, 28, 112, 140 -> 70; of
        // texels 2, 3, 6, 7: 56, 84, 168, 196 -> 126.
        assert_eq!([half[0], half[4]], [70, 126]);
    }
}
