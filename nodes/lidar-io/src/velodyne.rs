//! The part of the Velodyne pipeline that pcap and live UDP share: a data packet's UDP
//! payload in, revolutions out. [`Decoder::on_payload`] checks the size, decodes the
//! packet (`vlp16`), places its time (`SensorClock`), picks the echoes `return_mode`
//! wants and feeds the firings to the scan assembler (`scan`).
//!
//! The callers own what differs: where payloads come from (pcap records, a socket), which
//! host time goes with them, and whether an error ends the stream.

use crate::config::ReturnMode;
use crate::scan::{Scan, ScanAssembler};
use crate::tally::Tally;
use crate::vlp16::{self, Echo, PacketError, PacketMode};
use runtime_sdk::schemas::Point;
use std::collections::VecDeque;
use std::fmt;

const NS_PER_HOUR: u64 = 3_600_000_000_000;
const US_PER_HOUR: i64 = 3_600_000_000;
const HALF_HOUR_US: u64 = 1_800_000_000;
/// A sensor-clock step longer than this is a pause or a clock jump, not lost packets.
const MAX_GAP_US: i64 = 1_000_000;

#[derive(Clone, Copy, Debug)]
pub struct ScanOptions {
    /// UDP destination port of the data packets (pcap: records to other ports are skipped).
    pub port: u16,
    pub return_mode: ReturnMode,
    pub min_range_m: f64,
    pub max_range_m: f64,
    pub emit_partial: bool,
}

impl Default for ScanOptions {
    fn default() -> Self {
        ScanOptions {
            port: 2368,
            return_mode: ReturnMode::Any,
            min_range_m: 0.4,
            max_range_m: 100.0,
            emit_partial: true,
        }
    }
}

/// Counters for the end-of-stream summary.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Stats {
    /// pcap records, or datagrams received.
    pub records: u64,
    pub data_packets: u64,
    pub skipped: Tally,
    /// Data packets the sensor's timestamps say are missing (gaps of whole packet periods).
    pub missing_packets: u64,
    pub scans: u64,
    pub partial_scans: u64,
    pub partial_dropped: u64,
    pub points: u64,
    pub no_return: u64,
    pub out_of_range: u64,
    /// Dual packets: the two blocks reported the same echo; kept once.
    pub dual_duplicates: u64,
}

/// Why a payload stops the stream: a broken packet, or one the config cannot read.
#[derive(Clone, Debug, PartialEq)]
pub enum PayloadError {
    Packet(PacketError),
    ReturnMode(String),
}

impl fmt::Display for PayloadError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            PayloadError::Packet(e) => e.fmt(f),
            PayloadError::ReturnMode(e) => f.write_str(e),
        }
    }
}

/// Places the sensor's µs-past-the-hour in absolute time. The first data packet takes the
/// hour that puts it closest to its host time (pcap record time, or receive time); after
/// that the sensor clock alone counts, adding an hour when it wraps, so stamps never jump
/// with host jitter.
#[derive(Debug, Default)]
pub(crate) struct SensorClock {
    hour_start_ns: u64,
    previous_us: Option<u32>,
}

