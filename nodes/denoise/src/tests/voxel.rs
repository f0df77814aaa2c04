use super::at;
use crate::voxel::downsample;
use runtime_sdk::schemas::Point;

#[test]
fn centroids_are_means_of_all_five_fields() {
    let points = [
        Point { x: 0.125, y: 0.25, z: 0.5, v: 1.0, power: 10.0 },
        Point { x: 0.375, y: 0.75, z: 0.5, v: -3.0, power: 20.0 },
        Point { x: 0.25, y: 0.5, z: 0.125, v: 0.5, power: 30.0 },
    ];
    let v = downsample(&points, 1.0);
    assert_eq!(v.centroids, [Point { x: 0.25, y: 0.5, z: 0.375, v: -0.5, power: 20.0 }]);
    assert_eq!(v.voxel_of, [0, 0, 0]);
}

#[test]
fn outputs_follow_the_first_point_of_each_voxel() {
    let points = [at(1.5, 0.0, 0.0, 0.0), at(0.5, 0.0, 0.0, 0.0), at(1.7, 0.0, 0.0, 0.0), at(-0.5, 0.0, 0.0, 0.0)];
    let v = downsample(&points, 1.0);
    assert_eq!(v.voxel_of, [0, 1, 0, 2], "-0.5 floors to voxel −1, not 0");
    let xs: Vec<f32> = v.centroids.iter().map(|p| p.x).collect();
    assert_eq!(xs, [1.6, 0.5, -0.5]);
    // Deterministic: the same input gives the same output every time (no HashMap order).
    for _ in 0..20 {
        assert_eq!(downsample(&points, 1.0), v);
    }
}

#[test]
fn leaf_zero_is_the_identity_and_empty_is_empty() {
    let points = [at(1.0, 2.0, 3.0, 0.0), at(1.0, 2.0, 3.0, 1.0)];
    let v = downsample(&points, 0.0);
    assert_eq!((v.centroids.as_slice(), v.voxel_of.as_slice()), (points.as_slice(), [0, 1].as_slice()));
    let empty = downsample(&[], 0.2);
    assert!(empty.centroids.is_empty() && empty.voxel_of.is_empty());
}

#[test]
fn huge_coordinates_and_tiny_leaves_do_not_panic() {
    let points = [at(f32::MAX, f32::MAX, -f32::MAX, 0.0), at(f32::MAX, f32::MAX, -f32::MAX, 0.0), at(1.0, 1.0, 1.0, 0.0)];
    let v = downsample(&points, 0.1);
    assert_eq!(v.voxel_of, [0, 0, 1]);
    assert_eq!(v.centroids[0].x, f32::MAX, "the f64 sum does not overflow");
    let tiny = downsample(&points, 1.0e-38);
    assert_eq!(tiny.centroids.len(), tiny.voxel_of.iter().max().map_or(0, |m| m + 1));
}
