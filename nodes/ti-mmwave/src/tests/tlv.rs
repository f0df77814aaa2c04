//! The decoder on frames built byte for byte: both layouts, then garbage, cut frames and
//! corrupted lengths, with the counts of what was dropped.

use crate::frames::{self, Packet, QObject};
use crate::tlv::*;

fn decode_all(bytes: &[u8], opts: DecoderOptions) -> (Vec<Frame>, Stats) {
    let mut d = Decoder::new(opts);
    d.push(bytes);
    let mut out = Vec::new();
    while let Some(f) = d.next_frame() {
        out.push(f);
    }
    d.finish();
    while let Some(f) = d.next_frame() {
        out.push(f);
    }
    assert_eq!(d.pending(), 0);
    assert_eq!(d.stats().accounted(), d.stats().bytes, "every byte accounted for: {:?}", d.stats());
    (out, d.stats().clone())
}

fn decode(bytes: &[u8]) -> (Vec<Frame>, Stats) {
    decode_all(bytes, DecoderOptions::default())
}

fn sdk3_frame(n: u32) -> Vec<u8> {
    frames::sdk3(n, &[[0.5, 2.0, -0.25, -1.5], [-1.0, 3.5, 0.75, 0.25]], &[215, 98]).bytes()
}

fn iwr1443_frame(n: u32) -> Vec<u8> {
    let o = QObject { range_idx: 40, doppler_idx: -3, peak_val: 999, x: 256, y: -512, z: 64 };
    frames::iwr1443(n, 8, &[o, QObject { doppler_idx: 2, peak_val: 0, y: 1000, ..o }]).bytes()
}

#[test]
fn decodes_an_sdk3_frame_with_snr_side_info() {
    let bytes = sdk3_frame(7);
    assert_eq!(bytes.len() % 32, 0, "padded to 32 bytes");
    let (frames, stats) = decode(&bytes);
    assert_eq!(frames.len(), 1);
    let f = &frames[0];
    assert_eq!((f.frame_number, f.sub_frame, f.format, f.num_detected), (7, Some(0), PointFormat::Float, 2));
    assert_eq!((f.version, f.platform), (frames::SDK3_VERSION, frames::PLATFORM_XWR68XX));
    let p = f.points[0];
    assert_eq!((p.x, p.y, p.z, p.v), (0.5, 2.0, -0.25, -1.5));
    assert!((p.power - 21.5).abs() < 1e-5 && (f.points[1].power - 9.8).abs() < 1e-5, "SNR in dB: {:?}", f.points);
    assert!(!f.missing_side_info);
    assert_eq!((stats.frames, stats.points, stats.dropped_frames(), stats.garbage_bytes), (1, 2, 0, 0));
}

#[test]
fn decodes_an_iwr1443_frame_in_q_format_behind_a_36_byte_header() {
    let bytes = iwr1443_frame(3);
    let opts = DecoderOptions { doppler_resolution: Some(0.125), ..Default::default() };
    let (frames, _) = decode_all(&bytes, opts);
    let f = &frames[0];
    assert_eq!((f.frame_number, f.sub_frame, f.format), (3, None, PointFormat::QFormat));
    let p = f.points[0];
    // Q8: 256 → 1 m, −512 → −2 m, 64 → 0.25 m; doppler bin −3 × 0.125 m/s.
    assert_eq!((p.x, p.y, p.z, p.v), (1.0, -2.0, 0.25, -0.375));
    assert!((p.power - 30.0).abs() < 1e-4, "10·log10(999 + 1) = 30 dB, got {}", p.power);
    assert_eq!(f.points[1].power, 0.0);
    assert!(!f.missing_doppler);
    let (frames, _) = decode(&bytes);
    assert!(frames[0].missing_doppler && frames[0].points[0].v == 0.0, "no resolution: doppler 0, flagged");
}

