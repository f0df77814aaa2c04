//! The benchmark frame through the real pipeline: what the README's timing is timing.

use crate::config::GroundConfig;
use crate::euclidean::{ClusterParams, euclidean_clusters};
use crate::points::Finite;
use crate::ransac::fit_ground;
use crate::scene::{FRAME_POINTS, Part, bench_frame, to_kitti_bin};

#[test]
fn the_bench_frame_is_seeded_and_ground_ransac_then_clustering_find_the_people() {
    let frame = bench_frame(1);
    assert_eq!((frame.points.len(), FRAME_POINTS), (120_000, 120_000));
    assert_eq!(bench_frame(1).points, frame.points);
    assert_ne!(bench_frame(2).points, frame.points);
    let finite = Finite::of(&frame.points);
    let params = GroundConfig::default().ransac();
    let fit = fit_ground(&finite.xyz, &params);
    let ground_removed = frame
        .parts
        .iter()
        .zip(&fit.is_ground)
        .filter(|(p, g)| **p == Part::Ground && **g)
        .count();
    let others_removed: Vec<f32> = frame
        .points
        .iter()
        .zip(&frame.parts)
        .zip(&fit.is_ground)
        .filter(|((_, p), g)| **p != Part::Ground && **g)
        .map(|((q, _), _)| q.z)
        .collect();
    assert_eq!(
        ground_removed,
        crate::scene::GROUND_POINTS,
        "every ground point is within 0.15 m (noise σ 0.02)"
    );
    // Only wall bottoms go with the ground (clutter starts at 0.3 m, people at 0.2 m):
    // 0.15 m of 3 m walls is ~1,200 points.
    assert!(
        others_removed.iter().all(|&z| z < 0.25),
        "{:?}",
        others_removed.iter().copied().fold(0.0, f32::max)
    );
    assert!(
        (1_000..1_500).contains(&others_removed.len()),
        "{}",
        others_removed.len()
    );
    let rest: Vec<usize> = (0..finite.xyz.len())
        .filter(|&i| !fit.is_ground[i])
        .collect();
    let xyz: Vec<[f32; 3]> = rest.iter().map(|&i| finite.xyz[i]).collect();
    let clusters = euclidean_clusters(
        &xyz,
        &ClusterParams {
            tolerance: 0.3,
            min_size: 10,
            max_size: 25_000,
            range_factor: 0.0,
        },
    );
    // Each person is exactly one cluster of its own.
    for person in 0..10u8 {
        let labels: Vec<i32> = rest
            .iter()
            .zip(&clusters.labels)
            .filter(|(i, _)| frame.parts[**i] == Part::Person(person))
            .map(|(_, l)| *l)
            .collect();
        assert!(
            labels[0] >= 0 && labels.iter().all(|&l| l == labels[0]),
            "person {person}"
        );
        let owned = rest
            .iter()
            .zip(&clusters.labels)
            .filter(|(_, l)| **l == labels[0])
            .all(|(i, _)| {
                matches!(frame.parts[*i], Part::Person(p) if p == person)
                    || frame.parts[*i] == Part::Clutter
            });
        assert!(
            owned,
            "person {person} shares a cluster with a wall or another person"
        );
    }
    let bytes = to_kitti_bin(&frame.points[..2]);
    assert_eq!(bytes.len(), 32);
    assert_eq!(
        f32::from_le_bytes(bytes[16..20].try_into().unwrap()),
        frame.points[1].x
    );
}
