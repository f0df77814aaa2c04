//! The real recordings in `../shared/data/radar-real` (outside the repository; see its
//! README) through their sources with the default config: every radar file must read
//! without a skipped row, block or frame, and with plausible power. Skipped, with a
//! message, where the folder is missing.

use crate::config::{RostopicSourceConfig, TiCsvConfig};
use crate::rostopic::{RostopicOptions, RostopicReader};
use crate::ti_csv::{TiCsvOptions, TiCsvReader};
use runtime_sdk::schemas::PointCloud;
use std::fs::File;
use std::io::BufReader;
use std::path::{Path, PathBuf};

fn data_dir() -> Option<PathBuf> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../../shared/data/radar-real");
    let missing = "is missing (the real recordings live outside the repository)";
    runtime_sdk::testing::shared_data::present_or_skip(dir, Path::is_dir, missing)
}

/// Every file under `dir`, sorted.
fn files(dir: &Path) -> Vec<PathBuf> {
    let mut out = Vec::new();
    for entry in std::fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        if path.is_dir() {
            out.extend(files(&path));
        } else {
            out.push(path);
        }
    }
    out.sort();
    out
}

/// Frames, points, points per frame (min, max) and the stamps' mean period in ms.
fn describe(frames: &[PointCloud]) -> String {
    let points: usize = frames.iter().map(|f| f.points.len()).sum();
    let min = frames.iter().map(|f| f.points.len()).min().unwrap_or(0);
    let max = frames.iter().map(|f| f.points.len()).max().unwrap_or(0);
    format!(
        "{} frames, {points} points, {:.1} points/frame ({min}–{max})",
        frames.len(),
        points as f64 / frames.len().max(1) as f64
    )
}

fn assert_clean(frames: &[PointCloud], warnings: &[String], name: &str) {
    assert!(!frames.is_empty(), "{name}: no frames");
    assert!(frames.windows(2).all(|w| w[0].header.seq < w[1].header.seq), "{name}: seq must rise");
    let finite = |c: &PointCloud| c.points.iter().all(|p| [p.x, p.y, p.z, p.v, p.power].iter().all(|v| v.is_finite()));
    assert!(frames.iter().all(finite), "{name}: a point is not finite");
    assert!(!warnings.iter().any(|w| w.contains("power values")), "{name}: {warnings:?}");
}

fn read_ti(path: &Path) -> (Vec<PointCloud>, TiCsvReader<BufReader<File>>) {
    let config: TiCsvConfig = serde_json::from_value(serde_json::json!({ "path": path })).unwrap();
    config.check().unwrap();
    let options = TiCsvOptions::from_config(&config).unwrap();
    let name = path.file_name().unwrap().to_string_lossy().to_string();
    let mut reader = TiCsvReader::new(BufReader::new(File::open(path).unwrap()), name, options).unwrap();
    let mut frames = Vec::new();
    while let Some(frame) = reader.next_frame().unwrap() {
        frames.push(frame);
    }
    (frames, reader)
}

fn read_rostopic(path: &Path) -> (Vec<PointCloud>, RostopicReader<BufReader<File>>) {
    let config: RostopicSourceConfig = serde_json::from_value(serde_json::json!({ "path": path })).unwrap();
    config.check().unwrap();
    let name = path.file_name().unwrap().to_string_lossy().to_string();
    let options = RostopicOptions::from_config(&config);
    let mut reader = RostopicReader::new(BufReader::new(File::open(path).unwrap()), name, options);
    let mut frames = Vec::new();
    while let Some(frame) = reader.next_frame().unwrap() {
        frames.push(frame);
    }
    (frames, reader)
}

