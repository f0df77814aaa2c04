//! Where a radar recording's Kinect skeleton sits relative to the radar's own points.
//!
//! `kinect-truth` takes the MARS skeletons as they are (the data set says they are already
//! in the radar's frame). This measures that claim without any of our pipeline: it moves
//! the whole skeleton (bones as capsules: by default 0.15 m radius along the spine, 0.06 m
//! for limbs, neck and head) by the one translation that brings it closest to the radar
//! points near the person (within 1 m of the torso, horizontally), by iterated closest
//! points with distances capped (0.3 m) so that clutter does not pull. It prints that translation for
//! the whole recording and for each tenth (MARS records its ten movements in order).
//! `--spine R --limb R --cap D` change the body model, to see how much the answer
//! depends on it.
//!
//! ```text
//! cargo run --release -p node-radar-files --example kinect_registration -- \
//!     ../shared/data/radar-real/mars/subject1_radar_data_test.csv \
//!     ../shared/data/radar-real/mars/subject1_kinect_data_test.csv [--spine 0.15] [--limb 0.06] [--cap 0.3]
//! ```

use node_radar_files::kinect::{KinectReader, TORSO};
use node_radar_files::ti_csv::{TiCsvOptions, TiCsvReader};
use std::fs::File;
use std::io::BufReader;
use std::process::ExitCode;

/// Kinect v2 joint names, as the MARS header spells them.
const JOINTS: [&str; 25] = [
    "SpineBase",
    "SpineMid",
    "Neck",
    "Head",
    "ShoulderLeft",
    "ElbowLeft",
    "WristLeft",
    "HandLeft",
    "ShoulderRight",
    "ElbowRight",
    "WristRight",
    "HandRight",
    "HipLeft",
    "KneeLeft",
    "AnkleLeft",
    "FootLeft",
    "HipRight",
    "KneeRight",
    "AnkleRight",
    "FootRight",
    "SpineShoulder",
    "HandTipLeft",
    "ThumbLeft",
    "HandTipRight",
    "ThumbRight",
];
const SPINE: [(&str, &str); 2] = [("SpineBase", "SpineMid"), ("SpineMid", "SpineShoulder")];
const LIMBS: [(&str, &str); 20] = [
    ("SpineShoulder", "Neck"),
    ("Neck", "Head"),
    ("SpineShoulder", "ShoulderLeft"),
    ("ShoulderLeft", "ElbowLeft"),
    ("ElbowLeft", "WristLeft"),
    ("WristLeft", "HandLeft"),
    ("HandLeft", "HandTipLeft"),
    ("SpineBase", "HipLeft"),
    ("HipLeft", "KneeLeft"),
    ("KneeLeft", "AnkleLeft"),
    ("AnkleLeft", "FootLeft"),
    ("SpineShoulder", "ShoulderRight"),
    ("ShoulderRight", "ElbowRight"),
    ("ElbowRight", "WristRight"),
    ("WristRight", "HandRight"),
    ("HandRight", "HandTipRight"),
    ("SpineBase", "HipRight"),
    ("HipRight", "KneeRight"),
    ("KneeRight", "AnkleRight"),
    ("AnkleRight", "FootRight"),
];
const NEAR_TORSO: f64 = 1.0;

/// The body model: capsule radii, and the distance beyond which a point counts as that far
/// (so that clutter does not pull).
struct Model {
    spine: f64,
    limb: f64,
    cap: f64,
}

type V3 = [f64; 3];

struct Frame {
    /// (start, end, radius) per bone.
    bones: Vec<(V3, V3, f64)>,
    points: Vec<V3>,
}

const USAGE: &str = "usage: kinect_registration <radar.csv> <kinect.csv> [--spine 0.15] [--limb 0.06] [--cap 0.3]";

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let (files, model) = match parse_args(&args) {
        Ok(parsed) => parsed,
        Err(e) => {
            eprintln!("kinect_registration: {e}\n{USAGE}");
            return ExitCode::from(2);
        }
    };
    match load(&files[0], &files[1], &model) {
        Ok(frames) => {
            report(&frames, &model);
            ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("kinect_registration: {e}");
            ExitCode::FAILURE
        }
    }
}

fn parse_args(args: &[String]) -> Result<([String; 2], Model), String> {
    let mut model = Model { spine: 0.15, limb: 0.06, cap: 0.3 };
    let mut files = Vec::new();
    let mut rest = args.iter();
    while let Some(arg) = rest.next() {
        let slot = match arg.as_str() {
            "--spine" => &mut model.spine,
            "--limb" => &mut model.limb,
            "--cap" => &mut model.cap,
            flag if flag.starts_with("--") => return Err(format!("unknown option {flag}")),
            file => {
                files.push(file.to_string());
                continue;
            }
        };
        let value = rest.next().ok_or_else(|| format!("{arg} needs a value in metres"))?;
        *slot = value
            .parse::<f64>()
            .ok()
            .filter(|v| v.is_finite() && *v >= 0.0 && *v <= 2.0)
            .ok_or_else(|| format!("{arg} {value}: expected metres within 0..=2"))?;
    }
    if model.cap <= 0.0 {
        return Err("--cap must be > 0".into());
    }
    let [radar, kinect]: [String; 2] =
        files.try_into().map_err(|f: Vec<String>| format!("expected two files, got {}", f.len()))?;
    Ok(([radar, kinect], model))
}

