use crate::config::{Axis, Mode, XzConfig};
use crate::projection::{Projector, Skip, project};
use runtime_sdk::schemas::{ClusteredCloud, Header, Point};

fn cfg() -> XzConfig {
    // Checks loosened so that the thin test shapes pass them; the image is the subject.
    XzConfig {
        min_footprint: 0.0,
        min_points: 1,
        ..XzConfig::default()
    }
}

fn lit(values: &[f32], cols: usize) -> Vec<(usize, usize)> {
    values
        .iter()
        .enumerate()
        .filter(|(_, v)| **v > 0.0)
        .map(|(i, _)| (i / cols, i % cols))
        .collect()
}

/// A vertical line at (x, y), z from 0 to `top` in `n` steps.
fn vertical(x: f32, y: f32, top: f32, n: usize) -> Vec<[f32; 3]> {
    (0..n)
        .map(|i| [x, y, top * i as f32 / (n - 1) as f32])
        .collect()
}

#[test]
fn a_vertical_line_lights_one_column_from_the_bottom_up() {
    let config = XzConfig {
        axis: Axis::X,
        ..cfg()
    };
    let image = project(&vertical(3.0, 1.0, 1.0, 40), &config).unwrap();
    let cells = lit(&image.values, 30);
    let cols: Vec<usize> = cells.iter().map(|c| c.1).collect();
    // Centred: u midpoint 3.0 sits at window column 15 of 30.
    assert!(cols.iter().all(|&c| c == 15), "{cells:?}");
    // 1.0 m of a 2.0 m window over 52 rows: the bottom 27 rows (51 down to 25), no more.
    let rows: Vec<usize> = cells.iter().map(|c| c.0).collect();
    assert_eq!(
        (rows.iter().min(), rows.iter().max()),
        (Some(&25), Some(&51))
    );
    assert_eq!(cells.len(), 27);
    assert_eq!(image.values.len(), 1560);
}

/// A person-shaped blob: legs (two thin columns), a wider torso, a head, 1.8 m tall.
fn person(cx: f32, cy: f32, along: [f32; 2]) -> Vec<[f32; 3]> {
    let mut p = Vec::new();
    let mut put = |s: f32, z: f32| p.push([cx + along[0] * s, cy + along[1] * s, z]);
    for i in 0..=40 {
        let z = 0.8 * i as f32 / 40.0;
        put(-0.12, z);
        put(0.12, z);
    }
    for i in 0..=30 {
        for k in 0..=8 {
            put(-0.22 + 0.44 * k as f32 / 8.0, 0.8 + 0.75 * i as f32 / 30.0);
        }
    }
    for i in 0..=10 {
        for k in 0..=3 {
            put(-0.08 + 0.16 * k as f32 / 3.0, 1.55 + 0.25 * i as f32 / 10.0);
        }
    }
    p
}

#[test]
fn a_person_lights_the_rows_of_its_height_and_the_columns_of_its_width() {
    let image = project(&person(4.0, 0.0, [0.0, 1.0]), &cfg()).unwrap();
    let cells = lit(&image.values, 30);
    let rows: Vec<usize> = cells.iter().map(|c| c.0).collect();
    // 1.8 m of 2.0 m: rows 51 (floor) up to row 51 - floor(1.8 / 2 * 52) = 5; nothing above.
    assert_eq!(
        (rows.iter().min(), rows.iter().max()),
        (Some(&5), Some(&51))
    );
    // The torso row is wider than a leg row and the head row.
    let width_of = |row: usize| cells.iter().filter(|c| c.0 == row).count();
    let (leg, torso, head) = (width_of(45), width_of(25), width_of(8));
    assert!(
        torso > head && torso > leg && leg == 2,
        "leg {leg}, torso {torso}, head {head}"
    );
    assert!(
        (image.extent[2] - 1.8).abs() < 1e-5 && (image.footprint[0] - 0.44).abs() < 1e-5,
        "{image:?}"
    );
}

#[test]
fn the_principal_axis_makes_the_image_independent_of_the_walking_direction() {
    let config = XzConfig {
        mode: Mode::Density,
        ..cfg()
    };
    let face_on = project(&person(4.0, 0.0, [0.0, 1.0]), &config).unwrap();
    let (s, c) = (0.6f32.sin(), 0.6f32.cos());
    let turned = project(&person(4.0, 0.0, [s, c]), &config).unwrap();
    assert_eq!(lit(&face_on.values, 30), lit(&turned.values, 30));
    // A fixed x axis sees the turned person narrower.
    let x_axis = project(
        &person(4.0, 0.0, [s, c]),
        &XzConfig {
            axis: Axis::X,
            ..config
        },
    )
    .unwrap();
    assert!(lit(&x_axis.values, 30).len() < lit(&turned.values, 30).len());
    // Density: the fullest pixel is 1, every value within [0, 1].
    assert!(face_on.values.iter().all(|v| (0.0..=1.0).contains(v)));
    assert_eq!(face_on.values.iter().copied().fold(0.0, f32::max), 1.0);
}