#[test]
fn auto_layout_follows_the_version_word_and_forced_layouts_override_it() {
    let both = [sdk3_frame(1), iwr1443_frame(2)].concat();
    let (frames, stats) = decode(&both);
    assert_eq!(frames.iter().map(|f| f.format).collect::<Vec<_>>(), [PointFormat::Float, PointFormat::QFormat]);
    assert_eq!(stats.dropped_frames(), 0);
    // Forced SDK 3 on IWR1443 bytes: the TLVs no longer line up and the frame is dropped.
    let (frames, stats) = decode_all(&iwr1443_frame(2), DecoderOptions { layout: Layout::Sdk3, ..Default::default() });
    assert!(frames.is_empty());
    assert_eq!(stats.dropped_frames(), 1, "{stats:?}");
    // An xWR16xx SDK 2.x frame: Q format behind the 40-byte header.
    let mut p = frames::iwr1443(5, 7, &[QObject { y: 128, ..Default::default() }]);
    (p.platform, p.version, p.sub_frame) = (0xA1642, 0x0201_0004, Some(0));
    let (frames, _) = decode(&p.bytes());
    assert_eq!((frames[0].format, frames[0].sub_frame, frames[0].points[0].y), (PointFormat::QFormat, Some(0), 1.0));
}

#[test]
fn garbage_between_frames_is_skipped_and_counted() {
    let junk = b"mmwDemo:/>Done\r\n\x02\x01\x04\xff";
    let bytes = [&junk[..], &sdk3_frame(1), &junk[..5], &sdk3_frame(2), &[0x02, 0x01]].concat();
    let (frames, stats) = decode(&bytes);
    assert_eq!(frames.len(), 2);
    assert_eq!(stats.garbage_bytes, (junk.len() + 5 + 2) as u64);
    assert_eq!(stats.garbage_runs, 3);
    assert_eq!(stats.dropped_frames(), 0);
}

#[test]
fn a_frame_cut_in_the_middle_is_dropped_at_the_next_magic_word() {
    let whole = sdk3_frame(1);
    let cut = &whole[..whole.len() / 2];
    let tiny = &whole[..20]; // cut inside the header
    let bytes = [cut, &sdk3_frame(2), tiny, &sdk3_frame(3)].concat();
    let (frames, stats) = decode(&bytes);
    assert_eq!(frames.iter().map(|f| f.frame_number).collect::<Vec<_>>(), [2, 3]);
    assert_eq!(stats.dropped.get(&Reason::Cut), Some(&(2, (cut.len() + tiny.len()) as u64)));
    assert_eq!(stats.garbage_bytes, 0);
    // A frame cut by the end of the stream.
    let (frames, stats) = decode(&[&sdk3_frame(4)[..], cut].concat());
    assert_eq!(frames.len(), 1);
    assert_eq!(stats.dropped.get(&Reason::Incomplete), Some(&(1, cut.len() as u64)));
}

#[test]
fn corrupted_lengths_drop_only_their_frame() {
    let set_total = |mut b: Vec<u8>, total: u32| {
        b[12..16].copy_from_slice(&total.to_le_bytes());
        b
    };
    let huge = set_total(sdk3_frame(1), u32::MAX);
    let short = set_total(sdk3_frame(2), 20);
    let mut bad_tlv = sdk3_frame(3);
    bad_tlv[44..48].copy_from_slice(&100_000u32.to_le_bytes()); // first TLV's length
    let mut many_tlvs = sdk3_frame(4);
    many_tlvs[32..36].copy_from_slice(&1_000_000u32.to_le_bytes());
    let mut count = sdk3_frame(5);
    count[28..32].copy_from_slice(&3u32.to_le_bytes()); // numDetectedObj 3, 2 points sent
    let bytes = [huge, short, bad_tlv, many_tlvs, count, sdk3_frame(6)].concat();
    let (frames, stats) = decode(&bytes);
    assert_eq!(frames.iter().map(|f| f.frame_number).collect::<Vec<_>>(), [6]);
    assert_eq!(stats.dropped.get(&Reason::BadLength).map(|d| d.0), Some(2), "{stats:?}");
    assert_eq!(stats.dropped.get(&Reason::BadTlv).map(|d| d.0), Some(2), "{stats:?}");
    assert_eq!(stats.dropped.get(&Reason::PointCount).map(|d| d.0), Some(1), "{stats:?}");
    assert!(stats.summary().contains("dropped 5 frames"), "{}", stats.summary());
}

