//! Scoring clusters against ground truth, for dataset and evaluation sinks: joining a
//! per-cluster message with its `ClusteredCloud` and `GroundTruth` by seq, and the truth
//! object that contributed most points to each cluster.

use crate::join::{insert, trim};
use schemas::{
    Class, ClusteredCloud, GroundTruth, Header, Message, Point, PointCloud, TruthObject,
};
use std::collections::BTreeMap;

/// Truth id (and dataset label) of clutter, ghosts, floor and anything not an object.
pub const NOISE: i32 = -1;

/// A simulator's frame `seq` at `rate_hz`: the cloud and its truth under one header, so
/// every simulator stamps and labels its frames alike.
pub fn simulated_frame(
    seq: u64,
    rate_hz: f32,
    frame_id: &str,
    scenario: String,
    points: Vec<Point>,
    objects: Vec<TruthObject>,
    point_labels: Vec<i32>,
) -> (PointCloud, GroundTruth) {
    let header = Header {
        seq,
        stamp_ns: (seq as f64 * 1e9 / rate_hz as f64) as u64,
        frame_id: frame_id.to_string(),
    };
    let cloud = PointCloud {
        header: header.clone(),
        points,
    };
    let truth = GroundTruth {
        header,
        scenario,
        objects,
        point_labels,
    };
    (cloud, truth)
}

/// The three messages of one seq: a per-cluster message (features, vectors, …), the
/// clusters it describes, and their truth.
#[derive(Clone, Debug, PartialEq)]
pub struct ClusterFrame<T> {
    pub items: T,
    pub clusters: ClusteredCloud,
    pub truth: GroundTruth,
}

/// Joins the three inputs by `header.seq`, in any arrival order, with bounded buffers.
pub struct ClusterJoin<T> {
    max_pending: usize,
    items: BTreeMap<u64, T>,
    clusters: BTreeMap<u64, ClusteredCloud>,
    truths: BTreeMap<u64, GroundTruth>,
    /// Messages pushed out of a full buffer, or replaced by a later one of the same seq.
    pub evicted: u64,
    overflow: crate::join::Overflow,
}

impl<T: Message> ClusterJoin<T> {
    /// At most `max_pending` messages wait per input (at least 1).
    pub fn new(max_pending: usize) -> ClusterJoin<T> {
        ClusterJoin {
            max_pending: max_pending.max(1),
            items: BTreeMap::new(),
            clusters: BTreeMap::new(),
            truths: BTreeMap::new(),
            evicted: 0,
            overflow: Default::default(),
        }
    }

    pub fn push_items(&mut self, m: T) -> Option<ClusterFrame<T>> {
        let seq = m.header().seq;
        self.evicted += insert(&mut self.items, m) as u64;
        self.complete(seq)
    }

    pub fn push_clusters(&mut self, m: ClusteredCloud) -> Option<ClusterFrame<T>> {
        let seq = m.header.seq;
        self.evicted += insert(&mut self.clusters, m) as u64;
        self.complete(seq)
    }

    pub fn push_truth(&mut self, m: GroundTruth) -> Option<ClusterFrame<T>> {
        let seq = m.header.seq;
        self.evicted += insert(&mut self.truths, m) as u64;
        self.complete(seq)
    }

    /// Messages still waiting for a partner.
    pub fn pending(&self) -> usize {
        self.items.len() + self.clusters.len() + self.truths.len()
    }

    /// Takes frame `seq` out if it is whole, then trims the buffers. In that order, so a
    /// message that completes its frame is never the one evicted.
    fn complete(&mut self, seq: u64) -> Option<ClusterFrame<T>> {
        let whole = self.items.contains_key(&seq)
            && self.clusters.contains_key(&seq)
            && self.truths.contains_key(&seq);
        let frame = match whole {
            true => match (
                self.items.remove(&seq),
                self.clusters.remove(&seq),
                self.truths.remove(&seq),
            ) {
                (Some(items), Some(clusters), Some(truth)) => Some(ClusterFrame {
                    items,
                    clusters,
                    truth,
                }),
                _ => None,
            },
            false => None,
        };
        let max = self.max_pending;
        let dropped = trim(&mut self.items, max)
            + trim(&mut self.clusters, max)
            + trim(&mut self.truths, max);
        self.evicted += dropped;
        self.overflow.note(dropped, max);
        frame
    }

