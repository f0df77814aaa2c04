use super::at;
use crate::config::{DenoiseConfig, OutlierMode};
use crate::pipeline::Pipeline;
use runtime_sdk::schemas::Point;

fn only_finite() -> DenoiseConfig {
    DenoiseConfig {
        gate: false,
        clutter: false,
        voxel_leaf: 0.0,
        outlier: OutlierMode::None,
        ..DenoiseConfig::default()
    }
}

#[test]
fn non_finite_points_are_removed_even_with_every_stage_off() {
    let mut p = Pipeline::new(&only_finite());
    let points = [
        at(1.0, 2.0, 3.0, 0.0),
        at(f32::NAN, 2.0, 3.0, 0.0),
        Point {
            power: f32::INFINITY,
            ..at(0.0, 0.0, 0.0, 0.0)
        },
        at(1e30, -1e30, 0.0, 0.0),
    ];
    let out = p.run(&points);
    assert_eq!(out.kept_as, [Some(0), None, None, Some(1)]);
    assert_eq!(out.points, [points[0], points[3]]);
    assert_eq!(out.labels(), [0, -1, -1, 0]);
}

#[test]
fn empty_and_all_bad_clouds_are_fine_with_every_stage_on() {
    let config = DenoiseConfig {
        voxel_leaf: 0.1,
        outlier: OutlierMode::Statistical,
        ..DenoiseConfig::default()
    };
    let mut p = Pipeline::new(&config);
    let empty = p.run(&[]);
    assert!(empty.points.is_empty() && empty.kept_as.is_empty());
    let nan = p.run(&[at(f32::NAN, f32::NAN, f32::NAN, f32::NAN); 50]);
    assert!(nan.points.is_empty() && nan.kept_as.iter().all(Option::is_none));
}

#[test]
fn stages_run_in_order_and_kept_as_points_at_the_output() {
    // Gate: x in [-3, 3]. Voxel 1 m. Radius 1.5 m, 1 neighbour (between centroids).
    let config = DenoiseConfig {
        x_min: -3.0,
        x_max: 3.0,
        y_min: -10.0,
        y_max: 10.0,
        z_min: -10.0,
        z_max: 10.0,
        clutter: false,
        voxel_leaf: 1.0,
        outlier: OutlierMode::Radius,
        radius: 1.5,
        min_neighbours: 1,
        ..DenoiseConfig::default()
    };
    let mut p = Pipeline::new(&config);
    let points = [
        at(0.2, 0.5, 0.5, 0.0), // voxel A
        at(5.0, 0.5, 0.5, 0.0), // gated out
        at(1.5, 0.5, 0.5, 0.0), // voxel B, 1 m from A's centroid
        at(0.4, 0.5, 0.5, 0.0), // voxel A
        at(2.5, 8.5, 0.5, 0.0), // voxel C, alone: removed by the radius stage
        at(1.7, 0.5, 0.5, 2.0), // voxel B
    ];
    let out = p.run(&points);
    assert_eq!(
        out.kept_as,
        [Some(0), None, Some(1), Some(0), None, Some(1)]
    );
    assert_eq!(out.points.len(), 2);
    assert!(
        (out.points[0].x - 0.3).abs() < 1e-6
            && (out.points[1].x - 1.6).abs() < 1e-6
            && out.points[1].v == 1.0
    );
}

#[test]
fn clutter_state_carries_over_frames() {
    let config = DenoiseConfig {
        gate: false,
        voxel_leaf: 0.0,
        outlier: OutlierMode::None,
        clutter_window: 3,
        clutter_min_hits: 2,
        ..DenoiseConfig::default()
    };
    let mut p = Pipeline::new(&config);
    let frame = [at(1.0, 4.0, 0.5, 0.0), at(0.0, 3.0, 1.0, 1.2)];
    assert_eq!(p.run(&frame).kept_as, [Some(0), Some(1)]);
    assert_eq!(
        p.run(&frame).kept_as,
        [None, Some(0)],
        "the static point is clutter from its second frame"
    );
}

#[test]
fn defaults_remove_ghosts_and_strays_and_keep_a_walker() {
    let mut p = Pipeline::new(&DenoiseConfig::default());
    // A walker: 10 points 0.1 m apart, moving.
    let mut points: Vec<Point> = (0..10)
        .map(|i| at(0.5, 3.0, 0.2 + 0.15 * i as f32, 1.0))
        .collect();
    points.push(at(0.5, 3.0, -0.8, 1.0)); // floor ghost (below the floor)
    points.push(at(5.5, 3.0, 1.0, 1.0)); // wall ghost (beyond x = 3 m)
    points.push(at(-2.0, 6.0, 2.0, 0.0)); // a stray clutter point
    let labels = p.run(&points).labels();
    assert_eq!(labels, [0, 0, 0, 0, 0, 0, 0, 0, 0, 0, -1, -1, -1]);
}

#[test]
fn a_scene_replaces_the_gate_box() {
    // The simulated hall's gate keeps x ≤ 3; a real room declared by the graph's scene
    // keeps the walker at x = 3.8 and drops what lies outside the scene.
    let scene = runtime_sdk::scene::Scene {
        x: [-5.0, 5.0],
        y: [0.2, 9.0],
        z: [0.0, 2.5],
    };
    let config = DenoiseConfig {
        scene: Some(scene),
        clutter: false,
        outlier: OutlierMode::None,
        ..DenoiseConfig::default()
    };
    assert!(config.validate().is_ok());
    let points = [
        at(3.8, 4.0, 1.0, 0.3),
        at(-6.0, 4.0, 1.0, 0.3),
        at(0.0, 8.0, 2.8, 0.3),
    ];
    assert_eq!(
        Pipeline::new(&config).run(&points).kept_as,
        [Some(0), None, None]
    );
    let hall = DenoiseConfig {
        clutter: false,
        outlier: OutlierMode::None,
        ..DenoiseConfig::default()
    };
    assert_eq!(Pipeline::new(&hall).run(&points[..1]).kept_as, [None]);

    let bad: DenoiseConfig = serde_json::from_str(r#"{"scene": {"x": [2, 1]}}"#).unwrap();
    assert_eq!(
        bad.validate().unwrap_err(),
        "config.scene.x: must be [min, max] with finite min < max, got [2, 1]"
    );
}
