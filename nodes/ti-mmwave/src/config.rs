//! The two node kinds' configs. `check` has no side effects (`runtime check` calls it);
//! opening ports and files is `new`'s job.

use crate::tlv::Layout;
use runtime_sdk::NodeError;
use runtime_sdk::sensor::SensorConfig;
use serde::{Deserialize, Serialize};
use std::path::PathBuf;

fn err(text: String) -> NodeError {
    NodeError::new(text)
}

fn check_seconds(key: &str, value: f64, zero_ok: bool) -> Result<(), NodeError> {
    if value.is_finite() && (value > 0.0 || (zero_ok && value == 0.0)) {
        return Ok(());
    }
    let want = if zero_ok { "0 (off) or a positive number of seconds" } else { "a positive number of seconds" };
    Err(err(format!("config.{key}: must be {want}, got {value}")))
}

fn check_common(max_frame_bytes: usize, doppler_resolution_mps: f64, sensor: &SensorConfig) -> Result<(), NodeError> {
    if !(64..=16 << 20).contains(&max_frame_bytes) {
        return Err(err(format!("config.max_frame_bytes: must be 64 to 16777216, got {max_frame_bytes}")));
    }
    if !doppler_resolution_mps.is_finite() || doppler_resolution_mps < 0.0 {
        return Err(err(format!(
            "config.doppler_resolution_mps: must be 0 (from the cfg) or m/s per Doppler bin, got {doppler_resolution_mps}"
        )));
    }
    sensor.check("config.sensor")
}

/// `ti-mmwave`: a board on two serial ports.
#[derive(Clone, Debug, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct TiMmwaveConfig {
    pub cli_port: String,
    pub data_port: String,
    pub cli_baud: u32,
    pub data_baud: u32,
    /// The CLI profile sent line by line; it should end with `sensorStart`.
    pub cfg: PathBuf,
    pub layout: Layout,
    /// m/s per Doppler bin for the IWR1443 layout; 0 = computed from the cfg.
    pub doppler_resolution_mps: f64,
    pub frame_id: String,
    /// Per cfg line: how long to wait for `Done`.
    pub cli_timeout_s: f64,
    /// One warning per silence this long (0 = off).
    pub no_data_warn_s: f64,
    /// End the stream after this long without a frame (0 = never).
    pub timeout_s: f64,
    /// End the stream after this many frames (0 = never).
    pub max_frames: u64,
    /// Send `sensorStop` at the end.
    pub stop_on_finish: bool,
    pub max_frame_bytes: usize,
    pub sensor: SensorConfig,
}

impl Default for TiMmwaveConfig {
    fn default() -> Self {
        TiMmwaveConfig {
            cli_port: String::new(),
            data_port: String::new(),
            cli_baud: 115_200,
            data_baud: 921_600,
            cfg: PathBuf::new(),
            layout: Layout::Auto,
            doppler_resolution_mps: 0.0,
            frame_id: "radar".into(),
            cli_timeout_s: 3.0,
            no_data_warn_s: 5.0,
            timeout_s: 0.0,
            max_frames: 0,
            stop_on_finish: true,
            max_frame_bytes: 256 * 1024,
            sensor: SensorConfig::default(),
        }
    }
}

impl TiMmwaveConfig {
    pub fn check(&self) -> Result<(), NodeError> {
        for (key, port, example) in
            [("cli_port", &self.cli_port, "/dev/ttyUSB0"), ("data_port", &self.data_port, "/dev/ttyUSB1")]
        {
            if port.trim().is_empty() {
                return Err(err(format!(
                    "config.{key}: missing; set the board's {} serial port, e.g. `{key}: {example}` (COM3 on Windows)",
                    if key == "cli_port" { "CLI (configuration)" } else { "data" }
                )));
            }
        }
        if self.cli_port == self.data_port {
            return Err(err(format!(
                "config.data_port: `{}` is also the cli_port; a TI board has two ports (CLI first, data second)",
                self.data_port
            )));
        }
        for (key, baud) in runtime_sdk::keyed![self; cli_baud, data_baud] {
            if !(1200..=12_000_000).contains(&baud) {
                return Err(err(format!(
                    "config.{key}: {baud} is not a serial line rate (TI demos: 115200 CLI, 921600 data)"
                )));
            }
        }
        if self.cfg.as_os_str().is_empty() {
            return Err(err(
                "config.cfg: missing; set the board's CLI profile, e.g. `cfg: profiles/iwr6843.cfg`".into()
            ));
        }
        check_seconds("cli_timeout_s", self.cli_timeout_s, false)?;
        check_seconds("no_data_warn_s", self.no_data_warn_s, true)?;
        check_seconds("timeout_s", self.timeout_s, true)?;
        check_common(self.max_frame_bytes, self.doppler_resolution_mps, &self.sensor)
    }

