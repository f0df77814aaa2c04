use crate::geometry::{Shape, Vec3};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

fn ray_x() -> (Vec3, Vec3) {
    (Vec3::new(0.0, 0.0, 1.0), Vec3::x())
}

#[test]
fn known_distances_and_normals() {
    let (o, d) = ray_x();
    let cases = [
        (
            Shape::Ellipsoid {
                centre: Vec3::new(5.0, 0.0, 1.0),
                radii: Vec3::new(0.5, 0.2, 0.3),
                yaw: 0.0,
            },
            4.5,
        ),
        // Turned a quarter: the 0.2 axis now faces the ray.
        (
            Shape::Ellipsoid {
                centre: Vec3::new(5.0, 0.0, 1.0),
                radii: Vec3::new(0.5, 0.2, 0.3),
                yaw: std::f32::consts::FRAC_PI_2,
            },
            4.8,
        ),
        (
            Shape::Capsule {
                a: Vec3::new(3.0, 0.0, 0.0),
                b: Vec3::new(3.0, 0.0, 2.0),
                r: 0.1,
            },
            2.9,
        ),
        // Hitting the end sphere of a capsule lying along the ray.
        (
            Shape::Capsule {
                a: Vec3::new(4.0, 0.0, 1.0),
                b: Vec3::new(6.0, 0.0, 1.0),
                r: 0.2,
            },
            3.8,
        ),
        (
            Shape::Box {
                centre: Vec3::new(7.0, 0.0, 1.0),
                half: Vec3::new(0.5, 1.0, 1.0),
                yaw: 0.0,
            },
            6.5,
        ),
        (
            Shape::Cylinder {
                x: 2.0,
                y: 0.0,
                r: 0.25,
                z0: 0.0,
                z1: 2.0,
            },
            1.75,
        ),
        // A wheel: a rod across the ray shows its round side.
        (
            Shape::Rod {
                a: Vec3::new(5.0, -0.1, 1.0),
                b: Vec3::new(5.0, 0.1, 1.0),
                r: 0.3,
            },
            4.7,
        ),
        // A rod along the ray shows its flat cap (a capsule would show its sphere).
        (
            Shape::Rod {
                a: Vec3::new(6.0, 0.0, 1.0),
                b: Vec3::new(4.0, 0.0, 1.0),
                r: 0.3,
            },
            4.0,
        ),
    ];
    for (shape, t) in cases {
        let hit = shape
            .intersect(&o, &d)
            .unwrap_or_else(|| panic!("{shape:?} missed"));
        assert!(
            (hit.t - t).abs() < 1e-4,
            "{shape:?}: t {} instead of {t}",
            hit.t
        );
        assert!(
            (hit.normal - Vec3::new(-1.0, 0.0, 0.0)).norm() < 1e-3,
            "{shape:?}: normal {:?}",
            hit.normal
        );
    }
    // A box turned 45° shows its edge: nearer than its face.
    let turned = Shape::Box {
        centre: Vec3::new(7.0, 0.0, 1.0),
        half: Vec3::new(0.5, 0.5, 1.0),
        yaw: std::f32::consts::FRAC_PI_4,
    };
    assert!((turned.intersect(&o, &d).unwrap().t - (7.0 - 0.5 * 2f32.sqrt())).abs() < 1e-4);
    // A ray going down onto a cylinder's top cap.
    let down = Vec3::new(0.0, 0.0, -1.0);
    let cap = Shape::Cylinder {
        x: 0.0,
        y: 0.0,
        r: 0.2,
        z0: 0.0,
        z1: 0.5,
    }
    .intersect(&Vec3::new(0.1, 0.0, 2.0), &down)
    .unwrap();
    assert!((cap.t - 1.5).abs() < 1e-5 && cap.normal == Vec3::z());
    // A rod tilted 45° in x–z crossing the ray at x = 3: its side at 3 − 0.1·√2, the
    // normal perpendicular to the axis.
    let tilted = Shape::Rod {
        a: Vec3::new(2.5, 0.0, 0.5),
        b: Vec3::new(3.5, 0.0, 1.5),
        r: 0.1,
    }
    .intersect(&o, &d)
    .unwrap();
    assert!(
        (tilted.t - (3.0 - 0.1 * 2f32.sqrt())).abs() < 1e-4,
        "{tilted:?}"
    );
    assert!((tilted.normal - Vec3::new(-1.0, 0.0, 1.0).normalize()).norm() < 1e-3);
}

