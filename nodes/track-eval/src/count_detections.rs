//! `detection-count-eval`: `count-eval`'s known count, on detections instead of tracks. On
//! a recording without positions (RadHAR's one person) it says how often a frame holds
//! exactly N Human detections, fewer (the person missed or called Noise), or more (a split
//! or a false one), and how often a Drone detection appears.

use runtime_sdk::evaluator::EvalReport;
use runtime_sdk::schemas::{Class, Detections, Metrics};
use serde::Serialize;

#[derive(Debug, Default)]
pub struct DetectionCount {
    people: usize,
    frames: u64,
    exact: u64,
    fewer: u64,
    more: u64,
    drone_frames: u64,
}

#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct DetectionCountReport {
    pub label: String,
    pub people: usize,
    pub frames: u64,
    /// Frames with exactly `people` Human detections.
    pub exact_ratio: f64,
    /// Frames with fewer.
    pub fewer_ratio: f64,
    /// Frames with more.
    pub more_ratio: f64,
    /// Frames with at least one Drone detection.
    pub drone_frames: u64,
}

impl DetectionCount {
    pub fn new(people: usize) -> Self {
        DetectionCount {
            people,
            ..Default::default()
        }
    }

    pub fn push(&mut self, d: &Detections) {
        self.frames += 1;
        let humans = d
            .detections
            .iter()
            .filter(|d| d.class == Class::Human)
            .count();
        match humans.cmp(&self.people) {
            std::cmp::Ordering::Equal => self.exact += 1,
            std::cmp::Ordering::Less => self.fewer += 1,
            std::cmp::Ordering::Greater => self.more += 1,
        }
        self.drone_frames += u64::from(d.detections.iter().any(|d| d.class == Class::Drone));
    }

    pub fn report(&self, label: &str) -> DetectionCountReport {
        let ratio = |n: u64| {
            if self.frames == 0 {
                0.0
            } else {
                n as f64 / self.frames as f64
            }
        };
        DetectionCountReport {
            label: label.to_string(),
            people: self.people,
            frames: self.frames,
            exact_ratio: ratio(self.exact),
            fewer_ratio: ratio(self.fewer),
            more_ratio: ratio(self.more),
            drone_frames: self.drone_frames,
        }
    }
}

impl EvalReport for DetectionCountReport {
    fn table(&self) -> String {
        let pct = |r: f64| format!("{:.1} %", 100.0 * r);
        let n = self.people;
        let rows = [
            ("frames", self.frames.to_string()),
            (
                &*format!("frames with exactly {n} Human detection(s)"),
                pct(self.exact_ratio),
            ),
            ("  with fewer", pct(self.fewer_ratio)),
            ("  with more", pct(self.more_ratio)),
            (
                "frames with a Drone detection",
                self.drone_frames.to_string(),
            ),
        ];
        crate::count::table(&self.label, n, &rows)
    }

    fn metrics(&self) -> Metrics {
        let figures = [
            ("exact_ratio", self.exact_ratio),
            ("fewer_ratio", self.fewer_ratio),
            ("more_ratio", self.more_ratio),
            ("drone_frames", self.drone_frames as f64),
            ("frames", self.frames as f64),
        ];
        Metrics::from_rows(&self.label, [("all", figures)])
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use runtime_sdk::schemas::{Detection, Header};

    fn frame(classes: &[Class]) -> Detections {
        let detections = classes
            .iter()
            .map(|&class| Detection {
                class,
                ..Default::default()
            })
            .collect();
        Detections {
            header: Header::default(),
            detections,
        }
    }

    #[test]
    fn frames_are_exact_fewer_or_more_and_drones_are_counted() {
        let mut e = DetectionCount::new(1);
        e.push(&frame(&[Class::Human, Class::Noise]));
        e.push(&frame(&[Class::Noise]));
        e.push(&frame(&[]));
        e.push(&frame(&[Class::Human, Class::Human]));
        e.push(&frame(&[Class::Human, Class::Drone]));
        let r = e.report("walk");
        assert_eq!((r.frames, r.drone_frames), (5, 1));
        assert_eq!(
            (r.exact_ratio, r.fewer_ratio, r.more_ratio),
            (0.4, 0.4, 0.2)
        );
        assert_eq!(r.metrics().get("more_ratio"), Some(0.2));
        let table = r.table();
        assert!(
            table.contains("frames with exactly 1 Human detection(s) 40.0 %"),
            "{table}"
        );
    }

    #[test]
    fn no_frames_scores_zero_not_nan() {
        let r = DetectionCount::new(2).report("empty");
        assert_eq!(
            (r.exact_ratio, r.fewer_ratio, r.more_ratio),
            (0.0, 0.0, 0.0)
        );
        // Zero people: a frame without Human detections is exact.
        let mut e = DetectionCount::new(0);
        e.push(&frame(&[Class::Noise]));
        assert_eq!(e.report("none").exact_ratio, 1.0);
    }
}
