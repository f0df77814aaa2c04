//! The cfg exchange against an in-memory board that answers as TI's demo CLI does
//! (echo, CR LF, a prompt without newline glued to the next echo), in small reads.

use crate::cfg::Cfg;
use crate::cli::{self, CliPort, Reply};
use std::collections::VecDeque;
use std::io::{Read, Write};
use std::time::{Duration, Instant};

/// Answers each line with `answer(line)`: `None` = stay silent.
pub struct FakeBoard<F> {
    answer: F,
    line: Vec<u8>,
    out: VecDeque<u8>,
    pub heard: Vec<String>,
}

impl<F: FnMut(&str) -> Option<String>> FakeBoard<F> {
    pub fn new(answer: F) -> Self {
        FakeBoard { answer, line: Vec::new(), out: VecDeque::new(), heard: Vec::new() }
    }
}

impl<F: FnMut(&str) -> Option<String>> Write for FakeBoard<F> {
    fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
        for &b in buf {
            if b != b'\n' {
                self.line.push(b);
                continue;
            }
            let line = String::from_utf8_lossy(&std::mem::take(&mut self.line)).to_string();
            self.out.extend(format!("{line}\r\n").bytes());
            if let Some(reply) = (self.answer)(&line) {
                self.out.extend(format!("{reply}\nmmwDemo:/>").replace('\n', "\r\n").bytes());
            }
            self.heard.push(line);
        }
        Ok(buf.len())
    }
    fn flush(&mut self) -> std::io::Result<()> {
        Ok(())
    }
}

impl<F> Read for FakeBoard<F> {
    fn read(&mut self, buf: &mut [u8]) -> std::io::Result<usize> {
        if self.out.is_empty() {
            std::thread::sleep(Duration::from_millis(1));
            return Err(std::io::ErrorKind::TimedOut.into());
        }
        let n = buf.len().min(self.out.len()).min(5);
        for b in buf.iter_mut().take(n) {
            *b = self.out.pop_front().unwrap();
        }
        Ok(n)
    }
}

const CFG: &str = "% TI profile\r\n\r\nsensorStop\r\nflushCfg\r\n  % indented comment\r\nprofileCfg 0 60 7 7 58 0 0 68 1 256 5500 0 0 30\r\nsensorStart\r\n";

fn target(timeout_ms: u64) -> CliPort<'static> {
    CliPort { name: "/dev/ttyUSB0", baud: 115_200, timeout: Duration::from_millis(timeout_ms) }
}

#[test]
fn sends_every_command_skipping_comments_and_blank_lines() {
    let cfg = Cfg::parse("profile.cfg", CFG);
    assert_eq!(cfg.commands.iter().map(|c| c.line).collect::<Vec<_>>(), [3, 4, 6, 7]);
    let mut board = FakeBoard::new(|l: &str| {
        Some(if l == "sensorStop" { "Ignored: Sensor is already stopped\nDone".into() } else { "Done".into() })
    });
    let mut after = Vec::new();
    let notes = cli::send_cfg(&mut board, &cfg, &target(500), |c| {
        after.push(c.line);
        Ok(())
    })
    .unwrap();
    assert_eq!(
        board.heard,
        ["sensorStop", "flushCfg", "profileCfg 0 60 7 7 58 0 0 68 1 256 5500 0 0 30", "sensorStart"]
    );
    assert_eq!(after, [3, 4, 6, 7]);
    assert_eq!(notes, ["profile.cfg:3: Ignored: Sensor is already stopped"], "Ignored is a note, not a rejection");
}

#[test]
fn a_rejected_line_gives_the_boards_error_and_the_cfg_line() {
    let cfg = Cfg::parse("profile.cfg", CFG);
    let mut board = FakeBoard::new(|l: &str| {
        Some(if l.starts_with("profileCfg") {
            "Error: Invalid usage of the CLI command\nError -1".into()
        } else {
            "Done".into()
        })
    });
    let err = cli::send_cfg(&mut board, &cfg, &target(500), |_| Ok(())).unwrap_err().0;
    assert!(err.starts_with("profile.cfg:6: the board rejected `profileCfg 0 60"), "{err}");
    assert!(err.contains("Error: Invalid usage of the CLI command | Error -1"), "{err}");
    assert_eq!(board.heard.len(), 3, "nothing is sent after the rejected line");

    let mut board = FakeBoard::new(|l: &str| {
        Some(if l == "flushCfg" { format!("'{l}' is not recognized as a CLI command") } else { "Done".into() })
    });
    let err = cli::send_cfg(&mut board, &cfg, &target(500), |_| Ok(())).unwrap_err().0;
    assert!(err.contains("profile.cfg:4") && err.contains("'flushCfg' is not recognized as a CLI command"), "{err}");
    assert!(err.contains("another demo or SDK version"), "{err}");
}

#[test]
fn silence_times_out_naming_the_port_and_what_to_check() {
    let cfg = Cfg::parse("profile.cfg", CFG);
    let mut board = FakeBoard::new(|_: &str| None);
    let t0 = Instant::now();
    let err = cli::send_cfg(&mut board, &cfg, &target(200), |_| Ok(())).unwrap_err().0;
    assert!(t0.elapsed() < Duration::from_secs(2));
    assert!(
        err.starts_with("profile.cfg:3: no answer to `sensorStop` within 0.2 s on the CLI port `/dev/ttyUSB0`"),
        "{err}"
    );
    assert!(err.contains("got \"sensorStop\"") && err.contains("`cli_baud` 115200"), "{err}");
}

#[test]
fn a_prompt_glued_to_the_echo_and_split_reads_still_end_at_done() {
    let mut board = FakeBoard::new(|_: &str| Some("Debug: Init Calibration Status = 0x1ffe\nDone".into()));
    board.out.extend(b"\r\n******\r\nxWR68xx MMW Demo 03.05.00.04\r\nmmwDemo:/>");
    match cli::command(&mut board, "sensorStart", Duration::from_millis(500)).unwrap() {
        Reply::Done(notes) => assert!(notes.iter().any(|n| n.contains("Calibration")), "{notes:?}"),
        other => panic!("{other:?}"),
    }
}
