use super::build::{PCAP_SECONDS, frame, pcap, records, shared_capture};
use super::*;
use crate::config::ReturnMode;
use crate::net::build::udp_frame;
use crate::vlp16::build::{azimuths, packet, set_echo};
use crate::vlp16::{BLOCKS, ELEVATION_DEG, MODE_DUAL, MODE_LAST, MODE_STRONGEST, PRODUCT_HDL32E};
use runtime_sdk::schemas::Point;
use std::io::Cursor;

type MemoryScans = PcapScans<Cursor<Vec<u8>>>;

fn scans_of(bytes: Vec<u8>, options: ScanOptions) -> Result<(Vec<Scan>, MemoryScans), String> {
    let mut source = PcapScans::new(Cursor::new(bytes), "mem.pcap", options)?;
    let mut scans = Vec::new();
    while let Some(scan) = source.next_scan()? {
        scans.push(scan);
    }
    Ok((scans, source))
}

/// Data packets 10° per block (3 packets a turn), laser 0 at 10 m in every block.
fn turning_packets(starts: &[u16]) -> Vec<Vec<u8>> {
    starts
        .iter()
        .enumerate()
        .map(|(i, &start)| {
            let mut p = packet(
                azimuths(start, 1000),
                MODE_STRONGEST,
                1000 + i as u32 * 1327,
            );
            for block in 0..BLOCKS {
                set_echo(&mut p, block, 0, 5000, block as u8);
            }
            udp_frame(2368, &p)
        })
        .collect()
}

#[test]
fn scans_split_at_the_wrap_inside_a_packet() {
    // 180..290°, 300..350° | 0..50°, 60..170°, 180..290°, 300..350° | 0..50°.
    let frames = turning_packets(&[18_000, 30_000, 6_000, 18_000, 30_000]);
    let (scans, source) = scans_of(pcap(false, &frames), ScanOptions::default()).unwrap();
    let counts: Vec<usize> = scans.iter().map(|s| s.points.len()).collect();
    assert_eq!(counts, [18, 36, 6]);
    assert_eq!(
        scans.iter().map(|s| s.complete).collect::<Vec<_>>(),
        [false, true, false]
    );
    // The complete scan starts at packet 1's block 6 (0°, reflectivity 6) ...
    assert_eq!(scans[1].points[0].power, 6.0);
    assert!(scans[1].points[0].x.abs() < 1e-5 && (scans[1].points[0].y - 9.659258).abs() < 1e-5);
    // ... and is stamped with that block's time: packet 1 + 6 blocks of 110.592 µs.
    let packet1_ns = scans[0].stamp_ns + 1_327_000;
    assert_eq!(scans[1].stamp_ns, packet1_ns + 663_552);
    let stats = source.stats();
    assert_eq!(
        (
            stats.data_packets,
            stats.scans,
            stats.partial_scans,
            stats.points
        ),
        (5, 3, 2, 60)
    );
    assert_eq!(stats.no_return, 5 * 12 * 31);

    let no_partial = ScanOptions {
        emit_partial: false,
        ..ScanOptions::default()
    };
    let (scans, source) = scans_of(pcap(false, &frames), no_partial).unwrap();
    assert_eq!(scans.len(), 1);
    assert_eq!(scans[0].points.len(), 36);
    assert!(
        source
            .summary()
            .contains("1 scans (0 partial, 2 partial not emitted (emit_partial is false))")
    );
}

#[test]
fn both_byte_orders_read_the_same() {
    let frames = turning_packets(&[18_000, 30_000]);
    let (little, _) = scans_of(pcap(false, &frames), ScanOptions::default()).unwrap();
    let (big, _) = scans_of(pcap(true, &frames), ScanOptions::default()).unwrap();
    assert_eq!(little, big);
    assert_eq!(little.len(), 2);
}

#[test]
fn range_limits_drop_echoes() {
    let mut p = packet(azimuths(0, 40), MODE_STRONGEST, 0);
    set_echo(&mut p, 0, 0, 100, 1); // 0.2 m
    set_echo(&mut p, 0, 1, 60_000, 1); // 120 m
    set_echo(&mut p, 0, 2, 1000, 1); // 2 m
    let (scans, source) =
        scans_of(pcap(false, &[udp_frame(2368, &p)]), ScanOptions::default()).unwrap();
    assert_eq!(scans[0].points.len(), 1);
    assert_eq!(source.stats().out_of_range, 2);
    let p2 = scans[0].points[0];
    let elevation = (p2.z as f64 / 2.0).asin().to_degrees();
    assert!((elevation - ELEVATION_DEG[2]).abs() < 1e-4, "{elevation}");
}

