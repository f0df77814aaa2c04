//! The VLP-16 live: data packets on a UDP socket → the same [`Decoder`] as pcap files.
//!
//! [`UdpScans::receive`] waits at most about [`WAIT`] for packets, so that a caller that
//! checks a stop flag between calls (the runtime, on Ctrl-C) is never held up. Once a
//! scan completes it also takes what is already queued, without waiting, so a paced
//! caller keeps up with the sensor.
//!
//! Time: the first packet is placed in the hour nearest to the host's clock at receipt
//! (the packets carry µs past the hour only), then the sensor clock alone counts, as for
//! pcap records. After a silence the next packet is placed afresh (the sensor may have
//! restarted), and the scan in progress ends at the silence (partial).
//!
//! Silence: any datagram from the sensor (the first sender) counts as a packet. No packet for `no_data_warn`
//! gives one warning; "packets arriving again" when they return. No packet for `timeout`
//! ends the stream.

use crate::scan::Scan;
use crate::velodyne::{Decoder, PayloadError, ScanOptions, Stats};
use std::io::ErrorKind;
use std::net::{IpAddr, SocketAddr, UdpSocket};
use std::time::{Duration, Instant, SystemTime, UNIX_EPOCH};

/// The longest a `receive` waits for a packet.
pub const WAIT: Duration = Duration::from_millis(100);
/// Bigger than any VLP-16 packet: a longer datagram is counted as the wrong size.
const BUFFER_LEN: usize = 2048;
/// Datagrams taken without waiting after a scan completes (about 2.7 s of sensor data).
const DRAIN_MAX: usize = 2000;
/// Receive buffer asked for: about 3 s of data packets (the OS default of 208 KB holds
/// 0.1 s), so a graph that holds the source up briefly loses nothing. Linux caps it at
/// `net.core.rmem_max`.
const RECEIVE_BUFFER: usize = 4 << 20;

#[derive(Clone, Copy, Debug, Default)]
pub struct UdpOptions {
    /// Warn once per silence this long; `None` = never.
    pub no_data_warn: Option<Duration>,
    /// End the stream after a silence this long; `None` = wait forever.
    pub timeout: Option<Duration>,
}

impl UdpOptions {
    /// From seconds, 0 = off.
    pub fn from_seconds(no_data_warn_s: f64, timeout_s: f64) -> UdpOptions {
        let d = |s: f64| (s > 0.0).then(|| Duration::from_secs_f64(s));
        UdpOptions {
            no_data_warn: d(no_data_warn_s),
            timeout: d(timeout_s),
        }
    }
}

pub struct UdpScans {
    socket: UdpSocket,
    /// As bound (the port resolved when 0 was asked for): in every message.
    address: SocketAddr,
    options: UdpOptions,
    decoder: Decoder,
    buffer: Vec<u8>,
    last_packet: Instant,
    /// Warned about the current silence.
    silent: bool,
    silences: u64,
    /// The first sender: packets from others are skipped (two sensors on one port).
    sender: Option<SocketAddr>,
    other_sender_warned: bool,
    /// Skip reasons already warned about (once each).
    warned_skips: Vec<&'static str>,
    /// Why the stream ended (`timeout`).
    ended: Option<String>,
}

fn secs(d: Duration) -> String {
    format!("{}", d.as_secs_f64())
}

fn now_ns() -> u64 {
    SystemTime::now()
        .duration_since(UNIX_EPOCH)
        .map_or(0, |d| d.as_nanos() as u64)
}

