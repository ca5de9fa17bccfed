//! A small Vorbis I encoder, written from the specification for Meadow's
//! music: mono, 2048-sample blocks only, one flat floor a block, and the
//! residue as scalar codes from one Huffman book fitted to the whole sound.
//! It is no rival to libvorbis (no psychoacoustics, no short blocks), but
//! its streams are valid Vorbis that kira decodes, at about a fifth of
//! the size of 16-bit PCM for Meadow's music.

use std::cmp::Reverse;
use std::collections::BinaryHeap;
use std::f64::consts::PI;

use crate::ogg::{Place, Stream};

/// Block size exponents: long blocks of 2048 (the only ones used); the
/// short size must still be declared.
const SHORT_EXP: u32 = 8;
const LONG_EXP: u32 = 11;
const BLOCK: usize = 1 << LONG_EXP;
/// Coefficients (and new samples) a block.
const HALF: usize = BLOCK / 2;
/// Bits a codebook multiplicand; quantised coefficients run
/// −LIMIT..=LIMIT, one codebook entry each. 11 bits keep the music within
/// 48 dB of its synthesis (8 bits: 34 dB) at a fifth of its WAV size.
const VALUE_BITS: u32 = 11;
const LIMIT: i32 = (1 << (VALUE_BITS - 1)) - 1;
const ENTRIES: usize = 2 * LIMIT as usize + 1;
/// Coefficients a residue partition.
const PARTITION: usize = 32;

/// Encodes mono `samples` (−1 to 1) at `rate` Hz as an Ogg Vorbis file.
pub fn encode(samples: &[f32], rate: u32) -> Result<Vec<u8>, String> {
    let blocks = quantise(samples);
    let mut counts = vec![0u64; ENTRIES];
    for q in blocks.iter().flat_map(|b| b.as_ref()).flat_map(|b| &b.q) {
        counts[(q + LIMIT) as usize] += 1;
    }
    // A Huffman tree needs two leaves; a silent sound gives it a spare one.
    for e in [LIMIT as usize, LIMIT as usize + 1] {
        if counts.iter().filter(|&&c| c > 0).count() < 2 {
            counts[e] += 1;
        }
    }
    let lengths = huffman_lengths(&counts)?;
    let codes = codewords(&lengths)?;

    let mut ogg = Stream::new(0x4d45_4144); // "MEAD"
    ogg.page(&[&identification(rate)], 0, Place::First)?;
    ogg.page(&[&comment(), &setup(&lengths)], 0, Place::Middle)?;
    let last = blocks.len() - 1;
    for (k, block) in blocks.iter().enumerate() {
        let packet = audio_packet(block.as_ref(), &codes);
        // Packet k completes samples up to k·HALF; the last page's granule
        // is the true length, so decoders trim the padding.
        let (granule, place) = if k == last {
            (samples.len() as u64, Place::Last)
        } else {
            ((k * HALF) as u64, Place::Middle)
        };
        ogg.page(&[&packet], granule, place)?;
    }
    Ok(ogg.finish())
}

/// One block's spectrum: the floor value and the quantised coefficients.
struct Block {
    floor: u32,
    q: Vec<i32>,
}

/// The floor-1 amplitude of value `y`: the specification's inverse-dB
/// table, which is this exponential to seven digits.
fn floor_amplitude(y: u32) -> f64 {
    const LOWEST: f64 = 1.064_986_3e-7;
    LOWEST * (f64::from(y) * (1.0 / LOWEST).ln() / 255.0).exp()
}

