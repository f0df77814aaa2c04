//! Writes the hand-made regression corpus of the `tlv_stream` fuzz target:
//! `cargo run -p node-ti-mmwave --example make_corpus` (from the repository root).
//! Each file starts with the target's chunk spec: a count byte, then that many sizes − 1.

use node_ti_mmwave::frames::{self, Packet, QObject};
use node_ti_mmwave::tlv::MAGIC;

fn sdk3(n: u32) -> Vec<u8> {
    frames::sdk3(n, &[[0.5, 2.0, -0.25, -1.5], [-1.0, 3.5, 0.75, 0.25]], &[215, 98]).bytes()
}

fn iwr1443(n: u32) -> Vec<u8> {
    let o = QObject { range_idx: 40, doppler_idx: -3, peak_val: 999, x: 256, y: -512, z: 64 };
    frames::iwr1443(n, 8, &[o, o]).bytes()
}

fn with(mut b: Vec<u8>, at: usize, word: u32) -> Vec<u8> {
    b[at..at + 4].copy_from_slice(&word.to_le_bytes());
    b
}

fn main() {
    let dir = runtime_sdk::testing::corpus::dir(env!("CARGO_MANIFEST_DIR"), "tlv_stream");
    std::fs::create_dir_all(&dir).unwrap();
    let junk = b"mmwDemo:/>Done\r\n\x02\x01\x04\xff".to_vec();
    let files: Vec<(&str, Vec<Vec<u8>>)> = vec![
        ("sdk3-one-frame", vec![vec![0], sdk3(1)]),
        ("sdk3-two-frames-in-odd-chunks", vec![vec![3, 0, 6, 30], sdk3(1), sdk3(2)]),
        ("iwr1443-one-frame", vec![vec![0], iwr1443(1)]),
        ("mixed-layouts", vec![vec![2, 15, 99], sdk3(1), iwr1443(2), sdk3(3)]),
        ("garbage-between-frames", vec![vec![1, 4], junk.clone(), sdk3(1), junk.clone(), sdk3(2), junk[..5].to_vec()]),
        ("cut-frame", vec![vec![0], sdk3(1)[..60].to_vec(), sdk3(2)]),
        ("cut-in-header", vec![vec![0], sdk3(1)[..20].to_vec(), iwr1443(2)]),
        ("huge-total-length", vec![vec![0], with(sdk3(1), 12, u32::MAX), sdk3(2)]),
        ("short-total-length", vec![vec![0], with(sdk3(1), 12, 12), sdk3(2)]),
        ("bad-tlv-length", vec![vec![0], with(sdk3(1), 44, 0x7fff_ffff), sdk3(2)]),
        ("many-tlvs-claimed", vec![vec![0], with(iwr1443(1), 32, 1_000_000), iwr1443(2)]),
        ("zero-tlvs", vec![vec![0], Packet { tlvs: vec![], ..frames::sdk3(1, &[], &[]) }.bytes()]),
        ("no-points", vec![vec![0], frames::sdk3(1, &[], &[]).bytes(), frames::iwr1443(2, 7, &[]).bytes()]),
        ("point-count-mismatch", vec![vec![0], with(sdk3(1), 28, 5), with(iwr1443(2), 28, 1)]),
        ("no-side-info", vec![vec![0], frames::sdk3(1, &[[0.0, 1.0, 0.0, 0.0]], &[]).bytes()]),
        ("non-finite-points", vec![vec![0], frames::sdk3(1, &[[f32::NAN, 1.0, 0.0, f32::INFINITY]], &[1]).bytes()]),
        ("bad-q-format", vec![vec![0], frames::iwr1443(1, 40, &[QObject::default()]).bytes(), iwr1443(2)]),
        ("partial-magic-at-end", vec![vec![0], sdk3(1), MAGIC[..5].to_vec()]),
        ("frame-numbers-wrap-and-restart", vec![vec![0], sdk3(u32::MAX), sdk3(0), sdk3(7), sdk3(3)]),
        ("byte-by-byte", vec![vec![1, 0], sdk3(1), iwr1443(2)]),
        ("only-garbage", vec![vec![0], (0..=255u8).cycle().take(700).collect()]),
        ("empty", vec![]),
    ];
    for (name, parts) in &files {
        std::fs::write(dir.join(name), parts.concat()).unwrap();
    }
    println!("wrote {} files to {}", files.len(), dir.display());
}
