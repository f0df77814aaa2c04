//! A fake board on two pseudo-terminal pairs: a thread answers the CLI port as TI's demo
//! does; the test writes the data port's bytes itself.

use serialport::{SerialPort, TTYPort};
use std::io::{Read, Write};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, Mutex};
use std::thread::JoinHandle;
use std::time::Duration;

pub struct Board {
    pub cli_path: String,
    pub data_path: String,
    /// The test's end of the data port.
    pub data: TTYPort,
    pub heard: Arc<Mutex<Vec<String>>>,
    stop: Arc<AtomicBool>,
    thread: Option<JoinHandle<()>>,
    // The node opens these paths again; holding them keeps the ptys up meanwhile.
    _slaves: (TTYPort, TTYPort),
}

fn pair() -> (TTYPort, TTYPort, String) {
    // The slave end takes no lock (`set_exclusive(false)` would take a shared one, which
    // the node's exclusive open refuses), so the node can open its path.
    let (mut master, slave) = TTYPort::pair().expect("a pseudo-terminal pair");
    master.set_timeout(Duration::from_millis(20)).unwrap();
    let path = slave.name().expect("the slave's path");
    (master, slave, path)
}

impl Board {
    /// `answer(line)`: the reply lines before the prompt; `None` = silence.
    pub fn start(answer: impl Fn(&str) -> Option<String> + Send + 'static) -> Board {
        let (mut cli, cli_slave, cli_path) = pair();
        let (data, data_slave, data_path) = pair();
        let heard = Arc::new(Mutex::new(Vec::new()));
        let stop = Arc::new(AtomicBool::new(false));
        let (h, s) = (heard.clone(), stop.clone());
        let thread = std::thread::spawn(move || {
            let (mut line, mut buf) = (Vec::new(), [0u8; 256]);
            while !s.load(Ordering::SeqCst) {
                let n = match cli.read(&mut buf) {
                    Ok(n) => n,
                    Err(_) => {
                        std::thread::sleep(Duration::from_millis(5));
                        continue;
                    }
                };
                for &b in &buf[..n] {
                    if b != b'\n' {
                        line.push(b);
                        continue;
                    }
                    let text = String::from_utf8_lossy(&std::mem::take(&mut line)).trim().to_string();
                    let mut reply = format!("{text}\r\n");
                    if let Some(a) = answer(&text) {
                        reply += &format!("{a}\r\nmmwDemo:/>");
                    }
                    // Heard before answered: the node may look the moment it reads `Done`.
                    h.lock().unwrap().push(text);
                    let _ = cli.write_all(reply.as_bytes());
                }
            }
        });
        Board { cli_path, data_path, data, heard, stop, thread: Some(thread), _slaves: (cli_slave, data_slave) }
    }

    /// A board that answers every line `Done`.
    pub fn obliging() -> Board {
        Board::start(|_| Some("Done".into()))
    }

    pub fn send(&mut self, bytes: &[u8]) {
        self.data.write_all(bytes).unwrap();
        self.data.flush().unwrap();
    }

    pub fn heard(&self) -> Vec<String> {
        self.heard.lock().unwrap().clone()
    }
}

impl Drop for Board {
    fn drop(&mut self) {
        self.stop.store(true, Ordering::SeqCst);
        if let Some(t) = self.thread.take() {
            let _ = t.join();
        }
    }
}
