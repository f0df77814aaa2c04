//! Velodyne VLP-16 data packets (VLP-16 user manual, "Data Packet Format" and "Precision
//! Azimuth Calculation"): decoding the 1206-byte UDP payload into firings with their
//! interpolated azimuth and time offset.
//!
//! Layout: 12 blocks of 100 bytes — flag bytes `FF EE`, azimuth (u16 LE, hundredths of a
//! degree), 32 channel records of 3 bytes (distance u16 LE in 2 mm units, reflectivity
//! u8) = two firing sequences of the 16 lasers — then the timestamp (u32 LE, µs past the
//! hour), the return-mode byte and the product byte.

use std::fmt;

pub const PACKET_LEN: usize = 1206;
pub const BLOCKS: usize = 12;
const BLOCK_LEN: usize = 100;
pub const LASERS: usize = 16;
const CHANNELS: usize = 2 * LASERS;
/// The first two bytes of every block, in packet order.
pub const BLOCK_FLAG: [u8; 2] = [0xFF, 0xEE];
const TIMESTAMP_AT: usize = BLOCKS * BLOCK_LEN;
const RETURN_MODE_AT: usize = TIMESTAMP_AT + 4;
const PRODUCT_AT: usize = RETURN_MODE_AT + 1;

pub const MODE_STRONGEST: u8 = 0x37;
pub const MODE_LAST: u8 = 0x38;
pub const MODE_DUAL: u8 = 0x39;
pub const PRODUCT_VLP16: u8 = 0x22;
pub const PRODUCT_HDL32E: u8 = 0x21;

/// Metres per distance unit.
pub const DISTANCE_UNIT_M: f64 = 0.002;
/// Laser-to-laser firing interval and firing-sequence period (µs).
pub const LASER_PERIOD_US: f64 = 2.304;
pub const SEQUENCE_PERIOD_US: f64 = 55.296;
/// A block holds two firing sequences; a dual-return pair of blocks covers the same two.
const BLOCK_PERIOD_US: f64 = 2.0 * SEQUENCE_PERIOD_US;
const MICROS_PER_HOUR: u32 = 3_600_000_000;

/// Vertical angle (degrees) of laser ids 0..15.
pub const ELEVATION_DEG: [f64; LASERS] = [
    -15.0, 1.0, -13.0, 3.0, -11.0, 5.0, -9.0, 7.0, -7.0, 9.0, -5.0, 11.0, -3.0, 13.0, -1.0, 15.0,
];

/// What the packet's return-mode byte says the blocks hold.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PacketMode {
    Strongest,
    Last,
    /// Blocks in pairs for the same azimuths: even = last return, odd = strongest (or the
    /// second strongest when the last return is also the strongest).
    Dual,
}

impl PacketMode {
    fn from_byte(byte: u8) -> Option<PacketMode> {
        match byte {
            MODE_STRONGEST => Some(PacketMode::Strongest),
            MODE_LAST => Some(PacketMode::Last),
            MODE_DUAL => Some(PacketMode::Dual),
            _ => None,
        }
    }
}

impl fmt::Display for PacketMode {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            PacketMode::Strongest => "strongest (0x37)",
            PacketMode::Last => "last (0x38)",
            PacketMode::Dual => "dual (0x39)",
        })
    }
}

/// One laser echo as the packet encodes it.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Echo {
    /// 2 mm units; 0 = no return.
    pub distance: u16,
    pub reflectivity: u8,
}

impl Echo {
    pub fn range_m(self) -> f64 {
        self.distance as f64 * DISTANCE_UNIT_M
    }
}

/// One laser firing: where and when it fired and what came back.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Firing {
    pub laser: usize,
    /// Interpolated azimuth in degrees, in [0, 360).
    pub azimuth_deg: f64,
    /// Time after the packet timestamp (µs), which is the first firing's.
    pub offset_us: f64,
    /// Single-return packets: the one echo. Dual: the last return.
    pub first: Echo,
    /// Dual packets only: the strongest (or second-strongest) return.
    pub second: Option<Echo>,
}

