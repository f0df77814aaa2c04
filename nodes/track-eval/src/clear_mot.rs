//! CLEAR-MOT (Bernardin & Stiefelhagen 2008) over one sequence, plus the trajectory-level
//! figures of Li et al. 2009: fragmentations and mostly tracked / partially tracked /
//! mostly lost.

use crate::assign::{self, SCALE};
use crate::frame::{Distances, Frame};
use serde::Serialize;
use std::collections::{BTreeMap, HashMap};

/// Share of its frames a truth trajectory must be matched in to be mostly tracked.
pub const MOSTLY_TRACKED: f64 = 0.8;
/// Below this share it is mostly lost.
pub const MOSTLY_LOST: f64 = 0.2;

/// Sums that add up across sequences (pooled, as MOTChallenge does for its overall row).
/// Serialized as a report row's counts (flattened into it).
#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct ClearMotCounts {
    /// Truth objects over all frames (the MOTA denominator).
    pub truth_objects: u64,
    pub hypotheses: u64,
    pub matches: u64,
    pub misses: u64,
    pub false_positives: u64,
    pub id_switches: u64,
    pub fragmentations: u64,
    /// Sum of the distances of matched pairs, and of their squares (metres, m²). Not in
    /// the report: its rows give the means instead (`motp_m`, `rms_error_m`).
    #[serde(skip)]
    pub sum_distance: f64,
    #[serde(skip)]
    pub sum_distance_sq: f64,
    pub trajectories: u64,
    pub mostly_tracked: u64,
    pub partially_tracked: u64,
    pub mostly_lost: u64,
}

/// `num / den`; 0 when `den` is 0 (undefined).
pub(crate) fn ratio(num: f64, den: u64) -> f64 {
    if den == 0 { 0.0 } else { num / den as f64 }
}

runtime_sdk::add_up!(ClearMotCounts {
    truth_objects,
    hypotheses,
    matches,
    misses,
    false_positives,
    id_switches,
    fragmentations,
    sum_distance,
    sum_distance_sq,
    trajectories,
    mostly_tracked,
    partially_tracked,
    mostly_lost,
});

impl ClearMotCounts {
    /// 1 − (FN + FP + IDSW) / GT; 0 when there is no truth object at all (undefined).
    pub fn mota(&self) -> f64 {
        if self.truth_objects == 0 {
            0.0
        } else {
            1.0 - ratio(
                (self.misses + self.false_positives + self.id_switches) as f64,
                self.truth_objects,
            )
        }
    }
    /// Mean distance of matched pairs, metres (0 without matches). The same figure as
    /// [`Self::mean_error`]: MOTP with a distance (not an overlap) similarity *is* the mean error.
    pub fn motp(&self) -> f64 {
        ratio(self.sum_distance, self.matches)
    }
    pub fn mean_error(&self) -> f64 {
        ratio(self.sum_distance, self.matches)
    }
    /// Root mean square distance of matched pairs, metres.
    pub fn rms_error(&self) -> f64 {
        ratio(self.sum_distance_sq, self.matches).sqrt()
    }
    pub fn mostly_tracked_ratio(&self) -> f64 {
        ratio(self.mostly_tracked as f64, self.trajectories)
    }
    pub fn mostly_lost_ratio(&self) -> f64 {
        ratio(self.mostly_lost as f64, self.trajectories)
    }
}

/// What CLEAR-MOT remembers of one truth trajectory.
#[derive(Clone, Debug, Default)]
struct Trajectory {
    /// Frames the object was in the truth, and matched in.
    present: u64,
    matched: u64,
    /// Its status the last frame it was present (frames it is absent from do not count).
    last_matched: bool,
}

/// One sequence's CLEAR-MOT state. Feed frames in order with [`ClearMot::frame`].
#[derive(Clone, Debug)]
pub struct ClearMot {
    gate: f64,
    /// Truth id → the track it was last matched to (in any earlier frame), and back.
    last_hyp: HashMap<u32, u32>,
    last_truth: HashMap<u32, u32>,
    trajectories: BTreeMap<u32, Trajectory>,
    counts: ClearMotCounts,
}

impl ClearMot {
    /// A truth object and a track can be matched when their distance is ≤ `gate` (metres).
    pub fn new(gate: f64) -> ClearMot {
        ClearMot {
            gate,
            last_hyp: HashMap::new(),
            last_truth: HashMap::new(),
            trajectories: BTreeMap::new(),
            counts: ClearMotCounts::default(),
        }
    }

