//! Scoring one frame: the target class's detections against the truth.

use crate::assign::{distance_xy, match_within};
use runtime_sdk::schemas::{Class, Detection, TruthObject};
use serde::Serialize;

/// Counts that add up over frames.
#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct Counts {
    pub frames: u64,
    /// Frames where the target-class detections and objects pair one to one within the
    /// gate (no FP, no FN): for one person, "exactly one Human detection on them".
    pub exact_frames: u64,
    /// Truth objects of the target class.
    pub truth: u64,
    /// Detections of the target class.
    pub detections: u64,
    pub tp: u64,
    pub fp: u64,
    #[serde(rename = "fn")]
    pub fn_: u64,
    /// False positives that fell on a truth object of another class (a pole called human).
    pub confusions: u64,
    /// Target-class detections with a non-finite position (counted as false positives).
    pub non_finite: u64,
    /// Sum of the XY distances of the true positives, metres.
    pub sum_error_m: f64,
    /// Target-class detections within the gate of a don't-care object (`Unknown`, with
    /// `dont_care` on) and matched to no target: neither TP nor FP.
    #[serde(skip_serializing_if = "is_zero")]
    pub dont_care: u64,
    /// Target-class truth objects with fewer than `min_points` labelled points (not
    /// scored: neither found nor missed; a detection on one is excused like `dont_care`).
    #[serde(skip_serializing_if = "is_zero")]
    pub sparse_truth: u64,
    /// Frames scored with `min_points` set whose truth has no per-point labels: every
    /// target object of theirs was scored (nothing says how much of it the sensor saw).
    #[serde(skip_serializing_if = "is_zero")]
    pub unlabelled_frames: u64,
    /// Target-class truth objects outside the field of view or `max_range` (not scored).
    #[serde(skip_serializing_if = "is_zero")]
    pub outside_truth: u64,
    /// Target-class detections outside the field of view or `max_range` (not scored).
    #[serde(skip_serializing_if = "is_zero")]
    pub outside_detections: u64,
}

/// For `skip_serializing_if`: a count (or setting) that is zero is left out of the JSON.
pub(crate) fn is_zero<T: Default + PartialEq>(v: &T) -> bool {
    *v == T::default()
}

fn ratio(num: u64, den: u64) -> f64 {
    if den == 0 {
        0.0
    } else {
        num as f64 / den as f64
    }
}

runtime_sdk::add_up!(Counts {
    frames,
    exact_frames,
    truth,
    detections,
    tp,
    fp,
    fn_,
    confusions,
    non_finite,
    sum_error_m,
    dont_care,
    sparse_truth,
    unlabelled_frames,
    outside_truth,
    outside_detections,
});

impl Counts {
    /// Share of frames scored exact; 0 without frames.
    pub fn exact_ratio(&self) -> f64 {
        ratio(self.exact_frames, self.frames)
    }
    /// TP / (TP + FP); 0 without detections (undefined).
    pub fn precision(&self) -> f64 {
        ratio(self.tp, self.tp + self.fp)
    }
    /// TP / (TP + FN); 0 without truth objects (undefined).
    pub fn recall(&self) -> f64 {
        ratio(self.tp, self.tp + self.fn_)
    }
    /// 2·TP / (2·TP + FP + FN); 0 when there is neither truth nor detection.
    pub fn f1(&self) -> f64 {
        ratio(2 * self.tp, 2 * self.tp + self.fp + self.fn_)
    }
    /// Mean XY distance of the true positives, metres; 0 without any.
    pub fn mean_error_m(&self) -> f64 {
        if self.tp == 0 {
            0.0
        } else {
            self.sum_error_m / self.tp as f64
        }
    }
}

/// One frame's result, with the pairs so callers (and tests) can see who matched whom.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct FrameScore {
    pub counts: Counts,
    /// (index into `detections`, index into `objects`, XY distance) of each true positive.
    pub matches: Vec<(usize, usize, f64)>,
    /// (index into `detections`, index into `objects`) of each confusion.
    pub confusions: Vec<(usize, usize)>,
    /// Indices into `detections` of the false positives.
    pub false_positives: Vec<usize>,
    /// Indices into `objects` of the false negatives.
    pub false_negatives: Vec<usize>,
    /// Indices into `detections` excused by a don't-care object.
    pub dont_care: Vec<usize>,
}

