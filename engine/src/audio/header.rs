//! Checking a sound file's header before a decoder sees it.
//!
//! The decoders behind kira (symphonia) trust the header: a WAV claiming
//! 65535 channels overflows inside the RIFF reader (a panic in debug
//! builds), a sample rate of 0 decodes into a sound whose duration cannot
//! be computed. So the header is read here first, every size in it checked
//! against the limits below and against the file's length, and only a file
//! that passes is decoded: debug and release builds give the same error.

/// Most bytes a sound file may have: 256 MiB, 20 minutes of 48 kHz
/// 16-bit stereo WAV. Longer music belongs in a streamed file.
pub const MAX_SOUND_BYTES: u64 = 256 << 20;
/// Most channels a sound may have (7.1 surround).
pub const MAX_CHANNELS: u16 = 8;
/// Sample rates a sound may have, in Hz.
pub const SAMPLE_RATES: std::ops::RangeInclusive<u32> = 8_000..=384_000;

/// What the header says.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Header {
    /// Channels.
    pub channels: u16,
    /// Samples a second.
    pub sample_rate: u32,
}

/// Checks the header of a WAV (RIFF/WAVE, PCM or float) or Ogg Vorbis
/// file; why not, as a sentence, when it does not pass.
pub fn check(bytes: &[u8]) -> Result<Header, String> {
    if bytes.len() as u64 > MAX_SOUND_BYTES {
        return Err(format!(
            "the file has {} bytes; sounds are at most {MAX_SOUND_BYTES}",
            bytes.len()
        ));
    }
    match bytes {
        [
            b'R',
            b'I',
            b'F',
            b'F',
            _,
            _,
            _,
            _,
            b'W',
            b'A',
            b'V',
            b'E',
            ..,
        ] => wav(bytes),
        [b'O', b'g', b'g', b'S', ..] => vorbis(bytes),
        [] => Err("the file is empty".into()),
        _ => Err("not a WAV (RIFF/WAVE) or Ogg Vorbis file".into()),
    }
}

/// `header` when its channels and rate are within the limits.
fn within_limits(header: Header) -> Result<Header, String> {
    if header.channels == 0 || header.channels > MAX_CHANNELS {
        return Err(format!(
            "{} channels; sounds have 1 to {MAX_CHANNELS}",
            header.channels
        ));
    }
    if !SAMPLE_RATES.contains(&header.sample_rate) {
        return Err(format!(
            "a sample rate of {} Hz; sounds have {} to {} Hz",
            header.sample_rate,
            SAMPLE_RATES.start(),
            SAMPLE_RATES.end()
        ));
    }
    Ok(header)
}

fn u16_at(b: &[u8], at: usize) -> Option<u16> {
    Some(u16::from_le_bytes(b.get(at..at + 2)?.try_into().ok()?))
}

fn u32_at(b: &[u8], at: usize) -> Option<u32> {
    Some(u32::from_le_bytes(b.get(at..at + 4)?.try_into().ok()?))
}

