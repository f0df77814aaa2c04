//! A streaming decoder for the data port of TI's mmWave demo firmware: push bytes in as
//! they come off the wire, take frames out. It never panics, resynchronises on the magic
//! word after garbage or a cut frame, and accounts for every byte it is given (a frame,
//! garbage, or a dropped frame by reason), so `Stats::accounted() == Stats::bytes` once
//! the pending bytes are flushed.
//!
//! Layouts, checked against TI's headers (little-endian throughout):
//! - Frame header (`mmw_output.h`, `MmwDemo_output_message_header_t`): magic word
//!   `02 01 04 03 06 05 08 07`, then u32 version (major << 24 | minor << 16 | bugfix << 8 |
//!   build), totalPacketLen (whole packet incl. header and the padding to a multiple of
//!   32 bytes), platform, frameNumber, timeCpuCycles, numDetectedObj, numTLVs, and —
//!   in SDK 3.x (mmwave_sdk_03_04_00_03 xwr68xx/mmw/include/mmw_output.h) and on xWR16xx
//!   — subFrameNumber: 40 bytes. The xWR14xx SDK 1.x/2.x demo compiles subFrameNumber out
//!   (`#ifdef SOC_XWR16XX` in mmwave_sdk_01_02_00_05 io_interface/mmw_output.h): 36 bytes.
//! - TLV header: u32 type, u32 length of the payload only (the next TLV starts 8 + length
//!   further on).
//! - SDK 3.x type 1: `DPIF_PointCloudCartesian` {f32 x, y, z, velocity (m/s, positive away)}
//!   per point; type 7: `DPIF_PointCloudSideInfo` {i16 snr, i16 noise} in 0.1 dB steps
//!   (dpif_pointcloud.h). Neither is sent when no point was detected.
//! - SDK 1.x/2.x type 1: `MmwDemo_output_message_dataObjDescr` {u16 numDetetedObj, u16
//!   xyzQFormat}, then `MmwDemo_detectedObj` {u16 rangeIdx, i16 dopplerIdx, u16 peakVal,
//!   i16 x, y, z} (detected_obj.h): metres = value / 2^xyzQFormat; the doppler is a signed
//!   bin, m/s only with a resolution from the cfg.
//!
//! `Layout::Auto` picks per frame: SDK major version ≥ 3 → SDK 3.x points; older → Q
//! format, behind a 36-byte header on platform 0xA1443 (xWR14xx) and 40 bytes elsewhere
//! (xWR16xx SDK 2.x). The version word is what TI's demos fill in; a custom firmware that
//! writes something else there needs `layout` set.
//!
//! Power in the frames returned is dB: SDK 3.x SNR / 10 (the protocol's 0.1 dB steps), or
//! for the Q format 10·log10(peakVal + 1), as ti_mmwave_rospkg's DataHandlerClass.cpp
//! reports it (the RadHAR recordings' `intensity`); peakVal itself is no dB.

mod packet;
mod stats;

use packet::{parse, resolve};
use runtime_sdk::schemas::Point;
use serde::{Deserialize, Serialize};
pub use stats::{Reason, Stats};

pub const MAGIC: [u8; 8] = [0x02, 0x01, 0x04, 0x03, 0x06, 0x05, 0x08, 0x07];
/// Magic word and the seven u32 both layouts share (up to numTLVs).
pub const COMMON_HEADER: usize = 36;
pub const SDK3_HEADER: usize = 40;
pub const PLATFORM_XWR14XX: u32 = 0xA1443;
pub const TLV_POINTS: u32 = 1;
pub const TLV_SIDE_INFO: u32 = 7;

/// Which frame layout the board sends.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Layout {
    /// From each frame's version word (see the module docs).
    #[default]
    Auto,
    /// mmWave SDK 3.x demos (IWR6843, xWR18xx, ...): float points + SNR side info.
    Sdk3,
    /// The IWR1443 SDK 1.x/2.x demo: 36-byte header, Q-format points.
    Iwr1443,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PointFormat {
    /// f32 x, y, z, velocity + i16 SNR side info.
    Float,
    /// Descriptor + 12-byte Q-format objects.
    QFormat,
}

/// One decoded frame. Points are in the sensor's own (TI) axes: x right, y boresight, z
/// up, metres; doppler m/s positive away; power dB.
#[derive(Clone, Debug, PartialEq)]
pub struct Frame {
    pub version: u32,
    pub platform: u32,
    pub frame_number: u32,
    /// Absent in the 36-byte xWR14xx header.
    pub sub_frame: Option<u32>,
    pub format: PointFormat,
    pub num_detected: u32,
    pub points: Vec<Point>,
    /// SDK 3.x points came without SNR side info (their power is 0).
    pub missing_side_info: bool,
    /// Q-format points whose doppler is 0 because no resolution was given.
    pub missing_doppler: bool,
    pub total_len: usize,
}

#[derive(Clone, Debug, PartialEq)]
pub struct DecoderOptions {
    pub layout: Layout,
    /// Frames claiming more are dropped; bounds the buffer too.
    pub max_frame_bytes: usize,
    /// m/s per Doppler bin, for the Q format.
    pub doppler_resolution: Option<f32>,
}

impl Default for DecoderOptions {
    fn default() -> Self {
        DecoderOptions { layout: Layout::Auto, max_frame_bytes: 256 * 1024, doppler_resolution: None }
    }
}

/// Push bytes with [`Decoder::push`], then take frames with [`Decoder::next_frame`] until
/// it returns `None`; the buffer then holds less than one frame (≤ `max_frame_bytes`).
#[derive(Debug)]
pub struct Decoder {
    opts: DecoderOptions,
    buf: Vec<u8>,
    start: usize,
    /// Offset from `start` below which no magic word needs looking for again.
    scanned: usize,
    eof: bool,
    in_garbage: bool,
    last_number: Option<u32>,
    stats: Stats,
}