/// Windows and transforms the sound block by block; `None` is a silent
/// block. Block k covers samples (k−1)·HALF .. (k+1)·HALF, so the decoder's
/// output after packet k is samples (k−1)·HALF .. k·HALF.
fn quantise(samples: &[f32]) -> Vec<Option<Block>> {
    let count = samples.len().div_ceil(HALF) + 1;
    let window: Vec<f64> = (0..BLOCK)
        .map(|n| {
            let s = (PI * (n as f64 + 0.5) / BLOCK as f64).sin();
            (PI / 2.0 * s * s).sin()
        })
        .collect();
    // cos(π/HALF · (n + ½ + HALF/2)(k + ½)) = cos(2π·j / 8·HALF) with
    // j = (2n + 1 + HALF)(2k + 1), so one table of 8·HALF entries serves.
    let period = 8 * HALF;
    let cosine: Vec<f64> = (0..period)
        .map(|j| (2.0 * PI * j as f64 / period as f64).cos())
        .collect();
    let mut input = vec![0.0f64; BLOCK];
    (0..count)
        .map(|k| {
            for (n, x) in input.iter_mut().enumerate() {
                let at = (k * HALF + n).checked_sub(HALF);
                let s = at.and_then(|i| samples.get(i)).copied().unwrap_or(0.0);
                *x = f64::from(s) * window[n];
            }
            // The decoder's inverse transform is unscaled and its overlapped
            // halves each carry half the signal, so the forward one carries
            // 2/HALF (found by the round-trip test: 1/HALF halved the gain).
            let spectrum: Vec<f64> = (0..HALF)
                .map(|c| {
                    let odd = 2 * c + 1;
                    let sum: f64 = input
                        .iter()
                        .enumerate()
                        .map(|(n, x)| x * cosine[((2 * n + 1 + HALF) * odd) % period])
                        .sum();
                    sum * 2.0 / HALF as f64
                })
                .collect();
            let peak = spectrum.iter().fold(0.0f64, |m, x| m.max(x.abs()));
            // The smallest step that keeps the peak within the book.
            let floor = (0..=255)
                .find(|&y| floor_amplitude(y) * f64::from(LIMIT) >= peak)
                .unwrap_or(255);
            let step = floor_amplitude(floor);
            let q: Vec<i32> = spectrum
                .iter()
                .map(|x| ((x / step).round() as i32).clamp(-LIMIT, LIMIT))
                .collect();
            q.iter().any(|&v| v != 0).then_some(Block { floor, q })
        })
        .collect()
}

/// Huffman code lengths for `counts` (0 for unused entries).
fn huffman_lengths(counts: &[u64]) -> Result<Vec<u32>, String> {
    // Nodes 0..counts.len() are leaves; merged nodes follow. Ties break on
    // the node number, so the result never depends on the heap's order.
    let mut parent = vec![usize::MAX; counts.len()];
    let mut heap: BinaryHeap<Reverse<(u64, usize)>> = counts
        .iter()
        .enumerate()
        .filter(|&(_, &c)| c > 0)
        .map(|(i, &c)| Reverse((c, i)))
        .collect();
    while heap.len() > 1 {
        let (Some(Reverse((a, i))), Some(Reverse((b, j)))) = (heap.pop(), heap.pop()) else {
            break;
        };
        let node = parent.len();
        parent.push(usize::MAX);
        parent[i] = node;
        parent[j] = node;
        heap.push(Reverse((a + b, node)));
    }
    let mut lengths = vec![0u32; counts.len()];
    for (leaf, length) in lengths.iter_mut().enumerate() {
        if counts[leaf] == 0 {
            continue;
        }
        let mut at = leaf;
        while parent[at] != usize::MAX {
            at = parent[at];
            *length += 1;
        }
        if *length > 32 {
            return Err(format!("vorbis: code length {length} exceeds 32 bits"));
        }
    }
    Ok(lengths)
}

/// Codewords in the specification's order: each used entry in turn takes
/// the lowest-valued codeword of its length that is neither a prefix of an
/// earlier one nor has one as its prefix.
fn codewords(lengths: &[u32]) -> Result<Vec<(u32, u32)>, String> {
    let mut taken: Vec<(u32, u32)> = Vec::new();
    let mut codes = vec![(0, 0); lengths.len()];
    for (entry, &len) in lengths.iter().enumerate() {
        if len == 0 {
            continue;
        }
        let mut c = 0u64;
        'search: loop {
            if c >> len != 0 {
                return Err(format!("vorbis: no codeword of {len} bits left"));
            }
            for &(a, la) in &taken {
                if la <= len && (c >> (len - la)) == u64::from(a) {
                    c = (u64::from(a) + 1) << (len - la);
                    continue 'search;
                }
                if la > len && (u64::from(a) >> (la - len)) == c {
                    c += 1;
                    continue 'search;
                }
            }
            break;
        }
        taken.push((c as u32, len));
        codes[entry] = (c as u32, len);
    }
    Ok(codes)
}

/// Vorbis packs fields least significant bit first.
#[derive(Default)]
struct Bits {
    bytes: Vec<u8>,
    used: u32,
}

