//! Builds data-port packets byte for byte the way TI's demos send them (layouts in
//! [`crate::tlv`]): for the tests, the fuzz corpus and anyone simulating a board.

use crate::tlv::{COMMON_HEADER, MAGIC, PLATFORM_XWR14XX, TLV_POINTS, TLV_SIDE_INFO};

/// SDK 3.5.0.4 as the version word carries it.
pub const SDK3_VERSION: u32 = 0x0305_0004;
/// SDK 1.2.0.5.
pub const SDK1_VERSION: u32 = 0x0102_0005;
pub const PLATFORM_XWR68XX: u32 = 0xA6843;
/// TLV type 6: `MmwDemo_output_message_stats`, six u32.
pub const TLV_STATS: u32 = 6;

/// One packet: header fields and TLVs; `bytes()` fills in the lengths and pads to 32.
#[derive(Clone, Debug)]
pub struct Packet {
    pub version: u32,
    pub platform: u32,
    pub frame_number: u32,
    pub num_detected: u32,
    /// `Some` writes the 40-byte header.
    pub sub_frame: Option<u32>,
    pub tlvs: Vec<(u32, Vec<u8>)>,
}

impl Packet {
    pub fn bytes(&self) -> Vec<u8> {
        let mut b = MAGIC.to_vec();
        let header_len = if self.sub_frame.is_some() { COMMON_HEADER + 4 } else { COMMON_HEADER };
        let body: usize = self.tlvs.iter().map(|(_, v)| 8 + v.len()).sum();
        let total = (header_len + body).div_ceil(32) * 32;
        for word in [self.version, total as u32, self.platform, self.frame_number, 0x1234_5678, self.num_detected] {
            b.extend_from_slice(&word.to_le_bytes());
        }
        b.extend_from_slice(&(self.tlvs.len() as u32).to_le_bytes());
        if let Some(sub) = self.sub_frame {
            b.extend_from_slice(&sub.to_le_bytes());
        }
        for (kind, value) in &self.tlvs {
            b.extend_from_slice(&kind.to_le_bytes());
            b.extend_from_slice(&(value.len() as u32).to_le_bytes());
            b.extend_from_slice(value);
        }
        b.resize(total, 0);
        b
    }
}

/// What a demo's frames have in common: header fields, and the byte its stats TLV is
/// filled with (the decoder only skips that TLV).
struct Demo {
    version: u32,
    platform: u32,
    sub_frame: Option<u32>,
    stats_fill: u8,
}

const SDK3: Demo = Demo { version: SDK3_VERSION, platform: PLATFORM_XWR68XX, sub_frame: Some(0), stats_fill: 7 };
const IWR1443: Demo = Demo { version: SDK1_VERSION, platform: PLATFORM_XWR14XX, sub_frame: None, stats_fill: 3 };

impl Demo {
    /// A frame of this demo: `tlvs`, then the stats TLV each demo ends its frames with.
    fn packet(&self, frame_number: u32, num_detected: usize, mut tlvs: Vec<(u32, Vec<u8>)>) -> Packet {
        tlvs.push((TLV_STATS, vec![self.stats_fill; 24]));
        let Demo { version, platform, sub_frame, .. } = *self;
        Packet { version, platform, frame_number, num_detected: num_detected as u32, sub_frame, tlvs }
    }
}

/// An SDK 3.x frame: points `[x, y, z, v]` with SNRs in 0.1 dB (noise 0), and a stats TLV.
pub fn sdk3(frame_number: u32, points: &[[f32; 4]], snr_tenths: &[i16]) -> Packet {
    let mut tlvs = Vec::new();
    if !points.is_empty() {
        tlvs.push((TLV_POINTS, points.iter().flatten().flat_map(|v| v.to_le_bytes()).collect()));
    }
    if !snr_tenths.is_empty() {
        tlvs.push((
            TLV_SIDE_INFO,
            snr_tenths.iter().flat_map(|s| [s.to_le_bytes(), 0i16.to_le_bytes()]).flatten().collect(),
        ));
    }
    SDK3.packet(frame_number, points.len(), tlvs)
}

/// `MmwDemo_detectedObj` of the SDK 1.x/2.x demos.
#[derive(Clone, Copy, Debug, Default)]
pub struct QObject {
    pub range_idx: u16,
    pub doppler_idx: i16,
    pub peak_val: u16,
    pub x: i16,
    pub y: i16,
    pub z: i16,
}

/// An IWR1443 SDK 1.x frame: descriptor + objects in Q format `q`, 36-byte header.
pub fn iwr1443(frame_number: u32, q: u16, objects: &[QObject]) -> Packet {
    let mut tlvs = Vec::new();
    if !objects.is_empty() {
        let mut v = (objects.len() as u16).to_le_bytes().to_vec();
        v.extend_from_slice(&q.to_le_bytes());
        for o in objects {
            v.extend_from_slice(&o.range_idx.to_le_bytes());
            for word in [o.doppler_idx as u16, o.peak_val, o.x as u16, o.y as u16, o.z as u16] {
                v.extend_from_slice(&word.to_le_bytes());
            }
        }
        tlvs.push((TLV_POINTS, v));
    }
    IWR1443.packet(frame_number, objects.len(), tlvs)
}
