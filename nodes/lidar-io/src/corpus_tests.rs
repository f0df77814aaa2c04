//! The fuzzers' regression corpus (`fuzz/corpus/<target>/`), run as a normal test: every
//! file must go through its target, and through every other target, without a panic.
//!
//! The corpus is hand-made by `write_corpus` below (ignored; run it to regenerate:
//! `cargo test --release -p node-lidar-io write_corpus -- --ignored`). Files named
//! `valid-*` must also decode without error, so that the corpus keeps reaching the end of
//! the decoders.

use crate::fuzzing::{kitti_bytes, pcap_bytes, pcd_bytes, vlp16_packet_bytes};
use runtime_sdk::testing::corpus::{self, Target};

const TARGETS: [(&str, Target); 4] = [
    ("pcap", pcap_bytes),
    ("vlp16_packet", vlp16_packet_bytes),
    ("pcd", pcd_bytes),
    ("kitti_bin", kitti_bytes),
];

/// `target`'s corpus files by file name, in name order.
fn named_files(target: &str) -> Vec<(String, Vec<u8>)> {
    corpus::files(env!("CARGO_MANIFEST_DIR"), target)
        .into_iter()
        .map(|(p, bytes)| (p.file_name().unwrap().to_string_lossy().into_owned(), bytes))
        .collect()
}

#[test]
fn every_corpus_file_goes_through_its_target_without_panic() {
    for (target, run) in TARGETS {
        let files = named_files(target);
        assert!(
            files.len() >= 8,
            "{target}: only {} corpus files",
            files.len()
        );
        for (name, bytes) in &files {
            assert!(
                bytes.len() <= 20_000,
                "{target}/{name}: keep corpus files small"
            );
            let result = std::panic::catch_unwind(|| run(bytes));
            assert!(result.is_ok(), "{target} panicked on {name}");
        }
    }
}

#[test]
fn every_corpus_file_is_also_fed_to_the_other_targets() {
    for (target, _) in TARGETS {
        for (name, bytes) in named_files(target) {
            for (other, run) in TARGETS {
                let result = std::panic::catch_unwind(|| run(&bytes));
                assert!(result.is_ok(), "{other} panicked on {target}/{name}");
            }
        }
    }
}

#[test]
fn the_valid_samples_decode() {
    use crate::pcap_source::PcapScans;
    use crate::velodyne::ScanOptions;
    let valid = |target: &str| {
        let files: Vec<_> = named_files(target)
            .into_iter()
            .filter(|(name, _)| name.starts_with("valid-"))
            .collect();
        assert!(!files.is_empty(), "{target}: no valid- sample");
        files
    };
    for (name, bytes) in valid("pcap") {
        let mut scans = PcapScans::new(&bytes[..], name.as_str(), ScanOptions::default()).unwrap();
        let mut n = 0;
        while scans
            .next_scan()
            .unwrap_or_else(|e| panic!("{e}"))
            .is_some()
        {
            n += 1;
        }
        assert!(n > 0, "{name}: no scan");
    }
    for (name, bytes) in valid("vlp16_packet") {
        crate::vlp16::decode(&bytes).unwrap_or_else(|e| panic!("{name}: {e}"));
    }
    for (name, bytes) in valid("pcd") {
        let frame = crate::pcd_source::decode(&bytes, &name).unwrap();
        assert!(!frame.points.is_empty(), "{name}");
    }
    for (name, bytes) in valid("kitti_bin") {
        assert!(!crate::kitti::decode(&bytes, &name).unwrap().is_empty());
    }
}

/// Writes the hand-made corpus. Ignored: the files are kept in the repository.
#[test]
#[ignore]
fn write_corpus() {
    for (target, files) in [
        ("pcap", generate::pcap()),
        ("vlp16_packet", generate::vlp16_packet()),
        ("pcd", generate::pcd()),
        ("kitti_bin", generate::kitti_bin()),
    ] {
        let dir = corpus::dir(env!("CARGO_MANIFEST_DIR"), target);
        std::fs::create_dir_all(&dir).unwrap();
        for (name, bytes) in files {
            std::fs::write(dir.join(name), bytes).unwrap();
        }
    }
}