#[test]
fn every_real_recording_reads_through_its_source_cleanly() {
    let Some(dir) = data_dir() else { return };
    let mut read = 0;
    for path in files(&dir) {
        let file = path.file_name().unwrap().to_string_lossy().to_string();
        if file.ends_with(".csv") && file.contains("radar") {
            // MARS: the TI demo visualizer's export.
            let (frames, r) = read_ti(&path);
            eprintln!("{}: {}\n  {}", path.display(), describe(&frames), r.summary());
            r.warnings.shown().iter().for_each(|w| eprintln!("  warning: {w}"));
            assert_clean(&frames, r.warnings.shown(), &file);
            assert_eq!((r.skipped_rows.total(), r.skipped_frames), (0, 0), "{}", r.summary());
            // `Abs Time` is printed with 5 digits: stamps come from period_ms, said once.
            let coarse: Vec<_> = r.warnings.shown().iter().filter(|w| w.contains("resolution")).collect();
            assert_eq!(coarse.len(), 1, "{:?}", r.warnings.shown());
            assert!(coarse[0].contains("`Abs Time` has 10^5 s resolution (printed as 1.617"), "{}", coarse[0]);
            if file == "subject1_radar_data_test.csv" {
                // The data README's counts.
                assert_eq!(frames.len(), 2362);
                assert_eq!(frames.iter().map(|f| f.points.len()).sum::<usize>(), 79_274);
            }
            read += 1;
        } else if file.ends_with(".txt") {
            // RadHAR: rostopic echo of ti_mmwave_rospkg's point topic.
            let (frames, r) = read_rostopic(&path);
            eprintln!("{}: {}\n  {}", path.display(), describe(&frames), r.summary());
            assert_clean(&frames, r.warnings.shown(), &file);
            assert!(r.warnings.shown().is_empty(), "{:?}", r.warnings.shown());
            assert_eq!((r.skipped_blocks.total(), r.skipped_frames.total()), (0, 0), "{}", r.summary());
            // About 600 frames, 20 s at 30 fps (the data README).
            assert!((580..=620).contains(&frames.len()), "{}", frames.len());
            let period_ms = r.mean_period_ns().unwrap() / 1e6;
            assert!((31.0..36.0).contains(&period_ms), "mean period {period_ms} ms");
            read += 1;
        } else if file.contains("kinect") || file == "LICENSE" || file == "SOURCE_COMMIT" {
            eprintln!("{}: not radar data (skeletons, licence, provenance); no source reads it", path.display());
        } else {
            panic!("{}: no source is known for this file; add it to this test", path.display());
        }
    }
    assert!(read >= 5, "only {read} radar files found in {}", dir.display());
}

#[test]
fn a_mars_point_lands_where_the_sensor_block_puts_it() {
    let Some(dir) = data_dir() else { return };
    let path = dir.join("mars/subject1_radar_data_test.csv");
    // First row: 925,30,0.35742,1.8652,0.12695,0,6,1.6171e+09.
    let (frames, _) = read_ti(&path);
    let p = frames[0].points[0];
    assert_eq!((p.x, p.y, p.z), (0.35742, 1.8652, 0.12695));
    assert!((p.power - 10.0 * 6f32.log10()).abs() < 1e-5, "linear 6 is 7.8 dB, got {}", p.power);
}

/// nodes/radar-files/README.md ("How well the MARS skeletons fit the radar") and the
/// top README's real-data section rest on these: the data set's skeletons sit 14–22 cm
/// off the radar's points, to −x, on both subjects.
#[test]
fn the_mars_skeletons_sit_to_minus_x_of_the_radar_points() {
    use crate::skeleton_fit::{Model, load, register};
    let Some(dir) = data_dir() else { return };
    for (subject, x, horizontal) in [(1, -0.210, 0.217), (3, -0.139, 0.147)] {
        let file = |kind: &str| dir.join(format!("mars/subject{subject}_{kind}_data_test.csv")).display().to_string();
        let frames = load(&file("radar"), &file("kinect"), &Model::default()).unwrap();
        let shift = register(&frames, Model::default().cap).shift;
        let found = shift[0].hypot(shift[1]);
        assert!(
            (shift[0] - x).abs() < 0.005 && (found - horizontal).abs() < 0.005,
            "subject {subject}: shift {shift:?} (horizontal {found:.3} m), README says x {x}, horizontal {horizontal}"
        );
    }
}
