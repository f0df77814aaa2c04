use super::Xorshift;
use crate::euclidean::Clusters;
use crate::region_growing::{RegionParams, region_growing};

/// Regions of `xyz` with `params()` changed by `change`.
fn grown_with(xyz: &[[f32; 3]], change: impl FnOnce(&mut RegionParams)) -> Clusters {
    let mut p = params();
    change(&mut p);
    region_growing(xyz, &p)
}

fn params() -> RegionParams {
    RegionParams {
        k: 30,
        smoothness_deg: 3.0,
        curvature_threshold: 1.0,
        min_size: 50,
        max_size: 1_000_000,
    }
}

/// The top face (z = 1) and the side face (x = 1) of a unit box: they touch along the
/// edge x = 1, z = 1 at 90°.
fn box_faces(n: usize, rng: &mut Xorshift) -> Vec<[f32; 3]> {
    let mut xyz: Vec<[f32; 3]> = (0..n)
        .map(|_| [rng.range(0.0, 1.0), rng.range(0.0, 1.0), 1.0])
        .collect();
    xyz.extend((0..n).map(|_| [1.0, rng.range(0.0, 1.0), rng.range(0.0, 1.0)]));
    xyz
}

#[test]
fn two_faces_meeting_at_90_degrees_are_two_regions() {
    let mut rng = Xorshift(21);
    let n = 1_500;
    let xyz = box_faces(n, &mut rng);
    let regions = region_growing(&xyz, &params());
    assert_eq!(regions.n_clusters, 2, "labels {:?}", &regions.labels[..20]);
    // Each face is (nearly all) one region, the two different; points right on the edge
    // have blended normals and may end up in small rejected regions (−1).
    let majority = |labels: &[i32]| {
        let zeros = labels.iter().filter(|&&l| l == 0).count();
        let ones = labels.iter().filter(|&&l| l == 1).count();
        if zeros > ones { (0, zeros) } else { (1, ones) }
    };
    let (top, top_n) = majority(&regions.labels[..n]);
    let (side, side_n) = majority(&regions.labels[n..]);
    assert_ne!(top, side);
    assert!(
        top_n > n * 9 / 10 && side_n > n * 9 / 10,
        "{top_n} / {side_n} of {n}"
    );
    // Region 0 is the one holding the lowest point index: the top face's first point
    // unless that point fell in a rejected edge region.
    assert_eq!(top, 0);
}

#[test]
fn two_adjacent_boxes_tops_at_different_tilts_are_two_regions() {
    let mut rng = Xorshift(22);
    // Flat top for x in [0, 1]; from x = 1 a top tilted 20°, meeting it along x = 1.
    let slope = 20f32.to_radians().tan();
    let mut xyz: Vec<[f32; 3]> = (0..1_000)
        .map(|_| [rng.range(0.0, 1.0), rng.range(0.0, 1.0), 1.0])
        .collect();
    xyz.extend((0..1_000).map(|_| {
        let x = rng.range(1.0, 2.0);
        [x, rng.range(0.0, 1.0), 1.0 + slope * (x - 1.0)]
    }));
    // With PCL's tutorial curvature_threshold (1.0) every point may carry a region on,
    // and the normals blended along the crease turn in steps below 3°: one region.
    assert_eq!(region_growing(&xyz, &params()).n_clusters, 1);
    // A threshold that stops growth at the crease's higher curvature splits them.
    let regions = grown_with(&xyz, |p| p.curvature_threshold = 0.001);
    assert_eq!(regions.n_clusters, 2);
    assert!(regions.labels[..1_000].iter().filter(|&&l| l == 0).count() > 900);
    assert!(regions.labels[1_000..].iter().filter(|&&l| l == 1).count() > 900);
}

#[test]
fn a_wide_smoothness_merges_the_faces_and_size_limits_apply() {
    let mut rng = Xorshift(23);
    let xyz = box_faces(800, &mut rng);
    let merged = grown_with(&xyz, |p| p.smoothness_deg = 90.0);
    assert_eq!(merged.n_clusters, 1);
    let capped = grown_with(&xyz, |p| p.max_size = 500);
    assert_eq!(capped.n_clusters, 0);
    assert!(capped.labels.iter().all(|&l| l == -1));
    assert_eq!(region_growing(&[], &params()).n_clusters, 0);
}
