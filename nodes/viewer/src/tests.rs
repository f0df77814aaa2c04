//! Config rules, and the server driven over real sockets (port 0) with plain std TcpStreams.

use super::*;
use runtime_sdk::abi::STATUS_OK;
use std::io::{Read, Write};
use std::net::{TcpListener, TcpStream};
use std::time::Instant;

fn config(json: &str) -> ViewerConfig {
    serde_json::from_str(json).unwrap()
}

fn start(json: &str) -> Viewer {
    let mut c = config(json);
    c.port = 0;
    Viewer::new(c).expect("viewer starts on port 0")
}

/// The header of frame `seq` of a 20 Hz radar (also for the state tests).
pub(crate) fn header(seq: u64) -> Header {
    Header {
        seq,
        stamp_ns: seq * 50_000_000,
        frame_id: "radar".into(),
    }
}

fn frame(seq: u64, tracks: &[(u32, Class, TrackState, f32, f32)]) -> Tracks {
    Tracks {
        header: header(seq),
        tracks: tracks
            .iter()
            .map(|&(id, class, state, x, y)| Track {
                id,
                class,
                state,
                position: [x, y, 1.0],
                velocity: [0.5, 0.0, 0.0],
                position_std: [0.1, 0.1, 0.1],
                ..Default::default()
            })
            .collect(),
    }
}

/// One HTTP/1.0 request (the server closes after it): (status, headers, body).
fn get(addr: SocketAddr, path: &str) -> (u16, String, String) {
    let mut s = TcpStream::connect(addr).unwrap();
    s.set_read_timeout(Some(Duration::from_secs(10))).unwrap();
    write!(s, "GET {path} HTTP/1.0\r\nHost: test\r\n\r\n").unwrap();
    let mut raw = String::new();
    s.read_to_string(&mut raw).unwrap();
    let (head, body) = raw.split_once("\r\n\r\n").expect("a full response");
    let status = head.split(' ').nth(1).unwrap().parse().unwrap();
    (status, head.to_string(), body.to_string())
}

/// Opens `/events` and returns the stream (unread).
fn subscribe(addr: SocketAddr) -> TcpStream {
    let mut s = TcpStream::connect(addr).unwrap();
    s.set_read_timeout(Some(Duration::from_millis(200)))
        .unwrap();
    write!(
        s,
        "GET /events HTTP/1.1\r\nHost: test\r\nAccept: text/event-stream\r\n\r\n"
    )
    .unwrap();
    s
}

/// Reads from an event stream into `buf` until `pred(buf)` or 10 s pass.
fn read_until(s: &mut TcpStream, buf: &mut String, pred: impl Fn(&str) -> bool) -> bool {
    let deadline = Instant::now() + Duration::from_secs(10);
    let mut chunk = [0u8; 65536];
    while !pred(buf) {
        if Instant::now() > deadline {
            return false;
        }
        match s.read(&mut chunk) {
            Ok(0) => return pred(buf),
            Ok(n) => buf.push_str(&String::from_utf8_lossy(&chunk[..n])),
            Err(_) => {} // read timeout: try again
        }
    }
    true
}

/// Whether connecting to `addr` is refused within 2 s. (tiny_http drops its listener on its
/// own accept thread, a moment after the server is dropped.)
fn closes(addr: SocketAddr) -> bool {
    let deadline = Instant::now() + Duration::from_secs(2);
    while TcpStream::connect(addr).is_ok() {
        if Instant::now() > deadline {
            return false;
        }
        std::thread::sleep(Duration::from_millis(10));
    }
    true
}