/// A RIFF/WAVE file: its chunks must lie inside the file, and its `fmt `
/// chunk describe PCM or float samples of a size that divides evenly.
fn wav(b: &[u8]) -> Result<Header, String> {
    let truncated = || "the WAV file is truncated".to_string();
    let mut at = 12usize;
    let mut format = None;
    let mut data = false;
    while at + 8 <= b.len() {
        let id = &b[at..at + 4];
        let size = u32_at(b, at + 4).ok_or_else(truncated)? as usize;
        let body = at + 8;
        if size > b.len() - body {
            return Err(format!(
                "the WAV chunk `{}` claims {size} bytes; {} are left",
                String::from_utf8_lossy(id),
                b.len() - body
            ));
        }
        match id {
            b"fmt " => {
                if size < 16 {
                    return Err("the WAV `fmt ` chunk is too short".into());
                }
                let tag = u16_at(b, body).ok_or_else(truncated)?;
                let channels = u16_at(b, body + 2).ok_or_else(truncated)?;
                let sample_rate = u32_at(b, body + 4).ok_or_else(truncated)?;
                let header = within_limits(Header {
                    channels,
                    sample_rate,
                })?;
                let block = u16_at(b, body + 12).ok_or_else(truncated)?;
                let bits = u16_at(b, body + 14).ok_or_else(truncated)?;
                // 1 PCM, 3 IEEE float, 0xFFFE extensible (PCM or float inside).
                if ![1, 3, 0xfffe].contains(&tag) {
                    return Err(format!(
                        "WAV sample format {tag}; PCM (1) and float (3) are read"
                    ));
                }
                if ![8, 16, 24, 32].contains(&bits) {
                    return Err(format!("{bits}-bit WAV samples; 8, 16, 24 or 32 are read"));
                }
                if u32::from(block) != u32::from(channels) * u32::from(bits / 8) {
                    return Err(format!(
                        "the WAV block size {block} is not {channels} channels of {bits} bits"
                    ));
                }
                format = Some(header);
            }
            b"data" => data = true,
            _ => {}
        }
        // Chunks are padded to an even size.
        at = body + size + (size & 1);
    }
    let header = format.ok_or("the WAV file has no `fmt ` chunk")?;
    if !data {
        return Err("the WAV file has no `data` chunk".into());
    }
    Ok(header)
}

/// An Ogg Vorbis file: the first page's first packet must be the Vorbis
/// identification header.
fn vorbis(b: &[u8]) -> Result<Header, String> {
    let truncated = || "the Ogg file is truncated".to_string();
    let segments = *b.get(26).ok_or_else(truncated)? as usize;
    let packet = 27 + segments;
    let id = b.get(packet..packet + 16).ok_or_else(truncated)?;
    if &id[..7] != b"\x01vorbis" {
        return Err("the Ogg stream is not Vorbis".into());
    }
    if u32_at(id, 7) != Some(0) {
        return Err("an unknown Vorbis version".into());
    }
    within_limits(Header {
        channels: u16::from(id[11]),
        sample_rate: u32_at(id, 12).ok_or_else(truncated)?,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A PCM WAV header of `channels` at `rate` with `samples` frames.
    pub(crate) fn wav(channels: u16, rate: u32, bits: u16, samples: u32) -> Vec<u8> {
        // Wraps for absurd channel counts, as a hostile file's would.
        let block = (u32::from(channels) * u32::from(bits / 8)) as u16;
        let data = samples * u32::from(block);
        let mut w = b"RIFF".to_vec();
        w.extend_from_slice(&(36 + data).to_le_bytes());
        w.extend_from_slice(b"WAVEfmt ");
        w.extend_from_slice(&16u32.to_le_bytes());
        w.extend_from_slice(&1u16.to_le_bytes());
        w.extend_from_slice(&channels.to_le_bytes());
        w.extend_from_slice(&rate.to_le_bytes());
        w.extend_from_slice(&(rate * u32::from(block)).to_le_bytes());
        w.extend_from_slice(&block.to_le_bytes());
        w.extend_from_slice(&bits.to_le_bytes());
        w.extend_from_slice(b"data");
        w.extend_from_slice(&data.to_le_bytes());
        w.resize(w.len() + data as usize, 0);
        w
    }

    #[test]
    fn a_plain_wav_passes() {
        assert_eq!(
            check(&wav(2, 48_000, 16, 10)),
            Ok(Header {
                channels: 2,
                sample_rate: 48_000
            })
        );
    }

    #[test]
    fn hostile_headers_fail() {
        let cases: [(Vec<u8>, &str); 7] = [
            (wav(65_535, 44_100, 16, 0), "65535 channels"),
            (wav(1, 0, 16, 10), "sample rate of 0"),
            (wav(1, 44_100, 12, 10), "12-bit"),
            (
                wav(1, 44_100, 16, 10)[..50].to_vec(),
                "claims 20 bytes; 6 are left",
            ),
            (b"RIFF\0\0\0\0WAVE".to_vec(), "no `fmt `"),
            (vec![0; 40], "not a WAV"),
            (Vec::new(), "empty"),
        ];
        for (bytes, why) in cases {
            let e = check(&bytes).unwrap_err();
            assert!(e.contains(why), "{why}: {e}");
        }
    }
}
