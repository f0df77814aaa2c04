//! `count-eval`: scores tracks on a recording without positions, where only the number of
//! people in it is known (RadHAR's one person, a user's "two of us walked past"). What a
//! user sees as "one track per person": frames with exactly N Human tracks, how many Human
//! ids were used, frames with a Drone or any other non-Human track, and how much of the
//! recording the N main tracks cover once they exist.

use runtime_sdk::evaluator::EvalReport;
use runtime_sdk::schemas::{Class, Metrics, Tracks};
use serde::Serialize;
use std::collections::BTreeMap;

/// Frame-by-frame tallies; `report` turns them into the figures.
#[derive(Debug, Default)]
pub struct CountEval {
    people: usize,
    frames: u64,
    exact: u64,
    /// Frames from the first one with a Human track on.
    frames_after_first_human: u64,
    exact_after_first_human: u64,
    drone_frames: u64,
    other_frames: u64,
    /// Per Human track id: (first frame index, frames present).
    humans: BTreeMap<u32, (u64, u64)>,
    drones: BTreeMap<u32, u64>,
    others: BTreeMap<u32, u64>,
}

#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct CountReport {
    pub label: String,
    pub people: usize,
    pub frames: u64,
    /// Frames with exactly `people` Human tracks, over every frame.
    pub exact_ratio: f64,
    /// The same from the first frame with a Human track on (the tracker needs a few frames
    /// to confirm one).
    pub exact_ratio_after_start: f64,
    pub human_ids: usize,
    /// Human ids beyond `people`: each one a split, a duplicate or a lost-and-new track.
    pub extra_human_ids: usize,
    pub drone_ids: usize,
    pub drone_frames: u64,
    /// Tracks of any other class (Noise, Unknown, NonHuman).
    pub other_ids: usize,
    pub other_frames: u64,
    /// The `people` longest-present Human ids: frames they are present, over the frames
    /// from the first Human track (of any id) to the end (mean over them).
    pub coverage: f64,
    /// First frame (0-based) with a Human track, if any.
    pub first_human_frame: Option<u64>,
}

impl CountEval {
    pub fn new(people: usize) -> Self {
        CountEval {
            people,
            ..Default::default()
        }
    }

    /// One frame's tracks (every track in the message counts: what the tracker emits).
    pub fn push(&mut self, tracks: &Tracks) {
        let frame = self.frames;
        self.frames += 1;
        let mut humans = 0;
        let (mut drone, mut other) = (false, false);
        for t in &tracks.tracks {
            match t.class {
                Class::Human => {
                    humans += 1;
                    self.humans.entry(t.id).or_insert((frame, 0)).1 += 1;
                }
                Class::Drone => {
                    drone = true;
                    *self.drones.entry(t.id).or_insert(0) += 1;
                }
                _ => {
                    other = true;
                    *self.others.entry(t.id).or_insert(0) += 1;
                }
            }
        }
        let exact = humans == self.people;
        self.exact += u64::from(exact);
        if !self.humans.is_empty() {
            self.frames_after_first_human += 1;
            self.exact_after_first_human += u64::from(exact);
        }
        self.drone_frames += u64::from(drone);
        self.other_frames += u64::from(other);
    }

    pub fn report(&self, label: &str) -> CountReport {
        let ratio = |n: u64, d: u64| if d == 0 { 0.0 } else { n as f64 / d as f64 };
        let mut main: Vec<&(u64, u64)> = self.humans.values().collect();
        main.sort_by_key(|(first, present)| (std::cmp::Reverse(*present), *first));
        main.truncate(self.people);
        // Over the frames from the first Human track of any id on: a main track that came
        // late (after others were lost) covers little of the recording, not all of it.
        let first_human = self
            .humans
            .values()
            .map(|(first, _)| *first)
            .min()
            .unwrap_or(0);
        let coverage = if main.is_empty() {
            0.0
        } else {
            main.iter()
                .map(|(_, present)| ratio(*present, self.frames - first_human))
                .sum::<f64>()
                / main.len() as f64
        };
        CountReport {
            label: label.to_string(),
            people: self.people,
            frames: self.frames,
            exact_ratio: ratio(self.exact, self.frames),
            exact_ratio_after_start: ratio(
                self.exact_after_first_human,
                self.frames_after_first_human,
            ),
            human_ids: self.humans.len(),
            extra_human_ids: self.humans.len().saturating_sub(self.people),
            drone_ids: self.drones.len(),
            drone_frames: self.drone_frames,
            other_ids: self.others.len(),
            other_frames: self.other_frames,
            coverage,
            first_human_frame: self.humans.values().map(|(first, _)| *first).min(),
        }
    }
}

