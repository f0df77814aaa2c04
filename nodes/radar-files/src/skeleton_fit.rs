//! Where a radar recording's Kinect skeleton sits relative to the radar's own points,
//! measured without any pipeline stage.
//!
//! `kinect-truth` takes the MARS skeletons as they are (the data set says they are already
//! in the radar's frame). [`register`] tests that claim: it finds the one translation of
//! the whole skeleton (bones as capsules) that brings it closest to the radar points near
//! the person (within 1 m of the torso, horizontally), by iterated closest points with
//! distances capped so that clutter does not pull. `examples/kinect_registration.rs` prints
//! it per recording and per movement; nodes/radar-files/README.md has the figures.

use crate::kinect::{KinectReader, TORSO};
use crate::ti_csv::{TiCsvOptions, TiCsvReader};
use std::fs::File;
use std::io::BufReader;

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
/// Radar points this far (x-y) from the torso are left out: not the person.
pub const NEAR_TORSO: f64 = 1.0;

/// The body model: capsule radii, and the distance beyond which a point counts as that far
/// (so that clutter does not pull).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Model {
    pub spine: f64,
    pub limb: f64,
    pub cap: f64,
}

impl Default for Model {
    fn default() -> Self {
        Model { spine: 0.15, limb: 0.06, cap: 0.3 }
    }
}

pub type V3 = nalgebra::Vector3<f64>;

/// One radar frame with its skeleton.
#[derive(Clone, Debug, PartialEq)]
pub struct Frame {
    /// (start, end, radius) per bone.
    pub bones: Vec<(V3, V3, f64)>,
    /// The radar points near the person.
    pub points: Vec<V3>,
}

/// What [`register`] found.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Fit {
    /// The skeleton's best translation, m.
    pub shift: V3,
    /// Mean capped point-to-body distance before and after the shift, m.
    pub before: f64,
    pub after: f64,
}

/// A MARS recording's frames and skeletons (row i of the Kinect file is frame i), each
/// frame's points within 1 m of its torso. Errors name the file.
pub fn load(radar_path: &str, kinect_path: &str, model: &Model) -> Result<Vec<Frame>, String> {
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
        let joints: Vec<V3> = joints.into_iter().map(V3::from).collect();
        let centre = torso.iter().map(|&i| joints[i]).sum::<V3>() / torso.len() as f64;
        let points = cloud
            .points
            .iter()
            .map(|p| V3::new(f64::from(p.x), f64::from(p.y), f64::from(p.z)))
            .filter(|p| (p.x - centre.x).hypot(p.y - centre.y) < NEAR_TORSO)
            .collect();
        let bones = bone_ends.iter().map(|&(a, b, r)| (joints[a], joints[b], r)).collect();
        frames.push(Frame { bones, points });
    }
    if frames.is_empty() {
        return Err(format!("{radar_path}: no frame with a skeleton"));
    }
    Ok(frames)
}

/// The translation of the skeleton that minimises the capped point-to-body distance, and
/// that mean distance before and after.
pub fn register(frames: &[Frame], cap: f64) -> Fit {
    let mut shift = V3::zeros();
    // One pass over the points per shift: its distance and the step to the next shift.
    let (before, mut step) = mean_distance(frames, shift, cap);
    let mut after = before;
    for _ in 0..100 {
        shift += step;
        let (distance, next) = mean_distance(frames, shift, cap);
        after = distance;
        if step.norm() < 1e-5 {
            break;
        }
        step = next;
    }
    Fit { shift, before, after }
}

/// The capped mean distance from the points to the shifted body, and the mean vector from
/// the body's surface to the points that lie within the cap (the next ICP step).
fn mean_distance(frames: &[Frame], shift: V3, cap: f64) -> (f64, V3) {
    let (mut sum, mut n, mut step, mut inliers) = (0.0, 0usize, V3::zeros(), 0usize);
    for frame in frames {
        for &p in &frame.points {
            let (d, towards) = frame
                .bones
                .iter()
                .map(|&(a, b, r)| surface_offset(p, a + shift, b + shift, r))
                .min_by(|x, y| x.0.total_cmp(&y.0))
                .expect("a skeleton has bones");
            sum += d.min(cap);
            n += 1;
            if d < cap {
                step += towards;
                inliers += 1;
            }
        }
    }
    (sum / n.max(1) as f64, step / inliers.max(1) as f64)
}

