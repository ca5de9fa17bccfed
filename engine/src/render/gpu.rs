//! Finding a GPU — or the software rasterizer standing in for one.

use std::collections::HashSet;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, Mutex};

use thiserror::Error;

/// Why rendering could not start or go on.
#[derive(Debug, Error)]
#[non_exhaustive]
pub enum RenderError {
    /// No adapter at all: no GPU driver and no software rasterizer.
    #[error(
        "no graphics adapter found: install a GPU driver, or Mesa's software \
         rasterizer (Debian/Ubuntu: apt install mesa-vulkan-drivers libvulkan1)"
    )]
    NoAdapter,
    /// The device was lost and no new one could be had (or the new one
    /// could not take what the game had uploaded).
    #[error("the GPU device was lost and could not be replaced: {0}")]
    DeviceLost(Box<RenderError>),
    /// The adapter refused to create a device.
    #[error("the graphics adapter refused to create a device: {0}")]
    Device(#[from] wgpu::RequestDeviceError),
    /// A window surface could not be made.
    #[error("cannot draw into the window: {0}")]
    Surface(#[from] wgpu::CreateSurfaceError),
    /// Reading a frame back from the GPU failed.
    #[error("reading the frame back from the GPU failed: {0}")]
    Readback(String),
    /// No RGBA image has this id (it is unknown, or palette-indexed).
    #[error("image {id} is not an RGBA image of this renderer")]
    UnknownImage {
        /// The id given.
        id: u32,
    },
    /// The image does not fit in what is left of the atlas.
    #[error("no room for a {width}x{height} image in the {atlas_size}x{atlas_size} atlas")]
    AtlasFull {
        /// Image width.
        width: u32,
        /// Image height.
        height: u32,
        /// Side of the atlas texture.
        atlas_size: u32,
    },
    /// Every palette row is taken.
    #[error("all {0} palettes are in use")]
    PalettesFull(u32),
    /// Pixel data does not match the size given with it.
    #[error("image data has {got} bytes where {width}x{height} needs {expected}")]
    BadImageData {
        /// Width given.
        width: u32,
        /// Height given.
        height: u32,
        /// Bytes needed.
        expected: usize,
        /// Bytes given.
        got: usize,
    },
    /// An image file decoded but could not be registered (it does not
    /// fit the atlas, its cels do not divide it).
    #[error("{path}: {reason}")]
    Image {
        /// The file.
        path: String,
        /// Why.
        reason: Box<RenderError>,
    },
    /// A model that cannot be uploaded (nothing of it is registered).
    #[error("{path}: {reason}")]
    Model {
        /// The model's file.
        path: String,
        /// Why.
        reason: String,
    },
    /// A mesh could not take a new shape ([`Renderer::reshape_mesh`](crate::Renderer::reshape_mesh)).
    #[error("mesh {id} cannot be reshaped: {reason}")]
    Reshape {
        /// The mesh's id.
        id: u32,
        /// Why.
        reason: String,
    },
    /// A segment operation failed (putting a model into a display file,
    /// say), so `?` works on both in a game's `init`.
    #[error(transparent)]
    Segment(#[from] crate::segment::SegmentError),
    /// A model file could not be read ([`Renderer::load_model`](crate::Renderer::load_model)).
    #[error(transparent)]
    ModelFile(#[from] crate::model::ModelError),
    /// An image file could not be read or decoded.
    #[error("{path}: {source}")]
    ImageFile {
        /// The file.
        path: String,
        /// What went wrong.
        source: image::ImageError,
    },
}

/// The device the renderer draws with.
#[derive(Clone, Debug)]
pub struct Gpu {
    /// The wgpu instance.
    pub instance: wgpu::Instance,
    /// The adapter chosen.
    pub adapter: wgpu::Adapter,
    /// The device.
    pub device: wgpu::Device,
    /// Its queue.
    pub queue: wgpu::Queue,
    /// What the device's callbacks have said of it.
    health: Arc<Health>,
}

/// What a device's lost and error callbacks have said, shared with them.
#[derive(Debug, Default)]
struct Health {
    /// The device is gone: a driver reset, an unplugged GPU,
    /// [`wgpu::Device::destroy`].
    lost: AtomicBool,
    /// Errors are logged and the game goes on, rather than panicking.
    survive: AtomicBool,
    /// Error messages logged so far (the first 64), each logged once.
    seen: Mutex<HashSet<String>>,
}

impl Health {
    /// Watches `device`: its loss sets `lost`; its errors panic, as
    /// wgpu's default handler does, unless `survive` is set, when each
    /// distinct one is logged once. A lost device's errors are expected
    /// until it is replaced, and only logged.
    fn watch(device: &wgpu::Device) -> Arc<Health> {
        let health = Arc::new(Health::default());
        let h = health.clone();
        device.set_device_lost_callback(move |reason, message| {
            h.lost.store(true, Ordering::SeqCst);
            log::warn!("zoetrope: the GPU device was lost ({reason:?}): {message}");
        });
        let h = health.clone();
        device.on_uncaptured_error(Arc::new(move |e: wgpu::Error| {
            let lost = h.lost.load(Ordering::SeqCst);
            if !lost && !h.survive.load(Ordering::SeqCst) {
                panic!("wgpu error: {e}");
            }
            let message = e.to_string();
            let mut seen = h.seen.lock().unwrap_or_else(|p| p.into_inner());
            if seen.len() < 64 && seen.insert(message.clone()) {
                if lost {
                    log::debug!("zoetrope: the lost GPU device reported: {message}");
                } else {
                    log::error!("zoetrope: the GPU reported an error; the game goes on: {message}");
                }
            }
        }));
        health
    }
}

impl Gpu {
    /// A device for offscreen rendering. Honours `WGPU_BACKEND`
    /// (`vulkan`, `gl`, ...) to force a backend.
    pub fn headless() -> Result<Gpu, RenderError> {
        prepare_driver_environment();
        let instance =
            wgpu::Instance::new(wgpu::InstanceDescriptor::new_without_display_handle_from_env());
        pollster::block_on(Gpu::with_instance(instance, None))
    }

    /// A device on `instance` able to draw into `surface` when one is given:
    /// a hardware adapter if there is one, else a software one.
    pub async fn with_instance(
        instance: wgpu::Instance,
        surface: Option<&wgpu::Surface<'_>>,
    ) -> Result<Gpu, RenderError> {
        prepare_driver_environment();
        let mut adapter = None;
        for fallback in [false, true] {
            let options = wgpu::RequestAdapterOptions {
                power_preference: wgpu::PowerPreference::HighPerformance,
                force_fallback_adapter: fallback,
                compatible_surface: surface,
                apply_limit_buckets: false,
            };
            if let Ok(a) = instance.request_adapter(&options).await {
                adapter = Some(a);
                break;
            }
        }
        let adapter = adapter.ok_or(RenderError::NoAdapter)?;
        // The 2D shadow pass and the deforming of skinned meshes are
        // compute work over storage buffers: asked for where the adapter
        // has them (they are skipped, or done on the CPU, where not).
        let mut limits = wgpu::Limits::downlevel_webgl2_defaults();
        let compute = wgpu::Limits::downlevel_defaults();
        if compute.check_limits(&adapter.limits()) {
            limits = compute;
        }
        let (device, queue) = adapter
            .request_device(&wgpu::DeviceDescriptor {
                label: Some("zoetrope"),
                // Timestamps time the 2D pass for the profiler, where offered.
                required_features: adapter.features() & wgpu::Features::TIMESTAMP_QUERY,
                required_limits: limits.using_resolution(adapter.limits()),
                ..Default::default()
            })
            .await?;
        let gpu = Gpu {
            health: Health::watch(&device),
            instance,
            adapter,
            device,
            queue,
        };
        log::info!("zoetrope: drawing with {}", gpu.adapter_summary());
        Ok(gpu)
    }

    /// True once the device is lost (a driver reset, an unplugged GPU,
    /// [`Renderer::lose_device`](crate::Renderer::lose_device)): nothing
    /// drawn with it shows any more. The [`app`](crate::app) checks every
    /// frame and moves the renderer to a new device
    /// ([`Renderer::move_to`](crate::Renderer::move_to)).
    pub fn is_lost(&self) -> bool {
        // wgpu says so from its maintenance, which polling runs.
        let _ = self.device.poll(wgpu::PollType::Poll);
        self.health.lost.load(Ordering::SeqCst)
    }

    /// Logs the device's errors (each distinct one once) instead of
    /// panicking, as wgpu's default handler does: in a player's window a
    /// wrong frame is skipped and the game goes on. Headless runs and
    /// tests keep the panic: there an error should stop the run.
    pub fn survive_errors(&self) {
        self.health.survive.store(true, Ordering::SeqCst);
    }

    /// One line naming the adapter, its backend and kind, e.g.
    /// `llvmpipe (LLVM 15.0.6, 256 bits) (Vulkan, Cpu)`.
    pub fn adapter_summary(&self) -> String {
        let info = self.adapter.get_info();
        format!("{} ({:?}, {:?})", info.name, info.backend, info.device_type)
    }
}

/// Sets up this process's environment for the graphics drivers, once,
/// before the first `wgpu::Instance`: [`Gpu::headless`],
/// [`Gpu::with_instance`] and the [`app`](crate::app) entry points call it
/// first, before any thread of the engine's starts.
///
/// **A runtime folder.** Mesa and wgpu's Vulkan loader want
/// `XDG_RUNTIME_DIR` to name a private folder; on a headless machine, a
/// container or a shell without a login session there is none, and every
/// run printed `error: XDG_RUNTIME_DIR is invalid or not set in the
/// environment.` twice. When it is unset or not a folder, this makes
/// `zoetrope-runtime-UID` (mode 0700) in the temporary folder and names
/// it; a user's own value is kept.
///
/// **A driver fault.** Mesa's llvmpipe (lavapipe, the software Vulkan
/// driver of Debian 12 and of most VMs and CI machines) has a "linear
/// rasteriser" fast path for simple shaders drawing into BGRA targets —
/// and window surfaces are BGRA there. In Mesa 22.3 it swaps red and blue
/// of RGBA textures and blends with coarser alpha, in whole 64x64 tiles:
/// the meadow's green turns grey, a blue hero magenta, a fade a
/// checkerboard. Setting `LP_PERF=no_rast_linear` makes llvmpipe draw
/// every tile through its general path, which draws exactly what an RGBA
/// offscreen target gets; measured on this project's CI machine it costs
/// nothing a game notices (see benches/README.md). Other drivers ignore
/// the variable. A user who sets `LP_PERF` themselves keeps their value.
pub(crate) fn prepare_driver_environment() {
    static ONCE: std::sync::Once = std::sync::Once::new();
    ONCE.call_once(|| {
        let runtime = private_runtime_dir();
        // SAFETY: this runs once, before the first graphics instance and
        // before any thread the engine starts (the app's entry points call
        // it first), and Mesa reads these variables only when an instance
        // creates its device list.
        unsafe {
            if let Some(dir) = runtime {
                std::env::set_var("XDG_RUNTIME_DIR", dir);
            }
            if std::env::var_os("LP_PERF").is_none() {
                std::env::set_var("LP_PERF", "no_rast_linear");
            }
        }
    });
}

/// A private runtime folder to name when `XDG_RUNTIME_DIR` names none;
/// `None` when it already names a folder, or none could be made (the
/// drivers then complain as before, and still work).
fn private_runtime_dir() -> Option<std::path::PathBuf> {
    if std::env::var_os("XDG_RUNTIME_DIR").is_some_and(|d| std::path::Path::new(&d).is_dir()) {
        return None;
    }
    #[cfg(unix)]
    {
        use std::os::unix::fs::{MetadataExt, PermissionsExt};
        // The user's id, from a folder that is always this process's own.
        let uid = std::fs::metadata("/proc/self").map(|m| m.uid()).ok()?;
        let dir = std::env::temp_dir().join(format!("zoetrope-runtime-{uid}"));
        std::fs::create_dir_all(&dir).ok()?;
        let meta = std::fs::metadata(&dir).ok()?;
        // Another user's folder of that name is not ours to use.
        if meta.uid() != uid {
            return None;
        }
        std::fs::set_permissions(&dir, std::fs::Permissions::from_mode(0o700)).ok()?;
        Some(dir)
    }
    #[cfg(not(unix))]
    None
}
