use super::at;
use crate::background::BackgroundParams;
use crate::config::GroundConfig;
use crate::euclidean::ClusterParams;
use crate::ransac::RansacParams;
use crate::region_growing::RegionParams;
use crate::stage::{BackgroundStage, ClusterStage, GroundStage, Processed, Stage};
use runtime_sdk::schemas::{Header, Point, PointCloud};

fn cloud(points: Vec<Point>) -> PointCloud {
    PointCloud {
        header: Header {
            seq: 4,
            stamp_ns: 9,
            frame_id: "lidar".into(),
        },
        points,
    }
}

/// A 10 × 10 floor grid with a post above it (the post is not ground).
fn floor_and_post() -> Vec<Point> {
    let mut points: Vec<Point> = (0..100)
        .map(|i| at((i % 10) as f32 * 0.2, (i / 10) as f32 * 0.2, 0.0))
        .collect();
    points.extend((0..12).map(|i| at(1.0, 1.0, 0.5 + i as f32 * 0.1)));
    points
}

fn with_bad_points(mut points: Vec<Point>) -> Vec<Point> {
    points.insert(3, at(f32::NAN, 0.0, 0.0));
    points.push(at(0.0, f32::INFINITY, 0.0));
    points.push(Point {
        power: f32::NAN,
        ..at(1.0, 1.0, 1.0)
    });
    points
}

#[test]
fn ground_stage_removes_the_floor_and_drops_non_finite_points() {
    let params = RansacParams {
        max_distance: 0.05,
        iterations: 50,
        seed: 1,
        ..GroundConfig::default().ransac()
    };
    let mut stage = GroundStage::new(params);
    let input = with_bad_points(floor_and_post());
    let Processed::Filtered { cloud, labels } = stage.process(cloud(input.clone())).unwrap() else {
        panic!("a filter")
    };
    assert_eq!(cloud.points.len(), 12);
    assert!(cloud.points.iter().all(|p| p.z >= 0.5));
    assert_eq!(
        (labels.points.len(), labels.labels.len(), labels.n_clusters),
        (input.len(), input.len(), 1)
    );
    assert_eq!(
        (
            labels.labels[3],
            labels.labels[input.len() - 1],
            labels.labels[input.len() - 2]
        ),
        (-1, -1, -1)
    );
    assert_eq!(labels.labels.iter().filter(|&&l| l == 0).count(), 12);
    assert_eq!(
        (cloud.header.seq, labels.header.frame_id.as_str()),
        (4, "lidar")
    );
    assert!(
        stage
            .summary()
            .contains("115 points (3 non-finite dropped)"),
        "{}",
        stage.summary()
    );
}

#[test]
fn background_stage_sends_nothing_while_learning_unless_told_to() {
    let params = BackgroundParams {
        learn_frames: 2,
        cell: 0.2,
        min_hits: 2,
        dilate: 0,
    };
    for pass in [false, true] {
        let mut stage = BackgroundStage::new(params.clone(), pass);
        let learning = stage
            .process(cloud(with_bad_points(floor_and_post())))
            .unwrap();
        let Processed::Filtered { cloud: out, .. } = &learning else {
            panic!("a filter")
        };
        assert_eq!(out.points.len(), if pass { 112 } else { 0 }, "pass {pass}");
        stage.process(cloud(floor_and_post())).unwrap();
        let mut next = floor_and_post();
        next.push(at(5.0, 5.0, 1.0));
        let Processed::Filtered { cloud: out, labels } = stage.process(cloud(next)).unwrap() else {
            panic!()
        };
        assert_eq!(out.points, [at(5.0, 5.0, 1.0)]);
        assert_eq!(labels.labels.iter().filter(|&&l| l == -1).count(), 112);
    }
}

#[test]
fn cluster_stages_keep_every_point_in_place_with_non_finite_ones_as_noise() {
    let input = with_bad_points(floor_and_post());
    let mut euclidean = ClusterStage::euclidean(ClusterParams {
        tolerance: 0.25,
        min_size: 5,
        max_size: 1000,
        range_factor: 0.0,
    });
    let Processed::Clustered(out) = euclidean.process(cloud(input.clone())).unwrap() else {
        panic!("a clusterer")
    };
    // The floor and the post (0.5 m above it, 12 points 0.1 m apart).
    assert_eq!(
        (out.points.len(), out.n_clusters, out.eps),
        (input.len(), 2, 0.25)
    );
    assert_eq!(out.labels.iter().filter(|&&l| l == -1).count(), 3);
    assert_eq!(
        (
            out.labels[3],
            out.labels[0],
            out.labels[101],
            out.labels[112]
        ),
        (-1, 0, 1, 1)
    );
    let mut region = ClusterStage::region_growing(RegionParams {
        k: 8,
        smoothness_deg: 5.0,
        curvature_threshold: 1.0,
        min_size: 50,
        max_size: 1000,
    });
    let Processed::Clustered(out) = region.process(cloud(input.clone())).unwrap() else {
        panic!()
    };
    assert_eq!(
        (out.points.len(), out.labels[3], out.eps),
        (input.len(), -1, 0.0)
    );
    assert_eq!(
        out.n_clusters, 1,
        "the floor; the post is a line, too few points"
    );
    assert!(
        region
            .summary()
            .starts_with("region-growing: 1 frames, 115 points (3 non-finite dropped)"),
        "{}",
        region.summary()
    );
}

#[test]
fn empty_clouds_pass_through_every_stage() {
    let ransac = RansacParams {
        max_distance: 0.1,
        iterations: 10,
        ..GroundConfig::default().ransac()
    };
    let mut stages: Vec<Box<dyn Stage>> = vec![
        Box::new(GroundStage::new(ransac)),
        Box::new(BackgroundStage::new(
            BackgroundParams {
                learn_frames: 1,
                cell: 0.2,
                min_hits: 1,
                dilate: 1,
            },
            false,
        )),
        Box::new(ClusterStage::euclidean(ClusterParams {
            tolerance: 0.3,
            min_size: 1,
            max_size: 10,
            range_factor: 0.0,
        })),
        Box::new(ClusterStage::region_growing(RegionParams {
            k: 30,
            smoothness_deg: 3.0,
            curvature_threshold: 1.0,
            min_size: 1,
            max_size: 10,
        })),
    ];
    for stage in &mut stages {
        for _ in 0..2 {
            assert!(stage.process(cloud(Vec::new())).unwrap().kept().is_empty());
            let all_nan = stage
                .process(cloud(vec![at(f32::NAN, 0.0, 0.0); 4]))
                .unwrap();
            assert_eq!(all_nan.kept().len(), 4);
        }
    }
}