    pub const DOCS: &'static [(&'static str, &'static str)] = &[
        ("cli_port", "the board's CLI serial port (required), e.g. /dev/ttyUSB0, /dev/ttyACM0, COM3"),
        ("data_port", "the board's data serial port (required), e.g. /dev/ttyUSB1"),
        ("cli_baud", "CLI line rate (TI demos: 115200)"),
        ("data_baud", "data line rate (TI demos: 921600; a cfg's configDataPort changes it after its Done)"),
        ("cfg", "CLI profile (.cfg) sent line by line, each answered `Done`; should end with sensorStart (required)"),
        ("layout", "auto (from each frame's version word) | sdk3 (IWR6843 & SDK 3.x) | iwr1443 (SDK 1.x/2.x demo)"),
        ("doppler_resolution_mps", "m/s per Doppler bin for the iwr1443 layout; 0 = from the cfg"),
        ("frame_id", "frame id written into every header"),
        ("cli_timeout_s", "per cfg line: seconds to wait for the board's `Done`"),
        ("no_data_warn_s", "one warning per silence of this many seconds without a frame (0 = off)"),
        ("timeout_s", "end the stream after this many seconds without a frame (0 = run until stopped)"),
        ("max_frames", "end the stream after this many frames (0 = no limit)"),
        ("stop_on_finish", "send sensorStop on the CLI port at the end"),
        ("max_frame_bytes", "frames claiming a larger totalPacketLen are dropped (bounds memory)"),
        SensorConfig::DOCS,
    ];
}

/// `ti-tlv-file`: a raw capture of a data port.
#[derive(Clone, Debug, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct TiTlvFileConfig {
    pub path: PathBuf,
    pub layout: Layout,
    /// The capture's CLI profile, optional: Doppler resolution and frame period.
    pub cfg: PathBuf,
    pub doppler_resolution_mps: f64,
    pub frame_id: String,
    /// stamp = seq × period; 0 = the cfg's frameCfg period, else 100 ms.
    pub period_ms: f64,
    pub max_frames: u64,
    pub max_frame_bytes: usize,
    pub sensor: SensorConfig,
}

impl Default for TiTlvFileConfig {
    fn default() -> Self {
        TiTlvFileConfig {
            path: PathBuf::new(),
            layout: Layout::Auto,
            cfg: PathBuf::new(),
            doppler_resolution_mps: 0.0,
            frame_id: "radar".into(),
            period_ms: 0.0,
            max_frames: 0,
            max_frame_bytes: 256 * 1024,
            sensor: SensorConfig::default(),
        }
    }
}

/// Without a period in the config or the cfg.
pub const DEFAULT_PERIOD_MS: f64 = 100.0;

impl TiTlvFileConfig {
    pub fn check(&self) -> Result<(), NodeError> {
        runtime_sdk::checks::path_set(&self.path, "set the capture to read, e.g. `path: captures/walk.dat`")
            .map_err(err)?;
        if !self.period_ms.is_finite() || self.period_ms < 0.0 {
            return Err(err(format!(
                "config.period_ms: must be 0 (from the cfg) or milliseconds, got {}",
                self.period_ms
            )));
        }
        check_common(self.max_frame_bytes, self.doppler_resolution_mps, &self.sensor)
    }

    pub const DOCS: &'static [(&'static str, &'static str)] = &[
        ("path", "raw data-port capture: the bytes as they came off the board's data port (required)"),
        ("layout", "auto | sdk3 | iwr1443, as for ti-mmwave"),
        ("cfg", "the capture's CLI profile (optional): Doppler resolution (iwr1443) and frame period"),
        ("doppler_resolution_mps", "m/s per Doppler bin for the iwr1443 layout; 0 = from `cfg`"),
        ("frame_id", "frame id written into every header"),
        ("period_ms", "stamp = seq × period; 0 = the cfg's frameCfg period, else 100 ms"),
        ("max_frames", "stop after this many frames (0 = all)"),
        ("max_frame_bytes", "frames claiming a larger totalPacketLen are dropped (bounds memory)"),
        SensorConfig::DOCS,
    ];
}