/// A decoded data packet.
#[derive(Clone, Debug, PartialEq)]
pub struct Packet {
    pub mode: PacketMode,
    pub product: u8,
    /// µs past the top of the hour of the first firing.
    pub timestamp_us: u32,
    /// In firing order: by time, so azimuths increase (modulo 360°).
    pub firings: Vec<Firing>,
}

/// Why a payload is not a VLP-16 data packet; `offset` is within the payload.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum PacketError {
    Length(usize),
    Flag {
        block: usize,
        offset: usize,
        found: [u8; 2],
    },
    Azimuth {
        block: usize,
        offset: usize,
        value: u16,
    },
    DualAzimuths {
        block: usize,
        even: u16,
        odd: u16,
    },
    ReturnMode {
        offset: usize,
        value: u8,
    },
    Timestamp {
        offset: usize,
        value: u32,
    },
}

impl fmt::Display for PacketError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            PacketError::Length(n) => write!(
                f,
                "payload is {n} bytes, a VLP-16 data packet is {PACKET_LEN}"
            ),
            PacketError::Flag {
                block,
                offset,
                found,
            } => write!(
                f,
                "block {block} (payload byte {offset}) starts {:02X} {:02X}, not the block flag FF EE",
                found[0], found[1]
            ),
            PacketError::Azimuth {
                block,
                offset,
                value,
            } => {
                write!(
                    f,
                    "block {block} (payload byte {offset}) has azimuth {value}, above 35999 (359.99°)"
                )
            }
            PacketError::DualAzimuths { block, even, odd } => write!(
                f,
                "dual-return blocks {block} and {} have different azimuths ({even} and {odd}); a pair shares one",
                block + 1
            ),
            PacketError::ReturnMode { offset, value } => write!(
                f,
                "return-mode byte (payload byte {offset}) is 0x{value:02X}, not 0x37 (strongest), 0x38 (last) or 0x39 (dual)"
            ),
            PacketError::Timestamp { offset, value } => {
                write!(
                    f,
                    "timestamp (payload byte {offset}) is {value} µs, more than an hour"
                )
            }
        }
    }
}

fn u16_le(bytes: &[u8], at: usize) -> u16 {
    u16::from_le_bytes([bytes[at], bytes[at + 1]])
}

struct Block {
    azimuth: u16,
    echoes: [Echo; CHANNELS],
}

fn decode_block(payload: &[u8], index: usize) -> Result<Block, PacketError> {
    let at = index * BLOCK_LEN;
    let found = [payload[at], payload[at + 1]];
    if found != BLOCK_FLAG {
        return Err(PacketError::Flag {
            block: index,
            offset: at,
            found,
        });
    }
    let azimuth = u16_le(payload, at + 2);
    if azimuth >= 36_000 {
        return Err(PacketError::Azimuth {
            block: index,
            offset: at + 2,
            value: azimuth,
        });
    }
    let mut echoes = [Echo::default(); CHANNELS];
    for (channel, echo) in echoes.iter_mut().enumerate() {
        let record = at + 4 + 3 * channel;
        *echo = Echo {
            distance: u16_le(payload, record),
            reflectivity: payload[record + 2],
        };
    }
    Ok(Block { azimuth, echoes })
}

/// Hundredths of a degree turned from `from` to `to`, across 0° if need be.
fn azimuth_gap(from: u16, to: u16) -> f64 {
    ((to as i32 - from as i32).rem_euclid(36_000)) as f64
}

