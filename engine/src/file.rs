//! Reading a file whole, up to a bound: the one way the loaders read;
//! and writing one whole or not at all: the one way the engine writes.

use std::io::{Read, Write};
use std::path::{Path, PathBuf};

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

/// Writes `bytes` to `path` whole or not at all: into a file beside it,
/// synced to the disk, then renamed over it. A failed write (a full disk,
/// a missing folder, a crash part way) leaves what `path` held before and
/// nothing half-written under its name; the file beside it is removed.
/// A `path` that exists and is not a regular file (a device such as
/// `/dev/full`, a pipe) is written in place: renaming over it would
/// replace the device.
pub(crate) fn write_whole(path: &Path, bytes: &[u8]) -> std::io::Result<()> {
    if std::fs::metadata(path).is_ok_and(|m| !m.is_file()) {
        let mut f = std::fs::OpenOptions::new().write(true).open(path)?;
        return f.write_all(bytes).and_then(|()| f.flush());
    }
    let mut partial = path.as_os_str().to_owned();
    partial.push(".partial");
    let partial = PathBuf::from(partial);
    let written = std::fs::File::create(&partial)
        .and_then(|mut f| f.write_all(bytes).and_then(|()| f.sync_all()))
        .and_then(|()| std::fs::rename(&partial, path));
    if written.is_err() {
        let _ = std::fs::remove_file(&partial);
    }
    written
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A write replaces the file whole; one into a missing folder fails
    /// and leaves nothing; one onto a full device fails, and the device
    /// is still a device.
    #[test]
    fn whole_or_not_at_all() {
        let dir = std::env::temp_dir().join(format!("zoetrope-write-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("shot.png");
        write_whole(&path, b"first").unwrap();
        write_whole(&path, b"second").unwrap();
        assert_eq!(std::fs::read(&path).unwrap(), b"second");
        let missing = dir.join("no/such/folder/shot.png");
        let e = write_whole(&missing, b"x").unwrap_err();
        assert_eq!(e.kind(), std::io::ErrorKind::NotFound);
        assert!(!missing.exists());
        assert_eq!(std::fs::read_dir(&dir).unwrap().count(), 1, "only shot.png");
        #[cfg(target_os = "linux")]
        {
            use std::os::unix::fs::FileTypeExt;
            let full = Path::new("/dev/full");
            if full.exists() {
                let e = write_whole(full, &[0; 4096]).unwrap_err();
                assert_eq!(e.raw_os_error(), Some(28), "{e}"); // ENOSPC
                assert!(
                    std::fs::metadata(full)
                        .unwrap()
                        .file_type()
                        .is_char_device()
                );
            }
        }
        std::fs::remove_dir_all(&dir).ok();
    }
}
