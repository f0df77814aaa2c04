//! A live board: the cfg goes out on the CLI port at the first poll, then every poll
//! reads the data port for at most [`POLL_BUDGET`] and returns the frames that completed,
//! so the runtime can check its stop flag (Ctrl-C) between polls even when nothing comes.

use crate::cfg::Cfg;
use crate::cli::{self, CliPort, Reply};
use crate::config::TiMmwaveConfig;
use crate::emit::{Emitter, Log, Stamps};
use crate::tlv::{Decoder, DecoderOptions};
use runtime_sdk::NodeError;
use runtime_sdk::schemas::PointCloud;
use serialport::{ClearBuffer, SerialPort};
use std::io::ErrorKind;
use std::time::{Duration, Instant, SystemTime, UNIX_EPOCH};

/// Longest a poll waits for data.
pub const POLL_BUDGET: Duration = Duration::from_millis(100);
/// Serial read timeout: a read returns this soon when nothing arrives.
const READ_TIMEOUT: Duration = Duration::from_millis(20);

fn now_ns() -> u64 {
    SystemTime::now().duration_since(UNIX_EPOCH).map_or(0, |d| d.as_nanos() as u64)
}

/// Opens a port, saying what usually fixes a failure.
pub fn open_port(key: &str, path: &str, baud: u32) -> Result<Box<dyn SerialPort>, NodeError> {
    serialport::new(path, baud).timeout(READ_TIMEOUT).open().map_err(|e| {
        let hint = match e.kind() {
            _ if e.description.contains("lock") => {
                " (another program holds it: a serial terminal, ModemManager, or a second runtime?)"
            }
            serialport::ErrorKind::NoDevice | serialport::ErrorKind::Io(ErrorKind::NotFound) => {
                " (is the board plugged in? list the ports with `ls /dev/ttyUSB* /dev/ttyACM*`)"
            }
            serialport::ErrorKind::Io(ErrorKind::PermissionDenied) => " (add yourself to the `dialout` group)",
            _ => "",
        };
        NodeError::new(format!("config.{key}: cannot open `{path}` at {baud} baud: {e}{hint}"))
    })
}

/// Silences on the data port: one warning per silence, one note when frames resume.
#[derive(Debug)]
pub struct Silence {
    warn_after: Option<Duration>,
    last: Instant,
    any_frame: bool,
    warned: bool,
    bytes: u64,
    pub warnings: u64,
}

#[derive(Clone, Debug, PartialEq)]
pub enum Event {
    /// No frame for `silent`; `bytes` arrived meanwhile; `ever`: a frame came before.
    Warn {
        silent: Duration,
        bytes: u64,
        ever: bool,
    },
    Resumed {
        after: Duration,
    },
}

impl Silence {
    pub fn new(warn_after: Option<Duration>, now: Instant) -> Silence {
        Silence { warn_after, last: now, any_frame: false, warned: false, bytes: 0, warnings: 0 }
    }

    pub fn observe(&mut self, now: Instant, frames: usize, bytes: usize) -> Option<Event> {
        if frames > 0 {
            let event = self.warned.then(|| Event::Resumed { after: now - self.last });
            (self.last, self.any_frame, self.warned, self.bytes) = (now, true, false, 0);
            return event;
        }
        self.bytes += bytes as u64;
        let silent = now - self.last;
        if self.warn_after.is_some_and(|w| silent >= w) && !self.warned {
            self.warned = true;
            self.warnings += 1;
            return Some(Event::Warn { silent, bytes: self.bytes, ever: self.any_frame });
        }
        None
    }

    pub fn silent_for(&self, now: Instant) -> Duration {
        now - self.last
    }
}

pub struct Live {
    cli: Box<dyn SerialPort>,
    data: Box<dyn SerialPort>,
    config: TiMmwaveConfig,
    cfg: Cfg,
    configured: bool,
    decoder: Decoder,
    emitter: Emitter,
    silence: Silence,
    started: Instant,
    ended: Option<String>,
    buf: Vec<u8>,
    pub log: Log,
}

