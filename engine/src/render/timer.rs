//! GPU time of the 2D pass, from timestamp queries when the adapter has
//! them. Reading back never stalls a frame: a result is picked up once its
//! buffer has mapped, and frames in between are not timed.

use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Duration;

/// Timestamps at the start and end of the pass, resolved and read back.
pub(crate) struct GpuTimer {
    set: wgpu::QuerySet,
    resolve: wgpu::Buffer,
    read: wgpu::Buffer,
    /// Nanoseconds per timestamp tick.
    period: f32,
    /// A readback is in flight; set when it has mapped.
    in_flight: Option<Arc<AtomicBool>>,
    last: Option<Duration>,
}

impl GpuTimer {
    /// A timer, when the device was created with timestamp queries.
    pub(crate) fn new(device: &wgpu::Device, queue: &wgpu::Queue) -> Option<GpuTimer> {
        if !device.features().contains(wgpu::Features::TIMESTAMP_QUERY) {
            return None;
        }
        let set = device.create_query_set(&wgpu::QuerySetDescriptor {
            label: Some("2d pass timestamps"),
            ty: wgpu::QueryType::Timestamp,
            count: 2,
        });
        let buffer = |label, usage| {
            device.create_buffer(&wgpu::BufferDescriptor {
                label: Some(label),
                size: 16,
                usage,
                mapped_at_creation: false,
            })
        };
        Some(GpuTimer {
            set,
            resolve: buffer(
                "timestamp resolve",
                wgpu::BufferUsages::QUERY_RESOLVE | wgpu::BufferUsages::COPY_SRC,
            ),
            read: buffer(
                "timestamp read",
                wgpu::BufferUsages::MAP_READ | wgpu::BufferUsages::COPY_DST,
            ),
            period: queue.get_timestamp_period(),
            in_flight: None,
            last: None,
        })
    }

    /// Picks up a finished readback; true when this frame can be timed.
    pub(crate) fn ready(&mut self) -> bool {
        match &self.in_flight {
            None => true,
            Some(done) if done.load(Ordering::Acquire) => {
                if let Ok(view) = self.read.slice(..).get_mapped_range() {
                    let t: [u64; 2] = bytemuck::pod_read_unaligned(&view[..16]);
                    let ticks = t[1].saturating_sub(t[0]);
                    self.last = Some(Duration::from_nanos(
                        (ticks as f64 * f64::from(self.period)) as u64,
                    ));
                }
                self.read.unmap();
                self.in_flight = None;
                true
            }
            Some(_) => false,
        }
    }

    /// Where the pass writes its timestamps.
    pub(crate) fn writes(&self) -> wgpu::RenderPassTimestampWrites<'_> {
        wgpu::RenderPassTimestampWrites {
            query_set: &self.set,
            beginning_of_pass_write_index: Some(0),
            end_of_pass_write_index: Some(1),
        }
    }

    /// After the pass: resolve and copy the timestamps for reading.
    pub(crate) fn resolve(&self, encoder: &mut wgpu::CommandEncoder) {
        encoder.resolve_query_set(&self.set, 0..2, &self.resolve, 0);
        encoder.copy_buffer_to_buffer(&self.resolve, 0, &self.read, 0, 16);
    }

    /// After the submit: start reading back.
    pub(crate) fn start_read(&mut self) {
        let done = Arc::new(AtomicBool::new(false));
        let flag = done.clone();
        self.read
            .slice(..)
            .map_async(wgpu::MapMode::Read, move |r| {
                flag.store(r.is_ok(), Ordering::Release);
            });
        self.in_flight = Some(done);
    }

    /// The last pass time measured.
    pub(crate) fn last(&self) -> Option<Duration> {
        self.last
    }
}
