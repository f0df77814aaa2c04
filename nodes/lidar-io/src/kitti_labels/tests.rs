use super::*;
use std::f64::consts::FRAC_PI_2;

/// An ideal calibration: the camera 0.27 m behind and 0.08 m below the LiDAR, axes
/// swapped as in KITTI (camera x = −LiDAR y, y = −LiDAR z, z = LiDAR x); R0_rect = I.
/// Camera (x, y, z) is LiDAR (z + 0.27, −x, −(y + 0.08)).
pub(crate) const IDEAL_CALIB: &str = "P0: 7.07e+02 0 6.04e+02 0 0 7.07e+02 1.80e+02 0 0 0 1 0
P1: 7.07e+02 0 6.04e+02 -3.79e+02 0 7.07e+02 1.80e+02 0 0 0 1 0
P2: 7.07e+02 0 6.04e+02 4.57e+01 0 7.07e+02 1.80e+02 -3.4e-01 0 0 1 4.98e-03
P3: 7.07e+02 0 6.04e+02 -3.34e+02 0 7.07e+02 1.80e+02 2.33e+00 0 0 1 3.20e-03
R0_rect: 1 0 0 0 1 0 0 0 1
Tr_velo_to_cam: 0 -1 0 0 0 0 -1 -0.08 1 0 0 -0.27
Tr_imu_to_velo: 1 0 0 -0.8 0 1 0 0.3 0 0 1 -0.9

";

/// The first frame's calibration of KITTI's object split (training/calib/000000.txt).
const KITTI_CALIB: &str = "R0_rect: 9.999128000000e-01 1.009263000000e-02 -8.511932000000e-03 -1.012729000000e-02 9.999406000000e-01 -4.037671000000e-03 8.470675000000e-03 4.123522000000e-03 9.999556000000e-01
Tr_velo_to_cam: 6.927964000000e-03 -9.999722000000e-01 -2.757829000000e-03 -2.457729000000e-02 -1.162982000000e-03 2.749836000000e-03 -9.999955000000e-01 -6.127237000000e-02 9.999753000000e-01 6.931141000000e-03 -1.143899000000e-03 -3.321029000000e-01
";

fn close(a: f64, b: f64, tol: f64) -> bool {
    (a - b).abs() <= tol
}

fn ideal() -> Calib {
    Calib::parse_object(IDEAL_CALIB, "calib/000000.txt").unwrap()
}

#[test]
fn label_lines_parse_with_and_without_score_and_blank_lines_skip() {
    let text = "Pedestrian 0.00 0 -0.20 712.40 143.00 810.73 307.92 1.89 0.48 1.20 1.84 1.47 8.41 0.01\n\n\
                Car 0.5 2 1.0 1 2 3 4 1.5 1.6 3.9 -4.0 1.7 20.0 -1.57 0.93\n";
    let labels = parse_labels(text, "label_2/000000.txt").unwrap();
    assert_eq!(labels.len(), 2);
    let p = &labels[0];
    assert_eq!((p.line, p.kind.as_str()), (1, "Pedestrian"));
    assert_eq!((p.h, p.w, p.l), (1.89, 0.48, 1.20));
    assert_eq!(p.location, [1.84, 1.47, 8.41]);
    assert_eq!((p.rotation_y, p.score, p.bbox[2]), (0.01, None, 810.73));
    let c = &labels[1];
    assert_eq!((c.line, c.truncated, c.occluded), (3, 0.5, 2.0));
    assert_eq!((c.alpha, c.score), (1.0, Some(0.93)));
}

#[test]
fn the_classes_of_kitti_types() {
    assert_eq!(class_of("Pedestrian"), Class::Human);
    for t in ["Car", "Van", "Truck", "Tram", "Misc"] {
        assert_eq!(class_of(t), Class::NonHuman, "{t}");
    }
    for t in ["Person_sitting", "Cyclist", "DontCare", "Whatever"] {
        assert_eq!(class_of(t), Class::Unknown, "{t}");
    }
}

