//! Accuracy of one parameter set: the per-scene table, its header and rows, and `score`.

use crate::frames::Frame;
use crate::{MIN_PURITY, MIN_RECALL};
use node_clustering::{DynamicDbscanParams, dynamic_dbscan};
use node_eval::evaluator::Group;
use node_eval::metrics;
use std::collections::BTreeMap;

#[derive(Default)]
pub struct Table {
    groups: BTreeMap<String, Group>,
    all: Group,
    /// The proposed eval rule (not cluster-eval's): objects with fewer than
    /// `IGNORE_BELOW` points are not objects (their points count as clutter).
    proposal: Group,
}

/// Proposed eval rule: an object needs this many points in the frame to count
/// (`--ignore-below K`, default 4).
pub static IGNORE_BELOW: std::sync::atomic::AtomicUsize = std::sync::atomic::AtomicUsize::new(4);

impl Table {
    fn add(&mut self, scene: &str, above: &str, m: &metrics::FrameMetrics) {
        self.groups
            .entry(scene.to_string())
            .or_default()
            .add(m, m.correct);
        if !above.is_empty() {
            self.groups
                .entry(above.to_string())
                .or_default()
                .add(m, m.correct);
        }
        self.all.add(m, m.correct);
    }
    fn acc(g: &Group) -> f64 {
        g.row("").frame_accuracy_pct
    }
}

const COLUMNS: [&str; 11] = [
    "human", "drone", "above", "behind", "front", "left", "right", "multi", "above-p1", "above-p2",
    "above-p3",
];

pub fn header(name_width: usize) {
    print!("{:<name_width$} {:>6}", "variant", "all");
    for c in COLUMNS {
        print!(" {:>6}", c.replace("above-", "ab-"));
    }
    let k = IGNORE_BELOW.load(std::sync::atomic::Ordering::Relaxed);
    println!(
        " {:>9} {:>7} {:>6}",
        "clus/obj",
        format!("ign<{k}"),
        "us/fr"
    );
}

pub fn print_row(name: &str, name_width: usize, t: &Table, micros_per_frame: f64) {
    print!("{:<name_width$} {:>6.1}", name, Table::acc(&t.all));
    for c in COLUMNS {
        match t.groups.get(c) {
            Some(g) => print!(" {:>6.1}", Table::acc(g)),
            None => print!(" {:>6}", "-"),
        }
    }
    let r = t.all.row("all");
    println!(
        " {:>4.2}/{:.2} {:>7.1} {:>6.1}",
        r.mean_clusters,
        r.mean_objects,
        t.proposal.row("").detectable_accuracy_pct,
        micros_per_frame
    );
}

pub fn labels_of(
    points: &[[f32; 3]],
    params: &DynamicDbscanParams,
) -> node_clustering::DynamicClustering {
    dynamic_dbscan(points, params).expect("valid params")
}

/// The table and the mean clustering time per frame (µs, scoring excluded).
pub fn score(frames: &[Frame], params: &DynamicDbscanParams) -> (Table, f64) {
    let mut t = Table::default();
    let mut spent = std::time::Duration::ZERO;
    for f in frames {
        let start = std::time::Instant::now();
        let out = labels_of(&f.points, params);
        spent += start.elapsed();
        let m = metrics::evaluate(&out.labels, &f.truth, MIN_RECALL, MIN_PURITY);
        t.add(&f.scene, &f.above, &m);
        let k = IGNORE_BELOW.load(std::sync::atomic::Ordering::Relaxed);
        let detectable =
            metrics::detectable_correct(&out.labels, &f.truth, MIN_RECALL, MIN_PURITY, k);
        t.proposal.add(&m, detectable);
    }
    (t, spent.as_secs_f64() * 1e6 / frames.len().max(1) as f64)
}
