//! The board's CLI port: send one command, read its answer.
//!
//! TI's demo CLI (SDK 3.x `cli.c`, `mmw_cli.c`; the SDK 1.x/2.x demos alike) echoes each
//! line, may print message lines (`Ignored: Sensor is already stopped`, `Debug: ...`,
//! `Error: ...`), then answers `Done` or `Error <code>`, and prints its prompt
//! (`mmwDemo:/>`) without a newline, so the prompt arrives glued to the next echo. An
//! unknown command gets only `'<cmd>' is not recognized as a CLI command`. `Ignored:` is
//! followed by `Done` (a stopped sensor told to stop), so it is a note, not a rejection.

use crate::cfg::{Cfg, Command};
use runtime_sdk::NodeError;
use std::io::{ErrorKind, Read, Write};
use std::time::{Duration, Instant};

/// How a command went.
#[derive(Clone, Debug, PartialEq)]
pub enum Reply {
    /// `Done`, with the board's other lines (notes such as `Ignored: ...`).
    Done(Vec<String>),
    /// An error line came: every line the board answered, in order.
    Rejected(Vec<String>),
    /// Neither within the timeout: what arrived instead (lossy text, maybe nothing).
    Silent(String),
}

/// After an error line, the rest of the board's answer (`Error -1` after `Error: ...`)
/// comes at once; this much quiet ends it when no prompt does.
const ERROR_TAIL: Duration = Duration::from_millis(150);

fn is_error(line: &str) -> bool {
    line.starts_with("Error") || line.contains("not recognized as a CLI command") || line.starts_with("Exception")
}

/// Everything up to the last prompt (`...:/>`) is the prompt and what was before it.
fn strip_prompt(line: &str) -> &str {
    line.rfind(":/>").map_or(line, |at| &line[at + 3..]).trim()
}

/// Sends `command` + "\n" and reads until `Done`, an error answer or `timeout`. `port`
/// reads must return within a short time (a serial read timeout); `TimedOut` and
/// `WouldBlock` count as no data yet.
pub fn command<P: Read + Write + ?Sized>(port: &mut P, command: &str, timeout: Duration) -> std::io::Result<Reply> {
    port.write_all(format!("{command}\n").as_bytes())?;
    port.flush()?;
    let deadline = Instant::now() + timeout;
    let (mut pending, mut lines, mut error_at): (Vec<u8>, Vec<String>, Option<Instant>) =
        (Vec::new(), Vec::new(), None);
    let mut raw = Vec::new();
    let mut buf = [0u8; 512];
    loop {
        match port.read(&mut buf) {
            // A port without a read timeout (or at its end): do not spin.
            Ok(0) => std::thread::sleep(Duration::from_millis(2)),
            Ok(n) => {
                pending.extend_from_slice(&buf[..n]);
                if raw.len() < 400 {
                    raw.extend_from_slice(&buf[..n.min(400 - raw.len())]);
                }
                if n > 0 && error_at.is_some() {
                    error_at = Some(Instant::now());
                }
            }
            Err(e) if e.kind() == ErrorKind::WouldBlock => std::thread::sleep(Duration::from_millis(2)),
            Err(e) if matches!(e.kind(), ErrorKind::TimedOut | ErrorKind::Interrupted) => {}
            Err(e) => return Err(e),
        }
        while let Some(end) = pending.iter().position(|&b| b == b'\n' || b == b'\r') {
            let line: Vec<u8> = pending.drain(..=end).collect();
            let text = String::from_utf8_lossy(&line);
            let text = strip_prompt(&text);
            if text.is_empty() || text == command.trim() {
                continue; // a blank line, or the echo
            }
            if text == "Done" && error_at.is_none() {
                return Ok(Reply::Done(lines));
            }
            if is_error(text) {
                error_at = Some(Instant::now());
            }
            lines.push(text.to_string());
        }
        if let Some(at) = error_at {
            let prompt = String::from_utf8_lossy(&pending).contains(":/>");
            if prompt || at.elapsed() >= ERROR_TAIL || Instant::now() >= deadline {
                return Ok(Reply::Rejected(lines));
            }
        } else if Instant::now() >= deadline {
            return Ok(Reply::Silent(String::from_utf8_lossy(&raw).trim().to_string()));
        }
    }
}

/// The CLI port as messages name it.
#[derive(Clone, Debug)]
pub struct CliPort<'a> {
    pub name: &'a str,
    pub baud: u32,
    pub timeout: Duration,
}

/// Sends every command of `cfg`, each after the board answered the one before; `after`
/// runs once a command is done (e.g. to follow a `configDataPort`). The board's notes
/// (`Ignored: ...`) come back as `cfg:line: note`.
pub fn send_cfg<P: Read + Write + ?Sized>(
    port: &mut P,
    cfg: &Cfg,
    cli: &CliPort<'_>,
    mut after: impl FnMut(&Command) -> Result<(), NodeError>,
) -> Result<Vec<String>, NodeError> {
    let mut notes = Vec::new();
    for c in &cfg.commands {
        let at = format!("{}:{}", cfg.name, c.line);
        let reply = command(port, &c.text, cli.timeout)
            .map_err(|e| NodeError::new(format!("{at}: CLI port `{}`: {e} (board unplugged?)", cli.name)))?;
        match reply {
            Reply::Done(lines) => notes.extend(lines.into_iter().map(|l| format!("{at}: {l}"))),
            Reply::Rejected(lines) => return Err(NodeError::new(rejected(&at, &c.text, &lines))),
            Reply::Silent(got) => return Err(NodeError::new(silent(&at, &c.text, cli, &got))),
        }
        after(c)?;
    }
    Ok(notes)
}

fn rejected(at: &str, cmd: &str, lines: &[String]) -> String {
    let mut text = format!("{at}: the board rejected `{cmd}`: {}", lines.join(" | "));
    if lines.iter().any(|l| l.contains("not recognized")) {
        text += " (the firmware has no such command: a cfg written for another demo or SDK version?)";
    }
    text
}

fn silent(at: &str, cmd: &str, cli: &CliPort<'_>, got: &str) -> String {
    let got = if got.is_empty() {
        "nothing arrived".to_string()
    } else {
        format!("got {got:?} instead of `Done`: garbage like this means a wrong `cli_baud`")
    };
    format!(
        "{at}: no answer to `{cmd}` within {:.1} s on the CLI port `{}` ({got}); check that `cli_port` is the \
         board's CLI port (the first of its two, not the data port), that the board runs TI's mmWave demo \
         (not in flashing mode: SOP jumpers) and that `cli_baud` {} is the demo's (115200)",
        cli.timeout.as_secs_f64(),
        cli.name,
        cli.baud
    )
}
