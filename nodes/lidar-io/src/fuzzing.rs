//! Entry points of the cargo-fuzz targets in `fuzz/`, one per decoder of outside bytes,
//! also run by a unit test over the regression corpus (`fuzz/corpus/<target>/`), so CI
//! exercises them without cargo-fuzz.
//!
//! They panic only if a decoder breaks a promise: panicking itself, or returning points
//! that are not finite or (Velodyne) outside the configured ranges. Errors are fine:
//! they are what outside bytes should get.

use crate::config::ReturnMode;
use crate::pcap_source::PcapScans;
use crate::velodyne::{Decoder, ScanOptions};
use crate::{kitti, pcd_source, vlp16};
use runtime_sdk::schemas::Point;

const MODES: [ReturnMode; 4] = [
    ReturnMode::Any,
    ReturnMode::Strongest,
    ReturnMode::Last,
    ReturnMode::Dual,
];

fn finite(points: &[Point]) -> bool {
    points
        .iter()
        .all(|p| [p.x, p.y, p.z, p.v, p.power].iter().all(|v| v.is_finite()))
}

/// Velodyne points must also lie within the range limits (f32 rounding allowed).
fn check_velodyne(points: &[Point], options: &ScanOptions) {
    assert!(finite(points), "a non-finite point");
    for p in points {
        let r = ((p.x as f64).powi(2) + (p.y as f64).powi(2) + (p.z as f64).powi(2)).sqrt();
        assert!(
            r >= options.min_range_m - 1e-3 && r <= options.max_range_m + 1e-3,
            "range {r} outside the limits"
        );
    }
}

/// A whole file as a VLP-16 pcap capture, in every return mode.
pub fn pcap_bytes(data: &[u8]) {
    for return_mode in MODES {
        let options = ScanOptions {
            return_mode,
            max_range_m: 50.0,
            ..ScanOptions::default()
        };
        let Ok(mut scans) = PcapScans::new(data, "fuzz.pcap", options) else {
            return;
        };
        while let Ok(Some(scan)) = scans.next_scan() {
            check_velodyne(&scan.points, &options);
            assert!(scan.firings > 0, "a scan without firings");
        }
        let _ = (scans.summary(), scans.take_warnings());
    }
}

/// One UDP payload as a VLP-16 data packet: the packet decoder, then the decoder that
/// pcap and UDP share, in every return mode. Inputs of another length are also tried
/// cut or zero-padded to 1206 bytes, so that every input reaches the block decoding.
pub fn vlp16_packet_bytes(data: &[u8]) {
    let mut sized = data.to_vec();
    sized.resize(vlp16::PACKET_LEN, 0);
    for payload in [data, &sized[..]] {
        if let Ok(packet) = vlp16::decode(payload) {
            let per_position = 2 * vlp16::LASERS;
            let positions = match packet.mode {
                vlp16::PacketMode::Dual => vlp16::BLOCKS / 2,
                _ => vlp16::BLOCKS,
            };
            assert_eq!(packet.firings.len(), positions * per_position);
            for f in &packet.firings {
                assert!(
                    (0.0..360.0).contains(&f.azimuth_deg),
                    "azimuth {}",
                    f.azimuth_deg
                );
                assert!(
                    f.offset_us >= 0.0 && f.offset_us < 1400.0,
                    "offset {}",
                    f.offset_us
                );
                assert!(f.laser < vlp16::LASERS);
            }
        }
        for return_mode in MODES {
            let options = ScanOptions {
                return_mode,
                ..ScanOptions::default()
            };
            let mut decoder = Decoder::new("fuzz", options);
            // Twice: the second packet has the same time, exercising the clock and gaps.
            for host_ns in [1_415_644_617_000_000_000, 0] {
                let _ = decoder.on_payload(payload, host_ns);
            }
            decoder.finish();
            while let Some(scan) = decoder.pop() {
                check_velodyne(&scan.points, &options);
            }
            let _ = (
                decoder.summary("records", "records"),
                decoder.take_warnings(),
            );
        }
    }
}

/// One file as a PCD frame.
pub fn pcd_bytes(data: &[u8]) {
    if let Ok(frame) = pcd_source::decode(data, "fuzz.pcd") {
        assert!(finite(&frame.points), "a non-finite PCD point was kept");
    }
}

/// One file as a KITTI `.bin` frame.
pub fn kitti_bytes(data: &[u8]) {
    if let Ok(points) = kitti::decode(data, "fuzz.bin") {
        assert_eq!(points.len() * 16, data.len());
        assert!(finite(&points), "a non-finite KITTI point");
    }
}
