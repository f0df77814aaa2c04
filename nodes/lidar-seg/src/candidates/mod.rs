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

mod ground;
mod heads;
mod params;

pub use ground::GroundModel;
pub use heads::{depth_across, split_at_gaps, split_at_heads};
pub use params::{CANDIDATE_DOCS, CandidateParams};
use runtime_sdk::geometry::Bounds;
use std::collections::HashMap;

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
        if let Some(parts) = split_parts(&points, &geometry, verdict, ground, params) {
            tally.split += 1;
            tally.parts += parts.len() as u64;
            for part in parts.iter().filter(|part| part.passes) {
                for &k in &part.members {
                    out[idx[k]] = next;
                }
                next += 1;
                tally.kept += 1;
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

/// One part of a split cluster: its points (indices into the cluster) and whether it
/// passes as a person.
struct Part {
    members: Vec<usize>,
    passes: bool,
}

/// The cluster's parts when it is cut at its heads: a too-wide but person-tall cluster
/// (people abreast whose clouds touch) whenever it has two heads; one that passes as a
/// person but is `split_min_width` wide and `split_min_depth` deep (two far people linked
/// by the range-aware tolerance; not a flat piece of wall) only if two parts pass, so a
/// wide-armed walker is never lost to a split. Without two heads, either is cut at gaps
/// of `split_gap` if two parts pass.
fn split_parts(
    points: &[[f32; 3]],
    geometry: &Geometry,
    verdict: Result<(), Reject>,
    ground: &GroundModel,
    params: &CandidateParams,
) -> Option<Vec<Part>> {
    if !params.split_wide {
        return None;
    }
    let too_wide = verdict == Err(Reject::Footprint) && wide_but_person_tall(geometry, params);
    let wide_one = verdict.is_ok()
        && params.split_min_width > 0.0
        && geometry.footprint().0 >= params.split_min_width
        && depth_across(points) >= params.split_min_depth;
    if !(too_wide || wide_one) {
        return None;
    }
    let judged = |cuts: Vec<Vec<usize>>| -> Vec<Part> {
        cuts.into_iter()
            .filter_map(|members| {
                let part_points: Vec<[f32; 3]> = members.iter().map(|&k| points[k]).collect();
                let (g, _) = Geometry::of(&part_points, ground, params)?;
                let passes = judge(&g, params).is_ok();
                Some(Part { members, passes })
            })
            .collect()
    };
    let passing = |parts: &[Part]| parts.iter().filter(|part| part.passes).count();
    let at_heads = judged(split_at_heads(points, geometry.ground, params));
    let heads_enough = if too_wide {
        at_heads.len() >= 2
    } else {
        passing(&at_heads) >= 2
    };
    if heads_enough {
        return Some(at_heads);
    }
    // No valley between heads: a gap between bodies, and then two people must come of it.
    if params.split_gap > 0.0 {
        let at_gaps = judged(split_at_gaps(points, params));
        if passing(&at_gaps) >= 2 {
            return Some(at_gaps);
        }
    }
    None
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
