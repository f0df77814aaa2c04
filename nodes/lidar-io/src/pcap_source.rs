//! Velodyne captures: pcap records → UDP payloads → VLP-16 packets → revolutions.
//!
//! [`PcapScans`] reads any `Read` (tests feed bytes in memory) and yields one [`Scan`]
//! per revolution. Records that are not data packets are skipped and counted by reason
//! for the summary; a broken file or packet is an error naming the file, the record
//! index and its byte offset.

use crate::config::{ReturnMode, VelodyneConfig};
use crate::net::udp_in_ethernet;
use crate::scan::{Scan, ScanAssembler};
use crate::tally::Tally;
use crate::vlp16::{self, Echo, PacketMode};
use pcap_file::pcap::{PcapPacket, PcapReader};
use pcap_file::{DataLink, PcapError};
use runtime_sdk::schemas::Point;
use std::collections::VecDeque;
use std::io::{Cursor, Read};

/// The VLP-16's position (GPS / NMEA) packets go to this port.
pub const POSITION_PORT: u16 = 8308;
const PCAP_HEADER_LEN: usize = 24;
const RECORD_HEADER_LEN: u64 = 16;
const PCAPNG_MAGIC: [u8; 4] = [0x0A, 0x0D, 0x0D, 0x0A];
const NS_PER_HOUR: u64 = 3_600_000_000_000;
const HALF_HOUR_US: u64 = 1_800_000_000;

#[derive(Clone, Copy, Debug)]
pub struct ScanOptions {
    pub port: u16,
    pub return_mode: ReturnMode,
    pub min_range_m: f64,
    pub max_range_m: f64,
    pub emit_partial: bool,
}

impl ScanOptions {
    pub fn from_config(config: &VelodyneConfig) -> ScanOptions {
        ScanOptions {
            port: config.port,
            return_mode: config.return_mode,
            min_range_m: config.min_range as f64,
            max_range_m: config.max_range as f64,
            emit_partial: config.emit_partial,
        }
    }
}

impl Default for ScanOptions {
    fn default() -> Self {
        ScanOptions::from_config(&VelodyneConfig::default())
    }
}

/// Counters for the end-of-stream summary.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Stats {
    pub records: u64,
    pub data_packets: u64,
    pub skipped: Tally,
    pub scans: u64,
    pub partial_scans: u64,
    pub partial_dropped: u64,
    pub points: u64,
    pub no_return: u64,
    pub out_of_range: u64,
    /// Dual packets: the two blocks reported the same echo; kept once.
    pub dual_duplicates: u64,
}

/// Places the sensor's µs-past-the-hour in absolute time. The first data packet takes the
/// hour that puts it closest to its pcap timestamp; after that the sensor clock alone
/// counts, adding an hour when it wraps, so stamps never jump with capture jitter.
#[derive(Debug, Default)]
struct SensorClock {
    hour_start_ns: u64,
    previous_us: Option<u32>,
}

impl SensorClock {
    fn stamp_ns(&mut self, pcap_ns: u64, sensor_us: u32) -> u64 {
        let within_hour_ns = sensor_us as u64 * 1000;
        match self.previous_us {
            None => {
                let hour = pcap_ns / NS_PER_HOUR * NS_PER_HOUR;
                let candidates = [hour.saturating_sub(NS_PER_HOUR), hour, hour + NS_PER_HOUR];
                self.hour_start_ns = candidates
                    .into_iter()
                    .min_by_key(|start| (start + within_hour_ns).abs_diff(pcap_ns))
                    .expect("three candidates");
            }
            Some(previous) if sensor_us as u64 + HALF_HOUR_US < previous as u64 => {
                self.hour_start_ns += NS_PER_HOUR
            }
            // A straggler from before the wrap: the previous hour, the clock stays.
            Some(previous) if sensor_us as u64 > previous as u64 + HALF_HOUR_US => {
                return (self.hour_start_ns + within_hour_ns).saturating_sub(NS_PER_HOUR);
            }
            Some(_) => {}
        }
        self.previous_us = Some(sensor_us);
        self.hour_start_ns + within_hour_ns
    }
}

/// Everything but the pcap reader, so that a record borrowed from the reader can be
/// handed to it.
struct Decoder {
    name: String,
    options: ScanOptions,
    assembler: ScanAssembler,
    ready: VecDeque<Scan>,
    clock: SensorClock,
    product_warned: bool,
    warnings: Vec<String>,
    stats: Stats,
}

pub struct PcapScans<R: Read> {
    reader: PcapReader<std::io::Chain<Cursor<Vec<u8>>, R>>,
    /// Byte offset of the next record.
    offset: u64,
    done: bool,
    decoder: Decoder,
}

fn describe_magic(magic: &[u8]) -> String {
    let hex: Vec<String> = magic.iter().map(|b| format!("{b:02X}")).collect();
    if magic == PCAPNG_MAGIC {
        format!(
            "starts {} (pcapng), which is not read; convert it with `editcap -F pcap in.pcapng out.pcap`",
            hex.join(" ")
        )
    } else {
        format!(
            "starts {}, not a libpcap magic number (A1 B2 C3 D4 / D4 C3 B2 A1, or the nanosecond variants): not a pcap file",
            hex.join(" ")
        )
    }
}

