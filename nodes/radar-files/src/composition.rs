//! What a recording contains, printed by `recording-sink` at end of stream: enough to
//! see at a glance whether a data set is balanced.

use runtime_sdk::schemas::{GroundTruth, PointCloud};
use std::collections::{BTreeMap, BTreeSet};
use std::fmt;

/// Per scene type (the scenario name up to its first `-`: `human`, `above`, `multi`, …).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct TypeStats {
    pub scenarios: BTreeSet<String>,
    pub frames: u64,
    pub points: u64,
    /// Points whose truth label names an object (the rest is clutter, ghosts, furniture).
    pub object_points: u64,
}

#[derive(Clone, Debug, Default, PartialEq)]
pub struct Composition {
    pub frames: u64,
    pub with_truth: u64,
    pub points_total: u64,
    pub points_min: Option<usize>,
    pub points_max: usize,
    /// Frames with truth, by scene type.
    pub per_type: BTreeMap<String, TypeStats>,
    /// Frames with truth by object count: 0, 1, 2, 3, 4 or more.
    pub objects_histogram: [u64; 5],
}

impl Composition {
    pub fn add(&mut self, cloud: &PointCloud, truth: Option<&GroundTruth>) {
        let n = cloud.points.len();
        self.frames += 1;
        self.points_total += n as u64;
        self.points_min = Some(self.points_min.map_or(n, |m| m.min(n)));
        self.points_max = self.points_max.max(n);
        if let Some(truth) = truth {
            self.with_truth += 1;
            let name = if truth.scenario.is_empty() { "(unnamed)" } else { truth.scenario.as_str() };
            let kind = name.split('-').next().unwrap_or(name);
            let stats = self.per_type.entry(kind.to_string()).or_default();
            if !stats.scenarios.contains(name) {
                stats.scenarios.insert(name.to_string());
            }
            stats.frames += 1;
            stats.points += n as u64;
            stats.object_points += truth.point_labels.iter().filter(|l| **l >= 0).count() as u64;
            self.objects_histogram[truth.objects.len().min(4)] += 1;
        }
    }
}

impl fmt::Display for Composition {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        writeln!(f, "{} frames written, {} with truth", self.frames, self.with_truth)?;
        let mean = if self.frames == 0 { 0.0 } else { self.points_total as f64 / self.frames as f64 };
        writeln!(
            f,
            "  points per frame: mean {mean:.1}, min {}, max {}",
            self.points_min.unwrap_or(0),
            self.points_max
        )?;
        if !self.per_type.is_empty() {
            writeln!(
                f,
                "  {:<12} {:>9} {:>8} {:>13} {:>14}",
                "scene type", "scenarios", "frames", "points/frame", "object points"
            )?;
            for (kind, t) in &self.per_type {
                let per_frame = t.points as f64 / t.frames.max(1) as f64;
                let share = 100.0 * t.object_points as f64 / t.points.max(1) as f64;
                writeln!(f, "  {kind:<12} {:>9} {:>8} {per_frame:>13.1} {share:>13.0} %", t.scenarios.len(), t.frames)?;
            }
        }
        let h = &self.objects_histogram;
        write!(
            f,
            "  objects per frame (truth frames): 0: {}, 1: {}, 2: {}, 3: {}, 4+: {}",
            h[0], h[1], h[2], h[3], h[4]
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use runtime_sdk::schemas::{Point, TruthObject};

    #[test]
    fn counts_points_scenarios_and_objects() {
        let mut c = Composition::default();
        let cloud = |n| PointCloud { points: vec![Point::default(); n], ..PointCloud::default() };
        let truth = |scenario: &str, objects| GroundTruth {
            scenario: scenario.into(),
            objects: vec![TruthObject::default(); objects],
            ..GroundTruth::default()
        };
        c.add(&cloud(10), Some(&truth("walk", 1)));
        c.add(&cloud(0), Some(&truth("walk", 6)));
        c.add(&cloud(20), Some(&truth("drone", 0)));
        c.add(&cloud(2), None);
        assert_eq!((c.frames, c.with_truth, c.points_min, c.points_max), (4, 3, Some(0), 20));
        assert_eq!(c.objects_histogram, [1, 1, 0, 0, 1]);
        let text = c.to_string();
        assert!(text.contains("mean 8.0, min 0, max 20"), "{text}");
        assert!(
            text.lines().any(|l| l.split_whitespace().collect::<Vec<_>>() == ["walk", "1", "2", "5.0", "0", "%"]),
            "{text}"
        );
        assert!(text.lines().any(|l| l.trim_start().starts_with("drone") && l.contains(" 20.0")), "{text}");
        assert!(text.contains("0: 1, 1: 1, 2: 0, 3: 0, 4+: 1"), "{text}");
    }
}