    /// Whether a full buffer has dropped a message (and the warning was logged).
    pub fn overflowed(&self) -> bool {
        self.overflow.warned
    }
}

/// The truth object that contributed most points to a cluster.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Majority {
    /// Object id, or [`NOISE`] when non-object points are the majority.
    pub object_id: i32,
    /// Points of the cluster from `object_id`.
    pub count: usize,
    /// Points of the cluster that were counted.
    pub total: usize,
}

impl Majority {
    /// Share of the cluster's points from the majority (in (0, 1]).
    pub fn purity(&self) -> f32 {
        if self.total == 0 {
            0.0
        } else {
            (self.count as f64 / self.total as f64) as f32
        }
    }
}

/// The majority of every cluster label ≥ 0, over the points `counted` accepts (those the
/// caller's features use, so that `total` matches them). `truth_labels` is paired with the
/// points by index; the caller checks the lengths. Truth ids below 0 all count as
/// [`NOISE`]. Ties go to the smaller id; since [`NOISE`] is −1, noise wins every tie
/// against an object: a cluster that is half clutter is not a confident example.
pub fn majorities(
    clusters: &ClusteredCloud,
    truth_labels: &[i32],
    counted: impl Fn(&Point) -> bool,
) -> BTreeMap<i32, Majority> {
    let mut counts: BTreeMap<i32, BTreeMap<i32, usize>> = BTreeMap::new();
    for ((p, &cluster), &id) in clusters
        .points
        .iter()
        .zip(&clusters.labels)
        .zip(truth_labels)
    {
        if cluster >= 0 && counted(p) {
            *counts
                .entry(cluster)
                .or_default()
                .entry(id.max(NOISE))
                .or_default() += 1;
        }
    }
    counts
        .into_iter()
        .map(|(cluster, ids)| {
            let total = ids.values().sum();
            // Ascending ids and a strict `>`: the first (smallest) id of a tie stays.
            let mut best = Majority {
                object_id: NOISE,
                count: 0,
                total,
            };
            for (id, count) in ids {
                if count > best.count {
                    best = Majority {
                        object_id: id,
                        count,
                        total,
                    };
                }
            }
            (cluster, best)
        })
        .collect()
}

/// The dataset label of a majority id: [`NOISE`] for noise, else `label` of the object's
/// class in `truth.objects`. `None` for an object the truth does not list, or of a class
/// `label` has no label for: the caller writes label [`NOISE`] and counts it.
pub fn class_label(
    truth: &GroundTruth,
    object_id: i32,
    label: impl Fn(Class) -> Option<i32>,
) -> Option<i32> {
    if object_id < 0 {
        return Some(NOISE);
    }
    let object = truth
        .objects
        .iter()
        .find(|o| i64::from(o.id) == i64::from(object_id))?;
    label(object.class)
}

/// What a labelled-dataset sink wrote: rows per label −1, 0, 1 and how many rows had a
/// majority object of no trained class. Shared by the feature and vector dataset sinks.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct LabelTally {
    pub rows: u64,
    pub frames: u64,
    /// Rows per label −1, 0, 1 (index label + 1).
    pub balance: [u64; 3],
    /// Rows whose majority object is of neither class (written with label −1).
    pub unclassed: u64,
}

impl LabelTally {
    /// One row of `label` (−1, 0 or 1; anything else is counted as a row only).
    pub fn row(&mut self, label: i32) {
        self.rows += 1;
        if let Some(n) = usize::try_from(label + 1)
            .ok()
            .and_then(|i| self.balance.get_mut(i))
        {
            *n += 1;
        }
    }

    /// The end-of-run summary: `names` are labels −1, 0, 1 (e.g. noise, drone, human).
    pub fn summary(&self, output: &str, names: [&str; 3], evicted: u64, pending: usize) -> String {
        let mut s = format!("{output}: {} rows from {} frames\n", self.rows, self.frames);
        for (i, name) in names.iter().enumerate() {
            let n = self.balance[i];
            let pct = if self.rows == 0 {
                0.0
            } else {
                n as f64 * 100.0 / self.rows as f64
            };
            s += &format!(
                "  label {:>2} ({name}): {n:>8} ({pct:5.1} %)\n",
                i as i32 - 1
            );
        }
        s += &format!("  evicted: {evicted}, unmatched at end: {pending}\n");
        if self.unclassed > 0 {
            s += &format!(
                "  {} rows of objects that are neither {} nor {} (label -1)\n",
                self.unclassed, names[1], names[2]
            );
        }
        s
    }
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;
    use schemas::{ClusterFeatures, Header};

