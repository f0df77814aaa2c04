//! Person candidates before any classifier: a cluster goes on only if its geometry could
//! be a person, measured against the ground under it (not the sensor's height).
//!
//! Why here and not in the classifier: on real streets most clusters are poles, trunks,
//! bushes and parts of cars, which a classifier trained on a room has never seen. Cheap
//! geometric checks with documented bounds throw out what cannot be a person whatever it
//! looks like, count why, and leave the classifier the hard cases.
//!
//! The ground under a cluster is the mean height of the ground points (the points
//! `ground-ransac` removed) in cells within `ground_radius` of the cluster's centre; with
//! none near, a least-squares plane through all of them; with no ground points at all, the
//! cluster's own lowest point (counted: its `bottom` is then 0 by construction).
//!
//! Clusters too wide for one person but tall enough (people walking side by side, whose
//! clouds touch) are split at their heads first: local height maxima separated by a
//! height valley of `head_valley` metres (shoulders, the gap between two people). A flat
//! top (a car roof, a fence) has no valley, so it is never cut into person-sized slices.

use crate::ransac::least_squares;
use runtime_sdk::geometry::{Bounds, principal_axis_xy};
use serde::{Deserialize, Serialize};
use std::cell::OnceCell;
use std::collections::HashMap;

/// The checks' bounds; also the `person-candidates` node's config (every key documented in
/// [`CANDIDATE_DOCS`], validated by [`CandidateParams::validate`]).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct CandidateParams {
    /// Fewer points: not a candidate.
    pub min_points: usize,
    /// Points a candidate needs at 10 m, scaled by (10 / range)², never below `min_points`.
    pub min_points_at_10m: f32,
    /// The cluster's top above the ground (m).
    pub min_top: f32,
    pub max_top: f32,
    /// The cluster's lowest point above the ground (m): tree crowns and sign plates float.
    pub max_bottom: f32,
    /// The larger horizontal (x or y) extent must be at least this; both at most `max_footprint`.
    pub min_footprint: f32,
    pub max_footprint: f32,
    /// Vertical extent / larger horizontal extent.
    pub min_aspect: f32,
    /// Horizontal range of the centre from the sensor (m); 0 = no limit.
    pub max_range: f32,
    pub ground_cell: f32,
    pub ground_radius: f32,
    /// Split too-wide clusters at their heads.
    pub split_wide: bool,
    pub head_separation: f32,
    pub head_valley: f32,
    /// Node only: clusters and ground messages waiting for their partner of the same seq.
    pub max_pending: usize,
}

impl Default for CandidateParams {
    fn default() -> Self {
        CandidateParams {
            min_points: 5,
            min_points_at_10m: 10.0,
            min_top: 0.8,
            max_top: 2.3,
            max_bottom: 1.0,
            min_footprint: 0.2,
            max_footprint: 1.2,
            min_aspect: 0.8,
            max_range: 0.0,
            ground_cell: 1.0,
            ground_radius: 2.0,
            split_wide: true,
            head_separation: 0.4,
            head_valley: 0.2,
            max_pending: 100,
        }
    }
}

pub const CANDIDATE_DOCS: &[(&str, &str)] = &[
    ("min_points", "fewer points: not a candidate; >= 1"),
    (
        "min_points_at_10m",
        "points a candidate needs at 10 m horizontal range, scaled by (10 / range)^2 with range taken as at least 5 m (nearer, the voxel grid caps density); 0 = off; >= 0",
    ),
    (
        "min_top",
        "lowest allowed top of the cluster above the ground under it (m); >= 0",
    ),
    (
        "max_top",
        "highest allowed top above the ground (m); >= min_top",
    ),
    (
        "max_bottom",
        "highest allowed lowest point above the ground (m): tree crowns and sign plates float; >= 0",
    ),
    (
        "min_footprint",
        "the larger horizontal (x or y) extent must be at least this (m): poles are thinner; >= 0",
    ),
    (
        "max_footprint",
        "both horizontal extents at most this (m): cars, walls, hedges are wider; >= min_footprint",
    ),
    (
        "min_aspect",
        "vertical extent / larger horizontal extent at least this: people stand upright; >= 0",
    ),
    (
        "max_range",
        "horizontal range of the centre (m); 0 = no limit",
    ),
    (
        "ground_cell",
        "cell size (m) of the ground-height map built from the ground points; > 0",
    ),
    (
        "ground_radius",
        "ground cells within this distance (m) of a cluster's centre give its ground height; > 0",
    ),
    (
        "split_wide",
        "cut too-wide, person-tall clusters at their heads (people side by side) before judging the parts",
    ),
    (
        "head_separation",
        "two heads are at least this far apart horizontally (m); > 0",
    ),
    (
        "head_valley",
        "the height between two heads dips at least this far below the lower one (m); > 0",
    ),
    (
        "max_pending",
        "clusters and ground messages waiting for their partner of the same seq, per input; oldest evicted; >= 1",
    ),
];