/// A known-count report's table: a title line, then one `name  value` row each.
pub(crate) fn table(label: &str, people: usize, rows: &[(&str, String)]) -> String {
    let mut out = format!("{label} — known count: {people} person(s)\n");
    for (name, value) in rows {
        out += &format!("  {name:<40} {value}\n");
    }
    out
}

impl EvalReport for CountReport {
    fn table(&self) -> String {
        let pct = |r: f64| format!("{:.1} %", 100.0 * r);
        let first = self
            .first_human_frame
            .map_or("never".to_string(), |f| format!("frame {f}"));
        let rows = [
            ("frames", self.frames.to_string()),
            (
                &*format!("frames with exactly {} Human track(s)", self.people),
                pct(self.exact_ratio),
            ),
            (
                "  from the first Human track on",
                pct(self.exact_ratio_after_start),
            ),
            ("first Human track", first),
            (
                "Human track ids",
                format!(
                    "{} ({} more than people)",
                    self.human_ids, self.extra_human_ids
                ),
            ),
            ("coverage by the main track(s)", pct(self.coverage)),
            (
                "Drone track ids / frames",
                format!("{} / {}", self.drone_ids, self.drone_frames),
            ),
            (
                "other-class track ids / frames",
                format!("{} / {}", self.other_ids, self.other_frames),
            ),
        ];
        table(&self.label, self.people, &rows)
    }

    fn metrics(&self) -> Metrics {
        let figures = [
            ("exact_ratio", self.exact_ratio),
            ("exact_ratio_after_start", self.exact_ratio_after_start),
            ("human_ids", self.human_ids as f64),
            ("extra_human_ids", self.extra_human_ids as f64),
            ("coverage", self.coverage),
            ("drone_ids", self.drone_ids as f64),
            ("drone_frames", self.drone_frames as f64),
            ("other_ids", self.other_ids as f64),
            ("frames", self.frames as f64),
        ];
        Metrics::from_rows(&self.label, [("all", figures)])
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use runtime_sdk::schemas::{Header, Track};

    fn frame(tracks: &[(u32, Class)]) -> Tracks {
        let tracks = tracks
            .iter()
            .map(|&(id, class)| Track {
                id,
                class,
                ..Default::default()
            })
            .collect();
        Tracks {
            header: Header::default(),
            tracks,
        }
    }

    #[test]
    fn one_person_one_track_after_confirmation() {
        let mut e = CountEval::new(1);
        for _ in 0..2 {
            e.push(&frame(&[]));
        }
        for _ in 0..8 {
            e.push(&frame(&[(4, Class::Human)]));
        }
        let r = e.report("walk");
        assert_eq!(
            (
                r.frames,
                r.human_ids,
                r.extra_human_ids,
                r.first_human_frame
            ),
            (10, 1, 0, Some(2))
        );
        assert_eq!(
            (r.exact_ratio, r.exact_ratio_after_start, r.coverage),
            (0.8, 1.0, 1.0)
        );
        assert_eq!(r.metrics().get("coverage"), Some(1.0));
    }

    #[test]
    fn duplicates_new_ids_and_drones_are_counted() {
        let mut e = CountEval::new(1);
        e.push(&frame(&[(1, Class::Human)]));
        e.push(&frame(&[(1, Class::Human), (2, Class::Human)])); // a duplicate: not exactly 1
        e.push(&frame(&[(2, Class::Human), (7, Class::Drone)]));
        e.push(&frame(&[(3, Class::Noise)])); // the person lost, a noise track
        e.push(&frame(&[(5, Class::Human)]));
        e.push(&frame(&[(5, Class::Human)]));
        e.push(&frame(&[(5, Class::Human)]));
        let r = e.report("x");
        assert_eq!(
            (r.human_ids, r.extra_human_ids, r.drone_ids, r.drone_frames),
            (3, 2, 1, 1)
        );
        assert_eq!((r.other_ids, r.other_frames), (1, 1));
        assert_eq!(r.exact_ratio, 5.0 / 7.0);
        // Main track: id 5, 3 of the 7 frames since the first Human track (not 3 of its own 3).
        assert_eq!(r.coverage, 3.0 / 7.0);
        assert!(
            r.table()
                .contains("Human track ids                          3 (2 more than people)"),
            "{}",
            r.table()
        );
    }

    #[test]
    fn no_tracks_at_all_scores_zero_not_nan() {
        let mut e = CountEval::new(2);
        e.push(&frame(&[]));
        let r = e.report("empty");
        assert_eq!(
            (r.exact_ratio, r.coverage, r.first_human_frame),
            (0.0, 0.0, None)
        );
        assert!(
            r.table()
                .contains("first Human track                        never"),
            "{}",
            r.table()
        );
        assert_eq!(CountEval::new(0).report("none").exact_ratio, 0.0);
    }
}