    pub(crate) fn header(seq: u64) -> Header {
        Header {
            seq,
            ..Default::default()
        }
    }

    /// The three messages of frame `seq`, empty but for their header.
    pub(crate) fn empty_frame(seq: u64) -> (GroundTruth, ClusterFeatures, ClusteredCloud) {
        (
            GroundTruth {
                header: header(seq),
                ..Default::default()
            },
            ClusterFeatures {
                header: header(seq),
                ..Default::default()
            },
            ClusteredCloud {
                header: header(seq),
                ..Default::default()
            },
        )
    }

    #[test]
    fn a_frame_is_whole_in_any_arrival_order_and_buffers_are_bounded() {
        let mut j: ClusterJoin<ClusterFeatures> = ClusterJoin::new(2);
        let (truth, items, clusters) = empty_frame(1);
        assert!(j.push_truth(truth).is_none());
        assert!(j.push_items(items).is_none());
        let f = j.push_clusters(clusters).unwrap();
        assert_eq!(
            (f.items.header.seq, f.truth.header.seq, j.pending()),
            (1, 1, 0)
        );
        for seq in 2..6 {
            j.push_truth(empty_frame(seq).0);
        }
        assert_eq!(
            (j.pending(), j.evicted, j.overflowed()),
            (2, 2, true),
            "the two oldest truths went, and that was warned about"
        );
    }

    #[test]
    fn majority_counts_only_accepted_points_and_noise_wins_ties() {
        let p = |x: f32| Point {
            x,
            ..Default::default()
        };
        let clusters = ClusteredCloud {
            points: vec![p(0.0), p(1.0), p(f32::NAN), p(2.0), p(3.0)],
            labels: vec![0, 0, 0, 1, 1],
            ..Default::default()
        };
        let m = majorities(&clusters, &[7, 7, 9, -3, 4], |p| p.x.is_finite());
        assert_eq!(
            m[&0],
            Majority {
                object_id: 7,
                count: 2,
                total: 2
            }
        );
        // One clutter point (−3 counts as NOISE) against one of object 4: noise wins.
        assert_eq!((m[&1].object_id, m[&1].purity()), (NOISE, 0.5));
    }

    #[test]
    fn a_class_label_is_noise_the_mapped_class_or_none() {
        let object = |id, class| schemas::TruthObject {
            id,
            class,
            ..Default::default()
        };
        let truth = GroundTruth {
            objects: vec![object(3, Class::Human), object(4, Class::Drone)],
            ..Default::default()
        };
        let human_only = |c: Class| (c == Class::Human).then_some(1);
        assert_eq!(class_label(&truth, -1, human_only), Some(NOISE));
        assert_eq!(class_label(&truth, 3, human_only), Some(1));
        assert_eq!(
            class_label(&truth, 4, human_only),
            None,
            "a class of no label"
        );
        assert_eq!(
            class_label(&truth, 9, human_only),
            None,
            "an object not listed"
        );
    }

    #[test]
    fn a_label_tally_counts_rows_per_label_and_says_so() {
        let mut t = LabelTally::default();
        for label in [-1, 0, 1, 1, 7] {
            t.row(label);
        }
        t.frames = 2;
        t.unclassed = 1;
        assert_eq!(
            (t.rows, t.balance),
            (5, [1, 1, 2]),
            "label 7 is a row of no label"
        );
        let s = t.summary("out.csv", ["noise", "drone", "human"], 3, 1);
        assert!(s.starts_with("out.csv: 5 rows from 2 frames\n"), "{s}");
        assert!(s.contains("label  1 (human):        2 ( 40.0 %)"), "{s}");
        assert!(s.contains("evicted: 3, unmatched at end: 1"), "{s}");
        assert!(
            s.contains("1 rows of objects that are neither drone nor human (label -1)"),
            "{s}"
        );
    }
}