impl<R: Read> PcapScans<R> {
    /// Reads and checks the file header; `name` is used in every message.
    pub fn new(
        mut reader: R,
        name: impl Into<String>,
        options: ScanOptions,
    ) -> Result<PcapScans<R>, String> {
        let name = name.into();
        // The header is read here, not by the crate, to say what the bytes were.
        let mut header = Vec::with_capacity(PCAP_HEADER_LEN);
        (&mut reader)
            .take(PCAP_HEADER_LEN as u64)
            .read_to_end(&mut header)
            .map_err(|e| format!("{name}: cannot read: {e}"))?;
        match header.len() {
            0 => return Err(format!("{name}: empty file (0 bytes), not a pcap capture")),
            n if n < 4 => return Err(format!("{name}: {n} bytes, not a pcap capture")),
            _ => {}
        }
        let magic = &header[..4];
        let known = [
            [0xA1, 0xB2, 0xC3, 0xD4],
            [0xD4, 0xC3, 0xB2, 0xA1],
            [0xA1, 0xB2, 0x3C, 0x4D],
            [0x4D, 0x3C, 0xB2, 0xA1],
        ];
        if !known.iter().any(|k| k == magic) {
            return Err(format!("{name}: {}", describe_magic(magic)));
        }
        if header.len() < PCAP_HEADER_LEN {
            return Err(format!(
                "{name}: {} bytes, shorter than the 24-byte pcap file header",
                header.len()
            ));
        }
        let pcap = PcapReader::new(Cursor::new(header).chain(reader))
            .map_err(|e| format!("{name}: bad pcap file header: {e}"))?;
        let link = pcap.header().datalink;
        if link != DataLink::ETHERNET {
            return Err(format!(
                "{name}: link type {link:?} ({}), only Ethernet (1) captures are read",
                u32::from(link)
            ));
        }
        let decoder = Decoder {
            name,
            options,
            assembler: ScanAssembler::new(),
            ready: VecDeque::new(),
            clock: SensorClock::default(),
            product_warned: false,
            warnings: Vec::new(),
            stats: Stats::default(),
        };
        Ok(PcapScans {
            reader: pcap,
            offset: PCAP_HEADER_LEN as u64,
            done: false,
            decoder,
        })
    }

    /// The next revolution, `None` at the end of the capture.
    pub fn next_scan(&mut self) -> Result<Option<Scan>, String> {
        loop {
            if let Some(scan) = self.decoder.ready.pop_front() {
                return Ok(Some(scan));
            }
            if self.done {
                return Ok(None);
            }
            let index = self.decoder.stats.records;
            match self.reader.next_packet() {
                None => {
                    self.done = true;
                    if let Some(scan) = self.decoder.assembler.finish() {
                        self.decoder.offer(scan);
                    }
                }
                Some(Err(e)) => {
                    self.done = true;
                    let at = format!(
                        "{}: packet {index} at byte {}",
                        self.decoder.name, self.offset
                    );
                    return Err(match e {
                        PcapError::IoError(io)
                            if io.kind() == std::io::ErrorKind::UnexpectedEof =>
                        {
                            format!("{at}: truncated: the file ends inside this record")
                        }
                        other => format!("{at}: bad record: {other}"),
                    });
                }
                Some(Ok(packet)) => {
                    let record_offset = self.offset;
                    self.offset += RECORD_HEADER_LEN + packet.data.len() as u64;
                    self.decoder.stats.records += 1;
                    if let Err(e) = self.decoder.on_record(&packet) {
                        self.done = true;
                        return Err(format!(
                            "{}: packet {index} at byte {record_offset}: {e}",
                            self.decoder.name
                        ));
                    }
                }
            }
        }
    }

    pub fn stats(&self) -> &Stats {
        &self.decoder.stats
    }

    /// Warnings since the last call (each kind is given once per file).
    pub fn take_warnings(&mut self) -> Vec<String> {
        std::mem::take(&mut self.decoder.warnings)
    }

    pub fn summary(&self) -> String {
        let s = &self.decoder.stats;
        let partial = if s.partial_dropped > 0 {
            format!(
                "{} partial, {} partial not emitted (emit_partial is false)",
                s.partial_scans, s.partial_dropped
            )
        } else {
            format!("{} partial", s.partial_scans)
        };
        format!(
            "{}: {} records, {} data packets, {} scans ({partial}), {} points; skipped records: {}; \
             echoes dropped: {} without return, {} out of range, {} dual duplicates",
            self.decoder.name,
            s.records,
            s.data_packets,
            s.scans,
            s.points,
            s.skipped,
            s.no_return,
            s.out_of_range,
            s.dual_duplicates
        )
    }
}

