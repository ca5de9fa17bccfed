//! Reading a file whole, up to a bound: the one way the loaders read.

use std::io::Read;
use std::path::Path;

/// The bytes of `path`, or an error when it holds more than `max`: at
/// most `max + 1` bytes are read whatever the file claims, so a device
/// that never ends (`/dev/zero`) or a file grown past the bound costs
/// that much and no more.
pub(crate) fn read_bounded(path: &Path, max: u64) -> std::io::Result<Vec<u8>> {
    let file = std::fs::File::open(path)?;
    let mut bytes = Vec::new();
    file.take(max.saturating_add(1)).read_to_end(&mut bytes)?;
    if bytes.len() as u64 > max {
        return Err(std::io::Error::new(
            std::io::ErrorKind::InvalidData,
            format!("larger than the {} MiB such a file may be", max >> 20),
        ));
    }
    Ok(bytes)
}
