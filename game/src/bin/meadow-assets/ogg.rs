//! Ogg pages (RFC 3533): the container the Vorbis encoder's packets travel
//! in. One logical stream; every page is written whole with its checksum.

/// Builds one Ogg logical stream page by page.
pub struct Stream {
    out: Vec<u8>,
    serial: u32,
    sequence: u32,
}

/// Where a page sits in the stream (header type flags).
#[derive(Clone, Copy, PartialEq, Eq)]
pub enum Place {
    First,
    Middle,
    Last,
}

impl Stream {
    pub fn new(serial: u32) -> Self {
        Stream {
            out: Vec::new(),
            serial,
            sequence: 0,
        }
    }

    /// Writes `packets`, each ending on this page, as one page whose
    /// granule position is `granule` (the sample count once they decode).
    pub fn page(&mut self, packets: &[&[u8]], granule: u64, place: Place) -> Result<(), String> {
        // A packet is laced as 255-byte segments and a final shorter one
        // (zero-length when the packet is a multiple of 255).
        let mut lacing = Vec::new();
        for p in packets {
            lacing.extend(std::iter::repeat_n(255u8, p.len() / 255));
            lacing.push((p.len() % 255) as u8);
        }
        if lacing.len() > 255 {
            return Err(format!(
                "ogg: {} lacing values do not fit one page (255 at most)",
                lacing.len()
            ));
        }
        let start = self.out.len();
        self.out.extend_from_slice(b"OggS");
        self.out.push(0); // version
        self.out.push(match place {
            Place::First => 0x02,
            Place::Middle => 0x00,
            Place::Last => 0x04,
        });
        self.out.extend_from_slice(&granule.to_le_bytes());
        self.out.extend_from_slice(&self.serial.to_le_bytes());
        self.out.extend_from_slice(&self.sequence.to_le_bytes());
        let crc_at = self.out.len();
        self.out.extend_from_slice(&[0; 4]);
        self.out.push(lacing.len() as u8);
        self.out.extend_from_slice(&lacing);
        for p in packets {
            self.out.extend_from_slice(p);
        }
        let crc = crc32(&self.out[start..]);
        self.out[crc_at..crc_at + 4].copy_from_slice(&crc.to_le_bytes());
        self.sequence += 1;
        Ok(())
    }

    pub fn finish(self) -> Vec<u8> {
        self.out
    }
}

/// Ogg's CRC-32: polynomial 0x04C11DB7, most significant bit first,
/// initial value 0, no final inversion.
fn crc32(bytes: &[u8]) -> u32 {
    let mut crc = 0u32;
    for &b in bytes {
        crc ^= u32::from(b) << 24;
        for _ in 0..8 {
            crc = if crc & 0x8000_0000 != 0 {
                (crc << 1) ^ 0x04C1_1DB7
            } else {
                crc << 1
            };
        }
    }
    crc
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The standard check input: CRC-32/POSIX gives 0x765E7680 for it, and
    /// that is Ogg's CRC with a final inversion.
    #[test]
    fn checksum_matches_the_standard_check_value() {
        assert_eq!(crc32(b"123456789"), 0x765E_7680 ^ 0xFFFF_FFFF);
    }

    #[test]
    fn pages_lace_packets_and_count_up() {
        let mut s = Stream::new(7);
        let long = vec![1u8; 510];
        s.page(&[b"abc", &long], 0, Place::First).unwrap();
        s.page(&[b""], 99, Place::Last).unwrap();
        let out = s.finish();
        assert_eq!(&out[..4], b"OggS");
        assert_eq!(out[5], 0x02);
        assert_eq!(out[26], 4, "3 bytes → [3]; 510 bytes → [255, 255, 0]");
        assert_eq!(&out[27..31], &[3, 255, 255, 0]);
        let second = 27 + 4 + 3 + 510;
        assert_eq!(&out[second..second + 4], b"OggS");
        assert_eq!(out[second + 5], 0x04);
        assert_eq!(out[second + 6], 99);
        assert_eq!(out[second + 18], 1, "page sequence 1");
        assert!(
            Stream::new(1)
                .page(&[&vec![0u8; 255 * 255]], 0, Place::First)
                .is_err()
        );
    }
}
