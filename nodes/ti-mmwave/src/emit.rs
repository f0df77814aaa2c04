//! Decoded frames → `PointCloud`s in the pipeline frame: header, one `SensorTransform`
//! per point, and the one-time warnings about what a frame lacked.

use crate::tlv::{Frame, PointFormat};
use runtime_sdk::schemas::{Header, PointCloud};
use runtime_sdk::sensor::{PowerCheck, SensorTransform};

/// Warnings and notes: printed to stderr as `kind: text` (like the other sources) and
/// kept, the first [`Log::KEEP`], for tests and summaries.
#[derive(Debug, Default)]
pub struct Log {
    prefix: Option<String>,
    lines: Vec<String>,
}

impl Log {
    pub const KEEP: usize = 200;

    pub fn echo(prefix: &str) -> Log {
        Log { prefix: Some(prefix.to_string()), lines: Vec::new() }
    }

    pub fn quiet() -> Log {
        Log::default()
    }

    pub fn note(&mut self, text: impl Into<String>) {
        let text = text.into();
        if let Some(prefix) = &self.prefix {
            runtime_sdk::tracing::warn!("{prefix}: {text}");
        }
        if self.lines.len() < Self::KEEP {
            self.lines.push(text);
        }
    }

    pub fn lines(&self) -> &[String] {
        &self.lines
    }
}

/// How header stamps are made.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Stamps {
    /// The host's clock when the read that completed the frame returned (live).
    Arrival,
    /// seq × period (replays, which have no clock of their own).
    Period { ns: u64 },
}

pub struct Emitter {
    frame_id: String,
    transform: SensorTransform,
    power: PowerCheck,
    stamps: Stamps,
    seq: u64,
    warned_side_info: bool,
    warned_doppler: bool,
}

impl Emitter {
    pub fn new(frame_id: &str, transform: SensorTransform, stamps: Stamps) -> Emitter {
        Emitter {
            frame_id: frame_id.to_string(),
            transform,
            power: PowerCheck::default(),
            stamps,
            seq: 0,
            warned_side_info: false,
            warned_doppler: false,
        }
    }

    /// Clouds emitted so far (the next one's seq).
    pub fn count(&self) -> u64 {
        self.seq
    }

    /// seq counts clouds from 0 and never goes back, whatever the board's frameNumber does
    /// (it restarts with the board and wraps).
    pub fn cloud(&mut self, frame: &Frame, arrival_ns: u64, log: &mut Log) -> PointCloud {
        if self.seq == 0 {
            log.note(first_frame(frame));
        }
        if frame.missing_side_info && !self.warned_side_info {
            self.warned_side_info = true;
            log.note("frames carry points without SNR side info (TLV 7): their power is 0 dB; enable it with the cfg's guiMonitor (first argument 1)");
        }
        if frame.missing_doppler && !self.warned_doppler {
            self.warned_doppler = true;
            log.note("IWR1443 frames carry Doppler bins, not m/s, and neither `doppler_resolution_mps` nor a cfg with channelCfg, profileCfg and frameCfg gives the bin size: doppler is 0");
        }
        let stamp_ns = match self.stamps {
            Stamps::Arrival => arrival_ns,
            Stamps::Period { ns } => self.seq.saturating_mul(ns),
        };
        let mut points = Vec::with_capacity(frame.points.len());
        for &p in &frame.points {
            let q = self.transform.apply(p);
            if let Some(warning) = self.power.observe(p.power, q.power, &self.transform) {
                log.note(warning);
            }
            points.push(q);
        }
        let header = Header { seq: self.seq, stamp_ns, frame_id: self.frame_id.clone() };
        self.seq += 1;
        PointCloud { header, points }
    }

    /// At end of stream: the power warning if too few points came for it earlier.
    pub fn finish(&mut self, log: &mut Log) {
        if let Some(warning) = self.power.verdict(&self.transform) {
            log.note(warning);
        }
    }
}

fn first_frame(f: &Frame) -> String {
    let v = f.version.to_be_bytes();
    let layout = match f.format {
        PointFormat::Float => "SDK 3.x points",
        PointFormat::QFormat => "SDK 1.x/2.x Q-format points",
    };
    format!(
        "first frame: firmware version {}.{}.{}.{}, platform {:#x}, frame number {}, {layout}, {} points",
        v[0],
        v[1],
        v[2],
        v[3],
        f.platform,
        f.frame_number,
        f.points.len()
    )
}
