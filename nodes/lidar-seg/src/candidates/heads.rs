//! Splitting a cluster of people walking abreast: at their heads (height-profile maxima
//! separated by a valley), or, when the rings are too sparse to show a valley, at an empty
//! gap between their bodies.

use super::CandidateParams;
use runtime_sdk::geometry::{Bounds, principal_axis_xy};

/// Bin width (m) of the height profile heads are found in.
const HEAD_BIN: f32 = 0.1;

/// Each point's position along and across the footprint's principal axis (m; people
/// walking abreast line up along it); `None` for an empty cluster.
fn along_and_across(cluster: &[[f32; 3]]) -> Option<Vec<(f32, f32)>> {
    let bounds = Bounds::of(cluster)?;
    let [ax, ay] = principal_axis_xy(cluster, bounds.mean).map(|c| c as f32);
    Some(
        cluster
            .iter()
            .map(|q| (q[0] * ax + q[1] * ay, q[1] * ax - q[0] * ay))
            .collect(),
    )
}

/// The points of `cluster` grouped by the nearest head, heads tallest first; empty when
/// there are not two heads with a valley between them.
///
/// Heads are found in the height profile along the footprint's principal axis (people
/// walking abreast line up along it): the highest point per 0.1 m bin, an empty bin
/// filled from its neighbours so a sparse far cloud has no false gaps. A head is a bin at least
/// `min_top` above the ground, `head_separation` from every taller head, with the profile
/// between them dipping `head_valley` below the lower of the two (or empty: a gap).
pub fn split_at_heads(cluster: &[[f32; 3]], ground: f32, p: &CandidateParams) -> Vec<Vec<usize>> {
    let Some(positions) = along_and_across(cluster) else {
        return Vec::new();
    };
    let u: Vec<f32> = positions.iter().map(|&(along, _)| along).collect();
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

/// The points of `cluster` cut at the empty gaps of at least `p.split_gap` metres along
/// its footprint's principal axis, in order along it; empty when there is none.
///
/// A far person on a 16-beam sensor shows two or three rings, too few for a head valley,
/// but two people abreast still leave a gap between their bodies in every ring: one body
/// has none that wide (a torso fills the gaps between arms and legs).
pub fn split_at_gaps(cluster: &[[f32; 3]], p: &CandidateParams) -> Vec<Vec<usize>> {
    let Some(positions) = along_and_across(cluster) else {
        return Vec::new();
    };
    let mut order: Vec<(f32, usize)> = positions
        .iter()
        .enumerate()
        .map(|(k, &(along, _))| (along, k))
        .collect();
    order.sort_by(|a, b| a.0.total_cmp(&b.0));
    let mut parts = vec![Vec::new()];
    for (i, &(u, k)) in order.iter().enumerate() {
        if i > 0 && u - order[i - 1].0 >= p.split_gap {
            parts.push(Vec::new());
        }
        parts.last_mut().expect("one part at least").push(k);
    }
    if parts.len() < 2 {
        return Vec::new();
    }
    parts
}

/// How deep the cluster is across its footprint's principal axis (m): people are bodies
/// (0.2 m or more even as a far front surface), a piece of wall or fence is a plane.
pub fn depth_across(cluster: &[[f32; 3]]) -> f32 {
    let Some(positions) = along_and_across(cluster) else {
        return 0.0;
    };
    let (lo, hi) = positions.iter().fold(
        (f32::INFINITY, f32::NEG_INFINITY),
        |(lo, hi), &(_, across)| (lo.min(across), hi.max(across)),
    );
    hi - lo
}