/// A point's distance outside the capsule a–b of radius r (0 inside), and the vector from
/// the capsule's surface to the point.
fn surface_offset(p: V3, a: V3, b: V3, r: f64) -> (f64, V3) {
    let ab = b - a;
    let t = ((p - a).dot(&ab) / ab.norm_squared().max(1e-12)).clamp(0.0, 1.0);
    let to_point = p - (a + ab * t);
    let len = to_point.norm();
    let d = (len - r).max(0.0);
    (d, to_point * if len > 0.0 { d / len } else { 0.0 })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A standing stick body: a spine capsule and one arm held out, with points on their
    /// surfaces moved by `by`.
    fn body_seen_moved_by(by: V3) -> Frame {
        let spine = (V3::new(0.0, 2.0, 0.8), V3::new(0.0, 2.0, 1.4), 0.15);
        let arm = (V3::new(0.0, 2.0, 1.4), V3::new(0.6, 2.0, 1.4), 0.06);
        let mut points = Vec::new();
        for i in 0..=20 {
            let t = f64::from(i) / 20.0;
            for k in 0..8 {
                let a = std::f64::consts::TAU * f64::from(k) / 8.0;
                let on_spine = V3::new(0.15 * a.cos(), 2.0 + 0.15 * a.sin(), 0.8 + 0.6 * t);
                let on_arm = V3::new(0.6 * t, 2.0 + 0.06 * a.cos(), 1.4 + 0.06 * a.sin());
                points.push(on_spine + by);
                points.push(on_arm + by);
            }
        }
        Frame { bones: vec![spine, arm], points }
    }

    #[test]
    fn finds_the_translation_between_the_skeleton_and_the_points() {
        let by = V3::new(-0.12, 0.05, 0.09);
        let fit = register(&[body_seen_moved_by(by)], 0.3);
        let error = (fit.shift - by).norm();
        assert!(error < 0.005, "shift {:?}, expected {by:?}", fit.shift);
        assert!(fit.before > 0.03 && fit.after < 0.001, "{fit:?}");
        // Already aligned: nothing to move.
        let fit = register(&[body_seen_moved_by(V3::zeros())], 0.3);
        assert!(fit.shift.norm() < 1e-3 && fit.before < 1e-9, "{fit:?}");
    }

    #[test]
    fn far_clutter_does_not_pull_the_fit() {
        let by = V3::new(-0.12, 0.05, 0.09);
        let mut frame = body_seen_moved_by(by);
        // A wall 0.8 m to the side, as many points as the body.
        let n = frame.points.len();
        frame.points.extend((0..n).map(|i| V3::new(0.9, 1.5 + f64::from(i as u32) / n as f64, 1.0)));
        let fit = register(&[frame], 0.3);
        assert!((fit.shift - by).norm() < 0.01, "shift {:?}, expected {by:?}", fit.shift);
    }

    #[test]
    fn load_names_the_file_that_is_short_or_missing() {
        let dir = tempfile::tempdir().unwrap();
        let radar = dir.path().join("r.csv");
        std::fs::write(&radar, "Frame #,# Obj,X,Y,Z,Doppler,Intensity\n1,1,0,2,1,0,5\n2,1,0,2,1,0,5\n").unwrap();
        let kinect = dir.path().join("k.csv");
        let header: Vec<String> =
            ["X", "Y", "Z"].iter().flat_map(|a| JOINTS.iter().map(move |j| format!("{j}_{a}"))).collect();
        std::fs::write(&kinect, format!("{}\n{}\n", header.join(","), vec!["0.5"; 75].join(","))).unwrap();
        let (r, k) = (radar.display().to_string(), kinect.display().to_string());
        let err = load(&r, &k, &Model::default()).unwrap_err();
        assert_eq!(err, format!("{k} has fewer rows than {r} has frames"));
        let err = load("/nonexistent/r.csv", &k, &Model::default()).unwrap_err();
        assert!(err.starts_with("/nonexistent/r.csv: cannot open"), "{err}");
    }
}