/// One dual packet: positions at 20°, 20.4°, … with chosen last / other echoes.
fn dual_capture() -> Vec<u8> {
    let az: [u16; BLOCKS] = std::array::from_fn(|b| 2000 + (b / 2) as u16 * 40);
    let mut p = packet(az, MODE_DUAL, 0);
    set_echo(&mut p, 0, 0, 1000, 10); // last 2 m, dim
    set_echo(&mut p, 1, 0, 600, 90); // strongest 1.2 m
    set_echo(&mut p, 0, 1, 1500, 40); // a single echo, reported by both blocks
    set_echo(&mut p, 1, 1, 1500, 40);
    set_echo(&mut p, 0, 2, 800, 90); // the last is the strongest ...
    set_echo(&mut p, 1, 2, 700, 20); // ... so this is the second strongest
    pcap(false, &[udp_frame(2368, &p)])
}

fn ranges(options: ScanOptions) -> (Vec<f32>, Stats) {
    let (scans, source) = scans_of(dual_capture(), options).unwrap();
    let mut r: Vec<f32> = scans[0]
        .points
        .iter()
        .map(|p| (p.x * p.x + p.y * p.y + p.z * p.z).sqrt())
        .collect();
    r.iter_mut()
        .for_each(|v| *v = (*v * 1000.0).round() / 1000.0);
    (r, source.stats().clone())
}

#[test]
fn dual_packets_give_each_return_mode_its_echoes() {
    let mode = |return_mode| ScanOptions {
        return_mode,
        ..ScanOptions::default()
    };
    let (any, stats) = ranges(mode(ReturnMode::Any));
    assert_eq!(any, [2.0, 1.2, 3.0, 1.6, 1.4]);
    assert_eq!(stats.dual_duplicates, 1);
    assert_eq!(ranges(mode(ReturnMode::Dual)).0, any);
    assert_eq!(ranges(mode(ReturnMode::Last)).0, [2.0, 3.0, 1.6]);
    assert_eq!(ranges(mode(ReturnMode::Strongest)).0, [1.2, 3.0, 1.6]);
}

#[test]
fn a_return_mode_the_packets_cannot_give_is_an_error() {
    let strongest = pcap(false, &turning_packets(&[0]));
    let dual = ScanOptions {
        return_mode: ReturnMode::Dual,
        ..ScanOptions::default()
    };
    let err = scans_of(strongest, dual).err().unwrap();
    assert_eq!(
        err,
        "mem.pcap: packet 0 at byte 24: the packet is strongest (0x37) but config.return_mode is `dual`; \
         set `any` or the capture's mode"
    );
    let last = pcap(
        false,
        &[udp_frame(2368, &packet(azimuths(0, 40), MODE_LAST, 0))],
    );
    let strongest = ScanOptions {
        return_mode: ReturnMode::Strongest,
        ..ScanOptions::default()
    };
    assert!(
        scans_of(last, strongest)
            .err()
            .unwrap()
            .contains("the packet is last (0x38)")
    );
}

#[test]
fn other_records_are_skipped_and_counted_by_reason() {
    let data = packet(azimuths(0, 40), MODE_STRONGEST, 0);
    let mut arp = udp_frame(2368, &data);
    arp[12..14].copy_from_slice(&[0x08, 0x06]);
    let frames = vec![
        udp_frame(8308, &[0; 512]),
        udp_frame(2369, &data),
        udp_frame(2368, &data[..1000]),
        arp,
        udp_frame(2368, &data)[..50].to_vec(),
        udp_frame(2368, &data),
    ];
    let (scans, source) = scans_of(pcap(false, &frames), ScanOptions::default()).unwrap();
    assert_eq!(scans.len(), 1, "one data packet, no echoes: one empty scan");
    assert!(scans[0].points.is_empty());
    let skipped = &source.stats().skipped;
    assert_eq!(skipped.total(), 5);
    assert_eq!(skipped.get("position packets (port 8308)"), 1);
    let summary = source.summary();
    assert!(
        summary.contains(
            "skipped records: 1 non-IPv4 frames, 1 packets of the wrong size (not 1206 bytes), \
             1 packets to other UDP ports, 1 position packets (port 8308), 1 truncated frames"
        ),
        "{summary}"
    );
    assert!(
        summary.starts_with("mem.pcap: 6 records, 1 data packets, 1 scans (1 partial), 0 points"),
        "{summary}"
    );

    let other_port = ScanOptions {
        port: 2369,
        ..ScanOptions::default()
    };
    assert_eq!(
        scans_of(pcap(false, &frames), other_port)
            .unwrap()
            .1
            .stats()
            .data_packets,
        1
    );
}

#[test]
fn a_bad_block_flag_names_the_file_packet_and_block() {
    let mut bad = packet(azimuths(0, 40), MODE_STRONGEST, 0);
    bad[500] = 0x00;
    let frames = vec![udp_frame(8308, &[0; 512]), udp_frame(2368, &bad)];
    let err = scans_of(pcap(false, &frames), ScanOptions::default())
        .err()
        .unwrap();
    // Record 1 starts after the file header (24) and record 0 (16 + 42 + 512).
    assert_eq!(
        err,
        "mem.pcap: packet 1 at byte 594: block 5 (payload byte 500) starts 00 EE, not the block flag FF EE"
    );
}