#[test]
fn bad_label_lines_are_errors_naming_file_line_and_field() {
    let err = |text: &str| parse_labels(text, "l.txt").unwrap_err();
    assert_eq!(
        err("Car 0 0 0 1 2 3 4 1 1 1 0 0 0\n"),
        "l.txt: line 1: 14 fields, expected 15 (type, truncated, occluded, alpha, bbox ×4, h w l, x y z, rotation_y) or 16 (with score)"
    );
    assert!(err("Car 0 0 0 1 2 3 4 1 1 1 0 0 0 0 0.5 9\n").starts_with("l.txt: line 1: 17 fields"));
    assert_eq!(
        err("\nCar 0 0 0 1 2 3 4 1.5 abc 1 0 0 0 0\n"),
        "l.txt: line 2: width w: `abc` is not a number"
    );
    assert_eq!(
        err("Car 0 0 0 1 2 3 4 1.5 1 1 0 NaN 0 0\n"),
        "l.txt: line 1: location y: NaN is not a finite number"
    );
    assert_eq!(
        err("Car 0 0 0 1 2 3 4 1.5 1 1 0 0 0 inf\n"),
        "l.txt: line 1: rotation_y: inf is not a finite number"
    );
    assert_eq!(
        err("Car 0 0 0 1 2 3 4 1.5 1 1 0 0 0 0 x\n"),
        "l.txt: line 1: score: `x` is not a number"
    );
    assert_eq!(
        err("Pedestrian 0 0 0 1 2 3 4 1.7 0.5 -0.3 0 0 5 0\n"),
        "l.txt: line 1: length l: -0.3 is negative (only DontCare lines may have no box)"
    );
    // KITTI's DontCare lines: −1 dimensions, −1000 location: parsed, but no box.
    let labels = parse_labels(
        "DontCare -1 -1 -10 503.89 169.71 590.61 190.13 -1 -1 -1 -1000 -1000 -1000 -10\n",
        "l.txt",
    )
    .unwrap();
    assert!(!labels[0].has_box());
    assert!(boxes(&labels, &ideal()).is_empty());
}

#[test]
fn a_box_goes_to_the_lidar_frame() {
    // A pedestrian standing at camera (1.0, 1.6, 8.0) (bottom centre), 1.8 m tall: its
    // centre is camera (1.0, 0.7, 8.0) = LiDAR (8.27, −1.0, −0.78).
    let labels = parse_labels(
        "Pedestrian 0 0 0 1 2 3 4 1.8 0.6 0.8 1.0 1.6 8.0 0.3\n",
        "l.txt",
    )
    .unwrap();
    let b = &boxes(&labels, &ideal())[0];
    assert_eq!((b.id, b.class), (1, Class::Human));
    let [x, y, z] = b.centre;
    assert!(
        close(x, 8.27, 1e-12) && close(y, -1.0, 1e-12) && close(z, -0.78, 1e-12),
        "{b:?}"
    );
    assert_eq!(b.size, [0.8, 0.6, 1.8]);
    assert!(close(b.yaw, -0.3 - FRAC_PI_2, 1e-12), "{}", b.yaw);
    let t = b.truth_object();
    assert_eq!((t.id, t.position), (1, [8.27, -1.0, -0.78]));
    // The axis-aligned extent of the box turned by the yaw.
    let (s, c) = b.yaw.sin_cos();
    let ex = 0.8 * c.abs() + 0.6 * s.abs();
    let ey = 0.8 * s.abs() + 0.6 * c.abs();
    assert!(close(t.extent[0] as f64, ex, 1e-6) && close(t.extent[1] as f64, ey, 1e-6));
    assert_eq!(t.extent[2], 1.8);
    // ry = 0: the heading is the camera's x = the LiDAR's −y (yaw −π/2), so the
    // length lies along LiDAR y.
    let labels = parse_labels("Car 0 0 0 1 2 3 4 1.5 1.6 4.0 0 1.5 10 0\n", "l.txt").unwrap();
    let t = boxes(&labels, &ideal())[0].truth_object();
    assert!(close(t.extent[0] as f64, 1.6, 1e-6) && close(t.extent[1] as f64, 4.0, 1e-6));
}

#[test]
fn kittis_own_calibration_round_trips_and_gives_yaw_minus_ry_minus_half_pi() {
    let calib = Calib::parse_object(KITTI_CALIB, "000000.txt").unwrap();
    // Forward: rect = R0_rect · Tr_velo_to_cam · velo.
    let c = CalibText::parse(KITTI_CALIB, "x").unwrap();
    let r0 = mat3(&c.matrix("R0_rect", 3, 3).unwrap());
    let tr = c.matrix("Tr_velo_to_cam", 3, 4).unwrap();
    let tr = Matrix4::from_row_slice(&[&tr[..], &[0.0, 0.0, 0.0, 1.0]].concat());
    let forward = homogeneous(&r0, &Vector3::zeros()) * tr;
    for ry in [-2.5, -0.4, 0.0, 1.2, 3.0] {
        let label = Label {
            line: 4,
            kind: "Pedestrian".into(),
            truncated: 0.0,
            occluded: 0.0,
            alpha: 0.0,
            bbox: [0.0; 4],
            h: 1.7,
            w: 0.5,
            l: 0.9,
            location: [-3.2, 1.65, 14.0],
            rotation_y: ry,
            score: None,
        };
        let b = LidarBox::from_label(&label, &calib);
        let back = forward * Vector4::new(b.centre[0], b.centre[1], b.centre[2], 1.0);
        assert!(
            close(back[0], -3.2, 1e-9)
                && close(back[1], 1.65 - 0.85, 1e-9)
                && close(back[2], 14.0, 1e-9),
            "{back:?}"
        );
        // KITTI's axes are nearly the ideal ones: yaw = −ry − π/2 to within 0.01 rad.
        let expected = -ry - FRAC_PI_2;
        let diff = (b.yaw - expected + std::f64::consts::PI).rem_euclid(std::f64::consts::TAU)
            - std::f64::consts::PI;
        assert!(diff.abs() < 0.01, "ry {ry}: yaw {} vs {expected}", b.yaw);
    }
}

