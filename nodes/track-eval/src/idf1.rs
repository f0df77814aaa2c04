//! Identity scores IDP, IDR, IDF1 (Ristani et al. 2016) of one sequence: every truth
//! trajectory is bound to at most one track for the whole sequence (and vice versa) by
//! the bipartite matching that maximises the frames they agree on.

use crate::assign;
use crate::clear_mot::ratio;
use crate::frame::{Distances, Frame};
use serde::Serialize;
use std::collections::{BTreeMap, BTreeSet, HashMap};

/// Identity counts; they add up across sequences.
#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct IdCounts {
    /// Frames in which a truth object and the track bound to it are within the gate.
    pub idtp: u64,
    /// Track detections not explained by their bound truth (or by none).
    pub idfp: u64,
    /// Truth detections not covered by their bound track (or by none).
    pub idfn: u64,
}

runtime_sdk::add_up!(IdCounts { idtp, idfp, idfn });

impl IdCounts {
    /// 2·IDTP / (2·IDTP + IDFP + IDFN); 0 when undefined (no truth and no track at all).
    pub fn idf1(&self) -> f64 {
        ratio(
            2.0 * self.idtp as f64,
            2 * self.idtp + self.idfp + self.idfn,
        )
    }
    /// IDTP / (IDTP + IDFP): the share of track detections that carry the right identity.
    pub fn idp(&self) -> f64 {
        ratio(self.idtp as f64, self.idtp + self.idfp)
    }
    /// IDTP / (IDTP + IDFN): the share of truth detections found under the right identity.
    pub fn idr(&self) -> f64 {
        ratio(self.idtp as f64, self.idtp + self.idfn)
    }
}

/// Per-sequence tallies; the matching is done in [`IdAccumulator::counts`].
#[derive(Clone, Debug)]
pub struct IdAccumulator {
    gate: f64,
    truth_frames: BTreeMap<u32, u64>,
    hyp_frames: BTreeMap<u32, u64>,
    /// (truth id, track id) → frames in which both were present and within the gate.
    agree: HashMap<(u32, u32), u64>,
}

impl IdAccumulator {
    pub fn new(gate: f64) -> IdAccumulator {
        IdAccumulator {
            gate,
            truth_frames: BTreeMap::new(),
            hyp_frames: BTreeMap::new(),
            agree: HashMap::new(),
        }
    }

    pub fn frame(&mut self, f: &Frame, d: &Distances) {
        for t in &f.truth {
            *self.truth_frames.entry(t.id).or_default() += 1;
        }
        for h in &f.hyps {
            *self.hyp_frames.entry(h.id).or_default() += 1;
        }
        for (i, t) in f.truth.iter().enumerate() {
            for (j, h) in f.hyps.iter().enumerate() {
                if d.get(i, j) <= self.gate {
                    *self.agree.entry((t.id, h.id)).or_default() += 1;
                }
            }
        }
    }