fn load(radar_path: &str, kinect_path: &str, model: &Model) -> Result<Vec<Frame>, String> {
    let open = |p: &str| File::open(p).map(BufReader::new).map_err(|e| format!("{p}: cannot open: {e}"));
    let mut radar = TiCsvReader::new(open(radar_path)?, radar_path, TiCsvOptions::default())?;
    let names: Vec<String> = JOINTS.iter().map(|j| j.to_string()).collect();
    let mut kinect = KinectReader::new(open(kinect_path)?, kinect_path, &names)?;
    let index = |name: &str| JOINTS.iter().position(|j| *j == name).expect("a joint of JOINTS");
    let bone_ends: Vec<(usize, usize, f64)> = SPINE
        .iter()
        .map(|&(a, b)| (index(a), index(b), model.spine))
        .chain(LIMBS.iter().map(|&(a, b)| (index(a), index(b), model.limb)))
        .collect();
    let torso: Vec<usize> = TORSO.iter().map(|j| index(j)).collect();
    let mut frames = Vec::new();
    while let Some(cloud) = radar.next_frame().map_err(|e| format!("{radar_path}: {e}"))? {
        let row = kinect.next_joints().map_err(|e| format!("{kinect_path}: {e}"))?;
        let Some(row) = row else {
            return Err(format!("{kinect_path} has fewer rows than {radar_path} has frames"));
        };
        // A bad row (warned by the reader) leaves its frame out.
        let Some(joints) = row else { continue };
        let joints: Vec<V3> = joints.iter().map(|j| j.map(f64::from)).collect();
        let centre = torso.iter().fold([0.0; 3], |s, &i| add(s, scale(joints[i], 1.0 / torso.len() as f64)));
        let points = cloud
            .points
            .iter()
            .map(|p| [f64::from(p.x), f64::from(p.y), f64::from(p.z)])
            .filter(|p| (p[0] - centre[0]).hypot(p[1] - centre[1]) < NEAR_TORSO)
            .collect();
        let bones = bone_ends.iter().map(|&(a, b, r)| (joints[a], joints[b], r)).collect();
        frames.push(Frame { bones, points });
    }
    if frames.is_empty() {
        return Err(format!("{radar_path}: no frame with a skeleton"));
    }
    Ok(frames)
}

fn report(frames: &[Frame], model: &Model) {
    let points: usize = frames.iter().map(|f| f.points.len()).sum();
    println!("{} frames, {points} radar points within {NEAR_TORSO} m of the torso", frames.len());
    let cap = model.cap;
    let (shift, before, after) = register(frames, cap);
    println!(
        "all frames: the skeleton fits the points best moved by x {:+.3}, y {:+.3}, z {:+.3} m \
         (horizontal {:.1} cm); mean point-to-body distance (capped at {cap} m) {:.1} -> {:.1} cm",
        shift[0],
        shift[1],
        shift[2],
        100.0 * shift[0].hypot(shift[1]),
        100.0 * before,
        100.0 * after
    );
    for part in 0..10 {
        let range = part * frames.len() / 10..(part + 1) * frames.len() / 10;
        let (shift, before, after) = register(&frames[range.clone()], cap);
        println!(
            "tenth {:>2} (frames {:>4}..{:>4}): x {:+.3}, y {:+.3}, z {:+.3} m; distance {:.1} -> {:.1} cm",
            part + 1,
            range.start,
            range.end,
            shift[0],
            shift[1],
            shift[2],
            100.0 * before,
            100.0 * after
        );
    }
}

/// The translation of the skeleton that minimises the capped point-to-body distance, and
/// that mean distance before and after.
fn register(frames: &[Frame], cap: f64) -> (V3, f64, f64) {
    let mut shift = [0.0; 3];
    let before = mean_distance(frames, shift, cap).0;
    for _ in 0..100 {
        let step = mean_distance(frames, shift, cap).1;
        shift = add(shift, step);
        if norm(step) < 1e-5 {
            break;
        }
    }
    (shift, before, mean_distance(frames, shift, cap).0)
}

/// The capped mean distance from the points to the shifted body, and the mean vector from
/// the body's surface to the points that lie within the cap (the next ICP step).
fn mean_distance(frames: &[Frame], shift: V3, cap: f64) -> (f64, V3) {
    let (mut sum, mut n, mut step, mut inliers) = (0.0, 0usize, [0.0; 3], 0usize);
    for frame in frames {
        for &p in &frame.points {
            let (d, towards) = frame
                .bones
                .iter()
                .map(|&(a, b, r)| surface_offset(p, add(a, shift), add(b, shift), r))
                .min_by(|x, y| x.0.total_cmp(&y.0))
                .expect("a skeleton has bones");
            sum += d.min(cap);
            n += 1;
            if d < cap {
                step = add(step, towards);
                inliers += 1;
            }
        }
    }
    (sum / n.max(1) as f64, scale(step, 1.0 / inliers.max(1) as f64))
}

/// A point's distance outside the capsule a–b of radius r (0 inside), and the vector from
/// the capsule's surface to the point.
fn surface_offset(p: V3, a: V3, b: V3, r: f64) -> (f64, V3) {
    let ab = sub(b, a);
    let t = (dot(sub(p, a), ab) / dot(ab, ab).max(1e-12)).clamp(0.0, 1.0);
    let to_point = sub(p, add(a, scale(ab, t)));
    let len = norm(to_point);
    let d = (len - r).max(0.0);
    (d, scale(to_point, if len > 0.0 { d / len } else { 0.0 }))
}

fn add(a: V3, b: V3) -> V3 {
    [a[0] + b[0], a[1] + b[1], a[2] + b[2]]
}
fn sub(a: V3, b: V3) -> V3 {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}
fn scale(a: V3, s: f64) -> V3 {
    a.map(|v| v * s)
}
fn dot(a: V3, b: V3) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}
fn norm(a: V3) -> f64 {
    dot(a, a).sqrt()
}