impl CandidateParams {
    pub fn validate(&self) -> Result<(), String> {
        let non_negative = [
            ("min_points_at_10m", self.min_points_at_10m),
            ("min_top", self.min_top),
            ("max_bottom", self.max_bottom),
            ("min_footprint", self.min_footprint),
            ("min_aspect", self.min_aspect),
            ("max_range", self.max_range),
        ];
        for (key, v) in non_negative {
            if !(v.is_finite() && v >= 0.0) {
                return Err(format!("config.{key}: must be finite and >= 0 (got {v})"));
            }
        }
        let positive = [
            ("ground_cell", self.ground_cell),
            ("ground_radius", self.ground_radius),
            ("head_separation", self.head_separation),
            ("head_valley", self.head_valley),
        ];
        for (key, v) in positive {
            if !(v.is_finite() && v > 0.0) {
                return Err(format!("config.{key}: must be finite and > 0 (got {v})"));
            }
        }
        let ordered = [
            ("max_top", self.max_top, "min_top", self.min_top),
            (
                "max_footprint",
                self.max_footprint,
                "min_footprint",
                self.min_footprint,
            ),
        ];
        for (key, high, low_key, low) in ordered {
            if !(high.is_finite() && high >= low) {
                return Err(format!(
                    "config.{key}: must be a finite number >= {low_key} ({low}) (got {high})"
                ));
            }
        }
        if self.min_points == 0 {
            return Err("config.min_points: must be >= 1 (got 0)".into());
        }
        if self.max_pending == 0 {
            return Err("config.max_pending: must be >= 1 (got 0)".into());
        }
        Ok(())
    }
}

/// Below this range (m) `min_points_at_10m` scales no further.
pub const NEAR_RANGE: f32 = 5.0;

/// Why a cluster is not a person candidate.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Reject {
    TooFewPoints,
    SparseForRange,
    TooFar,
    Top,
    Bottom,
    Footprint,
    Aspect,
}

impl Reject {
    pub const ALL: [Reject; 7] = [
        Reject::TooFewPoints,
        Reject::SparseForRange,
        Reject::TooFar,
        Reject::Top,
        Reject::Bottom,
        Reject::Footprint,
        Reject::Aspect,
    ];

    pub fn name(self) -> &'static str {
        match self {
            Reject::TooFewPoints => "too few points",
            Reject::SparseForRange => "sparse for range",
            Reject::TooFar => "too far",
            Reject::Top => "top height",
            Reject::Bottom => "bottom height",
            Reject::Footprint => "footprint",
            Reject::Aspect => "aspect",
        }
    }
}

/// Counts over a run.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Tally {
    pub clusters: u64,
    pub kept: u64,
    pub rejected: HashMap<Reject, u64>,
    /// Wide clusters cut at their heads, and the parts that came of them.
    pub split: u64,
    pub parts: u64,
    /// Clusters judged against their own lowest point: no ground point in the frame.
    pub no_ground: u64,
}

impl Tally {
    pub fn line(&self) -> String {
        let reasons: Vec<String> = Reject::ALL
            .iter()
            .map(|r| format!("{} {}", self.rejected.get(r).unwrap_or(&0), r.name()))
            .collect();
        format!(
            "{} clusters, {} candidates; rejected: {}; {} wide clusters split into {} parts; {} without ground",
            self.clusters,
            self.kept,
            reasons.join(", "),
            self.split,
            self.parts,
            self.no_ground
        )
    }
}