    /// Matches one frame and returns the matched (truth index, track index) pairs.
    ///
    /// 1. A correspondence from before (truth o last matched to track h, and h last matched
    ///    to o) is kept if both are in this frame and still within the gate — so a track
    ///    that drifts a little towards a neighbour is not re-assigned.
    /// 2. The rest: the assignment with the most pairs within the gate and, among those,
    ///    the least total distance (Kuhn–Munkres).
    /// 3. A truth object matched to another track than the one it was last matched to
    ///    (however many frames ago) is an ID switch.
    pub fn frame(&mut self, f: &Frame, d: &Distances) -> Vec<(usize, usize)> {
        let gated = |i: usize, j: usize| d.get(i, j) <= self.gate;
        let mut truth_free = vec![true; f.truth.len()];
        let mut hyp_free = vec![true; f.hyps.len()];
        let hyp_index: HashMap<u32, usize> =
            f.hyps.iter().enumerate().map(|(j, h)| (h.id, j)).collect();
        let mut pairs = Vec::new();
        for (i, t) in f.truth.iter().enumerate() {
            let Some(&h) = self.last_hyp.get(&t.id) else {
                continue;
            };
            let Some(&j) = hyp_index.get(&h) else {
                continue;
            };
            if self.last_truth.get(&h) == Some(&t.id) && hyp_free[j] && gated(i, j) {
                truth_free[i] = false;
                hyp_free[j] = false;
                pairs.push((i, j));
            }
        }

        let rows: Vec<usize> = (0..f.truth.len()).filter(|&i| truth_free[i]).collect();
        let cols: Vec<usize> = (0..f.hyps.len()).filter(|&j| hyp_free[j]).collect();
        // Each gated pair is worth `big` minus its scaled distance: one pair more always
        // outweighs any saving in distance, since `big` > (pairs possible) × SCALE.
        let big = (rows.len().min(cols.len()) as i64 + 1) * SCALE;
        let weight = |r: usize, c: usize| {
            let (i, j) = (rows[r], cols[c]);
            if gated(i, j) {
                big - assign::scaled(d.get(i, j), self.gate)
            } else {
                0
            }
        };
        for (r, c) in assign::max_weight(rows.len(), cols.len(), weight)
            .into_iter()
            .enumerate()
        {
            let Some(c) = c else { continue };
            let (i, j) = (rows[r], cols[c]);
            if !gated(i, j) {
                continue;
            }
            if self
                .last_hyp
                .get(&f.truth[i].id)
                .is_some_and(|&h| h != f.hyps[j].id)
            {
                self.counts.id_switches += 1;
            }
            pairs.push((i, j));
        }

        let mut matched = vec![false; f.truth.len()];
        for &(i, j) in &pairs {
            let (o, h) = (f.truth[i].id, f.hyps[j].id);
            self.last_hyp.insert(o, h);
            self.last_truth.insert(h, o);
            matched[i] = true;
            let dist = d.get(i, j);
            self.counts.sum_distance += dist;
            self.counts.sum_distance_sq += dist * dist;
        }
        let c = &mut self.counts;
        c.truth_objects += f.truth.len() as u64;
        c.hypotheses += f.hyps.len() as u64;
        c.matches += pairs.len() as u64;
        c.misses += (f.truth.len() - pairs.len()) as u64;
        c.false_positives += (f.hyps.len() - pairs.len()) as u64;

        for (t, &now) in f.truth.iter().zip(&matched) {
            let traj = self.trajectories.entry(t.id).or_default();
            // Resuming after a gap, having been tracked before: one fragmentation.
            if now && traj.matched > 0 && !traj.last_matched {
                c.fragmentations += 1;
            }
            traj.present += 1;
            traj.matched += now as u64;
            traj.last_matched = now;
        }
        pairs.sort_unstable();
        pairs
    }