#[test]
fn broken_files_are_errors_naming_the_file_and_place() {
    let open = |bytes: Vec<u8>| scans_of(bytes, ScanOptions::default()).err().unwrap();
    assert_eq!(
        open(vec![]),
        "mem.pcap: empty file (0 bytes), not a pcap capture"
    );
    assert!(
        open(b"x,y,z\n1,2,3\n".to_vec())
            .starts_with("mem.pcap: starts 78 2C 79 2C, not a libpcap magic number")
    );
    assert!(open(vec![0x0A, 0x0D, 0x0D, 0x0A, 0, 0, 0, 0]).contains("(pcapng), which is not read"));
    let whole = pcap(false, &turning_packets(&[0, 12_000]));
    assert_eq!(
        open(whole[..20].to_vec()),
        "mem.pcap: 20 bytes, shorter than the 24-byte pcap file header"
    );

    let mut huge = pcap(false, &turning_packets(&[0]));
    huge[24 + 8..24 + 12].copy_from_slice(&0xFFFF_FFF0u32.to_le_bytes());
    assert_eq!(
        open(huge),
        "mem.pcap: packet 0 at byte 24: record says 4294967280 captured bytes, more than the snap length 65535 \
         (or 262144): a corrupt file"
    );

    // A 4 GB snap length and record in a 60-byte file: a cut, read without allocating 4 GB.
    let mut claims = pcap(false, &turning_packets(&[0]))[..60].to_vec();
    claims[16..20].copy_from_slice(&u32::MAX.to_le_bytes());
    claims[24 + 8..24 + 12].copy_from_slice(&0xFFFF_FFF0u32.to_le_bytes());
    let (scans, warnings, _) = scans_and_warnings(&claims, "claims.pcap");
    assert!(scans.is_empty());
    assert!(
        warnings[0].contains("(36 of its 4294967296 bytes)"),
        "{warnings:?}"
    );

    let mut raw_ip = whole.clone();
    raw_ip[20..24].copy_from_slice(&101u32.to_le_bytes());
    assert!(
        open(raw_ip).starts_with("mem.pcap: link type"),
        "only Ethernet"
    );
}

#[test]
fn a_product_byte_other_than_vlp16_is_warned_once() {
    let frames: Vec<Vec<u8>> = (0..3)
        .map(|_| {
            let mut p = packet(azimuths(0, 40), MODE_STRONGEST, 0);
            p[1205] = PRODUCT_HDL32E;
            udp_frame(2368, &p)
        })
        .collect();
    let (_, mut source) = scans_of(pcap(false, &frames), ScanOptions::default()).unwrap();
    let warnings = source.take_warnings();
    assert_eq!(warnings.len(), 1);
    assert!(
        warnings[0]
            .starts_with("mem.pcap: product byte 0x21 (HDL-32E in Velodyne's manuals), not 0x22")
    );
}

/// The shared real capture (not in the repository); skipped when absent.
#[test]
fn the_real_vlp16_capture_gives_two_plausible_scans() {
    let Some(path) = super::build::shared_capture_path() else {
        return;
    };
    let file = std::fs::File::open(&path).unwrap();
    let mut source =
        PcapScans::new(file, path.display().to_string(), ScanOptions::default()).unwrap();
    let mut scans = Vec::new();
    while let Some(scan) = source.next_scan().unwrap() {
        scans.push(scan);
    }
    println!("{}", source.summary());
    for (i, s) in scans.iter().enumerate() {
        println!(
            "scan {i}: {} points, {} firings, complete {}, stamp_ns {}",
            s.points.len(),
            s.firings,
            s.complete,
            s.stamp_ns
        );
    }
    let stats = source.stats();
    assert_eq!((stats.records, stats.data_packets), (100, 84));
    assert_eq!(stats.skipped.get("position packets (port 8308)"), 16);
    assert_eq!(
        scans.len(),
        2,
        "about 1.1 revolutions starting at 250°: one wrap"
    );
    assert_eq!(scans.iter().map(|s| s.firings).sum::<u64>(), 84 * 12 * 32);
    assert!(source.take_warnings()[0].contains("product byte 0x21"));
    // Data packet 22 starts at 355.37° and its last block at 359.77°; packet 23 at 0.17°:
    // the wrap falls inside packet 22's last block, splitting it.
    let wrap_packet = 22 * 384;
    assert!(
        (wrap_packet + 11 * 32..wrap_packet + 384).contains(&scans[0].firings),
        "{}",
        scans[0].firings
    );

    let points: Vec<&Point> = scans.iter().flat_map(|s| &s.points).collect();
    assert!(points.len() > 10_000, "{}", points.len());
    let mut off_ring = 0;
    for p in &points {
        let r = ((p.x * p.x + p.y * p.y + p.z * p.z) as f64).sqrt();
        assert!((0.4..=100.0001).contains(&r), "range {r}");
        let elevation = (p.z as f64 / r).asin().to_degrees();
        if !ELEVATION_DEG.iter().any(|e| (e - elevation).abs() < 0.01) {
            off_ring += 1;
        }
    }
    assert_eq!(off_ring, 0, "every point lies on one of the 16 laser cones");
    // Stamps: the sensor's hour position near the capture time (pcap 2014-11-10).
    let pcap_ns = PCAP_SECONDS as u64 * 1_000_000_000;
    assert!(scans[0].stamp_ns.abs_diff(pcap_ns) <= 1_800_000_000_000);
    assert!(scans[1].stamp_ns > scans[0].stamp_ns);
}

