//! Checking a sound file's header before a decoder sees it.
//!
//! The decoders behind kira (symphonia) trust the header: a WAV claiming
//! 65535 channels overflows inside the RIFF reader (a panic in debug
//! builds), a sample rate of 0 decodes into a sound whose duration cannot
//! be computed. So the header is read here first, every size in it checked
//! against the limits below and against the file's length, and only a file
//! that passes is decoded: debug and release builds give the same error.

use thiserror::Error;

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

/// Why a sound file's header does not pass [`check`]; each message is a
/// sentence naming what the file says and what is read.
#[derive(Clone, Debug, PartialEq, Eq, Error)]
#[non_exhaustive]
pub enum HeaderError {
    /// Larger than [`MAX_SOUND_BYTES`].
    #[error("the file has {0} bytes; sounds are at most {MAX_SOUND_BYTES}")]
    TooLarge(usize),
    /// No bytes at all.
    #[error("the file is empty")]
    Empty,
    /// Neither RIFF/WAVE nor Ogg.
    #[error("not a WAV (RIFF/WAVE) or Ogg Vorbis file")]
    UnknownFormat,
    /// The file ends inside its header.
    #[error("the {0} file is truncated")]
    Truncated(&'static str),
    /// Channels outside 1 to [`MAX_CHANNELS`].
    #[error("{0} channels; sounds have 1 to {MAX_CHANNELS}")]
    Channels(u16),
    /// A sample rate outside [`SAMPLE_RATES`].
    #[error("a sample rate of {0} Hz; sounds have {lo} to {hi} Hz", lo = SAMPLE_RATES.start(), hi = SAMPLE_RATES.end())]
    SampleRate(u32),
    /// A WAV chunk claiming more bytes than the file has left.
    #[error("the WAV chunk `{id}` claims {size} bytes; {left} are left")]
    ChunkTooLong {
        /// The chunk's four-letter id.
        id: String,
        /// What it claims.
        size: usize,
        /// What the file has after its header.
        left: usize,
    },
    /// A `fmt ` chunk of fewer than 16 bytes.
    #[error("the WAV `fmt ` chunk is too short")]
    FormatChunkTooShort,
    /// Neither PCM nor float samples.
    #[error("WAV sample format {0}; PCM (1) and float (3) are read")]
    SampleFormat(u16),
    /// Samples of another size than 8, 16, 24 or 32 bits.
    #[error("{0}-bit WAV samples; 8, 16, 24 or 32 are read")]
    SampleBits(u16),
    /// A block size that is not the channels' samples.
    #[error("the WAV block size {block} is not {channels} channels of {bits} bits")]
    BlockSize {
        /// The block size the file gives.
        block: u16,
        /// Its channels.
        channels: u16,
        /// Its bits a sample.
        bits: u16,
    },
    /// A WAV file without the named chunk (`fmt ` or `data`).
    #[error("the WAV file has no `{0}` chunk")]
    MissingChunk(&'static str),
    /// An Ogg stream of something else.
    #[error("the Ogg stream is not Vorbis")]
    NotVorbis,
    /// A Vorbis version other than 0.
    #[error("an unknown Vorbis version")]
    VorbisVersion,
}

/// Checks the header of a WAV (RIFF/WAVE, PCM or float) or Ogg Vorbis
/// file.
pub fn check(bytes: &[u8]) -> Result<Header, HeaderError> {
    if bytes.len() as u64 > MAX_SOUND_BYTES {
        return Err(HeaderError::TooLarge(bytes.len()));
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
        [] => Err(HeaderError::Empty),
        _ => Err(HeaderError::UnknownFormat),
    }
}

/// `header` when its channels and rate are within the limits.
fn within_limits(header: Header) -> Result<Header, HeaderError> {
    if header.channels == 0 || header.channels > MAX_CHANNELS {
        return Err(HeaderError::Channels(header.channels));
    }
    if !SAMPLE_RATES.contains(&header.sample_rate) {
        return Err(HeaderError::SampleRate(header.sample_rate));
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
fn wav(b: &[u8]) -> Result<Header, HeaderError> {
    let truncated = || HeaderError::Truncated("WAV");
    let mut at = 12usize;
    let mut format = None;
    let mut data = false;
    while at + 8 <= b.len() {
        let id = &b[at..at + 4];
        let size = u32_at(b, at + 4).ok_or_else(truncated)? as usize;
        let body = at + 8;
        if size > b.len() - body {
            return Err(HeaderError::ChunkTooLong {
                id: String::from_utf8_lossy(id).into_owned(),
                size,
                left: b.len() - body,
            });
        }
        match id {
            b"fmt " => {
                if size < 16 {
                    return Err(HeaderError::FormatChunkTooShort);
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
                    return Err(HeaderError::SampleFormat(tag));
                }
                if ![8, 16, 24, 32].contains(&bits) {
                    return Err(HeaderError::SampleBits(bits));
                }
                if u32::from(block) != u32::from(channels) * u32::from(bits / 8) {
                    return Err(HeaderError::BlockSize {
                        block,
                        channels,
                        bits,
                    });
                }
                format = Some(header);
            }
            b"data" => data = true,
            _ => {}
        }
        // Chunks are padded to an even size.
        at = body + size + (size & 1);
    }
    let header = format.ok_or(HeaderError::MissingChunk("fmt "))?;
    if !data {
        return Err(HeaderError::MissingChunk("data"));
    }
    Ok(header)
}

/// An Ogg Vorbis file: the first page's first packet must be the Vorbis
/// identification header.
fn vorbis(b: &[u8]) -> Result<Header, HeaderError> {
    let truncated = || HeaderError::Truncated("Ogg");
    let segments = *b.get(26).ok_or_else(truncated)? as usize;
    let packet = 27 + segments;
    let id = b.get(packet..packet + 16).ok_or_else(truncated)?;
    if &id[..7] != b"\x01vorbis" {
        return Err(HeaderError::NotVorbis);
    }
    if u32_at(id, 7) != Some(0) {
        return Err(HeaderError::VorbisVersion);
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
        let cases: [(Vec<u8>, HeaderError, &str); 7] = [
            (
                wav(65_535, 44_100, 16, 0),
                HeaderError::Channels(65_535),
                "65535 channels",
            ),
            (
                wav(1, 0, 16, 10),
                HeaderError::SampleRate(0),
                "sample rate of 0",
            ),
            (
                wav(1, 44_100, 12, 10),
                HeaderError::SampleBits(12),
                "12-bit",
            ),
            (
                wav(1, 44_100, 16, 10)[..50].to_vec(),
                HeaderError::ChunkTooLong {
                    id: "data".into(),
                    size: 20,
                    left: 6,
                },
                "claims 20 bytes; 6 are left",
            ),
            (
                b"RIFF\0\0\0\0WAVE".to_vec(),
                HeaderError::MissingChunk("fmt "),
                "no `fmt `",
            ),
            (vec![0; 40], HeaderError::UnknownFormat, "not a WAV"),
            (Vec::new(), HeaderError::Empty, "empty"),
        ];
        for (bytes, error, why) in cases {
            let e = check(&bytes).unwrap_err();
            assert_eq!(e, error);
            assert!(e.to_string().contains(why), "{why}: {e}");
        }
    }
}
