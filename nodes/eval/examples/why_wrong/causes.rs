//! Why each wrong frame is wrong: the causes, and the tables `causes` prints.

use crate::accuracy::labels_of;
use crate::frames::Frame;
use crate::overlap::{cluster_geometry, main_cluster, overlap};
use crate::{MIN_PURITY, MIN_RECALL};
use node_clustering::DynamicDbscanParams;
use node_eval::metrics;
use runtime_sdk::schemas::Class;
use std::collections::BTreeMap;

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

pub fn causes(frames: &[Frame], params: &DynamicDbscanParams) {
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