fn xy(p: &[f32; 3]) -> [f64; 2] {
    [p[0] as f64, p[1] as f64]
}

/// XY range of a position from the sensor, metres.
pub fn range_xy(p: &[f32; 3]) -> f64 {
    (p[0] as f64).hypot(p[1] as f64)
}

/// How a frame is scored: the class, the gate, the field-of-view mask, don't-care truth.
#[derive(Clone, Debug, PartialEq)]
pub struct Scoring {
    pub class: Class,
    /// Metres: the largest XY distance between a detection and the object it finds.
    pub gate: f64,
    /// Azimuth `atan2(y, x)` limits in degrees (inclusive); outside, objects and
    /// detections are not scored. `min > -180` and `max < 180` are not required: the
    /// interval may pass through ±180 (e.g. `[150, 210]`).
    pub fov_deg: Option<[f64; 2]>,
    /// XY range limit, metres (inclusive); beyond it, not scored.
    pub max_range: Option<f64>,
    /// Truth objects of class `Unknown` are don't-care: never missed, and a target
    /// detection within the gate of one (matched to no target) is no false positive.
    pub dont_care: bool,
    /// Target-class truth objects with fewer labelled points than this (in the truth's
    /// `point_labels`) are not scored, as benchmarks do with objects the sensor barely saw
    /// (Waymo's LEVEL_2: 5 points or fewer); 0 = all are scored.
    pub min_points: u32,
}

impl Scoring {
    /// Today's scoring: no mask, no don't-care.
    pub fn new(class: Class, gate: f64) -> Scoring {
        Scoring {
            class,
            gate,
            fov_deg: None,
            max_range: None,
            dont_care: false,
            min_points: 0,
        }
    }

    /// Whether a position is inside the field of view and range. A non-finite one is
    /// kept (it cannot be placed; a non-finite detection stays a counted false positive).
    pub fn inside(&self, p: &[f32; 3]) -> bool {
        if !(p[0].is_finite() && p[1].is_finite()) {
            return true;
        }
        if let Some(max) = self.max_range
            && range_xy(p) > max
        {
            return false;
        }
        if let Some([lo, hi]) = self.fov_deg {
            let az = (p[1] as f64).atan2(p[0] as f64).to_degrees();
            return [az, az + 360.0, az - 360.0]
                .iter()
                .any(|a| (lo..=hi).contains(a));
        }
        true
    }
}

/// Scores the detections of class `class` against the truth objects (no mask, no
/// don't-care): see [`score_frame_with`].
pub fn score_frame(
    detections: &[Detection],
    objects: &[TruthObject],
    class: Class,
    gate: f64,
) -> FrameScore {
    score_frame_with(detections, objects, &Scoring::new(class, gate))
}

/// Scores the target-class detections inside the mask against the truth:
///
/// 1. target-class detections ↔ target-class objects (both inside the field of view and
///    range), optimal matching within `gate` (most pairs, then least total XY distance):
///    the pairs are TP, the unmatched objects FN;
/// 2. with `dont_care`, an unmatched detection within `gate` of an `Unknown` object is
///    excused (counted as `dont_care`); the others are FP;
/// 3. the FP detections ↔ the objects of other classes (not don't-care ones), the same
///    matching: each pair is a confusion (it stays a false positive).
///
/// Detections and objects of other classes play no other part.
pub fn score_frame_with(
    detections: &[Detection],
    objects: &[TruthObject],
    s: &Scoring,
) -> FrameScore {
    score_frame_seen(detections, objects, &[], s)
}