impl Live {
    pub fn open(config: TiMmwaveConfig, mut log: Log) -> Result<Live, NodeError> {
        config.check()?;
        let cfg = Cfg::read(&config.cfg)?;
        if !cfg.starts_sensor() {
            log.note(format!("{} has no `sensorStart`: the board will not stream until something starts it", cfg.name));
        }
        let cli = open_port("cli_port", &config.cli_port, config.cli_baud)?;
        let data = open_port("data_port", &config.data_port, config.data_baud)?;
        let resolution = if config.doppler_resolution_mps > 0.0 {
            Some(config.doppler_resolution_mps)
        } else {
            cfg.doppler_resolution_mps()
        };
        let opts = DecoderOptions {
            layout: config.layout,
            max_frame_bytes: config.max_frame_bytes,
            doppler_resolution: resolution.map(|r| r as f32),
        };
        Ok(Live {
            cli,
            data,
            cfg,
            configured: false,
            decoder: Decoder::new(opts),
            emitter: Emitter::new(&config.frame_id, config.sensor.transform(), Stamps::Arrival),
            silence: Silence::new(None, Instant::now()),
            started: Instant::now(),
            ended: None,
            buf: vec![0; 16 * 1024],
            log,
            config,
        })
    }

    /// Sends the cfg; the board's error line, with the cfg's file:line, on rejection.
    fn configure(&mut self) -> Result<(), NodeError> {
        // A banner or answers left from an earlier session would read as replies.
        let _ = self.cli.clear(ClearBuffer::Input);
        let target = CliPort {
            name: &self.config.cli_port,
            baud: self.config.cli_baud,
            timeout: Duration::from_secs_f64(self.config.cli_timeout_s),
        };
        let data = &mut self.data;
        let data_port = &self.config.data_port;
        let notes = cli::send_cfg(&mut *self.cli, &self.cfg, &target, |c| {
            let mut words = c.text.split_whitespace();
            match (words.next(), words.next().and_then(|b| b.parse::<u32>().ok())) {
                (Some("configDataPort"), Some(baud)) => data.set_baud_rate(baud).map_err(|e| {
                    NodeError::new(format!("data port `{data_port}`: cannot follow configDataPort to {baud} baud: {e}"))
                }),
                _ => Ok(()),
            }
        })?;
        for note in notes {
            self.log.note(note);
        }
        // Frames from before this cfg (a board left streaming) are not this session's.
        let _ = self.data.clear(ClearBuffer::Input);
        self.configured = true;
        self.started = Instant::now();
        let warn = (self.config.no_data_warn_s > 0.0).then(|| Duration::from_secs_f64(self.config.no_data_warn_s));
        self.silence = Silence::new(warn, self.started);
        self.log.note(format!(
            "{}: {} commands answered Done on `{}`; reading frames on `{}`",
            self.cfg.name,
            self.cfg.commands.len(),
            self.config.cli_port,
            self.config.data_port
        ));
        Ok(())
    }

