use super::at;
use crate::voxel::{downsample, downsample_within};
use runtime_sdk::schemas::Point;

/// Points (with doppler 0) at these x on the x axis.
fn on_x_axis(xs: &[f32]) -> Vec<Point> {
    xs.iter().map(|&x| at(x, 0.0, 0.0, 0.0)).collect()
}

#[test]
fn centroids_are_means_of_all_five_fields() {
    let points = [
        Point {
            x: 0.125,
            y: 0.25,
            z: 0.5,
            v: 1.0,
            power: 10.0,
        },
        Point {
            x: 0.375,
            y: 0.75,
            z: 0.5,
            v: -3.0,
            power: 20.0,
        },
        Point {
            x: 0.25,
            y: 0.5,
            z: 0.125,
            v: 0.5,
            power: 30.0,
        },
    ];
    let v = downsample(&points, 1.0);
    assert_eq!(
        v.centroids,
        [Point {
            x: 0.25,
            y: 0.5,
            z: 0.375,
            v: -0.5,
            power: 20.0
        }]
    );
    assert_eq!(v.voxel_of, [0, 0, 0]);
}

#[test]
fn outputs_follow_the_first_point_of_each_voxel() {
    let points = on_x_axis(&[1.5, 0.5, 1.7, -0.5]);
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
    assert_eq!(
        (v.centroids.as_slice(), v.voxel_of.as_slice()),
        (points.as_slice(), [0, 1].as_slice())
    );
    let empty = downsample(&[], 0.2);
    assert!(empty.centroids.is_empty() && empty.voxel_of.is_empty());
}

#[test]
fn huge_coordinates_and_tiny_leaves_do_not_panic() {
    let points = [
        at(f32::MAX, f32::MAX, -f32::MAX, 0.0),
        at(f32::MAX, f32::MAX, -f32::MAX, 0.0),
        at(1.0, 1.0, 1.0, 0.0),
    ];
    let v = downsample(&points, 0.1);
    assert_eq!(v.voxel_of, [0, 0, 1]);
    assert_eq!(v.centroids[0].x, f32::MAX, "the f64 sum does not overflow");
    let tiny = downsample(&points, 1.0e-38);
    assert_eq!(
        tiny.centroids.len(),
        tiny.voxel_of.iter().max().map_or(0, |m| m + 1)
    );
}

#[test]
fn floor_to_i64_is_floor_as_i64() {
    use crate::voxel::floor_to_i64;
    let cases = [
        0.0,
        -0.0,
        0.5,
        -0.5,
        1.0,
        -1.0,
        2.999_999_999,
        -2.000_000_001,
        1e15 + 0.5,
        -1e15 - 0.5,
        9.007_199_254_740_993e15,
        -9.007_199_254_740_993e15,
        1e19,
        -1e19,
        9.3e18,
        -9.3e18,
        f64::MAX,
        f64::MIN,
        f64::INFINITY,
        f64::NEG_INFINITY,
        f64::NAN,
        f64::MIN_POSITIVE,
        -f64::MIN_POSITIVE,
        -1e-300,
    ];
    for q in cases {
        assert_eq!(floor_to_i64(q), q.floor() as i64, "{q}");
    }
}

#[test]
fn packed_and_wide_voxel_keys_never_merge_and_keep_first_index_order() {
    // Leaf 1: voxel keys 2^20 − 1 (packed) and 2^20 (too wide to pack) side by side, and
    // the same on the negative side (−2^20 packs, −2^20 − 1 does not).
    let points = on_x_axis(&[
        1_048_575.5,
        1_048_576.5,
        -1_048_576.5,
        1_048_576.0,
        -1_048_575.5,
        1_048_575.25,
    ]);
    assert_eq!(downsample(&points, 1.0).voxel_of, [0, 1, 2, 1, 3, 0]);
}

/// The former implementation (std HashMap, SipHash): the reference for byte-for-byte output.
fn reference(points: &[Point], leaf: f32) -> crate::voxel::Voxels {
    let leaf = leaf as f64;
    let mut index = std::collections::HashMap::new();
    let mut sums: Vec<([f64; 5], usize)> = Vec::new();
    let mut voxel_of = Vec::new();
    for p in points {
        let key = [p.x, p.y, p.z].map(|c| (c as f64 / leaf).floor() as i64);
        let next = sums.len();
        let i = *index.entry(key).or_insert(next);
        if i == next {
            sums.push(([0.0; 5], 0));
        }
        for (s, c) in sums[i].0.iter_mut().zip([p.x, p.y, p.z, p.v, p.power]) {
            *s += c as f64;
        }
        sums[i].1 += 1;
        voxel_of.push(i);
    }
    let mean = |s: &[f64; 5], n: usize, k: usize| (s[k] / n as f64) as f32;
    let centroids = sums
        .iter()
        .map(|(s, n)| Point {
            x: mean(s, *n, 0),
            y: mean(s, *n, 1),
            z: mean(s, *n, 2),
            v: mean(s, *n, 3),
            power: mean(s, *n, 4),
        })
        .collect();
    crate::voxel::Voxels {
        centroids,
        voxel_of,
    }
}

#[test]
fn equals_the_std_hashmap_reference_bit_for_bit() {
    // Dense and sparse regions, negative coordinates, huge and non-finite values.
    let mut state = 7u64;
    let mut next = move || {
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        (state >> 11) as f64 / (1u64 << 53) as f64
    };
    let mut points: Vec<Point> = (0..5000)
        .map(|k| {
            let scale = [2.0, 50.0, 3e5, 1e30][k % 4];
            let c = |u: f64| ((u - 0.5) * scale) as f32;
            at(c(next()), c(next()), c(next()), next() as f32)
        })
        .collect();
    points.extend([
        at(f32::NAN, 0.0, 0.0, 0.0),
        at(f32::INFINITY, 1.0, 0.0, 0.0),
        at(f32::NEG_INFINITY, 1.0, 0.0, 0.0),
    ]);
    for leaf in [0.05, 0.1, 1.0, 7.5] {
        let (ours, theirs) = (downsample(&points, leaf), reference(&points, leaf));
        assert_eq!(ours.voxel_of, theirs.voxel_of, "leaf {leaf}");
        let bits = |v: &crate::voxel::Voxels| -> Vec<[u32; 5]> {
            v.centroids
                .iter()
                .map(|p| [p.x, p.y, p.z, p.v, p.power].map(f32::to_bits))
                .collect()
        };
        assert_eq!(bits(&ours), bits(&theirs), "leaf {leaf}");
    }
}

#[test]
fn beyond_voxel_max_range_every_point_stays_its_own() {
    // Two pairs in one 1 m voxel each: one pair 3 m out, one 12 m out (horizontal range
    // from x and y, not z).
    let points = [
        at(3.1, 0.2, 5.0, 0.0),
        at(3.3, 0.4, 5.0, 0.0),
        at(12.1, 0.2, 0.0, 0.0),
        at(12.3, 0.4, 0.0, 0.0),
    ];
    let v = downsample_within(&points, 1.0, 10.0);
    assert_eq!(v.voxel_of, [0, 0, 1, 2]);
    let xs: Vec<f32> = v.centroids.iter().map(|p| p.x).collect();
    assert!((xs[0] - 3.2).abs() < 1e-5, "{xs:?}");
    assert_eq!(xs[1..], [12.1, 12.3]);
    // 0: voxels everywhere, as `downsample`.
    assert_eq!(
        downsample_within(&points, 1.0, 0.0),
        downsample(&points, 1.0)
    );
    assert_eq!(downsample(&points, 1.0).voxel_of, [0, 0, 1, 1]);
}