#[test]
fn config_defaults_docs_and_unknown_keys() {
    let c = config("{}");
    assert_eq!(c, ViewerConfig::default());
    assert_eq!(
        (c.bind.as_str(), c.port, c.trail, c.max_fps, c.linger_s),
        ("127.0.0.1", 8090, 20, 30.0, 0.0)
    );
    assert_eq!(c.area, [-2.5, 2.5, 0.0, 7.0]);
    assert!(c.check().is_ok());
    assert!(serde_json::from_str::<ViewerConfig>(r#"{"prot": 1}"#).is_err());
    let documented: Vec<&str> = Viewer::config_docs().iter().map(|d| d.0).collect();
    let keys: Vec<String> = match serde_json::to_value(&c).unwrap() {
        serde_json::Value::Object(m) => m.keys().cloned().collect(),
        _ => unreachable!(),
    };
    let mut sorted = documented.clone();
    sorted.sort();
    assert_eq!(sorted, keys, "every key documented once");
}

#[test]
fn non_loopback_bind_is_refused_unless_allow_remote() {
    runtime_sdk::testing::assert_remote_bind_needs_allow_remote(
        |json| config(json).check(),
        |json| Viewer::new(config(json)).is_err(),
    );
    for bind in ["127.0.0.1", "127.0.0.2", "::1", "localhost"] {
        assert!(
            config(&format!(r#"{{"bind": "{bind}"}}"#)).check().is_ok(),
            "{bind}"
        );
    }
    let err = config(r#"{"bind": "my-laptop"}"#).check().unwrap_err().0;
    assert!(
        err.contains("config.bind") && err.contains("not an IP address"),
        "{err}"
    );
}

#[test]
fn bad_area_and_other_ranges_name_their_key() {
    let cases = [
        (r#"{"area": [2, -2, 0, 7]}"#, "config.area"),
        (r#"{"area": [-2, 2, 5, 5]}"#, "config.area"),
        (r#"{"area": [-2, 2, 0, 1e9]}"#, "config.area"),
        (r#"{"max_fps": 0}"#, "config.max_fps"),
        (r#"{"linger_s": -1}"#, "config.linger_s"),
        (r#"{"trail": 5000}"#, "config.trail"),
        (r#"{"max_points": 0}"#, "config.max_points"),
    ];
    runtime_sdk::testing::assert_errors_start_with(&cases, |json| config(json).check());
    assert!(
        serde_json::from_str::<ViewerConfig>(r#"{"area": [0, 1, 2]}"#).is_err(),
        "four numbers"
    );
    assert!(
        config(r#"{"area": [-10, 10, -1, 30], "trail": 0, "linger_s": 2.5}"#)
            .check()
            .is_ok()
    );
}

#[test]
fn page_is_served_and_self_contained() {
    let v = start("{}");
    let (status, head, body) = get(v.addr(), "/");
    assert_eq!(status, 200);
    assert!(
        head.to_ascii_lowercase()
            .contains("content-type: text/html"),
        "{head}"
    );
    for needed in [
        "<canvas",
        "<script",
        r#"id="tracks""#,
        "EventSource",
        "stream ended",
    ] {
        assert!(body.contains(needed), "page lacks {needed}");
    }
    for external in ["http://", "https://", "//cdn", "src=\"//"] {
        assert!(!body.contains(external), "page refers to {external}");
    }
    assert_eq!(get(v.addr(), "/nope").0, 404);
}

#[test]
fn state_returns_the_latest_tracks() {
    let v = start(r#"{"trail": 3}"#);
    let (_, _, body) = get(v.addr(), "/state");
    let empty: serde_json::Value = serde_json::from_str(&body).unwrap();
    assert_eq!(empty["tracks"].as_array().unwrap().len(), 0);
    for seq in 1..=5 {
        v.push_tracks(&frame(
            seq,
            &[
                (
                    1,
                    Class::Human,
                    TrackState::Confirmed,
                    seq as f32 * 0.1,
                    3.0,
                ),
                (7, Class::Drone, TrackState::Tentative, -1.0, 5.0),
            ],
        ));
    }
    v.push_detections(&Detections {
        header: Header {
            seq: 5,
            ..Default::default()
        },
        detections: vec![Detection {
            class: Class::Drone,
            position: [-1.0, 5.0, 2.0],
            score: 0.9,
            ..Default::default()
        }],
    });
    let (status, head, body) = get(v.addr(), "/state");
    assert_eq!(status, 200);
    assert!(
        head.to_ascii_lowercase().contains("application/json"),
        "{head}"
    );
    let s: serde_json::Value = serde_json::from_str(&body).unwrap();
    assert_eq!(s["seq"], 5);
    assert_eq!(s["stats"]["frames"], 5);
    assert_eq!(s["stats"]["n_tracks"], 2);
    assert_eq!(s["tracks"][0]["id"], 1);
    assert_eq!(s["tracks"][0]["class"], "human");
    assert_eq!(s["tracks"][0]["state"], "confirmed");
    assert_eq!(s["tracks"][0]["x"], 0.5);
    assert_eq!(
        s["tracks"][0]["trail"],
        serde_json::json!([[0.3, 3.0], [0.4, 3.0], [0.5, 3.0]])
    );
    assert_eq!(s["tracks"][1]["class"], "drone");
    assert_eq!(s["detections"][0]["class"], "drone");
    assert_eq!(s["ended"], false);
}

#[test]
fn events_stream_frames_to_several_clients_then_end() {
    let mut v = start("{}");
    v.push_tracks(&frame(
        7,
        &[(3, Class::Human, TrackState::Confirmed, 0.0, 2.0)],
    ));
    let (mut a, mut b) = (subscribe(v.addr()), subscribe(v.addr()));
    let (mut abuf, mut bbuf) = (String::new(), String::new());
    // A new client gets the current picture at once.
    for (s, buf) in [(&mut a, &mut abuf), (&mut b, &mut bbuf)] {
        assert!(
            read_until(s, buf, |t| t.contains("event: frame\ndata: {\"seq\":7")),
            "{buf}"
        );
        assert!(
            buf.to_ascii_lowercase()
                .contains("content-type: text/event-stream"),
            "{buf}"
        );
    }
    v.push_tracks(&frame(
        8,
        &[(3, Class::Human, TrackState::Coasting, 0.1, 2.0)],
    ));
    for (s, buf) in [(&mut a, &mut abuf), (&mut b, &mut bbuf)] {
        assert!(read_until(s, buf, |t| t.contains("\"seq\":8")), "{buf}");
        let line = buf.lines().rev().find(|l| l.starts_with("data: ")).unwrap();
        let ev: serde_json::Value = serde_json::from_str(&line["data: ".len()..]).unwrap();
        assert_eq!(ev["tracks"][0]["state"], "coasting");
        assert!(ev["arrival_ms"].as_f64().unwrap() > 0.0);
    }
    v.end();
    assert!(
        read_until(&mut a, &mut abuf, |t| t.contains("event: end\ndata: {")
            && t.contains("\"ended\":true")),
        "{abuf}"
    );
    assert!(
        closes(v.addr()),
        "linger_s 0: the listener closes after `end`"
    );
}

#[test]
fn pushes_are_throttled_to_max_fps() {
    let v = start(r#"{"max_fps": 5}"#);
    let mut s = subscribe(v.addr());
    let mut buf = String::new();
    assert!(read_until(&mut s, &mut buf, |t| t.contains("event: frame")));
    let t0 = Instant::now();
    while t0.elapsed() < Duration::from_millis(1000) {
        v.push_tracks(&frame(1, &[]));
        std::thread::sleep(Duration::from_millis(2));
    }
    read_until(&mut s, &mut buf, |_| {
        t0.elapsed() > Duration::from_millis(1300)
    });
    let n = buf.matches("event: frame").count() - 1;
    // ~400 frames offered in 1 s at 5 fps: about 5 pushed (6 with timing slack at both ends).
    assert!((3..=7).contains(&n), "{n} pushes");
}

#[test]
fn slow_clients_do_not_block_the_node() {
    let v = start(r#"{"max_fps": 1000}"#);
    // Two clients that never read: their socket buffers fill within a few frames.
    let _stalled = [subscribe(v.addr()), subscribe(v.addr())];
    std::thread::sleep(Duration::from_millis(100));
    let points: Vec<Point> = (0..5000)
        .map(|i| Point {
            x: (i % 100) as f32 * 0.05,
            y: (i / 100) as f32 * 0.1,
            ..Default::default()
        })
        .collect();
    let t0 = Instant::now();
    for seq in 0..2000 {
        v.push_cloud(&PointCloud {
            header: Header {
                seq,
                ..Default::default()
            },
            points: points.clone(),
        });
        v.push_tracks(&frame(
            seq,
            &[(1, Class::Drone, TrackState::Confirmed, 0.0, 4.0)],
        ));
    }
    let took = t0.elapsed();
    eprintln!("2000 frames pushed in {took:?}");
    assert!(took < Duration::from_secs(5), "2000 frames took {took:?}");
    // The server still answers others.
    let (status, _, body) = get(v.addr(), "/state");
    assert_eq!(status, 200);
    assert!(body.contains("\"seq\":1999"));
}

#[test]
fn port_in_use_is_a_clear_error() {
    let (port, err) = runtime_sdk::testing::taken_port_error(|port| {
        Viewer::new(ViewerConfig {
            port,
            ..Default::default()
        })
        .map(drop)
    });
    assert!(
        err.starts_with("config.port:")
            && err.contains(&format!("port {port}"))
            && err.contains("in use"),
        "{err}"
    );
}

// ---- through the exported C declaration, as the runtime drives it ----

#[test]
fn tracks_through_the_abi_reach_state_and_finish_ends_the_stream() {
    let k =
        runtime_sdk::testing::Plugin::new(crate::runtime_plugin_declaration).only_kind("viewer");
    assert_eq!(
        k.inputs(),
        [
            ("tracks", "Tracks", true),
            ("cloud", "PointCloud", false),
            ("detections", "Detections", false)
        ]
    );
    assert!(k.outputs().is_empty());

    // The ABI hides the bound address, so pick a free port first (released just before use).
    let port = TcpListener::bind("127.0.0.1:0")
        .unwrap()
        .local_addr()
        .unwrap()
        .port();
    let mut node = k
        .create(&format!(r#"{{"port": {port}}}"#))
        .expect("a valid config");
    let c = node.deliver(
        0,
        &frame(42, &[(5, Class::Drone, TrackState::Confirmed, 1.0, 4.0)]),
    );
    assert_eq!((c.status, c.outputs.len()), (STATUS_OK, 0), "{}", c.error);
    let addr: SocketAddr = format!("127.0.0.1:{port}").parse().unwrap();
    let (_, _, body) = get(addr, "/state");
    let s: serde_json::Value = serde_json::from_str(&body).unwrap();
    assert_eq!(
        (
            s["seq"].clone(),
            s["tracks"][0]["id"].clone(),
            s["tracks"][0]["class"].clone()
        ),
        (42.into(), 5.into(), "drone".into())
    );

    // A cloud on the `tracks` port is refused with the port named.
    let c = node.deliver(0, &PointCloud::default());
    assert_ne!(c.status, STATUS_OK);
    assert!(c.error.contains("tracks"), "{}", c.error);

    let mut events = subscribe(addr);
    let mut buf = String::new();
    assert!(read_until(&mut events, &mut buf, |t| t.contains("event: frame")));
    let c = node.finish();
    assert_eq!((c.status, c.outputs.len()), (STATUS_OK, 0), "{}", c.error);
    assert!(
        read_until(&mut events, &mut buf, |t| t.contains("event: end")),
        "{buf}"
    );
    drop(node);
    assert!(closes(addr), "closed after finish (linger_s 0)");
}