/// Decodes one UDP payload. Distances are not filtered here: a 0 (no return) stays.
pub fn decode(payload: &[u8]) -> Result<Packet, PacketError> {
    if payload.len() != PACKET_LEN {
        return Err(PacketError::Length(payload.len()));
    }
    let mode = PacketMode::from_byte(payload[RETURN_MODE_AT]).ok_or(PacketError::ReturnMode {
        offset: RETURN_MODE_AT,
        value: payload[RETURN_MODE_AT],
    })?;
    let timestamp_us = u32::from_le_bytes(
        payload[TIMESTAMP_AT..TIMESTAMP_AT + 4]
            .try_into()
            .expect("4 bytes"),
    );
    if timestamp_us >= MICROS_PER_HOUR {
        return Err(PacketError::Timestamp {
            offset: TIMESTAMP_AT,
            value: timestamp_us,
        });
    }
    let blocks = (0..BLOCKS)
        .map(|i| decode_block(payload, i))
        .collect::<Result<Vec<_>, _>>()?;

    // A dual packet is 6 firing positions of two blocks each; a single one, 12 of one.
    let step = if mode == PacketMode::Dual { 2 } else { 1 };
    let positions: Vec<usize> = (0..BLOCKS).step_by(step).collect();
    if mode == PacketMode::Dual {
        for &b in &positions {
            if blocks[b].azimuth != blocks[b + 1].azimuth {
                return Err(PacketError::DualAzimuths {
                    block: b,
                    even: blocks[b].azimuth,
                    odd: blocks[b + 1].azimuth,
                });
            }
        }
    }

    let mut firings = Vec::with_capacity(positions.len() * CHANNELS);
    for (n, &b) in positions.iter().enumerate() {
        let azimuth = blocks[b].azimuth;
        // The azimuth advances by the gap to the next position over the block's two
        // sequences; the last position has no next one and reuses the previous gap.
        let gap = match positions.get(n + 1) {
            Some(&next) => azimuth_gap(azimuth, blocks[next].azimuth),
            None => azimuth_gap(blocks[positions[n - 1]].azimuth, azimuth),
        };
        for channel in 0..CHANNELS {
            let (sequence, laser) = (channel / LASERS, channel % LASERS);
            let within_block_us =
                sequence as f64 * SEQUENCE_PERIOD_US + laser as f64 * LASER_PERIOD_US;
            let centideg = azimuth as f64 + gap * within_block_us / BLOCK_PERIOD_US;
            firings.push(Firing {
                laser,
                azimuth_deg: centideg.rem_euclid(36_000.0) / 100.0,
                offset_us: n as f64 * BLOCK_PERIOD_US + within_block_us,
                first: blocks[b].echoes[channel],
                second: (mode == PacketMode::Dual).then(|| blocks[b + 1].echoes[channel]),
            });
        }
    }
    Ok(Packet {
        mode,
        product: payload[PRODUCT_AT],
        timestamp_us,
        firings,
    })
}

/// Sensor-frame position of an echo (manual's convention: y ahead at azimuth 0, x to the
/// right, azimuth clockwise seen from above).
pub fn position(range_m: f64, laser: usize, azimuth_deg: f64) -> [f64; 3] {
    let (omega, alpha) = (ELEVATION_DEG[laser].to_radians(), azimuth_deg.to_radians());
    [
        range_m * omega.cos() * alpha.sin(),
        range_m * omega.cos() * alpha.cos(),
        range_m * omega.sin(),
    ]
}

/// Builds payload bytes (tests here and in the other modules).
#[cfg(test)]
pub mod build {
    use super::*;

    /// A packet with every block's flag and azimuth set and no returns.
    pub fn packet(azimuths: [u16; BLOCKS], mode: u8, timestamp_us: u32) -> Vec<u8> {
        let mut p = vec![0u8; PACKET_LEN];
        for (b, az) in azimuths.iter().enumerate() {
            let at = b * BLOCK_LEN;
            p[at..at + 2].copy_from_slice(&BLOCK_FLAG);
            p[at + 2..at + 4].copy_from_slice(&az.to_le_bytes());
        }
        p[TIMESTAMP_AT..TIMESTAMP_AT + 4].copy_from_slice(&timestamp_us.to_le_bytes());
        p[RETURN_MODE_AT] = mode;
        p[PRODUCT_AT] = PRODUCT_VLP16;
        p
    }

    pub fn set_echo(p: &mut [u8], block: usize, channel: usize, distance: u16, reflectivity: u8) {
        let at = block * BLOCK_LEN + 4 + 3 * channel;
        p[at..at + 2].copy_from_slice(&distance.to_le_bytes());
        p[at + 2] = reflectivity;
    }

    /// Azimuths from `start` stepping `step` hundredths, wrapping at 360°.
    pub fn azimuths(start: u16, step: u16) -> [u16; BLOCKS] {
        std::array::from_fn(|b| ((start as u32 + b as u32 * step as u32) % 36_000) as u16)
    }
}

#[cfg(test)]
mod tests;