#[test]
fn points_are_labelled_by_the_oriented_box_that_holds_them() {
    // A 2 m long, 0.5 m wide, 1 m tall box at the origin turned 45°, and a second one.
    let turned = LidarBox {
        id: 3,
        class: Class::Human,
        centre: [0.0, 0.0, 0.0],
        size: [2.0, 0.5, 1.0],
        yaw: std::f64::consts::FRAC_PI_4,
    };
    let other = LidarBox {
        id: 7,
        class: Class::NonHuman,
        centre: [10.0, 0.0, 0.0],
        size: [1.0, 1.0, 1.0],
        yaw: 0.0,
    };
    let p = |x: f32, y: f32, z: f32| Point {
        x,
        y,
        z,
        ..Default::default()
    };
    let along = 0.95 / std::f32::consts::SQRT_2; // 0.95 m along the heading
    let points = [
        p(0.0, 0.0, 0.0),     // centre
        p(along, along, 0.4), // near the front end, inside
        p(0.7, -0.7, 0.0),    // across the heading, ~0.99 m: outside
        p(0.0, 0.0, 0.53),    // 0.03 m above the top: inside the 0.05 m margin
        p(0.0, 0.0, 0.56),    // 0.06 m above: outside
        p(10.4, 0.4, -0.4),   // the second box
        p(30.0, 0.0, 0.0),    // nothing
    ];
    let labels = point_labels(&points, &[turned.clone(), other.clone()], 0.05);
    assert_eq!(labels, [3, 3, -1, 3, -1, 7, -1]);
    // No margin: the point above the top is out too.
    assert_eq!(point_labels(&points[3..4], &[turned, other], 0.0), [-1]);
}

#[test]
fn bad_calibrations_are_errors_naming_file_line_and_key() {
    let err = |text: &str| Calib::parse_object(text, "c.txt").unwrap_err();
    assert_eq!(
        err("R0_rect: 1 0 0 0 1 0 0 0 1\n"),
        "c.txt: no `Tr_velo_to_cam:` line (the file has: R0_rect)"
    );
    assert_eq!(
        err("R0_rect: 1 0 0 0 1 0 0 0\nTr_velo_to_cam: 0 -1 0 0 0 0 -1 0 1 0 0 0\n"),
        "c.txt: line 1: R0_rect has 8 numbers, expected 9 (3×3)"
    );
    assert_eq!(
        err("R0_rect: 1 0 0 0 1 0 0 0 1\nTr_velo_to_cam: 0 -1 0 0 0 0 -1 0 1 0 0 0 5\n"),
        "c.txt: line 2: Tr_velo_to_cam has 13 numbers, expected 12 (3×4)"
    );
    assert_eq!(
        err("P2: 1 2 3\nR0_rect: 1 0 0 0 1 0 0 0 1\nTr_velo_to_cam: 0 -1 0 0 0 0 -1 0 1 0 0 0\n"),
        "c.txt: line 1: P2 has 3 numbers, expected 12 (3×4)"
    );
    assert_eq!(
        err("R0_rect: 1 0 0 0 1 0 0 0 one\nTr_velo_to_cam: 0 -1 0 0 0 0 -1 0 1 0 0 0\n"),
        "c.txt: line 1: R0_rect[8]: `one` is not a number"
    );
    assert_eq!(
        err("R0_rect: 1 0 0 0 1 0 0 0 1\nTr_velo_to_cam: 0 -1 0 0 0 0 -1 0 1 0 0 nan\n"),
        "c.txt: line 2: Tr_velo_to_cam[11]: NaN is not a finite number"
    );
    assert_eq!(
        err("R0_rect: 1 0 0 0 1 0 0 0 1\nTr_velo_to_cam: 0 -1 0 0 0 0 -1 0 0 0 0 0\n"),
        "c.txt: Tr_velo_to_cam is not invertible"
    );
    assert_eq!(
        err("R0_rect: 1 0 0 2 0 0 0 0 1\nTr_velo_to_cam: 0 -1 0 0 0 0 -1 0 1 0 0 0\n"),
        "c.txt: R0_rect is not invertible"
    );
    assert_eq!(
        err("R0_rect 1 0 0 0 1 0 0 0 1\n"),
        "c.txt: line 1: no `key:` in `R0_rect 1 0 0 0 1 0 0 0 1` (calibration lines are `KEY: numbers...`)"
    );
}

