//! Decoding a whole sound into memory, with a cap on how long it may be.
//!
//! The file's size is bounded before it is read ([`MAX_SOUND_BYTES`]),
//! but a compressed sound can be a thousand times smaller than its
//! samples: 30 minutes of silence are 120 KB of Ogg Vorbis, and a
//! 256 MiB file of it would decode into hundreds of gigabytes. kira's own
//! loader decodes to the end whatever that costs, so sounds are decoded
//! here, packet by packet, and refused as soon as they pass the cap.
//!
//! [`MAX_SOUND_BYTES`]: super::header::MAX_SOUND_BYTES

use kira::Frame;
use kira::sound::static_sound::{StaticSoundData, StaticSoundSettings};
use symphonia::core::codecs::CodecParameters;
use symphonia::core::formats::TrackType;
use symphonia::core::io::MediaSourceStream;

/// The longest sound decoded, in seconds of its own sample rate: 20
/// minutes, as [`MAX_SOUND_BYTES`](super::header::MAX_SOUND_BYTES) of
/// 48 kHz 16-bit stereo WAV. Longer music belongs in a streamed file.
pub const MAX_SOUND_SECONDS: u32 = 20 * 60;
/// The most frames a sound decodes to at any sample rate: 64 Mi, 512 MiB
/// of kira's stereo `f32` frames (23 minutes at 48 kHz).
pub const MAX_SOUND_FRAMES: u64 = 1 << 26;

/// Decodes a WAV or Ogg Vorbis file whose header passed
/// [`check`](super::header::check); why not, as a sentence.
pub(super) fn decode(bytes: Vec<u8>) -> Result<StaticSoundData, String> {
    let text = |e: symphonia::core::errors::Error| e.to_string();
    let source = MediaSourceStream::new(Box::new(std::io::Cursor::new(bytes)), Default::default());
    let mut reader = symphonia::default::get_probe()
        .probe(
            &Default::default(),
            source,
            Default::default(),
            Default::default(),
        )
        .map_err(text)?;
    let track = reader
        .default_track(TrackType::Audio)
        .ok_or("the file holds no audio track")?;
    let track_id = track.id;
    let Some(CodecParameters::Audio(params)) = track.codec_params.as_ref() else {
        return Err("the file holds no audio track".into());
    };
    let sample_rate = params.sample_rate.ok_or("the file gives no sample rate")?;
    let cap = (u64::from(sample_rate) * u64::from(MAX_SOUND_SECONDS)).min(MAX_SOUND_FRAMES);
    let mut decoder = symphonia::default::get_codecs()
        .make_audio_decoder(params, &Default::default())
        .map_err(text)?;
    let mut frames: Vec<Frame> = Vec::new();
    let mut samples: Vec<f32> = Vec::new();
    while let Some(packet) = reader.next_packet().map_err(text)? {
        if packet.track_id != track_id {
            continue;
        }
        let buffer = decoder.decode(&packet).map_err(text)?;
        if (frames.len() + buffer.frames()) as u64 > cap {
            return Err(format!(
                "it decodes to more than {cap} frames ({} minutes at {sample_rate} Hz), past the longest sound",
                cap / u64::from(sample_rate) / 60
            ));
        }
        buffer.copy_to_vec_interleaved(&mut samples);
        match buffer.num_planes() {
            1 => frames.extend(samples.iter().map(|&s| Frame::from_mono(s))),
            2 => frames.extend(samples.chunks_exact(2).map(|s| Frame::new(s[0], s[1]))),
            n => return Err(format!("{n} channels; sounds are played as mono or stereo")),
        }
    }
    if frames.is_empty() {
        return Err("the file holds no samples".into());
    }
    Ok(StaticSoundData {
        sample_rate,
        frames: frames.into(),
        settings: StaticSoundSettings::default(),
        slice: None,
    })
}
