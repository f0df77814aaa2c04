//! Why are Dynamic-DBSCAN frames wrong? Runs the radar simulator and
//! `node_clustering::dynamic_dbscan` directly (no runtime), scores every frame with
//! `node_eval::metrics::evaluate` (the `cluster-eval` rule) and
//!
//! 1. classifies each wrong frame of the defaults by its cause, per scene type;
//! 2. prints the points per object per frame (humans vs drones), the eps chosen, and the
//!    geometry of split pieces versus drone-above-head pairs (what a merge guard sees);
//! 3. prints the accuracy table of parameter / algorithm-choice variants.
//!
//! ```sh
//! cargo run --release -p node-eval --example why_wrong                 # everything
//! cargo run --release -p node-eval --example why_wrong -- --scenario all --skip-variants
//! ```
//!
//! Options: `--scenario paper|all|<name>` (default `paper`, the 210 × 360 frames of
//! `graphs/compare-clustering.yaml`), `--frames N` (per scenario), `--skip-causes`,
//! `--skip-variants`, `--only NAME[,NAME…]` (variants whose name contains one of them),
//! `--ignore-below K` (the proposed eval rule's column `ign<K`: objects with fewer than K
//! points are left out of the frame, default 4; cluster-eval itself is unchanged).
//! Single-threaded: about 4 s per variant on the full set.

use node_clustering::dynamic::HeightOf;
use node_clustering::{DistanceMode, DynamicDbscanParams, dynamic_dbscan};
use node_eval::evaluator::{Group, scenario_type};
use node_eval::metrics;
use node_radar_sim::{SimConfig, Simulator};
use runtime_sdk::schemas::Class;
use std::collections::BTreeMap;

const MIN_RECALL: f64 = 0.8;
const MIN_PURITY: f64 = 0.8;

struct Frame {
    scene: String,
    /// `above-p1` … for the drone-above-head scenes (gap 0.3 / 0.75 / 1.2 m), else empty.
    above: String,
    points: Vec<[f32; 3]>,
    truth: Vec<i32>,
    /// id → (class, truth position).
    objects: BTreeMap<i32, (Class, [f32; 3])>,
}

fn simulate(scenario: &str, frames: u64) -> Vec<Frame> {
    let sim = Simulator::new(SimConfig {
        scenario: scenario.into(),
        frames,
        ..SimConfig::default()
    })
    .expect("sim config");
    (0..sim.total_frames())
        .map(|seq| {
            let f = sim.frame(seq).expect("in range");
            Frame {
                scene: scenario_type(&f.truth.scenario),
                above: if f.truth.scenario.starts_with("above-") {
                    f.truth.scenario[..8].to_string()
                } else {
                    String::new()
                },
                points: f.cloud.points.iter().map(|p| [p.x, p.y, p.z]).collect(),
                truth: f.truth.point_labels,
                objects: f
                    .truth
                    .objects
                    .iter()
                    .map(|o| (o.id as i32, (o.class, o.position)))
                    .collect(),
            }
        })
        .collect()
}

// ---------------------------------------------------------------------------------------
// Accuracy of one parameter set

#[derive(Default)]
struct Table {
    groups: BTreeMap<String, Group>,
    all: Group,
    /// The proposed eval rule (not cluster-eval's): objects with fewer than
    /// `IGNORE_BELOW` points are not objects (their points count as clutter).
    proposal: Group,
}

/// Proposed eval rule: an object needs this many points in the frame to count
/// (`--ignore-below K`, default 4).
static IGNORE_BELOW: std::sync::atomic::AtomicUsize = std::sync::atomic::AtomicUsize::new(4);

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