fn mode_error(packet: PacketMode, wanted: ReturnMode) -> String {
    let wanted = match wanted {
        ReturnMode::Strongest => "strongest",
        ReturnMode::Last => "last",
        ReturnMode::Dual => "dual",
        ReturnMode::Any => "any",
    };
    format!(
        "the packet is {packet} but config.return_mode is `{wanted}`; set `any` or the capture's mode"
    )
}

impl Decoder {
    fn on_record(&mut self, record: &PcapPacket<'_>) -> Result<(), String> {
        let udp = match udp_in_ethernet(&record.data) {
            Ok(udp) => udp,
            Err(why) => {
                self.stats.skipped.add(why.reason());
                return Ok(());
            }
        };
        if udp.destination_port != self.options.port {
            self.stats.skipped.add(match udp.destination_port {
                POSITION_PORT => "position packets (port 8308)",
                _ => "packets to other UDP ports",
            });
            return Ok(());
        }
        if udp.payload.len() != vlp16::PACKET_LEN {
            self.stats
                .skipped
                .add("packets of the wrong size (not 1206 bytes)");
            return Ok(());
        }
        let packet = vlp16::decode(udp.payload).map_err(|e| e.to_string())?;
        self.stats.data_packets += 1;
        self.check_product(packet.product);
        let pick = pick_echoes(packet.mode, self.options.return_mode)?;
        let pcap_ns = record.timestamp.as_nanos() as u64;
        let packet_ns = self.clock.stamp_ns(pcap_ns, packet.timestamp_us);
        for firing in &packet.firings {
            let time_ns = packet_ns + (firing.offset_us * 1000.0).round() as u64;
            if let Some(scan) = self.assembler.push_firing(firing.azimuth_deg, time_ns) {
                self.offer(scan);
            }
            let (first, second) = pick(firing.first, firing.second);
            if firing.second.is_some()
                && second.is_none()
                && keeps_both(self.options.return_mode)
                && first.is_some_and(|e| e.distance != 0)
            {
                self.stats.dual_duplicates += 1;
            }
            for echo in [first, second].into_iter().flatten() {
                self.add_echo(echo, firing.laser, firing.azimuth_deg);
            }
        }
        Ok(())
    }

    fn check_product(&mut self, product: u8) {
        if product == vlp16::PRODUCT_VLP16 || self.product_warned {
            return;
        }
        self.product_warned = true;
        let known = match product {
            vlp16::PRODUCT_HDL32E => " (HDL-32E in Velodyne's manuals)",
            _ => "",
        };
        self.warnings.push(format!(
            "{}: product byte 0x{product:02X}{known}, not 0x22 (VLP-16); decoding as VLP-16 as config.model says \
             (shown once)",
            self.name
        ));
    }

    fn add_echo(&mut self, echo: Echo, laser: usize, azimuth_deg: f64) {
        if echo.distance == 0 {
            self.stats.no_return += 1;
            return;
        }
        let range = echo.range_m();
        if range < self.options.min_range_m || range > self.options.max_range_m {
            self.stats.out_of_range += 1;
            return;
        }
        let [x, y, z] = vlp16::position(range, laser, azimuth_deg);
        self.assembler.add(Point {
            x: x as f32,
            y: y as f32,
            z: z as f32,
            v: 0.0,
            power: echo.reflectivity as f32,
        });
    }

    fn offer(&mut self, scan: Scan) {
        if !scan.complete {
            if !self.options.emit_partial {
                self.stats.partial_dropped += 1;
                return;
            }
            self.stats.partial_scans += 1;
        }
        self.stats.scans += 1;
        self.stats.points += scan.points.len() as u64;
        self.ready.push_back(scan);
    }
}

fn keeps_both(wanted: ReturnMode) -> bool {
    matches!(wanted, ReturnMode::Dual | ReturnMode::Any)
}

/// Which of a firing's echoes (first, dual second) to keep.
type Pick = fn(Echo, Option<Echo>) -> (Option<Echo>, Option<Echo>);

/// What `return_mode` takes from a packet of `mode`, or why it cannot.
fn pick_echoes(mode: PacketMode, wanted: ReturnMode) -> Result<Pick, String> {
    Ok(match (mode, wanted) {
        (PacketMode::Strongest, ReturnMode::Strongest | ReturnMode::Any)
        | (PacketMode::Last, ReturnMode::Last | ReturnMode::Any) => |first, _| (Some(first), None),
        (PacketMode::Dual, ReturnMode::Last) => |last, _| (Some(last), None),
        // The odd block holds the strongest return, or the second strongest when the last
        // return was the strongest: then the last one is the brighter of the two.
        (PacketMode::Dual, ReturnMode::Strongest) => |last, other| match other {
            Some(other) if other.reflectivity >= last.reflectivity => (Some(other), None),
            _ => (Some(last), None),
        },
        // Both blocks report the same echo when there was only one: keep it once.
        (PacketMode::Dual, ReturnMode::Dual | ReturnMode::Any) => |last, other| match other {
            Some(other) if other == last => (Some(last), None),
            other => (Some(last), other),
        },
        (mode, wanted) => return Err(mode_error(mode, wanted)),
    })
}

#[cfg(test)]
mod tests;