mod generate {
    use crate::net::build::udp_frame;
    use crate::pcap_source::build::{frame, pcap as capture, records, shared_capture};
    use crate::vlp16::build::{azimuths, packet, set_echo};
    use crate::vlp16::{BLOCKS, MODE_DUAL, MODE_LAST, MODE_STRONGEST};

    type Files = Vec<(&'static str, Vec<u8>)>;

    /// A strongest-return packet with an echo in every block.
    fn data_packet(start: u16, timestamp_us: u32) -> Vec<u8> {
        let mut p = packet(azimuths(start, 1000), MODE_STRONGEST, timestamp_us);
        for block in 0..BLOCKS {
            set_echo(&mut p, block, block % 32, 2000 + block as u16 * 100, 50);
        }
        p
    }

    fn dual_packet() -> Vec<u8> {
        // Pairs of blocks at one azimuth, across 0°.
        let az: [u16; BLOCKS] =
            std::array::from_fn(|b| ((35_900 + (b / 2) as u32 * 40) % 36_000) as u16);
        let mut p = packet(az, MODE_DUAL, 5000);
        set_echo(&mut p, 0, 0, 1000, 10);
        set_echo(&mut p, 1, 0, 600, 90);
        set_echo(&mut p, 2, 3, 1500, 40);
        set_echo(&mut p, 3, 3, 1500, 40);
        p
    }

    pub fn pcap() -> Files {
        let turning: Vec<Vec<u8>> = [18_000u16, 30_000, 6_000]
            .iter()
            .enumerate()
            .map(|(i, &s)| udp_frame(2368, &data_packet(s, 1000 + i as u32 * 1327)))
            .collect();
        let valid = capture(false, &turning);
        let one = capture(false, &turning[..1]);
        let mut huge = one.clone();
        huge[24 + 8..24 + 12].copy_from_slice(&0xFFFF_FFF0u32.to_le_bytes());
        let mut claims_4gb = one[..60].to_vec();
        claims_4gb[16..20].copy_from_slice(&u32::MAX.to_le_bytes());
        claims_4gb[24 + 8..24 + 12].copy_from_slice(&0xFFFF_FFF0u32.to_le_bytes());
        let mut snap_lie = one.clone();
        snap_lie[16..20].copy_from_slice(&100u32.to_le_bytes());
        let mut raw_ip = one.clone();
        raw_ip[20..24].copy_from_slice(&101u32.to_le_bytes());
        let mut nanos_big = capture(true, &turning[..2]);
        nanos_big[..4].copy_from_slice(&[0xA1, 0xB2, 0x3C, 0x4D]);
        let mut bad_flag = data_packet(0, 0);
        bad_flag[500] = 0;
        let mut bad_mode = data_packet(0, 0);
        bad_mode[1204] = 0x40;
        let mut vlan = udp_frame(2368, &data_packet(9000, 10));
        vlan.splice(12..12, [0x81, 0x00, 0x00, 0x05]);
        let mut fragment = udp_frame(2368, &data_packet(9000, 10));
        fragment[14 + 6] = 0x20;
        let others = capture(
            false,
            &[
                udp_frame(8308, &[0; 512]),
                udp_frame(2369, &data_packet(0, 0)),
                udp_frame(2368, &[1; 1000]),
                vlan,
                fragment,
                udp_frame(2368, &data_packet(0, 0))[..50].to_vec(),
                vec![0xAA; 10],
            ],
        );
        let mut files: Files = vec![
            ("empty", vec![]),
            ("junk", b"x,y,z\n1,2,3\nnot a capture at all\n".to_vec()),
            (
                "pcapng-magic",
                vec![
                    0x0A, 0x0D, 0x0D, 0x0A, 0x1C, 0, 0, 0, 0x4D, 0x3C, 0x2B, 0x1A,
                ],
            ),
            ("truncated-file-header", valid[..20].to_vec()),
            ("truncated-record-header", valid[..24 + 10].to_vec()),
            ("truncated-record-data", valid[..valid.len() - 300].to_vec()),
            ("huge-record-length", huge),
            ("snaplen-smaller-than-records", snap_lie),
            ("snaplen-and-record-claim-4gb", claims_4gb),
            ("link-type-raw-ip", raw_ip),
            ("valid-built-three-packets", valid),
            ("valid-big-endian-nanoseconds", nanos_big),
            (
                "bad-block-flag",
                capture(false, &[udp_frame(2368, &bad_flag)]),
            ),
            (
                "bad-return-mode",
                capture(false, &[udp_frame(2368, &bad_mode)]),
            ),
            (
                "valid-dual-return",
                capture(false, &[udp_frame(2368, &dual_packet())]),
            ),
            ("other-frames", others),
            (
                "last-mode-packet",
                capture(
                    false,
                    &[udp_frame(2368, &packet(azimuths(0, 40), MODE_LAST, 0))],
                ),
            ),
        ];
        // The first records of the real capture (a position packet among them), if it is here.
        if let Some((_, bytes)) = shared_capture() {
            let end = records(&bytes)[5].end;
            files.push(("valid-shared-first-records", bytes[..end].to_vec()));
        }
        files
    }

    pub fn vlp16_packet() -> Files {
        let good = data_packet(9000, 1234);
        let mut bad_flag = good.clone();
        bad_flag[300] = 0xDD;
        let mut bad_azimuth = good.clone();
        bad_azimuth[702..704].copy_from_slice(&36_000u16.to_le_bytes());
        let mut bad_mode = good.clone();
        bad_mode[1204] = 0x40;
        let mut dual_mismatch = dual_packet();
        dual_mismatch[102..104].copy_from_slice(&1u16.to_le_bytes());
        let mut files: Files = vec![
            ("empty", vec![]),
            ("junk", b"hello velodyne".to_vec()),
            ("one-byte-short", good[..1205].to_vec()),
            ("one-byte-long", [&good[..], &[0]].concat()),
            ("valid-strongest", good),
            ("valid-dual", dual_packet()),
            ("valid-wraps-inside", data_packet(34_000, 0)),
            ("bad-block-flag", bad_flag),
            ("azimuth-36000", bad_azimuth),
            ("bad-return-mode", bad_mode),
            (
                "timestamp-past-the-hour",
                packet(azimuths(0, 40), MODE_STRONGEST, 3_600_000_000),
            ),
            ("all-ff", vec![0xFF; 1206]),
            ("dual-azimuths-differ", dual_mismatch),
        ];
        if let Some((_, bytes)) = shared_capture() {
            let udp = frame(&bytes, &records(&bytes)[0]);
            files.push(("valid-shared-packet-0", udp[42..].to_vec()));
        }
        files
    }

    const HEADER: &str =
        "VERSION 0.7\nFIELDS x y z intensity\nSIZE 4 4 4 4\nTYPE F F F F\nCOUNT 1 1 1 1\n";

    fn pcd_ascii(points: &str, rows: &str) -> Vec<u8> {
        format!("{HEADER}WIDTH {points}\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS {points}\nDATA ascii\n{rows}")
            .into_bytes()
    }

    /// A file written by pcd-rs in `kind`, 20 points.
    fn pcd_written(kind: pcd_rs::DataKind) -> Vec<u8> {
        use pcd_rs::{Field, ValueKind};
        let schema = vec![
            ("x", ValueKind::F32, 1),
            ("y", ValueKind::F32, 1),
            ("z", ValueKind::F32, 1),
        ];
        let rows = (0..20)
            .map(|i| {
                let v = i as f32;
                vec![
                    Field::F32(vec![v]),
                    Field::F32(vec![-v]),
                    Field::F32(vec![0.5]),
                ]
            })
            .collect();
        crate::pcd_source::tests::pcd_file(kind, schema, rows)
    }

    /// The header's end in a written file (where binary data starts).
    fn data_at(bytes: &[u8]) -> usize {
        let at = bytes.windows(5).position(|w| w == b"DATA ").unwrap();
        at + bytes[at..].iter().position(|&b| b == b'\n').unwrap() + 1
    }

    pub fn pcd() -> Files {
        let binary = pcd_written(pcd_rs::DataKind::Binary);
        let compressed = pcd_written(pcd_rs::DataKind::BinaryCompressed);
        let at = data_at(&compressed);
        let mut lying = compressed.clone();
        lying[at + 4..at + 8].copy_from_slice(&100u32.to_le_bytes());
        let mut huge_compressed = compressed.clone();
        huge_compressed[at..at + 4].copy_from_slice(&u32::MAX.to_le_bytes());
        let no_points_line = String::from_utf8_lossy(&compressed[..at])
            .lines()
            .filter(|l| !l.starts_with("POINTS"))
            .map(|l| format!("{l}\n"))
            .collect::<String>();
        let mut no_points = no_points_line.into_bytes();
        no_points.extend_from_slice(&lying[at..]);
        vec![
            ("empty", vec![]),
            ("junk", b"not a pcd\n\x00\x01\x02".to_vec()),
            ("header-without-data-line", HEADER.as_bytes().to_vec()),
            (
                "valid-ascii",
                pcd_ascii("3", "1.5 2 -3 200\nnan nan nan 0\n-0.25 0 7 5\n"),
            ),
            ("valid-binary", binary.clone()),
            ("valid-binary-compressed", compressed.clone()),
            ("truncated-binary", binary[..binary.len() - 10].to_vec()),
            (
                "truncated-compressed",
                compressed[..compressed.len() - 10].to_vec(),
            ),
            ("compressed-lying-uncompressed-size", lying),
            ("compressed-huge-compressed-size", huge_compressed),
            ("compressed-without-points-line", no_points),
            ("huge-points-count", pcd_ascii("99999999999", "1 2 3 4\n")),
            ("short-row", pcd_ascii("2", "1 2 3 4\n1 2 3\n")),
            (
                "missing-z",
                pcd_ascii("1", "1 2 3 4\n")
                    .iter()
                    .map(|&b| if b == b'z' { b'q' } else { b })
                    .collect(),
            ),
            (
                "count-two",
                String::from_utf8(pcd_ascii("1", "1 2 3 4 5\n"))
                    .unwrap()
                    .replace("COUNT 1 1 1 1", "COUNT 1 1 1 2")
                    .into_bytes(),
            ),
            (
                "size-type-mismatch",
                String::from_utf8(pcd_ascii("1", "1 2 3 4\n"))
                    .unwrap()
                    .replace("SIZE 4 4 4 4", "SIZE 8 4 2 4")
                    .into_bytes(),
            ),
            (
                "width-height-disagree",
                String::from_utf8(pcd_ascii("2", "1 2 3 4\n5 6 7 8\n"))
                    .unwrap()
                    .replace("HEIGHT 1", "HEIGHT 7")
                    .into_bytes(),
            ),
        ]
    }

    fn floats(values: &[f32]) -> Vec<u8> {
        values.iter().flat_map(|v| v.to_le_bytes()).collect()
    }

    pub fn kitti_bin() -> Files {
        let many: Vec<f32> = (0..400).map(|i| (i as f32 * 0.37).sin() * 30.0).collect();
        vec![
            ("empty", vec![]),
            ("valid-one-point", floats(&[1.5, -2.0, 0.25, 0.5])),
            ("valid-hundred-points", floats(&many)),
            (
                "valid-extremes",
                floats(&[f32::MAX, f32::MIN, -0.0, f32::MIN_POSITIVE / 2.0]),
            ),
            ("seventeen-bytes", vec![0; 17]),
            ("fifteen-bytes", vec![0; 15]),
            ("nan-y", floats(&[1.0, f32::NAN, 3.0, 0.0])),
            (
                "infinite-reflectance",
                floats(&[1.0, 2.0, 3.0, f32::INFINITY]),
            ),
            (
                "junk-text",
                b"these are not floats at all, but 48 bytes long!".to_vec(),
            ),
        ]
    }
}