enum Magic {
    None,
    At(usize),
    /// Could begin at this offset; the bytes after it have not arrived yet.
    Partial(usize),
}

impl Decoder {
    pub fn new(opts: DecoderOptions) -> Decoder {
        Decoder {
            opts,
            buf: Vec::new(),
            start: 0,
            scanned: 0,
            eof: false,
            in_garbage: false,
            last_number: None,
            stats: Stats::default(),
        }
    }

    pub fn push(&mut self, bytes: &[u8]) {
        if self.start > 0 && self.start * 2 >= self.buf.len() {
            self.buf.drain(..self.start);
            self.start = 0;
        }
        self.buf.extend_from_slice(bytes);
        self.stats.bytes += bytes.len() as u64;
    }

    /// No more bytes will come: the next calls return what is complete and then account
    /// for the rest (a started frame as `Incomplete`, anything else as garbage).
    pub fn finish(&mut self) {
        self.eof = true;
    }

    pub fn pending(&self) -> usize {
        self.buf.len() - self.start
    }

    pub fn stats(&self) -> &Stats {
        &self.stats
    }

    fn avail(&self) -> &[u8] {
        &self.buf[self.start..]
    }

    fn advance(&mut self, n: usize) {
        self.start += n;
        self.scanned = 0;
    }

    fn garbage(&mut self, n: usize) {
        if n == 0 {
            return;
        }
        if !self.in_garbage {
            self.stats.garbage_runs += 1;
            self.in_garbage = true;
        }
        self.stats.garbage_bytes += n as u64;
        self.advance(n);
    }

    fn drop_frame(&mut self, reason: Reason, n: usize) {
        let entry = self.stats.dropped.entry(reason).or_default();
        entry.0 += 1;
        entry.1 += n as u64;
        self.advance(n);
    }

    /// The first magic word starting in `from..upto` (offsets from `start`).
    fn find_magic(&self, from: usize, upto: usize) -> Magic {
        let avail = self.avail();
        for p in from..upto.min(avail.len()) {
            if avail[p] != MAGIC[0] {
                continue;
            }
            let have = (avail.len() - p).min(MAGIC.len());
            if avail[p..p + have] == MAGIC[..have] {
                if have == MAGIC.len() {
                    return Magic::At(p);
                }
                // At end of stream no more bytes can complete it.
                if !self.eof {
                    return Magic::Partial(p);
                }
            }
        }
        Magic::None
    }

    pub fn next_frame(&mut self) -> Option<Frame> {
        loop {
            // Align on a magic word; keep a tail that may be the start of one.
            match self.find_magic(0, self.pending()) {
                Magic::At(0) => self.in_garbage = false,
                Magic::At(p) => {
                    self.garbage(p);
                    self.in_garbage = false;
                }
                Magic::Partial(p) => {
                    self.garbage(p);
                    return None;
                }
                Magic::None => {
                    self.garbage(self.pending());
                    return None;
                }
            }
            let avail = self.pending();
            let word = |at: usize| u32::from_le_bytes(self.avail()[at..at + 4].try_into().unwrap());
            let total = if avail >= COMMON_HEADER { Some(word(12) as usize) } else { None };
            let format = total.map(|_| resolve(self.opts.layout, word(8), word(16)));
            let bad_length =
                matches!((total, format), (Some(t), Some(f)) if t < f.header_len || t > self.opts.max_frame_bytes);
            // A magic word before the frame's end means the frame lost bytes.
            let upto = if bad_length { COMMON_HEADER } else { total.unwrap_or(avail).min(avail) };
            match self.find_magic(self.scanned.max(MAGIC.len()), upto) {
                // Cut even when the length is bad: that length was read from a cut header,
                // and a stream arriving in small reads sees the magic before the length.
                Magic::At(p) => {
                    self.drop_frame(Reason::Cut, p);
                    continue;
                }
                Magic::Partial(p) => {
                    self.scanned = p;
                    return self.flush_at_eof();
                }
                Magic::None => self.scanned = upto.saturating_sub(MAGIC.len() - 1),
            }
            if bad_length {
                self.drop_frame(Reason::BadLength, COMMON_HEADER);
                continue;
            }
            let (Some(total), Some(format)) = (total, format) else { return self.flush_at_eof() };
            if avail < total {
                return self.flush_at_eof();
            }
            let parsed = parse(&self.avail()[..total], format, self.opts.doppler_resolution);
            match parsed {
                Ok((frame, non_finite)) => {
                    self.advance(total);
                    self.accept(&frame, non_finite);
                    return Some(frame);
                }
                Err(reason) => self.drop_frame(reason, total),
            }
        }
    }

    /// Waiting for more bytes; at end of stream, what is left is a cut frame.
    fn flush_at_eof(&mut self) -> Option<Frame> {
        if self.eof && self.pending() > 0 {
            self.drop_frame(Reason::Incomplete, self.pending());
        }
        None
    }

    fn accept(&mut self, frame: &Frame, non_finite: u64) {
        let s = &mut self.stats;
        s.frames += 1;
        s.frame_bytes += frame.total_len as u64;
        s.points += frame.points.len() as u64;
        s.non_finite_points += non_finite;
        let n = frame.frame_number;
        match self.last_number {
            // Same number: the next sub-frame of an advanced frame config.
            Some(last) if n == last || n == last.wrapping_add(1) => {}
            Some(last) if n > last && n - last < 1 << 20 => s.skipped_numbers += u64::from(n - last - 1),
            Some(_) => s.restarts += 1,
            None => {}
        }
        self.last_number = Some(n);
    }
}
