//! A raw data-port capture (the bytes as they came off the board, e.g. from
//! `cat /dev/ttyUSB1 > walk.dat` after `stty raw 921600`, or TI visualizer's
//! `*_processed_stream_*.dat`) replayed through the live decoder.

use crate::cfg::Cfg;
use crate::config::{DEFAULT_PERIOD_MS, TiTlvFileConfig};
use crate::emit::{Emitter, Log, Stamps};
use crate::tlv::{Decoder, DecoderOptions};
use runtime_sdk::NodeError;
use runtime_sdk::schemas::PointCloud;
use std::collections::VecDeque;
use std::io::Read;

const CHUNK: usize = 64 * 1024;

pub struct TlvReader<R> {
    reader: R,
    name: String,
    decoder: Decoder,
    emitter: Emitter,
    queue: VecDeque<PointCloud>,
    buf: Vec<u8>,
    eof: bool,
    max_frames: u64,
    returned: u64,
    pub log: Log,
}

impl<R: Read> TlvReader<R> {
    /// `cfg`: the capture's profile, already read, when the config names one.
    pub fn new(reader: R, name: &str, config: &TiTlvFileConfig, cfg: Option<&Cfg>, log: Log) -> TlvReader<R> {
        let resolution = if config.doppler_resolution_mps > 0.0 {
            Some(config.doppler_resolution_mps)
        } else {
            cfg.and_then(Cfg::doppler_resolution_mps)
        };
        let period_ms = if config.period_ms > 0.0 {
            config.period_ms
        } else {
            cfg.and_then(Cfg::frame_period_ms).unwrap_or(DEFAULT_PERIOD_MS)
        };
        let opts = DecoderOptions {
            layout: config.layout,
            max_frame_bytes: config.max_frame_bytes,
            doppler_resolution: resolution.map(|r| r as f32),
        };
        let stamps = Stamps::Period { ns: (period_ms * 1e6).round() as u64 };
        TlvReader {
            reader,
            name: name.to_string(),
            decoder: Decoder::new(opts),
            emitter: Emitter::new(&config.frame_id, config.sensor.transform(), stamps),
            queue: VecDeque::new(),
            buf: vec![0; CHUNK],
            eof: false,
            max_frames: config.max_frames,
            returned: 0,
            log,
        }
    }

    pub fn next_cloud(&mut self) -> Result<Option<PointCloud>, NodeError> {
        if self.max_frames > 0 && self.returned >= self.max_frames {
            return Ok(None);
        }
        while self.queue.is_empty() && !(self.eof && self.decoder.pending() == 0) {
            if !self.eof {
                match self.reader.read(&mut self.buf) {
                    Ok(0) => {
                        self.eof = true;
                        self.decoder.finish();
                    }
                    Ok(n) => self.decoder.push(&self.buf[..n]),
                    Err(e) if e.kind() == std::io::ErrorKind::Interrupted => continue,
                    Err(e) => return Err(NodeError::new(format!("cannot read {}: {e}", self.name))),
                }
            }
            while let Some(frame) = self.decoder.next_frame() {
                let cloud = self.emitter.cloud(&frame, 0, &mut self.log);
                self.queue.push_back(cloud);
            }
        }
        let cloud = self.queue.pop_front();
        self.returned += u64::from(cloud.is_some());
        Ok(cloud)
    }

    /// The end-of-stream line: frames, points, and what was dropped.
    pub fn summary(&mut self) -> String {
        self.emitter.finish(&mut self.log);
        format!("{}: {}", self.name, self.decoder.stats().summary())
    }
}
