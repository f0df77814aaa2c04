//! The parameter / algorithm-choice variants the accuracy table compares.

use node_clustering::dynamic::HeightOf;
use node_clustering::{DistanceMode, DynamicDbscanParams};

/// The defaults before this study (what `graphs/compare-clustering.yaml` reported as 30.3 %).
pub fn old_defaults() -> DynamicDbscanParams {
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

/// `base` with the fields `change` sets: one variant.
fn with(
    mut base: DynamicDbscanParams,
    change: impl FnOnce(&mut DynamicDbscanParams),
) -> DynamicDbscanParams {
    change(&mut base);
    base
}

/// One change to a variant's parameters.
type Change = fn(&mut DynamicDbscanParams);

/// The choices that C and the new defaults each revert alone, in this order.
const REVERTED: [(&str, Change); 7] = [
    ("nearest", |p| p.distances = DistanceMode::Nearest),
    ("z_scale 1", |p| p.z_scale = 1.0),
    ("z_scale 0.35", |p| p.z_scale = 0.35),
    ("height of cloud", |p| p.height_of = HeightOf::Cloud),
    ("3-D merge", |p| {
        p.merge_in_2d = false;
        p.merge_max_gap = None;
    }),
    ("2-D no guard", |p| p.merge_max_gap = None),
    ("gap 0.3", |p| p.merge_max_gap = Some(0.3)),
];

pub fn variants() -> Vec<(String, DynamicDbscanParams)> {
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
    let named = |list: Vec<(&str, DynamicDbscanParams)>| {
        list.into_iter()
            .map(|(name, p)| (name.to_string(), p))
            .collect::<Vec<_>>()
    };
    let reverted = |name: &'static str, base: &dyn Fn() -> DynamicDbscanParams| {
        REVERTED
            .iter()
            .map(|(what, change)| (format!("{name}, {what}"), with(base(), change)))
            .collect::<Vec<_>>()
    };
    let mut list: Vec<(String, DynamicDbscanParams)> = named(vec![
        // Round 1: one change at a time from the old defaults.
        ("old defaults", o()),
        (
            "all-pairs",
            with(o(), |p| p.distances = DistanceMode::AllPairs),
        ),
        ("bin 0.01", with(o(), |p| p.bin_width = 0.01)),
        ("bin 0.05", with(o(), |p| p.bin_width = 0.05)),
        ("z_scale 0.7", with(o(), |p| p.z_scale = 0.7)),
        ("z_scale 0.5", with(o(), |p| p.z_scale = 0.5)),
        ("z_scale 0.35", with(o(), |p| p.z_scale = 0.35)),
        (
            "height of clustered",
            with(o(), |p| p.height_of = HeightOf::Clustered),
        ),
        ("merge 2-D", with(o(), |p| p.merge_in_2d = true)),
        ("merge 2-D gap 0.2", guard(0.2)),
        ("merge 2-D gap 0.3", guard(0.3)),
        ("merge 2-D gap 0.4", guard(0.4)),
        ("merge 0.6", with(o(), |p| p.merge_distance = 0.6)),
        ("min_pts 3", with(o(), |p| p.min_pts = 3)),
        ("min_pts 2", with(o(), |p| p.min_pts = 2)),
        ("eps_high 0.5", with(o(), |p| p.eps_high = 0.5)),
        ("eps_high 0.7", with(o(), |p| p.eps_high = 0.7)),
        ("eps_low 0.1", with(o(), |p| p.eps_low = 0.1)),
        ("eps_step_up 0.05", with(o(), |p| p.eps_step_up = 0.05)),
        (
            "alpha 0 beta 1",
            with(o(), |p| {
                p.alpha = 0.0;
                p.beta = 1.0;
            }),
        ),
        // Round 2: A = all-pairs + z_scale 0.5 + height of clustered + 2-D merge, gap 0.3.
        ("A", a()),
        (
            "A, nearest",
            with(a(), |p| p.distances = DistanceMode::Nearest),
        ),
        ("A, z_scale 1", with(a(), |p| p.z_scale = 1.0)),
        (
            "A, height of cloud",
            with(a(), |p| p.height_of = HeightOf::Cloud),
        ),
        (
            "A, 3-D merge",
            with(a(), |p| {
                p.merge_in_2d = false;
                p.merge_max_gap = None;
            }),
        ),
        ("A, 2-D no guard", with(a(), |p| p.merge_max_gap = None)),
        ("A, gap 0.2", with(a(), |p| p.merge_max_gap = Some(0.2))),
        ("A, gap 0.4", with(a(), |p| p.merge_max_gap = Some(0.4))),
        ("A, eps_high 0.7", with(a(), |p| p.eps_high = 0.7)),
        // B = A + min_pts 3.
        ("B = A, min_pts 3", b()),
        (
            "B, nearest",
            with(b(), |p| p.distances = DistanceMode::Nearest),
        ),
        ("B, z_scale 0.35", with(b(), |p| p.z_scale = 0.35)),
        ("B, z_scale 0.7", with(b(), |p| p.z_scale = 0.7)),
        (
            "B, height of cloud",
            with(b(), |p| p.height_of = HeightOf::Cloud),
        ),
        ("B, 2-D no guard", with(b(), |p| p.merge_max_gap = None)),
        (
            "B, 3-D merge",
            with(b(), |p| {
                p.merge_in_2d = false;
                p.merge_max_gap = None;
            }),
        ),
        ("B, gap 0.2", with(b(), |p| p.merge_max_gap = Some(0.2))),
        ("B, gap 0.4", with(b(), |p| p.merge_max_gap = Some(0.4))),
        ("B, merge 0.35", with(b(), |p| p.merge_distance = 0.35)),
        ("B, merge 0.6", with(b(), |p| p.merge_distance = 0.6)),
        ("B, eps_high 0.7", with(b(), |p| p.eps_high = 0.7)),
        ("B, eps_high 0.5", with(b(), |p| p.eps_high = 0.5)),
        ("B, max_distance 0.5", with(b(), |p| p.max_distance = 0.5)),
        ("B, max_distance 2", with(b(), |p| p.max_distance = 2.0)),
        ("B, bin 0.01", with(b(), |p| p.bin_width = 0.01)),
        ("B, bin 0.05", with(b(), |p| p.bin_width = 0.05)),
        ("B, eps_step_up 0.05", with(b(), |p| p.eps_step_up = 0.05)),
        ("B, min_pts 2", with(b(), |p| p.min_pts = 2)),
        // C = B + eps_high 0.5 + gap 0.4.
        ("C = B, eps_high 0.5, gap 0.4", c()),
        ("C, min_pts 4", with(c(), |p| p.min_pts = 4)),
    ]);
    list.extend(reverted("C", &c));
    list.extend(named(vec![
        ("C, gap 0.5", with(c(), |p| p.merge_max_gap = Some(0.5))),
        ("C, eps_high 0.4", with(c(), |p| p.eps_high = 0.4)),
        ("C, eps_high 0.6", with(c(), |p| p.eps_high = 0.6)),
        ("C, bin 0.05", with(c(), |p| p.bin_width = 0.05)),
        ("C, merge 0.6", with(c(), |p| p.merge_distance = 0.6)),
        ("C, z_h 1.8", with(c(), |p| p.z_h = 1.8)),
        ("C, z_h 2.1", with(c(), |p| p.z_h = 2.1)),
        ("C, gap 0.6", with(c(), |p| p.merge_max_gap = Some(0.6))),
        (
            "C, gap 0.5, bin 0.05",
            with(c(), |p| {
                p.merge_max_gap = Some(0.5);
                p.bin_width = 0.05;
            }),
        ),
        // The chosen defaults, and each choice reverted alone.
        ("new defaults", n()),
    ]));
    list.extend(reverted("new", &n));
    list.extend(named(vec![
        ("new, gap 0.4", with(n(), |p| p.merge_max_gap = Some(0.4))),
        ("new, gap 0.6", with(n(), |p| p.merge_max_gap = Some(0.6))),
        ("new, min_pts 4", with(n(), |p| p.min_pts = 4)),
        ("new, min_pts 2", with(n(), |p| p.min_pts = 2)),
        ("new, eps_high 1", with(n(), |p| p.eps_high = 1.0)),
        ("new, eps_high 0.4", with(n(), |p| p.eps_high = 0.4)),
        ("new, eps_high 0.6", with(n(), |p| p.eps_high = 0.6)),
        ("new, merge 0.6", with(n(), |p| p.merge_distance = 0.6)),
    ]));
    list
}