#[test]
fn clusters_of_the_wrong_size_are_skipped() {
    let strict = XzConfig::default();
    // A 5 cm pole is too thin, a 3 m wall too wide, a 10 cm box too low, 3 points too few.
    let pole: Vec<[f32; 3]> = vertical(2.0, 0.0, 1.8, 30)
        .into_iter()
        .chain(vertical(2.05, 0.0, 1.8, 30))
        .collect();
    assert_eq!(project(&pole, &strict), Err(Skip::Footprint));
    let wall: Vec<[f32; 3]> = (0..60)
        .map(|i| [5.0, i as f32 * 0.05, (i % 20) as f32 * 0.1])
        .collect();
    assert_eq!(project(&wall, &strict), Err(Skip::Footprint));
    let low: Vec<[f32; 3]> = (0..60)
        .map(|i| [5.0, (i % 10) as f32 * 0.05, (i / 10) as f32 * 0.02])
        .collect();
    assert_eq!(project(&low, &strict), Err(Skip::Height));
    assert_eq!(
        project(&person(4.0, 0.0, [0.0, 1.0])[..3], &strict),
        Err(Skip::TooFewPoints)
    );
    assert!(project(&person(4.0, 0.0, [0.0, 1.0]), &strict).is_ok());
}

fn message(points: Vec<[f32; 3]>, labels: Vec<i32>) -> ClusteredCloud {
    ClusteredCloud {
        header: Header {
            seq: 9,
            stamp_ns: 1,
            frame_id: "lidar".into(),
        },
        points: points
            .into_iter()
            .map(|[x, y, z]| Point {
                x,
                y,
                z,
                v: 0.0,
                power: 10.0,
            })
            .collect(),
        labels,
        n_clusters: 2,
        eps: 0.3,
    }
}

#[test]
fn frames_keep_person_sized_clusters_skip_noise_and_nan_and_refuse_bad_lengths() {
    let mut projector = Projector::new(XzConfig::default()).unwrap();
    let mut points = person(4.0, 1.0, [0.0, 1.0]);
    let n_person = points.len();
    points.extend(vertical(6.0, 0.0, 1.5, 20)); // cluster 1: a thin pole, skipped
    points.push([f32::NAN, 0.0, 1.0]); // in cluster 0 but not finite
    points.push([1.0, 1.0, 1.0]); // noise
    let mut labels = vec![0; n_person];
    labels.extend([1; 20]);
    labels.extend([0, -1]);
    let out = projector
        .frame(&message(points.clone(), labels.clone()))
        .unwrap();
    assert_eq!(
        (out.header.seq, out.names.as_str(), out.width),
        (9, "xz52x30", 1560)
    );
    assert_eq!(out.clusters.len(), 1);
    let c = &out.clusters[0];
    assert_eq!((c.cluster_id, c.values.len()), (0, 1560));
    assert!(
        c.position.iter().all(|v| v.is_finite()) && (c.position[0] - 4.0).abs() < 1e-4,
        "{c:?}"
    );
    let t = projector.tally;
    assert_eq!(
        (
            t.clusters,
            t.projected,
            t.wrong_footprint,
            t.non_finite_points
        ),
        (2, 1, 1, 1)
    );

    let empty = projector.frame(&message(vec![], vec![])).unwrap();
    assert!(empty.clusters.is_empty() && empty.width == 1560);

    let err = projector
        .frame(&message(points, labels[1..].to_vec()))
        .unwrap_err();
    assert!(err.contains("seq 9") && err.contains("labels for"), "{err}");
}

#[test]
fn config_errors_name_the_key() {
    let bad = [
        (r#"{"rows": 0}"#, "config.rows"),
        (r#"{"window_height": -1}"#, "config.window_height"),
        (r#"{"min_points": 0}"#, "config.min_points"),
        (
            r#"{"min_footprint": 1.0, "max_footprint": 0.5}"#,
            "config.max_footprint",
        ),
        (r#"{"min_height": -0.1}"#, "config.min_height"),
    ];
    runtime_sdk::testing::assert_errors_start_with(&bad, |json| {
        serde_json::from_str::<XzConfig>(json).unwrap().validate()
    });
    let typo = runtime_sdk::testing::parse_error::<XzConfig>(r#"{"rowz": 3}"#);
    assert!(typo.contains("rowz"), "{typo}");
    let mode = runtime_sdk::testing::parse_error::<XzConfig>(r#"{"mode": "count"}"#);
    assert!(mode.contains("occupancy"), "{mode}");
    assert_eq!(
        XzConfig {
            mode: Mode::Density,
            ..XzConfig::default()
        }
        .names(),
        "xz52x30d"
    );
}

#[test]
fn geometry_appends_height_footprint_range_and_points_after_the_image() {
    let config = XzConfig {
        axis: Axis::X,
        geometry: true,
        ..cfg()
    };
    assert_eq!(
        (config.width(), config.names()),
        (1565, "xz52x30xg5".to_string())
    );
    // A 1.6 m tall, 0.6 m wide (along x), 0.3 m deep slab centred 20 m out along y.
    let mut points = Vec::new();
    for i in 0..7 {
        for j in 0..4 {
            for k in 0..17 {
                points.push([
                    -0.3 + 0.1 * i as f32,
                    20.0 - 0.15 + 0.1 * j as f32,
                    0.1 * k as f32,
                ]);
            }
        }
    }
    let image = project(&points, &config).unwrap();
    assert_eq!(image.values.len(), 1565);
    let plain = project(
        &points,
        &XzConfig {
            geometry: false,
            ..config.clone()
        },
    )
    .unwrap();
    assert_eq!(image.values[..1560], plain.values[..]);
    let g = &image.values[1560..];
    let expected = [
        1.6 / 2.0,
        0.6 / 1.2,
        0.3 / 1.2,
        20.0 / 40.0,
        (476f32).ln_1p() / 8.0,
    ];
    for (k, (got, want)) in g.iter().zip(expected).enumerate() {
        assert!((got - want).abs() < 1e-3, "value {k}: {got} vs {want}");
    }
}