impl SensorClock {
    pub(crate) fn stamp_ns(&mut self, host_ns: u64, sensor_us: u32) -> u64 {
        let within_hour_ns = sensor_us as u64 * 1000;
        match self.previous_us {
            None => {
                let hour = host_ns / NS_PER_HOUR * NS_PER_HOUR;
                let candidates = [hour.saturating_sub(NS_PER_HOUR), hour, hour + NS_PER_HOUR];
                self.hour_start_ns = candidates
                    .into_iter()
                    .min_by_key(|start| (start + within_hour_ns).abs_diff(host_ns))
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

pub struct Decoder {
    /// The file or socket address, in front of every warning.
    pub(crate) name: String,
    pub(crate) options: ScanOptions,
    assembler: ScanAssembler,
    ready: VecDeque<Scan>,
    clock: SensorClock,
    /// Sensor time and packet period of the previous data packet, for gaps.
    previous_packet: Option<(u32, f64)>,
    product_warned: bool,
    warnings: Vec<String>,
    pub(crate) stats: Stats,
}

impl Decoder {
    pub fn new(name: impl Into<String>, options: ScanOptions) -> Decoder {
        Decoder {
            name: name.into(),
            options,
            assembler: ScanAssembler::new(),
            ready: VecDeque::new(),
            clock: SensorClock::default(),
            previous_packet: None,
            product_warned: false,
            warnings: Vec::new(),
            stats: Stats::default(),
        }
    }

    /// One UDP payload received at `host_ns` (ns since the Unix epoch). A payload that is
    /// not a data packet by its size is skipped and counted: `Ok(Some(reason))`.
    pub fn on_payload(
        &mut self,
        payload: &[u8],
        host_ns: u64,
    ) -> Result<Option<&'static str>, PayloadError> {
        if payload.len() != vlp16::PACKET_LEN {
            let reason = "packets of the wrong size (not 1206 bytes)";
            self.stats.skipped.add(reason);
            return Ok(Some(reason));
        }
        let packet = vlp16::decode(payload).map_err(PayloadError::Packet)?;
        let pick =
            pick_echoes(packet.mode, self.options.return_mode).map_err(PayloadError::ReturnMode)?;
        self.stats.data_packets += 1;
        self.check_product(packet.product);
        self.count_gap(packet.timestamp_us, packet.firings.len());
        let packet_ns = self.clock.stamp_ns(host_ns, packet.timestamp_us);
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
        Ok(None)
    }

    /// End of data: the unfinished scan (partial) is offered.
    pub fn finish(&mut self) {
        if let Some(scan) = self.assembler.finish() {
            self.offer(scan);
        }
    }

    /// A silence in a live stream: the scan in progress ends there (partial), and the
    /// next packet is placed in the hour afresh (the sensor may have restarted).
    pub fn interrupt(&mut self) {
        self.finish();
        self.assembler = ScanAssembler::new();
        self.clock = SensorClock::default();
        self.previous_packet = None;
    }

    pub fn pop(&mut self) -> Option<Scan> {
        self.ready.pop_front()
    }

    pub fn has_ready(&self) -> bool {
        !self.ready.is_empty()
    }

    pub fn stats(&self) -> &Stats {
        &self.stats
    }

    /// Warnings since the last call (each kind is given once per stream).
    pub fn take_warnings(&mut self) -> Vec<String> {
        std::mem::take(&mut self.warnings)
    }

    pub(crate) fn warn(&mut self, warning: String) {
        self.warnings.push(warning);
    }

    /// `{name}: 100 {counted}, 84 data packets, 2 scans (...), ...; skipped {skipped}: ...`.
    pub fn summary(&self, counted: &str, skipped: &str) -> String {
        let s = &self.stats;
        let partial = if s.partial_dropped > 0 {
            format!(
                "{} partial, {} partial not emitted (emit_partial is false)",
                s.partial_scans, s.partial_dropped
            )
        } else {
            format!("{} partial", s.partial_scans)
        };
        let missing = match s.missing_packets {
            0 => String::new(),
            n => format!("; {n} data packets missing (gaps in the sensor's timestamps)"),
        };
        format!(
            "{}: {} {counted}, {} data packets, {} scans ({partial}), {} points; skipped {skipped}: {}; \
             echoes dropped: {} without return, {} out of range, {} dual duplicates{missing}",
            self.name,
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

    /// Packets lost between this one and the previous (capture or network drops): the
    /// sensor sends one every `firing positions × 110.592 µs`.
    fn count_gap(&mut self, sensor_us: u32, firings: usize) {
        let period_us = (firings / vlp16::LASERS / 2) as f64 * 110.592;
        if let Some((previous, previous_period)) =
            self.previous_packet.replace((sensor_us, period_us))
        {
            let step = (sensor_us as i64 - previous as i64).rem_euclid(US_PER_HOUR);
            if step as f64 > 1.5 * previous_period && step < MAX_GAP_US {
                self.stats.missing_packets += (step as f64 / previous_period).round() as u64 - 1;
            }
        }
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
mod tests {
    use super::*;
    use crate::vlp16::MODE_STRONGEST;
    use crate::vlp16::build::{azimuths, packet};

    #[test]
    fn sensor_time_is_placed_in_the_nearest_hour_then_unwrapped() {
        const HOUR_NS: u64 = 3_600_000_000_000;
        let mut clock = SensorClock::default();
        // Host at 10:00:00.5, sensor says 59:59.9 of the hour: that was 09:59:59.9.
        let host_ns = 10 * HOUR_NS + 500_000_000;
        assert_eq!(
            clock.stamp_ns(host_ns, 3_599_900_000),
            10 * HOUR_NS - 100_000_000
        );
        // The sensor clock wraps: the next hour, whatever the host clock says.
        assert_eq!(clock.stamp_ns(host_ns, 50_000), 10 * HOUR_NS + 50_000_000);
        assert_eq!(clock.stamp_ns(0, 100_000), 10 * HOUR_NS + 100_000_000);
        // A straggler from before the wrap stays in the previous hour.
        assert_eq!(clock.stamp_ns(0, 3_599_950_000), 10 * HOUR_NS - 50_000_000);
        assert_eq!(clock.stamp_ns(0, 200_000), 10 * HOUR_NS + 200_000_000);
    }

    #[test]
    fn gaps_in_the_sensor_clock_count_missing_packets() {
        let mut d = Decoder::new("gaps", ScanOptions::default());
        // Packets 1327.104 µs apart; two lost after the second, none across the hour.
        for us in [1_000, 2_327, 6_308, 7_635, 3_599_999_000, 328] {
            let p = packet(azimuths(0, 40), MODE_STRONGEST, us);
            assert_eq!(d.on_payload(&p, 0), Ok(None));
        }
        assert_eq!(d.stats().missing_packets, 2);
        assert!(
            d.summary("packets received", "packets")
                .ends_with("; 2 data packets missing (gaps in the sensor's timestamps)")
        );
        // A long pause (> 1 s) is not counted as loss.
        let p = packet(azimuths(0, 40), MODE_STRONGEST, 10_000_000);
        d.on_payload(&p, 0).unwrap();
        assert_eq!(d.stats().missing_packets, 2);
        assert_eq!(
            d.on_payload(&[0; 512], 0),
            Ok(Some("packets of the wrong size (not 1206 bytes)"))
        );
    }
}