const RAW_VELO: &str = "calib_time: 15-Mar-2012 11:37:16
R: 0 -1 0 0 0 -1 1 0 0
T: 0 -0.08 -0.27
delta_f: 0.000000e+00 0.000000e+00
delta_c: 0.000000e+00 0.000000e+00
";
const RAW_CAM: &str = "calib_time: 09-Jan-2012 13:57:47
corner_dist: 9.950000e-02
S_00: 1.392000e+03 5.120000e+02
R_rect_00: 1 0 0 0 1 0 0 0 1
P_rect_00: 7.2e+02 0 6.0e+02 0 0 7.2e+02 1.7e+02 0 0 0 1 0
";

#[test]
fn the_raw_data_split_gives_the_same_transform() {
    let raw = Calib::parse_raw(RAW_VELO, "v.txt", RAW_CAM, "c.txt").unwrap();
    assert_eq!(raw, ideal());
    let err = Calib::parse_raw("R: 1 0 0 0 1 0 0 0 1\n", "v.txt", RAW_CAM, "c.txt").unwrap_err();
    assert_eq!(err, "v.txt: no `T:` line (the file has: R)");
    let err = Calib::parse_raw(RAW_VELO, "v.txt", "S_00: 1 2\n", "c.txt").unwrap_err();
    assert_eq!(err, "c.txt: no `R_rect_00:` line (the file has: S_00)");
    // From files: a folder with both, or calib_velo_to_cam.txt naming its folder.
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("calib_velo_to_cam.txt"), RAW_VELO).unwrap();
    let err = CalibSource::open(dir.path()).unwrap_err();
    assert!(
        err.starts_with("config.calib: cannot read") && err.contains("calib_cam_to_cam.txt"),
        "{err}"
    );
    std::fs::write(dir.path().join("calib_cam_to_cam.txt"), RAW_CAM).unwrap();
    assert_eq!(
        CalibSource::open(dir.path()).unwrap(),
        CalibSource::Fixed(ideal())
    );
    assert_eq!(
        CalibSource::open(&dir.path().join("calib_velo_to_cam.txt")).unwrap(),
        CalibSource::Fixed(ideal())
    );
}

#[test]
fn frames_find_their_label_and_calibration_files_by_stem() {
    let dir = tempfile::tempdir().unwrap();
    let labels = dir.path().join("label_2");
    let calib = dir.path().join("calib");
    std::fs::create_dir_all(&labels).unwrap();
    std::fs::create_dir_all(&calib).unwrap();
    std::fs::write(calib.join("000001.txt"), IDEAL_CALIB).unwrap();
    std::fs::write(
        labels.join("000001.txt"),
        "Car 0 0 0 1 2 3 4 1.5 1.6 4.0 0 1.5 10 0\nPedestrian 0 0 0 1 2 3 4 1.8 0.6 0.8 1.0 1.6 8.0 0.3\n",
    )
    .unwrap();
    let source = CalibSource::open(&calib).unwrap();
    assert_eq!(source, CalibSource::PerFrame(calib.clone()));
    let b = read_frame_boxes(&labels, &source, "000001").unwrap();
    assert_eq!(b.iter().map(|b| b.id).collect::<Vec<_>>(), [1, 2]);
    let err = read_frame_boxes(&labels, &source, "000002").unwrap_err();
    assert!(
        err.starts_with("frame 000002: cannot read its label file") && err.contains("000002.txt"),
        "{err}"
    );
    std::fs::write(labels.join("000002.txt"), "").unwrap();
    let err = read_frame_boxes(&labels, &source, "000002").unwrap_err();
    assert!(
        err.starts_with("frame 000002: cannot read its calibration"),
        "{err}"
    );
    // One calibration file for every frame.
    let fixed = CalibSource::open(&calib.join("000001.txt")).unwrap();
    assert!(
        read_frame_boxes(&labels, &fixed, "000002")
            .unwrap()
            .is_empty()
    );
    // A bad label file names itself.
    std::fs::write(labels.join("000003.txt"), "Car 1 2\n").unwrap();
    let err = read_frame_boxes(&labels, &fixed, "000003").unwrap_err();
    assert!(err.contains("000003.txt: line 1: 3 fields"), "{err}");
    assert!(
        CalibSource::open(&dir.path().join("nope"))
            .unwrap_err()
            .starts_with("config.calib: cannot read")
    );
}
