//! Config rules, the encodings, and the server's bind errors. The wire itself is checked
//! by a Python Foxglove client in tests/python_client.rs.

use super::encode::*;
use super::*;
use foxglove::messages::scene_entity_deletion::Type as Deletion;
use std::net::TcpListener;

fn config(json: &str) -> FoxgloveConfig {
    serde_json::from_str(json).unwrap()
}

fn header(seq: u64) -> Header {
    Header {
        seq,
        stamp_ns: 1_700_000_000_123_456_789 + seq,
        frame_id: "radar".into(),
    }
}

fn track(id: u32, class: Class, state: TrackState, velocity: [f32; 3]) -> Track {
    Track {
        id,
        class,
        state,
        position: [1.0, 2.0, 1.0],
        velocity,
        ..Default::default()
    }
}

#[test]
fn config_defaults_docs_and_unknown_keys() {
    let c = config("{}");
    assert_eq!(c, FoxgloveConfig::default());
    assert_eq!(
        (c.bind.as_str(), c.port, c.allow_remote),
        ("127.0.0.1", 8765, false)
    );
    assert!(c.check().is_ok());
    assert!(serde_json::from_str::<FoxgloveConfig>(r#"{"prot": 1}"#).is_err());
    let mut documented: Vec<&str> = Foxglove::config_docs().iter().map(|d| d.0).collect();
    documented.sort();
    let keys: Vec<String> = match serde_json::to_value(&c).unwrap() {
        serde_json::Value::Object(m) => m.keys().cloned().collect(),
        _ => unreachable!(),
    };
    assert_eq!(documented, keys, "every key documented once");
}

#[test]
fn bad_bind_and_linger_name_their_key() {
    runtime_sdk::testing::assert_remote_bind_needs_allow_remote(
        |json| config(json).check(),
        |json| Foxglove::new(config(json)).is_err(),
    );
    let err = config(r#"{"bind": "my-laptop"}"#).check().unwrap_err().0;
    assert!(
        err.starts_with("config.bind:") && err.contains("not an IP address"),
        "{err}"
    );
    for linger in ["-1", "1e9"] {
        let err = config(&format!(r#"{{"linger_s": {linger}}}"#))
            .check()
            .unwrap_err()
            .0;
        assert!(err.starts_with("config.linger_s:"), "{err}");
    }
    // A port is a u16: out of range or not a number is refused when the config is read.
    for port in ["70000", "-1", "\"http\""] {
        let err =
            runtime_sdk::export::parse_config::<FoxgloveConfig>(&format!(r#"{{"port": {port}}}"#))
                .unwrap_err()
                .0;
        assert!(err.starts_with("config.port:"), "{err}");
    }
}

#[test]
fn port_in_use_is_a_clear_error() {
    let (port, err) = runtime_sdk::testing::taken_port_error(|port| {
        Foxglove::new(FoxgloveConfig {
            port,
            ..Default::default()
        })
        .map(drop)
    });
    assert!(
        err.starts_with(&format!(
            "config.port: port {port} on 127.0.0.1 is already in use"
        )),
        "{err}"
    );
}

#[test]
fn an_address_not_on_this_machine_is_a_bind_error() {
    // 192.0.2.1 is TEST-NET-1 (RFC 5737): never assigned, so bind fails without any traffic.
    let c = config(r#"{"bind": "192.0.2.1", "allow_remote": true, "port": 0}"#);
    let err = Foxglove::new(c).err().expect("not a local address").0;
    assert!(
        err.starts_with("config.bind: cannot listen on 192.0.2.1:"),
        "{err}"
    );
}

#[test]
fn starts_on_a_free_port_v4_and_v6_and_stops() {
    let mut node = Foxglove::new(config(r#"{"port": 0}"#)).unwrap();
    let addr = node.live().addr();
    assert!(addr.port() != 0 && addr.ip().is_loopback());
    assert_eq!(node.live().url(), format!("ws://127.0.0.1:{}", addr.port()));
    assert!(std::net::TcpStream::connect(addr).is_ok());
    node.end();
    // The SDK drops its listener on its own task, a moment after `stop` returns.
    let deadline = std::time::Instant::now() + Duration::from_secs(5);
    while std::net::TcpStream::connect(addr).is_ok() {
        assert!(
            std::time::Instant::now() < deadline,
            "still listening after end"
        );
        std::thread::sleep(Duration::from_millis(20));
    }
    // ::1 may be missing in a container without IPv6; only check it where it exists.
    if TcpListener::bind("[::1]:0").is_ok() {
        let node = Foxglove::new(config(r#"{"bind": "::1", "port": 0}"#)).unwrap();
        assert!(
            node.live().url().starts_with("ws://[::1]:"),
            "{}",
            node.live().url()
        );
    }
}

#[test]
fn timestamps_split_seconds_and_saturate() {
    let t = timestamp(1_700_000_000_123_456_789);
    assert_eq!((t.sec(), t.nsec()), (1_700_000_000, 123_456_789));
    assert_eq!(timestamp(u64::MAX), foxglove::messages::Timestamp::MAX);
}

#[test]
fn cloud_is_packed_little_endian_f32_in_field_order() {
    let points = vec![
        Point {
            x: 1.0,
            y: -2.5,
            z: 0.25,
            v: -0.75,
            power: 12.0,
        },
        Point {
            x: 3.0,
            y: 4.0,
            z: 5.0,
            v: 6.0,
            power: 7.0,
        },
    ];
    let cloud = PointCloud {
        header: header(3),
        points: points.clone(),
    };
    let m = point_cloud(&cloud);
    assert_eq!(m.frame_id, "radar");
    assert_eq!(m.point_stride, 20);
    let names: Vec<&str> = m.fields.iter().map(|f| f.name.as_str()).collect();
    assert_eq!(names, ["x", "y", "z", "doppler", "power"]);
    assert!(
        m.fields
            .iter()
            .enumerate()
            .all(|(i, f)| f.offset == 4 * i as u32 && f.r#type == 7)
    );
    assert_eq!(m.data.len(), 40);
    let f = |i: usize| f32::from_le_bytes(m.data[4 * i..4 * i + 4].try_into().unwrap());
    assert_eq!(
        (f(0), f(1), f(2), f(3), f(4)),
        (1.0, -2.5, 0.25, -0.75, 12.0)
    );
    assert_eq!(f(9), 7.0);
    assert_eq!(point_cloud(&PointCloud::default()).data.len(), 0);
}

#[test]
fn track_entities_keep_their_id_and_gone_tracks_are_deleted() {
    let mut scene = TrackScene::default();
    let first = Tracks {
        header: header(1),
        tracks: vec![
            track(7, Class::Human, TrackState::Confirmed, [1.0, 0.0, 0.0]),
            track(9, Class::Drone, TrackState::Tentative, [0.0; 3]),
        ],
    };
    let u = scene.update(&first);
    assert!(u.deletions.is_empty());
    let ids: Vec<&str> = u.entities.iter().map(|e| e.id.as_str()).collect();
    assert_eq!(ids, ["track/7", "track/9"]);
    let (human, drone) = (&u.entities[0], &u.entities[1]);
    assert_eq!(
        (human.cubes.len(), human.spheres.len()),
        (1, 0),
        "a person is a box"
    );
    assert_eq!(
        (drone.cubes.len(), drone.spheres.len()),
        (0, 1),
        "a drone is a ball"
    );
    assert_eq!(human.texts[0].text, "#7 human");
    assert_eq!(drone.texts[0].text, "#9 drone (tentative)");
    assert_eq!(
        (human.arrows.len(), drone.arrows.len()),
        (1, 0),
        "still tracks get no arrow"
    );
    assert_eq!(human.frame_id, "radar");

    let second = Tracks {
        header: header(2),
        tracks: vec![first.tracks[1].clone()],
    };
    let u = scene.update(&second);
    assert_eq!(u.entities.len(), 1);
    assert_eq!(u.entities[0].id, "track/9");
    assert_eq!(u.deletions.len(), 1);
    assert_eq!(u.deletions[0].id, "track/7");
    assert_eq!(u.deletions[0].r#type, Deletion::MatchingId as i32);
    // Nothing left to delete the next time.
    assert!(scene.update(&second).deletions.is_empty());
}

/// Rotates `v` by `q` (v' = q v q*).
fn rotate(q: &foxglove::messages::Quaternion, v: [f64; 3]) -> [f64; 3] {
    let (w, u) = (q.w, [q.x, q.y, q.z]);
    let cross = |a: [f64; 3], b: [f64; 3]| {
        [
            a[1] * b[2] - a[2] * b[1],
            a[2] * b[0] - a[0] * b[2],
            a[0] * b[1] - a[1] * b[0],
        ]
    };
    let t = cross(u, v).map(|c| 2.0 * c);
    let ut = cross(u, t);
    [0, 1, 2].map(|i| v[i] + w * t[i] + ut[i])
}

#[test]
fn velocity_arrow_points_along_the_velocity() {
    for v in [
        [1.0, 0.0, 0.0],
        [0.0, 2.0, 0.0],
        [-1.0, -1.0, 0.5],
        [0.3, -0.2, -0.9],
    ] {
        let q = towards(v);
        let n = v.iter().map(|c| c * c).sum::<f32>().sqrt();
        let got = rotate(&q, [1.0, 0.0, 0.0]);
        for i in 0..3 {
            assert!(
                (got[i] - f64::from(v[i] / n)).abs() < 1e-6,
                "{v:?} → {got:?}"
            );
        }
    }
    let t = track(1, Class::Unknown, TrackState::Confirmed, [0.0, 3.0, 0.0]);
    let u = TrackScene::default().update(&Tracks {
        header: header(1),
        tracks: vec![t],
    });
    let a = &u.entities[0].arrows[0];
    assert!(
        (a.shaft_length + a.head_length - 3.0).abs() < 1e-9,
        "1 s of travel"
    );
}

#[test]
fn detections_replace_the_previous_frame() {
    let d = Detections {
        header: header(4),
        detections: vec![Detection {
            cluster_id: 3,
            class: Class::Human,
            score: 0.93,
            position: [1.0, 2.0, 0.9],
            extent: [0.4, 0.0, 1.6],
        }],
    };
    let u = detections_scene(&d);
    assert_eq!(u.deletions.len(), 1);
    assert_eq!(u.deletions[0].r#type, Deletion::All as i32);
    assert_eq!(u.entities.len(), 1);
    let e = &u.entities[0];
    assert_eq!(e.id, "detection/0");
    let size = e.cubes[0].size.as_ref().unwrap();
    assert_eq!(
        (size.x, size.y, size.z),
        (0.4f32 as f64, 0.05f32 as f64, 1.6f32 as f64)
    );
    let pos = e.cubes[0].pose.as_ref().unwrap().position.as_ref().unwrap();
    assert_eq!((pos.x, pos.y, pos.z), (1.0, 2.0, 0.9f32 as f64));
    assert_eq!(e.texts[0].text, "human 0.93");
    assert!(detections_scene(&Detections::default()).entities.is_empty());
}

// ---- through the exported C declaration, as the runtime drives it ----

#[test]
fn the_declaration_lists_optional_ports_and_create_names_the_bad_key() {
    let k =
        runtime_sdk::testing::Plugin::new(crate::runtime_plugin_declaration).only_kind("foxglove");
    assert_eq!(
        k.inputs(),
        [
            ("tracks", "Tracks", false),
            ("cloud", "PointCloud", false),
            ("detections", "Detections", false)
        ]
    );
    assert!(k.outputs().is_empty());
    let err = k.create(r#"{"bind": "10.0.0.1"}"#).expect_err("refused");
    assert!(
        err.contains("config.bind") && err.contains("allow_remote"),
        "{err}"
    );
}
