//! Scoring one frame: the target class's detections against the truth.

use crate::assign::match_within;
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
}

fn ratio(num: u64, den: u64) -> f64 {
    if den == 0 {
        0.0
    } else {
        num as f64 / den as f64
    }
}

impl Counts {
    pub fn add(&mut self, o: &Counts) {
        self.frames += o.frames;
        self.exact_frames += o.exact_frames;
        self.truth += o.truth;
        self.detections += o.detections;
        self.tp += o.tp;
        self.fp += o.fp;
        self.fn_ += o.fn_;
        self.confusions += o.confusions;
        self.non_finite += o.non_finite;
        self.sum_error_m += o.sum_error_m;
    }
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
}

fn xy(p: &[f32; 3]) -> [f64; 2] {
    [p[0] as f64, p[1] as f64]
}

/// Scores the detections of class `class` against the truth objects:
///
/// 1. target-class detections ↔ target-class objects, optimal matching within `gate`
///    (most pairs, then least total XY distance): the pairs are TP, the unmatched
///    detections FP, the unmatched objects FN;
/// 2. the FP detections ↔ the objects of other classes, the same matching: each pair is
///    a confusion (it stays a false positive).
///
/// Detections and objects of other classes play no other part.
pub fn score_frame(
    detections: &[Detection],
    objects: &[TruthObject],
    class: Class,
    gate: f64,
) -> FrameScore {
    let dets: Vec<usize> = (0..detections.len())
        .filter(|&i| detections[i].class == class)
        .collect();
    let (targets, others): (Vec<usize>, Vec<usize>) =
        (0..objects.len()).partition(|&j| objects[j].class == class);
    let det_xy: Vec<[f64; 2]> = dets.iter().map(|&i| xy(&detections[i].position)).collect();
    let target_xy: Vec<[f64; 2]> = targets.iter().map(|&j| xy(&objects[j].position)).collect();
    let matches: Vec<(usize, usize, f64)> = match_within(&det_xy, &target_xy, gate)
        .into_iter()
        .map(|(d, t, dist)| (dets[d], targets[t], dist))
        .collect();

    let mut matched = vec![false; detections.len()];
    for m in &matches {
        matched[m.0] = true;
    }
    let unmatched: Vec<usize> = dets.iter().copied().filter(|&i| !matched[i]).collect();
    let unmatched_xy: Vec<[f64; 2]> = unmatched
        .iter()
        .map(|&i| xy(&detections[i].position))
        .collect();
    let other_xy: Vec<[f64; 2]> = others.iter().map(|&j| xy(&objects[j].position)).collect();
    let confusions: Vec<(usize, usize)> = match_within(&unmatched_xy, &other_xy, gate)
        .into_iter()
        .map(|(d, o, _)| (unmatched[d], others[o]))
        .collect();

    let tp = matches.len() as u64;
    let counts = Counts {
        frames: 1,
        exact_frames: u64::from(tp == dets.len() as u64 && tp == targets.len() as u64),
        truth: targets.len() as u64,
        detections: dets.len() as u64,
        tp,
        fp: dets.len() as u64 - tp,
        fn_: targets.len() as u64 - tp,
        confusions: confusions.len() as u64,
        non_finite: dets
            .iter()
            .filter(|&&i| !detections[i].position[..2].iter().all(|c| c.is_finite()))
            .count() as u64,
        sum_error_m: matches.iter().map(|m| m.2).sum(),
    };
    FrameScore {
        counts,
        matches,
        confusions,
    }
}
