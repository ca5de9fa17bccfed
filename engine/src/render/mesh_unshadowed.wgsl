// Without the `shadows` feature every light reaches every surface.
fn shadow_of(k: u32, world: vec3<f32>, n: vec3<f32>, l: vec3<f32>, weight: f32) -> f32 {
    return 1.0;
}

fn shadow_setup() {}

// No hard sun without the feature (see mesh_shadow.wgsl).
const sun_slot: u32 = 0u;

fn sun_shadow() -> f32 {
    return 1.0;
}