#[test]
fn misses_and_shapes_behind_the_ray() {
    let (o, d) = ray_x();
    for shape in [
        Shape::Ellipsoid {
            centre: Vec3::new(5.0, 0.6, 1.0),
            radii: Vec3::new(0.5, 0.5, 0.5),
            yaw: 0.0,
        },
        Shape::Capsule {
            a: Vec3::new(3.0, 0.0, 1.2),
            b: Vec3::new(3.0, 0.0, 2.0),
            r: 0.1,
        },
        Shape::Box {
            centre: Vec3::new(-3.0, 0.0, 1.0),
            half: Vec3::new(0.5, 0.5, 0.5),
            yaw: 0.3,
        },
        Shape::Cylinder {
            x: 2.0,
            y: 0.0,
            r: 0.25,
            z0: 0.0,
            z1: 0.9,
        },
        Shape::Cylinder {
            x: -2.0,
            y: 0.0,
            r: 0.25,
            z0: 0.0,
            z1: 2.0,
        },
    ] {
        assert_eq!(shape.intersect(&o, &d), None, "{shape:?}");
    }
}

/// Random rays at random shapes: every hit lies on the surface, inside the shape's
/// bounds, with a unit normal facing the ray; the test fails if `aabb` is too tight.
#[test]
fn random_hits_lie_on_the_shape_and_in_its_bounds() {
    let mut rng = ChaCha8Rng::seed_from_u64(7);
    let mut hits = 0;
    for _ in 0..4000 {
        let centre = Vec3::new(
            rng.random_range(2.0..6.0),
            rng.random_range(-2.0..2.0),
            rng.random_range(0.3..2.0),
        );
        let r3 = Vec3::new(
            rng.random_range(0.05..0.6),
            rng.random_range(0.05..0.6),
            rng.random_range(0.05..0.6),
        );
        let yaw = rng.random_range(-3.0..3.0);
        let shape = match rng.random_range(0..5) {
            0 => Shape::Ellipsoid {
                centre,
                radii: r3,
                yaw,
            },
            1 => Shape::Capsule {
                a: centre,
                b: centre + r3 * 2.0 - Vec3::repeat(0.3),
                r: r3.x * 0.5,
            },
            2 => Shape::Box {
                centre,
                half: r3,
                yaw,
            },
            3 => Shape::Rod {
                a: centre,
                b: centre + r3 * 2.0 - Vec3::repeat(0.3),
                r: r3.y * 0.5,
            },
            _ => Shape::Cylinder {
                x: centre.x,
                y: centre.y,
                r: r3.x,
                z0: centre.z - r3.z,
                z1: centre.z + r3.z,
            },
        };
        let o = Vec3::new(0.0, 0.0, 0.8);
        let aim = centre
            + Vec3::new(
                rng.random_range(-0.5..0.5),
                rng.random_range(-0.5..0.5),
                rng.random_range(-0.5..0.5),
            );
        let d = (aim - o).normalize();
        let Some(hit) = shape.intersect(&o, &d) else {
            continue;
        };
        hits += 1;
        let p = o + d * hit.t;
        assert!(
            shape.aabb().contains(&p, 1e-3),
            "{shape:?}: hit {p:?} outside {:?}",
            shape.aabb()
        );
        assert!(
            (hit.normal.norm() - 1.0).abs() < 1e-3 && hit.normal.dot(&d) <= 1e-3,
            "{shape:?}: normal {:?}",
            hit.normal
        );
        // Just before the hit the ray is outside: a tiny step back must not hit nearer.
        let back = o + d * (hit.t - 1e-2);
        if let Some(again) = shape.intersect(&back, &d) {
            assert!(
                again.t < 2e-2,
                "{shape:?}: a hit beyond the first one was reported first"
            );
        }
    }
    assert!(hits > 1000, "only {hits} hits: the test aims badly");
}