/// Ground heights from the ground points of one frame.
pub struct GroundModel<'a> {
    cell: f32,
    cells: HashMap<(i32, i32), (f64, u32)>,
    points: &'a [[f32; 3]],
    /// The least-squares plane through all ground points (ransac's fit), fitted only when
    /// a cluster has no ground cell near: most frames never need it.
    plane: OnceCell<Option<[f64; 3]>>,
}

impl<'a> GroundModel<'a> {
    pub fn new(ground: &'a [[f32; 3]], cell: f32) -> GroundModel<'a> {
        let mut cells: HashMap<(i32, i32), (f64, u32)> = HashMap::new();
        for p in ground {
            let entry = cells.entry(cell_of(p[0], p[1], cell)).or_default();
            entry.0 += p[2] as f64;
            entry.1 += 1;
        }
        GroundModel {
            cell,
            cells,
            points: ground,
            plane: OnceCell::new(),
        }
    }

    /// The ground height at (x, y): cells within `radius`, else the plane, else none.
    pub fn height_at(&self, x: f32, y: f32, radius: f32) -> Option<f32> {
        let reach = (radius / self.cell).ceil() as i32;
        let (cx, cy) = cell_of(x, y, self.cell);
        let (mut sum, mut count) = (0f64, 0u64);
        for dx in -reach..=reach {
            for dy in -reach..=reach {
                let key = (cx.saturating_add(dx), cy.saturating_add(dy));
                let Some(&(s, n)) = self.cells.get(&key) else {
                    continue;
                };
                let centre = [
                    (key.0 as f32 + 0.5) * self.cell,
                    (key.1 as f32 + 0.5) * self.cell,
                ];
                if (centre[0] - x).hypot(centre[1] - y) <= radius + 0.71 * self.cell {
                    sum += s;
                    count += n as u64;
                }
            }
        }
        if count > 0 {
            return Some((sum / count as f64) as f32);
        }
        self.plane
            .get_or_init(|| height_plane(self.points))
            .map(|[a, b, c]| (a * x as f64 + b * y as f64 + c) as f32)
    }
}

/// The ground plane as z = a·x + b·y + c, or none for fewer than 3 points or a plane too
/// steep to give a height (a vertical normal component below 1e-6).
fn height_plane(points: &[[f32; 3]]) -> Option<[f64; 3]> {
    let (n, centroid) = least_squares(points)?;
    (n.z.abs() > 1e-6).then(|| {
        let (a, b) = (-n.x / n.z, -n.y / n.z);
        [a, b, centroid.z - a * centroid.x - b * centroid.y]
    })
}

fn cell_of(x: f32, y: f32, cell: f32) -> (i32, i32) {
    // `as` saturates: far or huge coordinates land in the edge cells, never panic.
    ((x / cell).floor() as i32, (y / cell).floor() as i32)
}

/// One cluster's measurements against the ground.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Geometry {
    pub centre: [f32; 3],
    pub lo: [f32; 3],
    pub hi: [f32; 3],
    pub ground: f32,
    pub range: f32,
    pub points: usize,
}

impl Geometry {
    pub fn of(
        points: &[[f32; 3]],
        ground: &GroundModel,
        params: &CandidateParams,
    ) -> Option<(Geometry, bool)> {
        let Bounds { mean, lo, hi } = Bounds::of(points)?;
        let centre = mean.map(|m| m as f32);
        let found = ground.height_at(centre[0], centre[1], params.ground_radius);
        Some((
            Geometry {
                centre,
                lo,
                hi,
                ground: found.unwrap_or(lo[2]),
                range: centre[0].hypot(centre[1]),
                points: points.len(),
            },
            found.is_some(),
        ))
    }

    pub fn top(&self) -> f32 {
        self.hi[2] - self.ground
    }
    pub fn bottom(&self) -> f32 {
        self.lo[2] - self.ground
    }
    /// Larger and smaller horizontal extent.
    pub fn footprint(&self) -> (f32, f32) {
        let (dx, dy) = (self.hi[0] - self.lo[0], self.hi[1] - self.lo[1]);
        (dx.max(dy), dx.min(dy))
    }
}

