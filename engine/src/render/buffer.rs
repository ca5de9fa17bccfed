//! GPU buffers that grow with what a frame needs.

/// A vertex buffer that grows to the largest frame seen, by doubling.
pub(crate) struct GrowingBuffer {
    label: &'static str,
    buffer: Option<wgpu::Buffer>,
}

impl GrowingBuffer {
    pub(crate) fn new(label: &'static str) -> Self {
        GrowingBuffer {
            label,
            buffer: None,
        }
    }

    pub(crate) fn buffer(&self) -> Option<&wgpu::Buffer> {
        self.buffer.as_ref()
    }

    /// Uploads `data`; returns the bytes written.
    pub(crate) fn write(&mut self, device: &wgpu::Device, queue: &wgpu::Queue, data: &[u8]) -> u64 {
        if data.is_empty() {
            return 0;
        }
        self.reserve(device, data.len() as u64);
        if let Some(b) = &self.buffer {
            queue.write_buffer(b, 0, data);
        }
        data.len() as u64
    }

    /// Makes the buffer hold at least `needed` bytes; true when it had to
    /// be made anew (and so holds nothing).
    pub(crate) fn reserve(&mut self, device: &wgpu::Device, needed: u64) -> bool {
        if self.buffer.as_ref().is_some_and(|b| b.size() >= needed) {
            return false;
        }
        self.buffer = Some(device.create_buffer(&wgpu::BufferDescriptor {
            label: Some(self.label),
            size: needed.next_power_of_two().max(4096),
            usage: wgpu::BufferUsages::VERTEX | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        }));
        true
    }

    /// Brings the buffer up to `items`, of which only `changed` differ
    /// from the last upload; returns the bytes written.
    pub(crate) fn write_changed<T: bytemuck::Pod>(
        &mut self,
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        items: &[T],
        changed: Option<std::ops::Range<u32>>,
    ) -> u64 {
        let size = std::mem::size_of::<T>() as u64;
        if self.reserve(device, items.len() as u64 * size) {
            return self.write(device, queue, bytemuck::cast_slice(items));
        }
        let Some(r) = changed else {
            return 0;
        };
        let r = r.start.min(items.len() as u32)..r.end.min(items.len() as u32);
        let bytes: &[u8] = bytemuck::cast_slice(&items[r.start as usize..r.end as usize]);
        if let Some(b) = &self.buffer {
            queue.write_buffer(b, u64::from(r.start) * size, bytes);
        }
        bytes.len() as u64
    }
}
