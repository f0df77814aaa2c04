use super::*;

fn close(a: [f32; 3], b: [f32; 3]) -> bool {
    a.iter().zip(&b).all(|(x, y)| (x - y).abs() < 1e-5)
}

/// `s`'s transform moves the sensor-frame point `from` to `to` (room frame).
fn assert_places(s: &SensorConfig, from: [f32; 3], to: [f32; 3]) {
    let got = s.transform().position(from);
    assert!(close(got, to), "{from:?} → {got:?}, expected {to:?}");
}

fn point(x: f32, y: f32, z: f32) -> Point {
    Point {
        x,
        y,
        z,
        v: 0.5,
        power: 20.0,
    }
}

#[test]
fn default_is_the_identity() {
    let t = SensorConfig::default().transform();
    let p = t.apply(point(1.0, 2.0, 3.0));
    assert_eq!((p.x, p.y, p.z, p.v, p.power), (1.0, 2.0, 3.0, 0.5, 20.0));
}

#[test]
fn height_and_position_shift_the_point() {
    let s = SensorConfig {
        x: 0.5,
        y: -1.0,
        height: 1.2,
        ..Default::default()
    };
    assert_places(&s, [0.0, 2.0, -1.0], [0.5, 1.0, 0.2]);
}

#[test]
fn ros_axes_become_x_right_y_forward() {
    // REP 103: 2 m ahead, 1 m to the left → x = −1, y = 2.
    let s = SensorConfig {
        axes: Axes::Ros,
        ..Default::default()
    };
    assert_places(&s, [2.0, 1.0, 0.3], [-1.0, 2.0, 0.3]);
}

#[test]
fn yaw_turns_the_boresight_left() {
    let s = SensorConfig {
        yaw: 90.0,
        ..Default::default()
    };
    assert_places(&s, [0.0, 2.0, 0.0], [-2.0, 0.0, 0.0]);
}

#[test]
fn pitch_down_puts_boresight_points_below_the_sensor() {
    let s = SensorConfig {
        height: 2.0,
        pitch: -30.0,
        ..Default::default()
    };
    let p = s.transform().position([0.0, 2.0, 0.0]);
    assert!(
        close(p, [0.0, 2.0 * 30f32.to_radians().cos(), 2.0 - 1.0]),
        "{p:?}"
    );
}

#[test]
fn roll_turns_the_top_to_the_right() {
    let s = SensorConfig {
        roll: 90.0,
        ..Default::default()
    };
    assert_places(&s, [0.0, 1.0, 1.0], [1.0, 1.0, 0.0]);
}

#[test]
fn a_ros_sensor_on_a_tripod_turned_and_tilted() {
    // A point 3 m along a ROS sensor's boresight, sensor 1.5 m up at (1, 0), yawed
    // 90° (looking along −x) and pitched 10° down.
    let s = SensorConfig {
        x: 1.0,
        height: 1.5,
        yaw: 90.0,
        pitch: -10.0,
        axes: Axes::Ros,
        ..Default::default()
    };
    let p = s.transform().position([3.0, 0.0, 0.0]);
    let (c, d) = (
        3.0 * 10f32.to_radians().cos(),
        3.0 * 10f32.to_radians().sin(),
    );
    assert!(close(p, [1.0 - c, 0.0, 1.5 - d]), "{p:?}");
}

#[test]
fn power_units_convert_to_db() {
    let t = |units, scale, offset| {
        SensorConfig {
            power_units: units,
            power_scale: scale,
            power_offset: offset,
            ..Default::default()
        }
        .transform()
    };
    assert_eq!(t(PowerUnits::Db, 1.0, 0.0).power_db(17.0), 17.0);
    assert!((t(PowerUnits::DbTenths, 1.0, 0.0).power_db(215.0) - 21.5).abs() < 1e-5);
    assert!((t(PowerUnits::Linear, 1.0, 0.0).power_db(100.0) - 20.0).abs() < 1e-5);
    assert!((t(PowerUnits::Db, 0.5, -3.0).power_db(40.0) - 17.0).abs() < 1e-5);
    assert!(t(PowerUnits::Linear, 1.0, 0.0).power_db(0.0).is_finite());
    let inv = SensorConfig {
        invert_doppler: true,
        ..Default::default()
    }
    .transform();
    assert_eq!(inv.apply(point(0.0, 1.0, 0.0)).v, -0.5);
}

#[test]
fn bad_values_name_the_key() {
    crate::testing::assert_errors_start_with(
        &[
            (
                r#"{"pitch": 120}"#,
                "config.sensor.pitch: must be within ±90",
            ),
            (r#"{"height": 120}"#, "config.sensor.height: 120 m"),
            (r#"{"power_scale": 0}"#, "config.sensor.power_scale"),
            (r#"{"yaw": 400}"#, "config.sensor.yaw"),
        ],
        |json| {
            let s: SensorConfig = serde_json::from_str(json).unwrap();
            s.check("config.sensor")
        },
    );
    // JSON has no NaN.
    let nan = SensorConfig {
        height: f64::NAN,
        ..Default::default()
    };
    let err = nan.check("config.sensor").unwrap_err().0;
    assert!(
        err.starts_with("config.sensor.height: must be a finite"),
        "{err}"
    );
    let typo = crate::testing::parse_error::<SensorConfig>(r#"{"hieght": 1}"#);
    assert!(typo.contains("hieght"), "{typo}");
    let units = crate::testing::parse_error::<SensorConfig>(r#"{"power_units": "dbm"}"#);
    assert!(units.contains("db_tenths"), "{units}");
}

#[test]
fn implausible_power_gets_one_warning_saying_what_to_set() {
    let t = SensorConfig::default().transform();
    let mut check = PowerCheck::default();
    let mut warnings = Vec::new();
    for i in 0..2000 {
        let raw = 150.0 + (i % 140) as f32;
        warnings.extend(check.observe(raw, t.power_db(raw), &t));
    }
    warnings.extend(check.verdict(&t));
    assert_eq!(warnings.len(), 1, "{warnings:?}");
    assert!(warnings[0].contains("not plausible dB"), "{}", warnings[0]);
    assert!(
        warnings[0].contains("`sensor.power_units: linear`"),
        "{}",
        warnings[0]
    );

    let linear = SensorConfig {
        power_units: PowerUnits::Linear,
        ..Default::default()
    }
    .transform();
    let mut check = PowerCheck::default();
    for raw in [150.0f32, 200.0, 290.0] {
        assert!(check.observe(raw, linear.power_db(raw), &linear).is_none());
    }
    assert!(check.verdict(&linear).is_none(), "21–25 dB is plausible");
}