/// [`score_frame_with`], where `point_labels` (the truth's per-point object ids) say how
/// many points of each object the sensor saw: with `min_points`, a target object seen
/// less is neither found nor missed, and a detection on it is excused (as a don't-care).
/// Without labels every object is scored and the frame is counted as `unlabelled_frames`.
pub fn score_frame_seen(
    detections: &[Detection],
    objects: &[TruthObject],
    point_labels: &[i32],
    s: &Scoring,
) -> FrameScore {
    let class = s.class;
    let sparse = sparse_targets(objects, point_labels, s);
    let (dets, outside_dets): (Vec<usize>, Vec<usize>) = (0..detections.len())
        .filter(|&i| detections[i].class == class)
        .partition(|&i| s.inside(&detections[i].position));
    let is_dont_care = |j: usize| (s.dont_care && objects[j].class == Class::Unknown) || sparse[j];
    let (all_targets, others): (Vec<usize>, Vec<usize>) = (0..objects.len())
        .filter(|&j| !is_dont_care(j))
        .partition(|&j| objects[j].class == class);
    let (targets, outside_targets): (Vec<usize>, Vec<usize>) = all_targets
        .into_iter()
        .partition(|&j| s.inside(&objects[j].position));
    let det_xy: Vec<[f64; 2]> = dets.iter().map(|&i| xy(&detections[i].position)).collect();
    let target_xy: Vec<[f64; 2]> = targets.iter().map(|&j| xy(&objects[j].position)).collect();
    let matches: Vec<(usize, usize, f64)> = match_within(&det_xy, &target_xy, s.gate)
        .into_iter()
        .map(|(d, t, dist)| (dets[d], targets[t], dist))
        .collect();

    let mut matched = vec![false; detections.len()];
    let mut found = vec![false; objects.len()];
    for m in &matches {
        matched[m.0] = true;
        found[m.1] = true;
    }
    let dont_care_xy: Vec<[f64; 2]> = (0..objects.len())
        .filter(|&j| is_dont_care(j))
        .map(|j| xy(&objects[j].position))
        .collect();
    let (excused, unmatched): (Vec<usize>, Vec<usize>) = dets
        .iter()
        .copied()
        .filter(|&i| !matched[i])
        .partition(|&i| {
            let p = xy(&detections[i].position);
            dont_care_xy.iter().any(|&q| distance_xy(p, q) <= s.gate)
        });
    let unmatched_xy: Vec<[f64; 2]> = unmatched
        .iter()
        .map(|&i| xy(&detections[i].position))
        .collect();
    let other_xy: Vec<[f64; 2]> = others.iter().map(|&j| xy(&objects[j].position)).collect();
    let confusions: Vec<(usize, usize)> = match_within(&unmatched_xy, &other_xy, s.gate)
        .into_iter()
        .map(|(d, o, _)| (unmatched[d], others[o]))
        .collect();
    let false_negatives: Vec<usize> = targets.iter().copied().filter(|&j| !found[j]).collect();

    let tp = matches.len() as u64;
    let fp = unmatched.len() as u64;
    let fn_ = false_negatives.len() as u64;
    let counts = Counts {
        frames: 1,
        exact_frames: u64::from(fp == 0 && fn_ == 0),
        truth: targets.len() as u64,
        detections: dets.len() as u64,
        tp,
        fp,
        fn_,
        confusions: confusions.len() as u64,
        non_finite: dets
            .iter()
            .filter(|&&i| !detections[i].position[..2].iter().all(|c| c.is_finite()))
            .count() as u64,
        sum_error_m: matches.iter().map(|m| m.2).sum(),
        dont_care: excused.len() as u64,
        sparse_truth: sparse.iter().filter(|&&b| b).count() as u64,
        unlabelled_frames: u64::from(s.min_points > 0 && point_labels.is_empty()),
        outside_truth: outside_targets.len() as u64,
        outside_detections: outside_dets.len() as u64,
    };
    FrameScore {
        counts,
        matches,
        confusions,
        false_positives: unmatched,
        false_negatives,
        dont_care: excused,
    }
}

/// Per object: a target-class object inside the mask with fewer than `min_points` points
/// labelled with its id. All false when off or without labels.
fn sparse_targets(objects: &[TruthObject], point_labels: &[i32], s: &Scoring) -> Vec<bool> {
    if s.min_points == 0 || point_labels.is_empty() {
        return vec![false; objects.len()];
    }
    let mut seen: std::collections::HashMap<i32, u32> = Default::default();
    for &id in point_labels {
        *seen.entry(id).or_default() += 1;
    }
    objects
        .iter()
        .map(|o| {
            let points = i32::try_from(o.id).map_or(0, |id| seen.get(&id).copied().unwrap_or(0));
            o.class == s.class && s.inside(&o.position) && points < s.min_points
        })
        .collect()
}