impl Bits {
    fn put(&mut self, value: u32, count: u32) {
        for i in 0..count {
            if self.used == 0 {
                self.bytes.push(0);
            }
            if let Some(last) = self.bytes.last_mut() {
                *last |= (((value >> i) & 1) as u8) << self.used;
            }
            self.used = (self.used + 1) % 8;
        }
    }

    /// Huffman codewords go root first: their most significant bit.
    fn put_code(&mut self, (code, len): (u32, u32)) {
        for i in (0..len).rev() {
            self.put(code >> i, 1);
        }
    }

    fn put_bytes(&mut self, bytes: &[u8]) {
        for &b in bytes {
            self.put(u32::from(b), 8);
        }
    }

    fn header(kind: u32) -> Bits {
        let mut b = Bits::default();
        b.put(kind, 8);
        b.put_bytes(b"vorbis");
        b
    }
}

fn identification(rate: u32) -> Vec<u8> {
    let mut b = Bits::header(1);
    b.put(0, 32); // version
    b.put(1, 8); // channels
    b.put(rate, 32);
    for _ in 0..3 {
        b.put(0, 32); // bitrates: maximum, nominal, minimum unset
    }
    b.put(SHORT_EXP, 4);
    b.put(LONG_EXP, 4);
    b.put(1, 1); // framing
    b.bytes
}

fn comment() -> Vec<u8> {
    let vendor = b"meadow-assets";
    let mut b = Bits::header(3);
    b.put(vendor.len() as u32, 32);
    b.put_bytes(vendor);
    b.put(0, 32); // no user comments
    b.put(1, 1);
    b.bytes
}

/// A float in Vorbis's packing, for small integers: mantissa |v|,
/// exponent bias 788, sign in the top bit.
fn vorbis_float(v: i32) -> u32 {
    let sign = if v < 0 { 0x8000_0000 } else { 0 };
    sign | (788 << 21) | v.unsigned_abs()
}

fn setup(lengths: &[u32]) -> Vec<u8> {
    let mut b = Bits::header(5);
    b.put(1, 8); // two codebooks (stored less one)
    // Book 0 classifies residue partitions; there is one class, so its two
    // one-bit entries only ever send entry 0.
    codebook_header(&mut b, &[1, 1]);
    b.put(0, 4); // no lookup: a scalar book
    // Book 1 holds the coefficients: entry e is the value e − LIMIT.
    codebook_header(&mut b, lengths);
    b.put(1, 4); // lookup type 1
    b.put(vorbis_float(-LIMIT), 32); // minimum
    b.put(vorbis_float(1), 32); // delta
    b.put(VALUE_BITS - 1, 4);
    b.put(0, 1); // not cumulative
    for m in 0..ENTRIES as u32 {
        b.put(m, VALUE_BITS);
    }
    b.put(0, 6); // one time-domain transform, a placeholder
    b.put(0, 16);
    // Floor 1 with no partitions: a line between its two end points.
    b.put(0, 6);
    b.put(1, 16);
    b.put(0, 5); // partitions
    b.put(0, 2); // multiplier 1 (stored less one): Y values of 8 bits
    b.put(LONG_EXP - 1, 4); // range bits: X runs to HALF
    // Residue type 1 over the whole half-block, one class, book 1 in pass 0.
    b.put(0, 6);
    b.put(1, 16);
    b.put(0, 24); // begin
    b.put(HALF as u32, 24); // end
    b.put(PARTITION as u32 - 1, 24);
    b.put(0, 6); // one classification
    b.put(0, 8); // classbook
    b.put(1, 3); // cascade: pass 0 only
    b.put(0, 1);
    b.put(1, 8); // pass 0's book
    // Mapping 0: one submap, no coupling.
    b.put(0, 6);
    b.put(0, 16);
    b.put(0, 1);
    b.put(0, 1);
    b.put(0, 2);
    b.put(0, 8); // time placeholder
    b.put(0, 8); // floor 0
    b.put(0, 8); // residue 0
    // Mode 0: long blocks through mapping 0.
    b.put(0, 6);
    b.put(1, 1);
    b.put(0, 16);
    b.put(0, 16);
    b.put(0, 8);
    b.put(1, 1); // framing
    b.bytes
}

/// A codebook's sync, shape (one dimension) and code lengths, sparse so
/// that unused entries cost one bit.
fn codebook_header(b: &mut Bits, lengths: &[u32]) {
    b.put(0x56_4342, 24);
    b.put(1, 16); // dimensions
    b.put(lengths.len() as u32, 24);
    b.put(0, 1); // not length-ordered
    b.put(1, 1); // sparse
    for &len in lengths {
        b.put(u32::from(len > 0), 1);
        if len > 0 {
            b.put(len - 1, 5);
        }
    }
}