    /// The counts so far, with the trajectories classified as they stand.
    pub fn counts(&self) -> ClearMotCounts {
        let mut c = self.counts.clone();
        for t in self.trajectories.values() {
            let share = t.matched as f64 / t.present as f64;
            c.trajectories += 1;
            if share >= MOSTLY_TRACKED {
                c.mostly_tracked += 1;
            } else if share < MOSTLY_LOST {
                c.mostly_lost += 1;
            } else {
                c.partially_tracked += 1;
            }
        }
        c
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::frame::{frame_xy, one_id_switch_frames, perfect_track_frames, score_2d};

    fn run(gate: f64, frames: &[Frame]) -> ClearMotCounts {
        score_2d(ClearMot::new(gate), frames, ClearMot::frame).counts()
    }

    #[test]
    fn perfect_track() {
        // One object walking along x, one track exactly on it, 5 frames:
        // FN = FP = IDSW = 0 → MOTA = 1; every distance 0 → MOTP 0; 5/5 matched → MT.
        let c = run(0.5, &perfect_track_frames());
        assert_eq!(
            (
                c.truth_objects,
                c.matches,
                c.misses,
                c.false_positives,
                c.id_switches
            ),
            (5, 5, 0, 0, 0)
        );
        assert_eq!((c.mota(), c.motp(), c.fragmentations), (1.0, 0.0, 0));
        assert_eq!((c.trajectories, c.mostly_tracked, c.mostly_lost), (1, 1, 0));
    }

    #[test]
    fn one_id_switch_two_objects_ten_frames() {
        // A (id 1) at (0, 0), B (id 2) at (10, 0), 10 frames. B is followed by track 20
        // throughout; A by track 10 in frames 0–3 and by track 30 in frames 4–9, all 0.1 m
        // off in x. GT = 20, FN = FP = 0, IDSW = 1 (A: 10 → 30)
        // → MOTA = 1 − 1/20 = 0.95; MOTP = 0.1 m; no fragmentation.
        let frames = one_id_switch_frames();
        let c = run(0.5, &frames);
        assert_eq!(
            (
                c.truth_objects,
                c.misses,
                c.false_positives,
                c.id_switches,
                c.fragmentations
            ),
            (20, 0, 0, 1, 0)
        );
        assert!((c.mota() - 0.95).abs() < 1e-12);
        assert!((c.motp() - 0.1).abs() < 1e-6 && (c.rms_error() - 0.1).abs() < 1e-6);
    }

    #[test]
    fn keeps_previous_correspondences_within_the_gate() {
        // A at 0, B at 0.4 (x). Frame 0: track 1 on A, track 2 on B. Frame 1: the tracks
        // drift across (1 at 0.3, 2 at 0.1). A fresh optimal assignment would swap them
        // (0.1 + 0.1 < 0.3 + 0.3); CLEAR keeps 1↔A and 2↔B, both still within 0.5 m:
        // no ID switch, MOTP = (0 + 0 + 0.3 + 0.3) / 4 = 0.15.
        let frames = [
            frame_xy(
                &[(1, 0.0, 0.0), (2, 0.4, 0.0)],
                &[(1, 0.0, 0.0), (2, 0.4, 0.0)],
            ),
            frame_xy(
                &[(1, 0.0, 0.0), (2, 0.4, 0.0)],
                &[(1, 0.3, 0.0), (2, 0.1, 0.0)],
            ),
        ];
        let c = run(0.5, &frames);
        assert_eq!((c.matches, c.id_switches), (4, 0));
        assert!((c.motp() - 0.15).abs() < 1e-6);
        // Once a track leaves the gate its correspondence is dropped: track 1 at 0.6 (0.6
        // from A, 0.2 from B), track 2 at −0.2 (0.6 from B, 0.2 from A) → 1↔B, 2↔A: two
        // ID switches.
        let mut frames = frames.to_vec();
        frames.push(frame_xy(
            &[(1, 0.0, 0.0), (2, 0.4, 0.0)],
            &[(1, 0.6, 0.0), (2, -0.2, 0.0)],
        ));
        assert_eq!(run(0.5, &frames).id_switches, 2);
    }

    #[test]
    fn fragmentations_count_each_resumption() {
        // Matched pattern over 8 frames: miss, hit, hit, miss, hit, miss, miss, hit.
        // The leading miss is no fragmentation (never tracked before); tracking resumes in
        // frames 4 and 7 → 2 fragmentations. 4/8 matched = 0.5 → partially tracked.
        // Frames without the object at all (here between 5 and 6) change nothing.
        let pattern = [false, true, true, false, true, false, false, true];
        let mut frames = Vec::new();
        for (k, &hit) in pattern.iter().enumerate() {
            let hyps: &[(u32, f64, f64)] = if hit { &[(7, 0.0, 0.0)] } else { &[] };
            frames.push(frame_xy(&[(1, 0.0, 0.0)], hyps));
            if k == 5 {
                frames.push(frame_xy(&[], &[]));
            }
        }
        let c = run(0.5, &frames);
        assert_eq!(
            (c.fragmentations, c.matches, c.misses, c.id_switches),
            (2, 4, 4, 0)
        );
        assert_eq!(
            (c.mostly_tracked, c.partially_tracked, c.mostly_lost),
            (0, 1, 0)
        );
    }

    #[test]
    fn mostly_tracked_and_mostly_lost() {
        // 10 frames, 3 objects far apart. A matched in 8 (share 0.8 → MT, the bound is
        // inclusive), B in 1 (0.1 → ML), C in 2 (0.2 → not ML: PT).
        // MT ratio = ML ratio = 1/3.
        let frames: Vec<_> = (0..10)
            .map(|k| {
                let mut hyps = Vec::new();
                if k < 8 {
                    hyps.push((1, 0.0, 0.0));
                }
                if k < 1 {
                    hyps.push((2, 10.0, 0.0));
                }
                if k < 2 {
                    hyps.push((3, 20.0, 0.0));
                }
                frame_xy(&[(1, 0.0, 0.0), (2, 10.0, 0.0), (3, 20.0, 0.0)], &hyps)
            })
            .collect();
        let c = run(0.5, &frames);
        assert_eq!(
            (
                c.trajectories,
                c.mostly_tracked,
                c.partially_tracked,
                c.mostly_lost
            ),
            (3, 1, 1, 1)
        );
        assert!(
            (c.mostly_tracked_ratio() - 1.0 / 3.0).abs() < 1e-12
                && (c.mostly_lost_ratio() - 1.0 / 3.0).abs() < 1e-12
        );
    }

    #[test]
    fn gate_is_inclusive_and_a_track_beyond_it_is_fp_plus_fn() {
        // 0.6 m away with a 0.5 m gate: no match → FN 1, FP 1, MOTA = 1 − 2/1 = −1.
        let c = run(0.5, &[frame_xy(&[(1, 0.0, 0.0)], &[(1, 0.6, 0.0)])]);
        assert_eq!((c.matches, c.misses, c.false_positives), (0, 1, 1));
        assert_eq!(c.mota(), -1.0);
        // Exactly on the gate: matched.
        let c = run(0.5, &[frame_xy(&[(1, 0.0, 0.0)], &[(1, 0.5, 0.0)])]);
        assert_eq!((c.matches, c.mota(), c.motp()), (1, 1.0, 0.5));
    }

    #[test]
    fn prefers_more_pairs_over_shorter_distances() {
        // A at 0, B at 0.8; track 1 at 0.4 (0.4 from both), track 2 at −0.1 (0.1 from A).
        // The least total distance alone would be the single pair 2↔A (0.1 m); CLEAR wants
        // the most pairs: 2↔A + 1↔B → FN = FP = 0, MOTP = (0.1 + 0.4) / 2 = 0.25.
        let c = run(
            0.5,
            &[frame_xy(
                &[(1, 0.0, 0.0), (2, 0.8, 0.0)],
                &[(1, 0.4, 0.0), (2, -0.1, 0.0)],
            )],
        );
        assert_eq!((c.matches, c.misses, c.false_positives), (2, 0, 0));
        assert!((c.motp() - 0.25).abs() < 1e-6);
    }

    #[test]
    fn more_tracks_than_objects_and_empty_frames() {
        // 1 object, 3 tracks: the nearest is matched, 2 FP. An empty frame changes nothing.
        let c = run(
            0.5,
            &[
                frame_xy(
                    &[(1, 0.0, 0.0)],
                    &[(1, 0.3, 0.0), (2, 0.1, 0.0), (3, 5.0, 0.0)],
                ),
                frame_xy(&[], &[]),
            ],
        );
        assert_eq!((c.matches, c.false_positives, c.truth_objects), (1, 2, 1));
        assert!((c.motp() - 0.1).abs() < 1e-6);
        let empty = ClearMotCounts::default();
        assert_eq!(
            (
                empty.mota(),
                empty.motp(),
                empty.rms_error(),
                empty.mostly_tracked_ratio()
            ),
            (0.0, 0.0, 0.0, 0.0)
        );
    }
}