/// All scans and the warnings of a capture that may be cut.
fn scans_and_warnings(bytes: &[u8], name: &str) -> (Vec<Scan>, Vec<String>, String) {
    let mut source = PcapScans::new(bytes, name, ScanOptions::default()).unwrap();
    let (mut scans, mut warnings) = (Vec::new(), Vec::new());
    while let Some(scan) = source.next_scan().unwrap() {
        warnings.extend(source.take_warnings());
        scans.push(scan);
    }
    warnings.extend(source.take_warnings());
    assert_eq!(source.next_scan(), Ok(None), "nothing after the end");
    (scans, warnings, source.summary())
}

#[test]
fn a_capture_cut_inside_its_last_record_ends_with_a_warning_after_the_scans_before() {
    // 5 packets, 3 scans; the cut falls in the last record (its data, then its header).
    let whole = pcap(
        false,
        &turning_packets(&[18_000, 30_000, 6_000, 18_000, 30_000]),
    );
    let last = records(&whole).pop().unwrap();
    let (before, _, _) = scans_and_warnings(&whole[..last.start], "before.pcap");
    // 180..350° | 0..290°: the second, partial, is emitted as at any end of a file.
    assert_eq!(before.len(), 2);

    let (scans, warnings, summary) = scans_and_warnings(&whole[..whole.len() - 100], "cut.pcap");
    assert_eq!(scans, before);
    assert_eq!(
        warnings,
        [format!(
            "cut.pcap: packet 4 at byte {}: the file ends inside this record (1164 of its 1264 bytes), \
             as stopping a capture leaves it; the stream ends with the 4 records before it",
            last.start
        )]
    );
    assert!(
        summary.ends_with("; the file ends inside record 4 (a cut capture)"),
        "{summary}"
    );

    let (scans, warnings, _) = scans_and_warnings(&whole[..last.start + 10], "cut.pcap");
    assert_eq!(scans, before);
    assert!(
        warnings[0].ends_with(&format!(
            "at byte {}: the file ends inside this record (10 bytes of its 16-byte header), \
             as stopping a capture leaves it; the stream ends with the 4 records before it",
            last.start
        )),
        "{warnings:?}"
    );
    // A cut in the first record: no scan, a warning, no error.
    let (scans, warnings, _) = scans_and_warnings(&whole[..24 + 50], "cut.pcap");
    assert!(scans.is_empty());
    assert!(warnings[0].starts_with(
        "cut.pcap: packet 0 at byte 24: the file ends inside this record (50 of its 1264 bytes)"
    ));
}

#[test]
fn the_shared_capture_cut_mid_record_gives_the_scans_of_the_records_before() {
    let Some((_, bytes)) = shared_capture() else {
        return;
    };
    let all = records(&bytes);
    assert_eq!(all.len(), 100);
    // Cut at the end (a stopped capture) and inside record 60 (after the wrap).
    for cut_in in [99, 60] {
        let record = &all[cut_in];
        let cut = record.start + 16 + 700;
        let (before, _, _) = scans_and_warnings(&bytes[..record.start], "before.pcap");
        let (scans, warnings, _) = scans_and_warnings(&bytes[..cut], "velodyne_vlp16.pcap");
        assert_eq!(scans, before, "cut in record {cut_in}");
        assert_eq!(scans.len(), 2);
        let whole = record.len();
        assert_eq!(
            warnings.last().unwrap(),
            &format!(
                "velodyne_vlp16.pcap: packet {cut_in} at byte {}: the file ends inside this record \
                 (716 of its {whole} bytes), as stopping a capture leaves it; the stream ends with the \
                 {cut_in} records before it",
                record.start
            )
        );
    }
    // And the frames are real: record 0 is a data packet to 2368.
    assert_eq!(frame(&bytes, &all[0]).len(), 42 + 1206);
}