fn audio_packet(block: Option<&Block>, codes: &[(u32, u32)]) -> Vec<u8> {
    let mut b = Bits::default();
    b.put(0, 1); // audio
    // One mode: no mode bits. Long blocks either side.
    b.put(1, 1);
    b.put(1, 1);
    let Some(block) = block else {
        b.put(0, 1); // floor unused: silence, and no residue
        return b.bytes;
    };
    b.put(1, 1);
    b.put(block.floor, 8);
    b.put(block.floor, 8);
    for part in block.q.chunks(PARTITION) {
        b.put(0, 1); // class 0 (book 0's entry 0)
        for &q in part {
            b.put_code(codes[(q + LIMIT) as usize]);
        }
    }
    b.bytes
}

#[cfg(test)]
mod tests {
    use super::*;
    use kira::sound::static_sound::StaticSoundData;

    fn decode(ogg: Vec<u8>) -> (u32, Vec<f32>) {
        let data = StaticSoundData::from_cursor(std::io::Cursor::new(ogg)).expect("decodes");
        let samples = data.frames.iter().map(|f| f.left).collect();
        (data.sample_rate, samples)
    }

    fn snr_db(reference: &[f32], decoded: &[f32]) -> f64 {
        let (mut signal, mut noise) = (0.0f64, 0.0f64);
        for (a, b) in reference.iter().zip(decoded) {
            signal += f64::from(*a).powi(2);
            noise += f64::from(a - b).powi(2);
        }
        10.0 * (signal / noise).log10()
    }

    /// Decoded by kira: the same length and rate, the samples within 35 dB.
    #[test]
    fn tone_round_trips_through_kira() {
        let tone: Vec<f32> = (0..10_000)
            .map(|i| (i as f32 * 440.0 / 22_050.0 * std::f32::consts::TAU).sin() * 0.5)
            .collect();
        let ogg = encode(&tone, 22_050).unwrap();
        assert_eq!(&ogg[..4], b"OggS");
        let (rate, decoded) = decode(ogg);
        assert_eq!(rate, 22_050);
        assert_eq!(decoded.len(), tone.len());
        let snr = snr_db(&tone, &decoded);
        assert!(snr > 35.0, "SNR {snr:.1} dB");
    }

    /// Silence (every block's floor unused) and a lone click decode to
    /// what went in.
    #[test]
    fn silence_and_a_click() {
        let (_, decoded) = decode(encode(&[0.0; 3000], 8_000).unwrap());
        assert_eq!(decoded.len(), 3000);
        assert!(decoded.iter().all(|&s| s == 0.0));
        let mut click = vec![0.0f32; 5000];
        click[2500] = 0.9;
        let (_, decoded) = decode(encode(&click, 8_000).unwrap());
        let loudest = (0..decoded.len())
            .max_by(|&a, &b| decoded[a].abs().total_cmp(&decoded[b].abs()))
            .unwrap();
        assert_eq!(loudest, 2500);
        assert!((decoded[2500] - 0.9).abs() < 0.1, "{}", decoded[2500]);
    }

    #[test]
    fn codewords_follow_the_specification_example() {
        // The specification's example: lengths 2 4 4 4 4 2 3 3.
        let codes = codewords(&[2, 4, 4, 4, 4, 2, 3, 3]).unwrap();
        let bits: Vec<String> = codes
            .iter()
            .map(|&(c, l)| format!("{c:0w$b}", w = l as usize))
            .collect();
        assert_eq!(
            bits,
            ["00", "0100", "0101", "0110", "0111", "10", "110", "111"]
        );
        assert!(codewords(&[1, 1, 1]).is_err(), "three one-bit codes");
    }

    #[test]
    fn huffman_lengths_are_complete_and_favour_the_common() {
        let lengths = huffman_lengths(&[50, 0, 20, 20, 5, 5]).unwrap();
        assert_eq!(lengths[1], 0);
        assert!(lengths[0] < lengths[4]);
        let kraft: f64 = lengths
            .iter()
            .filter(|&&l| l > 0)
            .map(|&l| 0.5f64.powi(l as i32))
            .sum();
        assert_eq!(kraft, 1.0);
    }
}