impl UdpScans {
    /// Binds `ip:port` (port 0: any free one, see [`address`](Self::address)).
    pub fn bind(
        ip: IpAddr,
        port: u16,
        scan: ScanOptions,
        options: UdpOptions,
    ) -> Result<UdpScans, String> {
        let wanted = SocketAddr::new(ip, port);
        let socket = UdpSocket::bind(wanted).map_err(|e| match e.kind() {
            ErrorKind::AddrInUse => format!(
                "config.port: cannot receive on {wanted}: the port is in use by another program \
                 (another runtime, a Velodyne driver, VeloView?); stop it, or set config.port / config.bind ({e})"
            ),
            ErrorKind::AddrNotAvailable => format!(
                "config.bind: cannot receive on {wanted}: {ip} is not an address of this host; \
                 use 0.0.0.0 or one that `ip addr` lists ({e})"
            ),
            _ => format!("config.bind: cannot receive on {wanted}: {e}"),
        })?;
        let cannot = |e: std::io::Error| format!("{wanted}: cannot set up the socket: {e}");
        socket.set_read_timeout(Some(WAIT)).map_err(cannot)?;
        let address = socket.local_addr().map_err(cannot)?;
        // Best effort: a smaller buffer still works, the summary counts what it loses.
        let _ = socket2::SockRef::from(&socket).set_recv_buffer_size(RECEIVE_BUFFER);
        Ok(UdpScans {
            socket,
            address,
            options,
            decoder: Decoder::new(address.to_string(), scan),
            buffer: vec![0; BUFFER_LEN],
            last_packet: Instant::now(),
            silent: false,
            silences: 0,
            sender: None,
            other_sender_warned: false,
            warned_skips: Vec::new(),
            ended: None,
        })
    }

    pub fn address(&self) -> SocketAddr {
        self.address
    }

    /// The receive buffer the OS gave (bytes; Linux counts its bookkeeping too).
    pub fn receive_buffer(&self) -> Option<usize> {
        socket2::SockRef::from(&self.socket).recv_buffer_size().ok()
    }

    /// Waits up to about [`WAIT`] (twice that at worst, when packets trickle in without
    /// completing a scan) and decodes what came. `Ok(false)` once the stream has ended
    /// (`timeout`); scans may still be ready then. An error: a packet the config cannot
    /// read (return mode), or the socket failing.
    pub fn receive(&mut self) -> Result<bool, String> {
        if self.ended.is_some() {
            return Ok(false);
        }
        let start = Instant::now();
        loop {
            match self.socket.recv_from(&mut self.buffer) {
                Ok((n, from)) => {
                    self.on_datagram(n, from)?;
                    if self.decoder.has_ready() {
                        self.drain()?;
                        break;
                    }
                    if start.elapsed() >= WAIT {
                        break;
                    }
                }
                Err(e) if matches!(e.kind(), ErrorKind::WouldBlock | ErrorKind::TimedOut) => break,
                Err(e) if e.kind() == ErrorKind::Interrupted => {}
                Err(e) => return Err(format!("{}: cannot receive: {e}", self.address)),
            }
        }
        self.check_silence();
        Ok(self.ended.is_none())
    }

    /// What is queued already, without waiting.
    fn drain(&mut self) -> Result<(), String> {
        let address = self.address;
        let cannot = move |e: std::io::Error| format!("{address}: cannot receive: {e}");
        self.socket.set_nonblocking(true).map_err(cannot)?;
        let mut result = Ok(());
        for _ in 0..DRAIN_MAX {
            match self.socket.recv_from(&mut self.buffer) {
                Ok((n, from)) => {
                    if let Err(e) = self.on_datagram(n, from) {
                        result = Err(e);
                        break;
                    }
                }
                Err(e) if e.kind() == ErrorKind::Interrupted => {}
                Err(e) if e.kind() == ErrorKind::WouldBlock => break,
                Err(e) => {
                    result = Err(cannot(e));
                    break;
                }
            }
        }
        // The read timeout stays set across the switch.
        self.socket.set_nonblocking(false).map_err(cannot)?;
        result
    }