    /// IDTP = the largest total agreement of a one-to-one truth ↔ track binding (which is
    /// the binding minimising IDFP + IDFN); IDFN = truth detections − IDTP, IDFP = track
    /// detections − IDTP.
    pub fn counts(&self) -> IdCounts {
        let rows: Vec<u32> = self.truth_frames.keys().copied().collect();
        // Tracks that never agree with any truth cannot add to IDTP: leave them out of the
        // matrix (trackers spawn many short clutter tracks).
        let cols: Vec<u32> = self
            .agree
            .keys()
            .map(|&(_, h)| h)
            .collect::<BTreeSet<_>>()
            .into_iter()
            .collect();
        let weight =
            |r: usize, c: usize| self.agree.get(&(rows[r], cols[c])).copied().unwrap_or(0) as i64;
        let idtp: u64 = assign::max_weight(rows.len(), cols.len(), weight)
            .into_iter()
            .enumerate()
            .filter_map(|(r, c)| c.map(|c| weight(r, c) as u64))
            .sum();
        let truth: u64 = self.truth_frames.values().sum();
        let hyps: u64 = self.hyp_frames.values().sum();
        IdCounts {
            idtp,
            idfp: hyps - idtp,
            idfn: truth - idtp,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::frame::{frame_xy, one_id_switch_frames, perfect_track_frames, score_2d};

    fn run(gate: f64, frames: &[Frame]) -> IdCounts {
        score_2d(IdAccumulator::new(gate), frames, IdAccumulator::frame).counts()
    }

    #[test]
    fn perfect_track() {
        // 5 frames, track 9 always on object 1: IDTP 5, IDFP = IDFN = 0 → IDF1 = 1.
        let c = run(0.5, &perfect_track_frames());
        assert_eq!(
            c,
            IdCounts {
                idtp: 5,
                idfp: 0,
                idfn: 0
            }
        );
        assert_eq!((c.idf1(), c.idp(), c.idr()), (1.0, 1.0, 1.0));
    }

    #[test]
    fn one_id_switch_two_objects_ten_frames() {
        // As in clear_mot: A followed by track 10 in frames 0–3 and track 30 in 4–9, B by
        // track 20 in all 10. Truth detections 20, track detections 4 + 6 + 10 = 20.
        // Best binding: A↔30 (6 frames), B↔20 (10) → IDTP 16, IDFP = IDFN = 4
        // → IDF1 = 32 / (32 + 8) = 0.8.
        let frames = one_id_switch_frames();
        let c = run(0.5, &frames);
        assert_eq!(
            c,
            IdCounts {
                idtp: 16,
                idfp: 4,
                idfn: 4
            }
        );
        assert!((c.idf1() - 0.8).abs() < 1e-12);
    }

    #[test]
    fn one_track_over_two_objects_is_bound_to_one() {
        // Track 5 follows A for 3 frames, then B for 7 (a swap after a crossing). It can be
        // bound to one truth only: B (7). Truth detections 20 (both present all 10 frames),
        // track detections 10 → IDTP 7, IDFP 3, IDFN 13, IDF1 = 14 / (14 + 16) = 7/15.
        let frames: Vec<_> = (0..10)
            .map(|k| {
                let x = if k < 3 { 0.0 } else { 10.0 };
                frame_xy(&[(1, 0.0, 0.0), (2, 10.0, 0.0)], &[(5, x, 0.0)])
            })
            .collect();
        let c = run(0.5, &frames);
        assert_eq!(
            c,
            IdCounts {
                idtp: 7,
                idfp: 3,
                idfn: 13
            }
        );
        assert!((c.idf1() - 7.0 / 15.0).abs() < 1e-12);
    }

    #[test]
    fn more_truths_than_agreeing_tracks_and_gating() {
        // Three objects, one track on C only, and one clutter track far away (never
        // agrees, so it is not in the matrix but counts as IDFP). 2 frames:
        // IDTP 2, IDFN 6 − 2 = 4, IDFP 4 − 2 = 2 → IDF1 = 4 / (4 + 6) = 0.4.
        let f = frame_xy(
            &[(1, 0.0, 0.0), (2, 5.0, 0.0), (3, 10.0, 0.0)],
            &[(8, 10.0, 0.2), (9, 50.0, 0.0)],
        );
        let c = run(0.5, &[f.clone(), f]);
        assert_eq!(
            c,
            IdCounts {
                idtp: 2,
                idfp: 2,
                idfn: 4
            }
        );
        assert!((c.idf1() - 0.4).abs() < 1e-12);
        // 0.6 m away with a 0.5 m gate never agrees: IDF1 0.
        let c = run(0.5, &[frame_xy(&[(1, 0.0, 0.0)], &[(1, 0.6, 0.0)])]);
        assert_eq!((c.idtp, c.idfp, c.idfn, c.idf1()), (0, 1, 1, 0.0));
        assert_eq!(IdCounts::default().idf1(), 0.0);
    }
}