/// The checks, cheapest and most telling first; the first failed one is the reason.
pub fn judge(g: &Geometry, p: &CandidateParams) -> Result<(), Reject> {
    if g.points < p.min_points {
        return Err(Reject::TooFewPoints);
    }
    if p.max_range > 0.0 && g.range > p.max_range {
        return Err(Reject::TooFar);
    }
    // Within 5 m the voxel grid, not the sensor, sets how dense a cluster can be.
    let needed = p.min_points_at_10m * (10.0 / g.range.max(NEAR_RANGE)).powi(2);
    if (g.points as f32) < needed {
        return Err(Reject::SparseForRange);
    }
    if !(p.min_top..=p.max_top).contains(&g.top()) {
        return Err(Reject::Top);
    }
    if g.bottom() > p.max_bottom {
        return Err(Reject::Bottom);
    }
    let (wide, narrow) = g.footprint();
    if wide < p.min_footprint || wide > p.max_footprint || narrow > p.max_footprint {
        return Err(Reject::Footprint);
    }
    if g.hi[2] - g.lo[2] < p.min_aspect * wide {
        return Err(Reject::Aspect);
    }
    Ok(())
}

/// Which clusters are candidates: new labels (candidates renumbered from 0 in order of
/// their old id, split parts in order of head height, the rest −1) and their count.
/// `xyz` are finite points with `labels` one per point.
pub fn select(
    xyz: &[[f32; 3]],
    labels: &[i32],
    ground: &GroundModel,
    params: &CandidateParams,
    tally: &mut Tally,
) -> (Vec<i32>, u32) {
    let mut members: std::collections::BTreeMap<i32, Vec<usize>> = Default::default();
    for (i, &l) in labels.iter().enumerate() {
        if l >= 0 {
            members.entry(l).or_default().push(i);
        }
    }
    let mut out = vec![-1; labels.len()];
    let mut next = 0i32;
    let points_of = |idx: &[usize]| idx.iter().map(|&i| xyz[i]).collect::<Vec<_>>();
    for idx in members.into_values() {
        tally.clusters += 1;
        let points = points_of(&idx);
        let Some((geometry, has_ground)) = Geometry::of(&points, ground, params) else {
            continue;
        };
        tally.no_ground += (!has_ground) as u64;
        let verdict = judge(&geometry, params);
        let parts = match verdict {
            Err(Reject::Footprint)
                if params.split_wide && wide_but_person_tall(&geometry, params) =>
            {
                split_at_heads(&points, geometry.ground, params)
            }
            _ => Vec::new(),
        };
        if parts.len() >= 2 {
            tally.split += 1;
            for part in parts {
                let part_idx: Vec<usize> = part.iter().map(|&k| idx[k]).collect();
                let part_points = points_of(&part_idx);
                let Some((g, _)) = Geometry::of(&part_points, ground, params) else {
                    continue;
                };
                tally.parts += 1;
                if judge(&g, params).is_ok() {
                    for &i in &part_idx {
                        out[i] = next;
                    }
                    next += 1;
                    tally.kept += 1;
                }
            }
            continue;
        }
        match verdict {
            Ok(()) => {
                for &i in &idx {
                    out[i] = next;
                }
                next += 1;
                tally.kept += 1;
            }
            Err(reason) => *tally.rejected.entry(reason).or_default() += 1,
        }
    }
    (out, next as u32)
}

/// Widest cluster tried as people abreast (m): four or five people; beyond, a wall or a row
/// of cars, never split.
const MAX_GROUP_WIDTH: f32 = 3.5;

/// Worth splitting: as tall as a person, one person deep, a few people wide.
fn wide_but_person_tall(g: &Geometry, p: &CandidateParams) -> bool {
    let (wide, narrow) = g.footprint();
    (p.min_top..=p.max_top).contains(&g.top())
        && g.bottom() <= p.max_bottom
        && narrow <= p.max_footprint
        && wide <= MAX_GROUP_WIDTH
}

