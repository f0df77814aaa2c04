use super::Xorshift;
use crate::config::GroundConfig;
use crate::ransac::{RansacParams, fit_ground};

fn params() -> RansacParams {
    RansacParams {
        seed: 3,
        ..GroundConfig::default().ransac()
    }
}

fn angle_deg(a: [f32; 3], b: [f32; 3]) -> f32 {
    let dot = (a[0] * b[0] + a[1] * b[1] + a[2] * b[2]) as f64;
    let norms = ((a.iter().map(|c| c * c).sum::<f32>() * b.iter().map(|c| c * c).sum::<f32>())
        as f64)
        .sqrt();
    (dot / norms).clamp(-1.0, 1.0).acos().to_degrees() as f32
}

/// Points on the plane through the origin with unit `normal`, ±`noise` off it.
fn plane_points(
    normal: [f32; 3],
    n: usize,
    half: f32,
    noise: f32,
    rng: &mut Xorshift,
) -> Vec<[f32; 3]> {
    let [a, b, c] = normal;
    (0..n)
        .map(|_| {
            let (x, y) = (rng.range(-half, half), rng.range(-half, half));
            let z = -(a * x + b * y) / c + rng.range(-noise, noise);
            [x, y, z]
        })
        .collect()
}

fn tilted(deg: f32) -> [f32; 3] {
    let t = deg.to_radians();
    [t.sin(), 0.0, t.cos()]
}

#[test]
fn a_tilted_plane_with_30_percent_outliers_is_recovered_within_a_degree() {
    let mut rng = Xorshift(7);
    let truth = tilted(4.0);
    let mut xyz = plane_points(truth, 7_000, 10.0, 0.05, &mut rng);
    xyz.extend((0..3_000).map(|_| {
        [
            rng.range(-10.0, 10.0),
            rng.range(-10.0, 10.0),
            rng.range(0.5, 4.0),
        ]
    }));
    for refine in [false, true] {
        let fit = fit_ground(&xyz, &RansacParams { refine, ..params() });
        let plane = fit.plane.expect("a plane");
        let error = angle_deg(plane.normal, truth);
        assert!(error < 1.0, "refine {refine}: normal off by {error}°");
        // Every plane point is within 0.05 m of the true plane, so all should be inliers;
        // outliers start 0.5 m above the ground, minus the tilt over 10 m (~0.7 m).
        assert!(
            fit.is_ground[..7_000].iter().filter(|g| **g).count() >= 6_900,
            "refine {refine}"
        );
        assert!(
            fit.is_ground[7_000..].iter().filter(|g| **g).count() < 150,
            "refine {refine}"
        );
    }
    // Refining moves the normal closer to the truth than one 3-point sample typically is.
    let rough = fit_ground(
        &xyz,
        &RansacParams {
            refine: false,
            ..params()
        },
    )
    .plane
    .unwrap();
    let fine = fit_ground(&xyz, &params()).plane.unwrap();
    assert!(angle_deg(fine.normal, truth) <= angle_deg(rough.normal, truth) + 0.05);
    assert!(angle_deg(fine.normal, truth) < 0.2);
}

#[test]
fn a_wall_bigger_than_the_ground_is_not_taken_as_ground() {
    let mut rng = Xorshift(11);
    let mut xyz = plane_points([0.0, 0.0, 1.0], 2_000, 5.0, 0.02, &mut rng);
    // A wall x = 3 with three times the ground's points.
    xyz.extend((0..6_000).map(|_| {
        [
            3.0 + rng.range(-0.02, 0.02),
            rng.range(-5.0, 5.0),
            rng.range(0.3, 6.0),
        ]
    }));
    let fit = fit_ground(&xyz, &params());
    let plane = fit.plane.expect("the ground");
    assert!(
        angle_deg(plane.normal, [0.0, 0.0, 1.0]) < 1.0,
        "normal {:?}",
        plane.normal
    );
    assert!(
        fit.is_ground[2_000..].iter().all(|g| !g),
        "wall points taken as ground"
    );
    assert!(fit.n_ground >= 1_990);
    // Without the angle limit (90°) the wall wins: the limit is what decides.
    let unconstrained = fit_ground(
        &xyz,
        &RansacParams {
            max_angle_deg: 90.0,
            ..params()
        },
    );
    assert!(angle_deg(unconstrained.plane.unwrap().normal, [1.0, 0.0, 0.0]) < 1.0);
}

#[test]
fn the_normal_points_along_the_reference_and_the_seed_fixes_the_result() {
    let mut rng = Xorshift(5);
    let xyz = plane_points(tilted(2.0), 500, 4.0, 0.03, &mut rng);
    let down = fit_ground(
        &xyz,
        &RansacParams {
            reference_normal: [0.0, 0.0, -2.0],
            ..params()
        },
    )
    .plane
    .unwrap();
    assert!(down.normal[2] < -0.99, "{:?}", down.normal);
    assert_eq!(fit_ground(&xyz, &params()), fit_ground(&xyz, &params()));
}

#[test]
fn empty_tiny_and_degenerate_clouds_give_no_plane() {
    for xyz in [
        vec![],
        vec![[0.0, 0.0, 0.0]],
        vec![[0.0, 0.0, 0.0], [1.0, 0.0, 0.0]],
    ] {
        let fit = fit_ground(&xyz, &params());
        assert_eq!(
            (fit.plane, fit.n_ground, fit.is_ground.len()),
            (None, 0, xyz.len())
        );
    }
    // Collinear and coincident points span no plane.
    let line: Vec<[f32; 3]> = (0..10).map(|i| [i as f32, 0.0, 0.0]).collect();
    assert_eq!(fit_ground(&line, &params()).plane, None);
    assert_eq!(fit_ground(&[[1.0, 1.0, 1.0]; 5], &params()).plane, None);
    // Exactly three points on a flat triangle: that is a plane, all inliers.
    let fit = fit_ground(
        &[[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]],
        &params(),
    );
    assert_eq!(fit.n_ground, 3);
    // Only a wall: no acceptable plane, nothing is ground.
    let wall: Vec<[f32; 3]> = (0..100)
        .map(|i| [0.0, (i % 10) as f32, (i / 10) as f32])
        .collect();
    assert_eq!(fit_ground(&wall, &params()).n_ground, 0);
}