    /// The frames that completed within one [`POLL_BUDGET`] (maybe none); `None` once the
    /// stream has ended (`timeout_s`, `max_frames`).
    pub fn poll(&mut self) -> Result<Option<Vec<PointCloud>>, NodeError> {
        if self.ended.is_some() {
            return Ok(None);
        }
        if !self.configured {
            self.configure()?;
        }
        let begin = Instant::now();
        let (mut clouds, mut bytes) = (Vec::new(), 0);
        loop {
            match self.data.read(&mut self.buf) {
                // Hung up, or no timeout honoured: do not spin.
                Ok(0) => std::thread::sleep(Duration::from_millis(5)),
                Ok(n) => {
                    self.decoder.push(&self.buf[..n]);
                    bytes += n;
                }
                Err(e) if matches!(e.kind(), ErrorKind::TimedOut | ErrorKind::WouldBlock | ErrorKind::Interrupted) => {}
                Err(e) => {
                    return Err(NodeError::new(format!(
                        "data port `{}`: read failed: {e} (board unplugged or reset?)",
                        self.config.data_port
                    )));
                }
            }
            let arrival = now_ns();
            while let Some(frame) = self.decoder.next_frame() {
                clouds.push(self.emitter.cloud(&frame, arrival, &mut self.log));
            }
            if !clouds.is_empty() || begin.elapsed() >= POLL_BUDGET {
                break;
            }
        }
        let now = Instant::now();
        if let Some(event) = self.silence.observe(now, clouds.len(), bytes) {
            let text = self.describe(event);
            self.log.note(text);
        }
        let max = self.config.max_frames;
        if max > 0 && self.emitter.count() >= max {
            clouds.truncate(clouds.len().saturating_sub((self.emitter.count() - max) as usize));
            self.ended = Some(format!("max_frames {max} reached"));
        }
        let timeout = self.config.timeout_s;
        if timeout > 0.0 && self.silence.silent_for(now).as_secs_f64() >= timeout {
            self.ended = Some(format!("no frame for {timeout} s (timeout_s)"));
        }
        Ok(if clouds.is_empty() && self.ended.is_some() { None } else { Some(clouds) })
    }

    fn describe(&self, event: Event) -> String {
        let port = &self.config.data_port;
        match event {
            Event::Resumed { after } => {
                format!("frames resumed on `{port}` after {:.1} s without", after.as_secs_f64())
            }
            Event::Warn { silent, bytes, ever: true } => format!(
                "no frame on the data port `{port}` for {:.1} s ({bytes} bytes arrived); the board stopped \
                 streaming: reset, unplugged, or stopped by another program?",
                silent.as_secs_f64()
            ),
            Event::Warn { silent, bytes, ever: false } => {
                let got = if bytes > 0 {
                    format!("{bytes} bytes arrived but formed no frame: a wrong `data_baud` or `layout`?")
                } else {
                    "nothing arrived".to_string()
                };
                format!(
                    "no frame on the data port `{port}` for {:.1} s since the cfg was sent ({got}); likely causes: \
                     `data_port` is not the board's data port (swapped with `cli_port`?), the cfg does not start \
                     the sensor (it must end with sensorStart), or `data_baud` {} is not the board's (921600 \
                     unless the cfg's configDataPort changes it)",
                    silent.as_secs_f64(),
                    self.config.data_baud
                )
            }
        }
    }

    /// Stops the board (`stop_on_finish`) and returns the end-of-stream line.
    pub fn finish(&mut self) -> String {
        self.decoder.finish();
        while self.decoder.next_frame().is_some() {} // only a cut frame can be left
        self.emitter.finish(&mut self.log);
        let stop = if self.configured && self.config.stop_on_finish {
            match cli::command(&mut *self.cli, "sensorStop", Duration::from_secs(1)) {
                Ok(Reply::Done(_)) => "; sensorStop: Done".to_string(),
                Ok(Reply::Rejected(lines)) => format!("; sensorStop: {}", lines.join(" | ")),
                Ok(Reply::Silent(_)) => "; sensorStop: no answer".to_string(),
                Err(e) => format!("; sensorStop: {e}"),
            }
        } else {
            String::new()
        };
        let ended = self.ended.clone().unwrap_or_else(|| "stopped (Ctrl-C or the graph ended)".into());
        let silences = match self.silence.warnings {
            0 => String::new(),
            n => format!("; {n} silences of {} s or more", self.config.no_data_warn_s),
        };
        format!(
            "{}: {:.1} s, {}{silences}; {ended}{stop}",
            self.config.data_port,
            self.started.elapsed().as_secs_f64(),
            self.decoder.stats().summary()
        )
    }

    pub fn stats(&self) -> &crate::tlv::Stats {
        self.decoder.stats()
    }
}