/// Bin width (m) of the height profile heads are found in.
const HEAD_BIN: f32 = 0.1;

/// The points of `cluster` grouped by the nearest head, heads tallest first; empty when
/// there are not two heads with a valley between them.
///
/// Heads are found in the height profile along the footprint's principal axis (people
/// walking abreast line up along it): the highest point per 0.1 m bin, each bin widened
/// an empty bin filled from its neighbours so a sparse far cloud has no false gaps. A head is a bin at least
/// `min_top` above the ground, `head_separation` from every taller head, with the profile
/// between them dipping `head_valley` below the lower of the two (or empty: a gap).
pub fn split_at_heads(cluster: &[[f32; 3]], ground: f32, p: &CandidateParams) -> Vec<Vec<usize>> {
    let Some(bounds) = Bounds::of(cluster) else {
        return Vec::new();
    };
    let axis = principal_axis_xy(cluster, bounds.mean).map(|c| c as f32);
    let u: Vec<f32> = cluster
        .iter()
        .map(|q| q[0] * axis[0] + q[1] * axis[1])
        .collect();
    let u_min = u.iter().copied().fold(f32::INFINITY, f32::min);
    let bin_of = |v: f32| ((v - u_min) / HEAD_BIN) as usize;
    let n_bins = u.iter().map(|&v| bin_of(v)).max().unwrap_or(0) + 1;
    if n_bins > 10_000 {
        return Vec::new(); // not person-wide by any measure; nothing to split
    }
    let mut highest = vec![f32::NEG_INFINITY; n_bins];
    for (q, &v) in cluster.iter().zip(&u) {
        let b = bin_of(v);
        highest[b] = highest[b].max(q[2]);
    }
    // An empty bin takes its neighbours' height (a sparse far cloud's gaps are not
    // valleys); two empty bins in a row stay a gap.
    let profile: Vec<f32> = (0..n_bins)
        .map(|b| match highest[b] {
            z if z.is_finite() => z,
            _ => highest[b.saturating_sub(1)..(b + 2).min(n_bins)]
                .iter()
                .copied()
                .fold(f32::NEG_INFINITY, f32::max),
        })
        .collect();
    let mut order: Vec<usize> = (0..n_bins)
        .filter(|&b| profile[b] - ground >= p.min_top)
        .collect();
    order.sort_by(|&a, &b| profile[b].total_cmp(&profile[a]).then(a.cmp(&b)));
    // A head stands out on both sides: within `head_separation` the profile dips by
    // `head_valley` (or the cluster ends). Random dips on a car roof are one-sided.
    let reach = (p.head_separation / HEAD_BIN).round().max(1.0) as usize;
    let stands_out = |b: usize| {
        let dip = |z: &f32| *z <= profile[b] - p.head_valley;
        let left = b < reach || profile[b - reach..b].iter().any(dip);
        let right = b + reach >= n_bins || profile[b + 1..=b + reach].iter().any(dip);
        left && right
    };
    let mut heads: Vec<usize> = Vec::new();
    for b in order.into_iter().filter(|&b| stands_out(b)) {
        let distinct = heads.iter().all(|&h| {
            let (lo, hi) = (b.min(h), b.max(h));
            let apart = (hi - lo) as f32 * HEAD_BIN >= p.head_separation;
            let floor = profile[lo..=hi]
                .iter()
                .copied()
                .fold(f32::INFINITY, f32::min);
            apart && floor <= profile[b].min(profile[h]) - p.head_valley
        });
        if distinct {
            heads.push(b);
        }
    }
    if heads.len() < 2 {
        return Vec::new();
    }
    let mut parts = vec![Vec::new(); heads.len()];
    for (k, &v) in u.iter().enumerate() {
        let b = bin_of(v) as f32;
        let nearest = (0..heads.len())
            .min_by(|&x, &y| {
                (heads[x] as f32 - b)
                    .abs()
                    .total_cmp(&(heads[y] as f32 - b).abs())
            })
            .unwrap_or(0);
        parts[nearest].push(k);
    }
    parts.retain(|part| !part.is_empty());
    parts
}