    fn on_datagram(&mut self, len: usize, from: SocketAddr) -> Result<(), String> {
        self.decoder.stats.records += 1;
        match self.sender {
            None => {
                self.sender = Some(from);
                if self.silences == 0 {
                    self.decoder
                        .warn(format!("first packet on {} from {from}", self.address));
                }
            }
            Some(first) if first != from => {
                self.decoder
                    .stats
                    .skipped
                    .add("packets from a second sender");
                if !std::mem::replace(&mut self.other_sender_warned, true) {
                    self.decoder.warn(format!(
                        "{}: packets from {from} skipped: this source reads one sensor, {first} (the first to send); \
                         give each sensor its own port on its web page (shown once)",
                        self.address
                    ));
                }
                return Ok(());
            }
            Some(_) => {}
        }
        // Only the sensor's packets end a silence: after one, another sender may take over.
        let quiet = self.last_packet.elapsed();
        self.last_packet = Instant::now();
        if std::mem::replace(&mut self.silent, false) {
            self.decoder.warn(format!(
                "packets arriving again on {} from {from}, after {:.1} s without",
                self.address,
                quiet.as_secs_f64()
            ));
        }
        let payload = &self.buffer[..len.min(BUFFER_LEN)];
        match self.decoder.on_payload(payload, now_ns()) {
            Ok(None) => Ok(()),
            Ok(Some(reason)) => {
                if !self.warned_skips.contains(&reason) {
                    self.warned_skips.push(reason);
                    self.decoder.warn(format!(
                        "{}: a {len}-byte datagram from {from} skipped: {reason}; a VLP-16 data packet is 1206 bytes \
                         (position packets go to port 8308) (shown once)",
                        self.address
                    ));
                }
                Ok(())
            }
            // One broken datagram does not stop a live sensor: skipped, told once.
            Err(PayloadError::Packet(e)) => {
                self.decoder.stats.skipped.add("malformed data packets");
                if !self.warned_skips.contains(&"malformed") {
                    self.warned_skips.push("malformed");
                    self.decoder.warn(format!(
                        "{}: a datagram from {from} skipped: {e} (shown once; all are counted)",
                        self.address
                    ));
                }
                Ok(())
            }
            // The sensor's mode does not change by itself: the config must.
            Err(e @ PayloadError::ReturnMode(_)) => {
                Err(format!("{}: packet from {from}: {e}", self.address))
            }
        }
    }

    fn check_silence(&mut self) {
        let quiet = self.last_packet.elapsed();
        if let Some(warn) = self.options.no_data_warn
            && quiet >= warn
            && !self.silent
        {
            self.silent = true;
            self.silences += 1;
            self.decoder.warn(format!(
                "no packet on {} for {} s — is the sensor connected and sending to this host's address? \
                 (check its web page's destination IP and port)",
                self.address,
                secs(warn)
            ));
            self.end_of_data();
        }
        if let Some(timeout) = self.options.timeout
            && quiet >= timeout
        {
            self.ended = Some(format!(
                "ended: no packet for {} s (config.timeout_s)",
                secs(timeout)
            ));
            self.end_of_data();
        }
    }

    /// The scan in progress ends (partial); the next packet starts afresh.
    fn end_of_data(&mut self) {
        self.decoder.interrupt();
        self.sender = None;
    }

    /// The stream stops (the caller's end): the scan in progress is offered.
    pub fn finish(&mut self) {
        self.decoder.finish();
    }

    pub fn next_ready(&mut self) -> Option<Scan> {
        self.decoder.pop()
    }

    pub fn has_ready(&self) -> bool {
        self.decoder.has_ready()
    }

    pub fn stats(&self) -> &Stats {
        self.decoder.stats()
    }

    /// Silences warned about.
    pub fn silences(&self) -> u64 {
        self.silences
    }

    /// Warnings and notices since the last call.
    pub fn take_warnings(&mut self) -> Vec<String> {
        self.decoder.take_warnings()
    }

    /// The end-of-stream line; `how` says why it stopped if the stream did not end by itself.
    pub fn summary(&self, how: &str) -> String {
        let silences = match self.silences {
            0 => String::new(),
            n => format!("; {n} silences warned about"),
        };
        let end = self.ended.as_deref().unwrap_or(how);
        format!(
            "{}{silences}; {end}",
            self.decoder.summary("packets received", "packets")
        )
    }
}

#[cfg(test)]
mod tests;