fn header(name_width: usize) {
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

fn print_row(name: &str, name_width: usize, t: &Table, micros_per_frame: f64) {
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

fn labels_of(
    points: &[[f32; 3]],
    params: &DynamicDbscanParams,
) -> node_clustering::DynamicClustering {
    dynamic_dbscan(points, params).expect("valid params")
}

/// The table and the mean clustering time per frame (µs, scoring excluded).
fn score(frames: &[Frame], params: &DynamicDbscanParams) -> (Table, f64) {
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

// ---------------------------------------------------------------------------------------
// Causes

#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
enum Cause {
    FewPoints,
    ClutterCluster,
    SplitFixedBy2d,
    Split,
    MergedAbove,
    MergedSide,
    Missed,
    LowRecall,
    LowPurity,
    Other,
}

impl Cause {
    const ALL: [Cause; 10] = [
        Cause::FewPoints,
        Cause::ClutterCluster,
        Cause::SplitFixedBy2d,
        Cause::Split,
        Cause::MergedAbove,
        Cause::MergedSide,
        Cause::Missed,
        Cause::LowRecall,
        Cause::LowPurity,
        Cause::Other,
    ];
    fn name(self) -> &'static str {
        match self {
            Cause::FewPoints => "object < min_pts points",
            Cause::ClutterCluster => "clutter cluster (extra)",
            Cause::SplitFixedBy2d => "split, plain 2-D merge fixes",
            Cause::Split => "split, 2-D merge wouldn't",
            Cause::MergedAbove => "merged: drone above",
            Cause::MergedSide => "merged: side by side",
            Cause::Missed => "object missed (>=min_pts)",
            Cause::LowRecall => "right count, recall < 0.8",
            Cause::LowPurity => "right count, purity < 0.8",
            Cause::Other => "other",
        }
    }
}

/// Per-frame overlap bookkeeping: which cluster holds most of each object, who owns each
/// cluster (majority truth label, −1 = clutter).
struct Overlap {
    /// object id → (points, cluster → points).
    objects: BTreeMap<i32, (usize, BTreeMap<i32, usize>)>,
    /// cluster → (points, owner).
    clusters: BTreeMap<i32, (usize, i32)>,
}

fn overlap(labels: &[i32], truth: &[i32]) -> Overlap {
    let mut objects: BTreeMap<i32, (usize, BTreeMap<i32, usize>)> = BTreeMap::new();
    let mut per_cluster: BTreeMap<i32, BTreeMap<i32, usize>> = BTreeMap::new();
    for (&c, &t) in labels.iter().zip(truth) {
        if t >= 0 {
            let e = objects.entry(t).or_default();
            e.0 += 1;
            if c >= 0 {
                *e.1.entry(c).or_default() += 1;
            }
        }
        if c >= 0 {
            *per_cluster.entry(c).or_default().entry(t).or_default() += 1;
        }
    }
    let clusters = per_cluster
        .into_iter()
        .map(|(c, m)| {
            let n = m.values().sum();
            // Majority; ties to the lower label (clutter first: a tie is not an object's).
            let owner = m
                .iter()
                .fold((-2, 0), |b, (&t, &k)| if k > b.1 { (t, k) } else { b })
                .0;
            (c, (n, owner))
        })
        .collect();
    Overlap { objects, clusters }
}

fn main_cluster(ov: &Overlap, object: i32) -> Option<i32> {
    ov.objects[&object]
        .1
        .iter()
        .fold(None, |b: Option<(i32, usize)>, (&c, &k)| match b {
            Some((_, bk)) if bk >= k => b,
            _ => Some((c, k)),
        })
        .map(|(c, _)| c)
}

fn classify(f: &Frame, labels: &[i32], min_pts: usize, fixed_by_2d: bool) -> Cause {
    let ov = overlap(labels, &f.truth);
    let (nc, no) = (ov.clusters.len(), ov.objects.len());
    if ov.objects.values().any(|(n, _)| *n < min_pts) {
        return Cause::FewPoints;
    }
    if nc > no {
        if ov.clusters.values().any(|&(_, owner)| owner < 0) {
            return Cause::ClutterCluster;
        }
        return if fixed_by_2d {
            Cause::SplitFixedBy2d
        } else {
            Cause::Split
        };
    }
    if nc < no {
        // Two objects whose main clusters coincide: merged.
        let mains: Vec<(i32, Option<i32>)> = ov
            .objects
            .keys()
            .map(|&o| (o, main_cluster(&ov, o)))
            .collect();
        for (i, &(a, ca)) in mains.iter().enumerate() {
            for &(b, cb) in &mains[i + 1..] {
                if ca.is_some() && ca == cb {
                    let (pa, pb) = (f.objects[&a].1, f.objects[&b].1);
                    let flat = ((pa[0] - pb[0]).powi(2) + (pa[1] - pb[1]).powi(2)).sqrt();
                    return if flat < 0.6 {
                        Cause::MergedAbove
                    } else {
                        Cause::MergedSide
                    };
                }
            }
        }
        if mains.iter().any(|(_, c)| c.is_none()) {
            return Cause::Missed;
        }
        // Its main cluster is owned by clutter or another object.
        return Cause::Missed;
    }
    if nc == no {
        // Matching failed a threshold; which one, for the object-wise best cluster.
        let recall_ok = ov.objects.iter().all(|(&o, (n, _))| {
            main_cluster(&ov, o)
                .is_some_and(|c| ov.objects[&o].1[&c] as f64 / *n as f64 >= MIN_RECALL)
        });
        return if recall_ok {
            Cause::LowPurity
        } else {
            Cause::LowRecall
        };
    }
    Cause::Other
}

fn quantiles(mut v: Vec<f32>, qs: &[f64]) -> Vec<f32> {
    if v.is_empty() {
        return qs.iter().map(|_| f32::NAN).collect();
    }
    v.sort_by(f32::total_cmp);
    qs.iter()
        .map(|q| v[((v.len() - 1) as f64 * q).round() as usize])
        .collect()
}

/// Cluster geometry for the merge guard: centroid (x, y, z) and z range.
fn cluster_geometry(
    points: &[[f32; 3]],
    labels: &[i32],
) -> BTreeMap<i32, ([f32; 3], f32, f32, usize)> {
    let mut g: BTreeMap<i32, ([f64; 3], f32, f32, usize)> = BTreeMap::new();
    for (p, &l) in points.iter().zip(labels) {
        if l >= 0 {
            let e = g
                .entry(l)
                .or_insert(([0.0; 3], f32::INFINITY, f32::NEG_INFINITY, 0));
            (0..3).for_each(|d| e.0[d] += f64::from(p[d]));
            e.1 = e.1.min(p[2]);
            e.2 = e.2.max(p[2]);
            e.3 += 1;
        }
    }
    g.into_iter()
        .map(|(l, (s, lo, hi, n))| (l, (s.map(|x| (x / n as f64) as f32), lo, hi, n)))
        .collect()
}

fn causes(frames: &[Frame], params: &DynamicDbscanParams) {
    // "Would merging in 2-D have fixed it": the same run, merged in (x, y) without a guard.
    let flat = DynamicDbscanParams {
        merge_in_2d: true,
        merge_max_gap: None,
        ..params.clone()
    };
    let mut table: BTreeMap<String, BTreeMap<Cause, usize>> = BTreeMap::new();
    let mut wrong: BTreeMap<String, (usize, usize)> = BTreeMap::new();
    let mut points_per_object: BTreeMap<&str, BTreeMap<usize, usize>> = BTreeMap::new();
    let mut eps: BTreeMap<String, Vec<f32>> = BTreeMap::new();
    let mut steps: BTreeMap<String, [usize; 4]> = BTreeMap::new(); // raised, lowered, reverted, merged frames
    // Pairs of clusters before merging: same owner (a split object) vs a human and a drone.
    let mut same_owner: Vec<[f32; 3]> = Vec::new(); // (2-D dist, 3-D dist, vertical gap)
    let mut human_drone: Vec<[f32; 3]> = Vec::new();
    let no_merge = DynamicDbscanParams {
        merge_distance: 0.0,
        ..params.clone()
    };
    for f in frames {
        let out = labels_of(&f.points, params);
        let m = metrics::evaluate(&out.labels, &f.truth, MIN_RECALL, MIN_PURITY);
        let w = wrong.entry(f.scene.clone()).or_default();
        w.0 += 1;
        eps.entry(f.scene.clone()).or_default().push(out.eps);
        let s = steps.entry(f.scene.clone()).or_default();
        s[0] += (out.trace.raise_steps > 0) as usize;
        s[1] += (out.trace.lower_steps > 0 && !out.trace.lowering_reverted) as usize;
        s[2] += out.trace.lowering_reverted as usize;
        s[3] += (out.trace.merges > 0) as usize;
        let ov = overlap(&out.labels, &f.truth);
        for (&o, (n, _)) in &ov.objects {
            let class = if f.objects.get(&o).is_some_and(|(c, _)| *c == Class::Drone) {
                "drone"
            } else {
                "human"
            };
            *points_per_object
                .entry(class)
                .or_default()
                .entry(*n)
                .or_default() += 1;
        }
        // Geometry of the pre-merge clusters (same eps, no merging).
        if f.scene != "drone" {
            let pre = labels_of(&f.points, &no_merge);
            let pov = overlap(&pre.labels, &f.truth);
            let geo = cluster_geometry(&f.points, &pre.labels);
            let ids: Vec<i32> = geo.keys().copied().collect();
            for (i, &a) in ids.iter().enumerate() {
                for &b in &ids[i + 1..] {
                    let (oa, ob) = (pov.clusters[&a].1, pov.clusters[&b].1);
                    if oa < 0 || ob < 0 {
                        continue;
                    }
                    let (ga, gb) = (geo[&a], geo[&b]);
                    let d2 = ((ga.0[0] - gb.0[0]).powi(2) + (ga.0[1] - gb.0[1]).powi(2)).sqrt();
                    let d3 = (d2 * d2 + (ga.0[2] - gb.0[2]).powi(2)).sqrt();
                    let gap = (ga.1.max(gb.1) - ga.2.min(gb.2)).max(0.0);
                    let classes = (f.objects[&oa].0, f.objects[&ob].0);
                    if oa == ob {
                        same_owner.push([d2, d3, gap]);
                    } else if classes.0 != classes.1 && d2 < 0.6 {
                        human_drone.push([d2, d3, gap]);
                    }
                }
            }
        }
        if m.correct {
            continue;
        }
        w.1 += 1;
        let fixed = metrics::evaluate(
            &labels_of(&f.points, &flat).labels,
            &f.truth,
            MIN_RECALL,
            MIN_PURITY,
        )
        .correct;
        let cause = classify(f, &out.labels, params.min_pts, fixed);
        *table
            .entry(f.scene.clone())
            .or_default()
            .entry(cause)
            .or_default() += 1;
    }

    println!("\n## Causes of wrong frames ({params:?})\n");
    println!(
        "Share of the scene type's frames (%); one primary cause per wrong frame, in the order listed."
    );
    let scenes: Vec<String> = wrong.keys().cloned().collect();
    print!("{:<27}", "cause");
    for s in &scenes {
        print!(" {:>7}", s);
    }
    println!(" {:>7}", "all");
    let total: usize = wrong.values().map(|w| w.0).sum();
    for cause in Cause::ALL {
        print!("{:<27}", cause.name());
        let mut sum = 0;
        for s in &scenes {
            let k = table
                .get(s)
                .and_then(|t| t.get(&cause))
                .copied()
                .unwrap_or(0);
            sum += k;
            print!(" {:>7.1}", 100.0 * k as f64 / wrong[s].0 as f64);
        }
        println!(" {:>7.1}", 100.0 * sum as f64 / total as f64);
    }
    print!("{:<27}", "= wrong frames");
    for s in &scenes {
        print!(" {:>7.1}", 100.0 * wrong[s].1 as f64 / wrong[s].0 as f64);
    }
    println!(
        " {:>7.1}",
        100.0 * wrong.values().map(|w| w.1).sum::<usize>() as f64 / total as f64
    );

    println!("\n## Points per object per frame (frames where the object has >= 1 point)\n");
    let buckets: [(usize, usize); 9] = [
        (1, 1),
        (2, 2),
        (3, 3),
        (4, 4),
        (5, 5),
        (6, 7),
        (8, 11),
        (12, 19),
        (20, usize::MAX),
    ];
    print!("{:<7}", "class");
    for (lo, hi) in buckets {
        let l = if lo == hi {
            format!("{lo}")
        } else if hi == usize::MAX {
            format!("{lo}+")
        } else {
            format!("{lo}-{hi}")
        };
        print!(" {:>7}", l);
    }
    println!(" {:>8} {:>7}", "objects", "median");
    for (class, hist) in &points_per_object {
        let n: usize = hist.values().sum();
        print!("{:<7}", class);
        for (lo, hi) in buckets {
            let k: usize = hist.range(lo..=hi).map(|(_, v)| v).sum();
            print!(" {:>6.1}%", 100.0 * k as f64 / n as f64);
        }
        let mut acc = 0;
        let median = hist.iter().find(|(_, v)| {
            acc += **v;
            acc * 2 >= n
        });
        println!(" {:>8} {:>7}", n, median.map_or(0, |m| *m.0));
    }

    println!("\n## eps chosen (final) and what the steps did, per scene type\n");
    println!(
        "{:<8} {:>6} {:>6} {:>6} {:>6} {:>6} {:>8} {:>8} {:>9} {:>8}",
        "scene", "p10", "p25", "p50", "p75", "p90", "raised%", "lowered%", "reverted%", "merged%"
    );
    for (scene, v) in eps {
        let n = v.len() as f64;
        let q = quantiles(v, &[0.1, 0.25, 0.5, 0.75, 0.9]);
        let s = steps[&scene];
        println!(
            "{:<8} {:>6.3} {:>6.3} {:>6.3} {:>6.3} {:>6.3} {:>8.1} {:>8.1} {:>9.1} {:>8.1}",
            scene,
            q[0],
            q[1],
            q[2],
            q[3],
            q[4],
            100.0 * s[0] as f64 / n,
            100.0 * s[1] as f64 / n,
            100.0 * s[2] as f64 / n,
            100.0 * s[3] as f64 / n
        );
    }

    println!(
        "\n## Pairs of pre-merge clusters: pieces of one object vs a human and a drone within 0.6 m in (x, y)\n"
    );
    println!(
        "(2-D / 3-D centroid distance, vertical gap between the clusters' z ranges; quantiles p10 p50 p90)"
    );
    for (name, v) in [("same object", &same_owner), ("human+drone", &human_drone)] {
        let q = |k: usize| quantiles(v.iter().map(|p| p[k]).collect(), &[0.1, 0.5, 0.9]);
        let (d2, d3, gap) = (q(0), q(1), q(2));
        println!(
            "{:<12} n {:>6}   2-D {:.2} {:.2} {:.2}   3-D {:.2} {:.2} {:.2}   gap {:.2} {:.2} {:.2}",
            name,
            v.len(),
            d2[0],
            d2[1],
            d2[2],
            d3[0],
            d3[1],
            d3[2],
            gap[0],
            gap[1],
            gap[2]
        );
    }
    for limit in [0.0f32, 0.1, 0.2, 0.25, 0.3, 0.35, 0.4, 0.5] {
        let share = |v: &Vec<[f32; 3]>| {
            100.0 * v.iter().filter(|p| p[0] <= 0.47 && p[2] <= limit).count() as f64
                / v.len().max(1) as f64
        };
        println!(
            "  2-D <= 0.47 and gap <= {limit:.2}: same object {:>5.1}%   human+drone {:>5.1}%",
            share(&same_owner),
            share(&human_drone)
        );
    }
}

// ---------------------------------------------------------------------------------------
// Variants

/// The defaults before this study (what `graphs/compare-clustering.yaml` reported as 30.3 %).
fn old_defaults() -> DynamicDbscanParams {
    DynamicDbscanParams {
        distances: DistanceMode::Nearest,
        min_pts: 4,
        z_scale: 1.0,
        eps_high: 1.0,
        height_of: HeightOf::Cloud,
        merge_in_2d: false,
        merge_max_gap: None,
        ..DynamicDbscanParams::default()
    }
}

fn variants() -> Vec<(&'static str, DynamicDbscanParams)> {
    let o = old_defaults;
    let guard = |gap: f32| DynamicDbscanParams {
        merge_in_2d: true,
        merge_max_gap: Some(gap),
        ..o()
    };
    let a = || DynamicDbscanParams {
        distances: DistanceMode::AllPairs,
        z_scale: 0.5,
        height_of: HeightOf::Clustered,
        merge_in_2d: true,
        merge_max_gap: Some(0.3),
        ..o()
    };
    let b = || DynamicDbscanParams { min_pts: 3, ..a() };
    let c = || DynamicDbscanParams {
        eps_high: 0.5,
        merge_max_gap: Some(0.4),
        ..b()
    };
    let n = DynamicDbscanParams::default;
    vec![
        // Round 1: one change at a time from the old defaults.
        ("old defaults", o()),
        (
            "all-pairs",
            DynamicDbscanParams {
                distances: DistanceMode::AllPairs,
                ..o()
            },
        ),
        (
            "bin 0.01",
            DynamicDbscanParams {
                bin_width: 0.01,
                ..o()
            },
        ),
        (
            "bin 0.05",
            DynamicDbscanParams {
                bin_width: 0.05,
                ..o()
            },
        ),
        (
            "z_scale 0.7",
            DynamicDbscanParams {
                z_scale: 0.7,
                ..o()
            },
        ),
        (
            "z_scale 0.5",
            DynamicDbscanParams {
                z_scale: 0.5,
                ..o()
            },
        ),
        (
            "z_scale 0.35",
            DynamicDbscanParams {
                z_scale: 0.35,
                ..o()
            },
        ),
        (
            "height of clustered",
            DynamicDbscanParams {
                height_of: HeightOf::Clustered,
                ..o()
            },
        ),
        (
            "merge 2-D",
            DynamicDbscanParams {
                merge_in_2d: true,
                ..o()
            },
        ),
        ("merge 2-D gap 0.2", guard(0.2)),
        ("merge 2-D gap 0.3", guard(0.3)),
        ("merge 2-D gap 0.4", guard(0.4)),
        (
            "merge 0.6",
            DynamicDbscanParams {
                merge_distance: 0.6,
                ..o()
            },
        ),
        ("min_pts 3", DynamicDbscanParams { min_pts: 3, ..o() }),
        ("min_pts 2", DynamicDbscanParams { min_pts: 2, ..o() }),
        (
            "eps_high 0.5",
            DynamicDbscanParams {
                eps_high: 0.5,
                ..o()
            },
        ),
        (
            "eps_high 0.7",
            DynamicDbscanParams {
                eps_high: 0.7,
                ..o()
            },
        ),
        (
            "eps_low 0.1",
            DynamicDbscanParams {
                eps_low: 0.1,
                ..o()
            },
        ),
        (
            "eps_step_up 0.05",
            DynamicDbscanParams {
                eps_step_up: 0.05,
                ..o()
            },
        ),
        (
            "alpha 0 beta 1",
            DynamicDbscanParams {
                alpha: 0.0,
                beta: 1.0,
                ..o()
            },
        ),
        // Round 2: A = all-pairs + z_scale 0.5 + height of clustered + 2-D merge, gap 0.3.
        ("A", a()),
        (
            "A, nearest",
            DynamicDbscanParams {
                distances: DistanceMode::Nearest,
                ..a()
            },
        ),
        (
            "A, z_scale 1",
            DynamicDbscanParams {
                z_scale: 1.0,
                ..a()
            },
        ),
        (
            "A, height of cloud",
            DynamicDbscanParams {
                height_of: HeightOf::Cloud,
                ..a()
            },
        ),
        (
            "A, 3-D merge",
            DynamicDbscanParams {
                merge_in_2d: false,
                merge_max_gap: None,
                ..a()
            },
        ),
        (
            "A, 2-D no guard",
            DynamicDbscanParams {
                merge_max_gap: None,
                ..a()
            },
        ),
        (
            "A, gap 0.2",
            DynamicDbscanParams {
                merge_max_gap: Some(0.2),
                ..a()
            },
        ),
        (
            "A, gap 0.4",
            DynamicDbscanParams {
                merge_max_gap: Some(0.4),
                ..a()
            },
        ),
        (
            "A, eps_high 0.7",
            DynamicDbscanParams {
                eps_high: 0.7,
                ..a()
            },
        ),
        // B = A + min_pts 3.
        ("B = A, min_pts 3", b()),
        (
            "B, nearest",
            DynamicDbscanParams {
                distances: DistanceMode::Nearest,
                ..b()
            },
        ),
        (
            "B, z_scale 0.35",
            DynamicDbscanParams {
                z_scale: 0.35,
                ..b()
            },
        ),
        (
            "B, z_scale 0.7",
            DynamicDbscanParams {
                z_scale: 0.7,
                ..b()
            },
        ),
        (
            "B, height of cloud",
            DynamicDbscanParams {
                height_of: HeightOf::Cloud,
                ..b()
            },
        ),
        (
            "B, 2-D no guard",
            DynamicDbscanParams {
                merge_max_gap: None,
                ..b()
            },
        ),
        (
            "B, 3-D merge",
            DynamicDbscanParams {
                merge_in_2d: false,
                merge_max_gap: None,
                ..b()
            },
        ),
        (
            "B, gap 0.2",
            DynamicDbscanParams {
                merge_max_gap: Some(0.2),
                ..b()
            },
        ),
        (
            "B, gap 0.4",
            DynamicDbscanParams {
                merge_max_gap: Some(0.4),
                ..b()
            },
        ),
        (
            "B, merge 0.35",
            DynamicDbscanParams {
                merge_distance: 0.35,
                ..b()
            },
        ),
        (
            "B, merge 0.6",
            DynamicDbscanParams {
                merge_distance: 0.6,
                ..b()
            },
        ),
        (
            "B, eps_high 0.7",
            DynamicDbscanParams {
                eps_high: 0.7,
                ..b()
            },
        ),
        (
            "B, eps_high 0.5",
            DynamicDbscanParams {
                eps_high: 0.5,
                ..b()
            },
        ),
        (
            "B, max_distance 0.5",
            DynamicDbscanParams {
                max_distance: 0.5,
                ..b()
            },
        ),
        (
            "B, max_distance 2",
            DynamicDbscanParams {
                max_distance: 2.0,
                ..b()
            },
        ),
        (
            "B, bin 0.01",
            DynamicDbscanParams {
                bin_width: 0.01,
                ..b()
            },
        ),
        (
            "B, bin 0.05",
            DynamicDbscanParams {
                bin_width: 0.05,
                ..b()
            },
        ),
        (
            "B, eps_step_up 0.05",
            DynamicDbscanParams {
                eps_step_up: 0.05,
                ..b()
            },
        ),
        ("B, min_pts 2", DynamicDbscanParams { min_pts: 2, ..b() }),
        // C = B + eps_high 0.5 + gap 0.4.
        ("C = B, eps_high 0.5, gap 0.4", c()),
        ("C, min_pts 4", DynamicDbscanParams { min_pts: 4, ..c() }),
        (
            "C, nearest",
            DynamicDbscanParams {
                distances: DistanceMode::Nearest,
                ..c()
            },
        ),
        (
            "C, z_scale 1",
            DynamicDbscanParams {
                z_scale: 1.0,
                ..c()
            },
        ),
        (
            "C, z_scale 0.35",
            DynamicDbscanParams {
                z_scale: 0.35,
                ..c()
            },
        ),
        (
            "C, height of cloud",
            DynamicDbscanParams {
                height_of: HeightOf::Cloud,
                ..c()
            },
        ),
        (
            "C, 3-D merge",
            DynamicDbscanParams {
                merge_in_2d: false,
                merge_max_gap: None,
                ..c()
            },
        ),
        (
            "C, 2-D no guard",
            DynamicDbscanParams {
                merge_max_gap: None,
                ..c()
            },
        ),
        (
            "C, gap 0.3",
            DynamicDbscanParams {
                merge_max_gap: Some(0.3),
                ..c()
            },
        ),
        (
            "C, gap 0.5",
            DynamicDbscanParams {
                merge_max_gap: Some(0.5),
                ..c()
            },
        ),
        (
            "C, eps_high 0.4",
            DynamicDbscanParams {
                eps_high: 0.4,
                ..c()
            },
        ),
        (
            "C, eps_high 0.6",
            DynamicDbscanParams {
                eps_high: 0.6,
                ..c()
            },
        ),
        (
            "C, bin 0.05",
            DynamicDbscanParams {
                bin_width: 0.05,
                ..c()
            },
        ),
        (
            "C, merge 0.6",
            DynamicDbscanParams {
                merge_distance: 0.6,
                ..c()
            },
        ),
        ("C, z_h 1.8", DynamicDbscanParams { z_h: 1.8, ..c() }),
        ("C, z_h 2.1", DynamicDbscanParams { z_h: 2.1, ..c() }),
        (
            "C, gap 0.6",
            DynamicDbscanParams {
                merge_max_gap: Some(0.6),
                ..c()
            },
        ),
        (
            "C, gap 0.5, bin 0.05",
            DynamicDbscanParams {
                merge_max_gap: Some(0.5),
                bin_width: 0.05,
                ..c()
            },
        ),
        // The chosen defaults, and each choice reverted alone.
        ("new defaults", n()),
        (
            "new, nearest",
            DynamicDbscanParams {
                distances: DistanceMode::Nearest,
                ..n()
            },
        ),
        (
            "new, z_scale 1",
            DynamicDbscanParams {
                z_scale: 1.0,
                ..n()
            },
        ),
        (
            "new, z_scale 0.35",
            DynamicDbscanParams {
                z_scale: 0.35,
                ..n()
            },
        ),
        (
            "new, height of cloud",
            DynamicDbscanParams {
                height_of: HeightOf::Cloud,
                ..n()
            },
        ),
        (
            "new, 3-D merge",
            DynamicDbscanParams {
                merge_in_2d: false,
                merge_max_gap: None,
                ..n()
            },
        ),
        (
            "new, 2-D no guard",
            DynamicDbscanParams {
                merge_max_gap: None,
                ..n()
            },
        ),
        (
            "new, gap 0.3",
            DynamicDbscanParams {
                merge_max_gap: Some(0.3),
                ..n()
            },
        ),
        (
            "new, gap 0.4",
            DynamicDbscanParams {
                merge_max_gap: Some(0.4),
                ..n()
            },
        ),
        (
            "new, gap 0.6",
            DynamicDbscanParams {
                merge_max_gap: Some(0.6),
                ..n()
            },
        ),
        ("new, min_pts 4", DynamicDbscanParams { min_pts: 4, ..n() }),
        ("new, min_pts 2", DynamicDbscanParams { min_pts: 2, ..n() }),
        (
            "new, eps_high 1",
            DynamicDbscanParams {
                eps_high: 1.0,
                ..n()
            },
        ),
        (
            "new, eps_high 0.4",
            DynamicDbscanParams {
                eps_high: 0.4,
                ..n()
            },
        ),
        (
            "new, eps_high 0.6",
            DynamicDbscanParams {
                eps_high: 0.6,
                ..n()
            },
        ),
        (
            "new, merge 0.6",
            DynamicDbscanParams {
                merge_distance: 0.6,
                ..n()
            },
        ),
    ]
}

fn main() {
    let mut scenario = "paper".to_string();
    let mut frames = 360u64;
    let (mut skip_causes, mut skip_variants) = (false, false);
    let mut only: Vec<String> = Vec::new();
    let mut args = std::env::args().skip(1);
    while let Some(a) = args.next() {
        match a.as_str() {
            "--scenario" => scenario = args.next().expect("--scenario NAME"),
            "--frames" => {
                frames = args
                    .next()
                    .and_then(|v| v.parse().ok())
                    .expect("--frames N")
            }
            "--skip-causes" => skip_causes = true,
            "--skip-variants" => skip_variants = true,
            "--ignore-below" => IGNORE_BELOW.store(
                args.next()
                    .and_then(|v| v.parse().ok())
                    .expect("--ignore-below K"),
                std::sync::atomic::Ordering::Relaxed,
            ),
            "--only" => {
                only = args
                    .next()
                    .expect("--only NAMES")
                    .split(',')
                    .map(String::from)
                    .collect()
            }
            other => panic!("unknown argument {other}"),
        }
    }
    let t0 = std::time::Instant::now();
    let data = simulate(&scenario, frames);
    eprintln!(
        "simulated {} frames of `{scenario}` in {:.1} s",
        data.len(),
        t0.elapsed().as_secs_f64()
    );

    if !skip_causes {
        println!("\n# Old defaults");
        causes(&data, &old_defaults());
        println!("\n# New defaults");
        causes(&data, &DynamicDbscanParams::default());
    }
    if !skip_variants {
        println!(
            "\n## Variants: frame accuracy % (all, per scene type), mean clusters / objects per frame\n"
        );
        let list: Vec<_> = variants()
            .into_iter()
            .filter(|(n, _)| only.is_empty() || only.iter().any(|o| n.contains(o.as_str())))
            .collect();
        let width = list.iter().map(|(n, _)| n.len()).max().unwrap_or(8).max(8);
        header(width);
        for (name, params) in list {
            params.validate().expect("valid variant");
            let (table, micros) = score(&data, &params);
            print_row(name, width, &table, micros);
        }
    }
    eprintln!("done in {:.1} s", t0.elapsed().as_secs_f64());
}