#[test]
fn a_huge_claimed_length_never_buffers_more_than_max_frame_bytes() {
    let opts = DecoderOptions { max_frame_bytes: 4096, ..Default::default() };
    let mut d = Decoder::new(opts);
    let mut claim = sdk3_frame(1);
    claim[12..16].copy_from_slice(&4000u32.to_le_bytes()); // plausible, then never delivered
    d.push(&claim[..36]);
    for _ in 0..1000 {
        d.push(&[0xff; 997]); // the TLV headers it lands on claim 4 GiB
        while d.next_frame().is_some() {}
        assert!(d.pending() <= 4096, "pending {}", d.pending());
    }
    d.push(&sdk3_frame(2));
    let frame = d.next_frame().expect("the next real frame decodes");
    assert_eq!(frame.frame_number, 2);
    assert_eq!(d.stats().dropped.get(&Reason::BadTlv).map(|d| d.0), Some(1));
}

#[test]
fn every_chunking_decodes_the_same_frames() {
    let bytes =
        [&b"\x02\x01\x04junk"[..], &sdk3_frame(1), &sdk3_frame(2)[..50], &iwr1443_frame(3), &sdk3_frame(4)].concat();
    let (whole, stats) = decode(&bytes);
    assert_eq!(whole.len(), 3);
    for chunk in [1, 2, 7, 8, 9, 31, 64, 1000] {
        let mut d = Decoder::new(DecoderOptions::default());
        let mut got = Vec::new();
        for c in bytes.chunks(chunk) {
            d.push(c);
            got.extend(std::iter::from_fn(|| d.next_frame()));
        }
        d.finish();
        got.extend(std::iter::from_fn(|| d.next_frame()));
        assert_eq!(got, whole, "chunks of {chunk}");
        assert_eq!(d.stats(), &stats, "chunks of {chunk}");
    }
}

#[test]
fn frames_without_points_zero_tlvs_and_no_side_info_are_still_frames() {
    let empty = frames::sdk3(1, &[], &[]);
    let zero_tlvs = Packet { tlvs: vec![], ..frames::sdk3(2, &[], &[]) };
    let no_side = frames::sdk3(3, &[[0.0, 1.0, 0.0, 0.0]], &[]);
    let bytes = [empty.bytes(), zero_tlvs.bytes(), no_side.bytes()].concat();
    let (frames, stats) = decode(&bytes);
    assert_eq!(frames.iter().map(|f| f.points.len()).collect::<Vec<_>>(), [0, 0, 1]);
    assert!(frames[2].missing_side_info && !frames[0].missing_side_info);
    assert_eq!(stats.dropped_frames(), 0);
}

#[test]
fn frame_number_gaps_and_restarts_are_counted() {
    let bytes = [sdk3_frame(10), sdk3_frame(11), sdk3_frame(11), sdk3_frame(15), sdk3_frame(0)].concat();
    let (frames, stats) = decode(&bytes);
    assert_eq!(frames.len(), 5);
    assert_eq!((stats.skipped_numbers, stats.restarts), (3, 1));
    let summary = stats.summary();
    assert!(summary.contains("3 frame numbers never arrived") && summary.contains("restarted 1 times"), "{summary}");
}

#[test]
fn non_finite_points_are_left_out_and_counted_and_bad_q_formats_dropped() {
    let p =
        frames::sdk3(1, &[[f32::NAN, 1.0, 0.0, 0.0], [0.0, 1.0, 0.0, f32::INFINITY], [0.0, 2.0, 0.0, 0.0]], &[1, 2, 3]);
    let (frames, stats) = decode(&p.bytes());
    assert_eq!(frames[0].points.len(), 1);
    assert_eq!(stats.non_finite_points, 2);
    let q = frames::iwr1443(1, 40, &[QObject::default()]);
    let (frames, stats) = decode(&q.bytes());
    assert!(frames.is_empty());
    assert_eq!(stats.dropped.get(&Reason::QFormat).map(|d| d.0), Some(1));
}
