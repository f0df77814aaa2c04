//! Replaying ROS 2 bags: PointCloud2 channels (CDR) become our clouds.

use crate::node::ports;
use crate::reader::Replay;
use ros2_msgs::{bag, cdr::Writer, cloud as pc2};
use runtime_sdk::schemas::{self, Header, Point, PointCloud, Tracks};
use std::collections::BTreeMap;
use std::path::Path;

fn cloud(seq: u64) -> PointCloud {
    PointCloud {
        header: Header {
            seq,
            stamp_ns: 1_000_000_000 + seq * 100_000_000,
            frame_id: "radar".into(),
        },
        points: (0..4)
            .map(|i| Point {
                x: 0.5 * i as f32,
                y: 1.0 + seq as f32,
                z: -0.25,
                v: 0.1 * i as f32,
                power: 20.0 + i as f32,
            })
            .collect(),
    }
}

/// A LiDAR driver's layout: FLOAT64 x y z, FLOAT32 intensity, 32-byte points, no doppler.
fn lidar_cdr(stamp_sec: i32, xyz: [f64; 3], point_step: u32) -> Vec<u8> {
    let mut w = Writer::new();
    w.i32(stamp_sec);
    w.u32(0);
    w.string("os_lidar");
    w.u32(1);
    w.u32(1);
    w.len(4);
    for (name, offset, ty) in [
        ("x", 0, pc2::FLOAT64),
        ("y", 8, pc2::FLOAT64),
        ("z", 16, pc2::FLOAT64),
        ("intensity", 24, pc2::FLOAT32),
    ] {
        w.string(name);
        w.u32(offset);
        w.u8(ty);
        w.u32(1);
    }
    w.bool(false);
    w.u32(point_step);
    w.u32(point_step);
    let mut data = Vec::new();
    for v in xyz {
        data.extend(v.to_le_bytes());
    }
    data.extend(77.0f32.to_le_bytes());
    data.extend([0; 4]);
    w.bytes(&data);
    w.bool(true);
    w.finish()
}

/// A ROS 2 bag: `/source/cloud` (ours, 3 clouds), `/tracker/tracks` (MarkerArray),
/// `/os/points` (a driver's layout: one good, one truncated, one with point_step too
/// small) and `/imu` (a type we do not read).
fn write_bag(path: &Path) {
    let file = std::io::BufWriter::new(std::fs::File::create(path).unwrap());
    let mut w = bag::write_options().create(file).unwrap();
    let mut ids = BTreeMap::new();
    let none = BTreeMap::new();
    let cloud_ch = bag::add_channel(&mut w, &mut ids, "source/cloud", "PointCloud", &none).unwrap();
    let tracks_ch = bag::add_channel(&mut w, &mut ids, "tracker/tracks", "Tracks", &none).unwrap();
    let lidar_ch = w
        .add_channel(ids[pc2::TYPE], "/os/points", bag::MESSAGE_ENCODING, &none)
        .unwrap();
    let imu_schema = w
        .add_schema("sensor_msgs/msg/Imu", bag::SCHEMA_ENCODING, b"")
        .unwrap();
    let imu_ch = w
        .add_channel(imu_schema, "/imu", bag::MESSAGE_ENCODING, &none)
        .unwrap();
    let mut put = |ch: u16, t: u64, data: &[u8]| {
        let h = mcap::records::MessageHeader {
            channel_id: ch,
            sequence: 0,
            log_time: t,
            publish_time: t,
        };
        w.write_to_known_channel(&h, data).unwrap();
    };
    for seq in 0..3 {
        let c = cloud(seq);
        let t = c.header.stamp_ns;
        put(cloud_ch, t, &pc2::encode(&c).unwrap());
        put(
            tracks_ch,
            t,
            &bag::to_cdr("Tracks", 1, &schemas::encode(&Tracks::default()).unwrap()).unwrap(),
        );
        put(imu_ch, t, &[0, 1, 0, 0]);
    }
    let good = lidar_cdr(1, [1.5, -2.0, 0.75], 32);
    put(lidar_ch, 1_000_000_000, &good);
    put(lidar_ch, 1_100_000_000, &good[..good.len() - 9]);
    put(lidar_ch, 1_200_000_000, &lidar_cdr(1, [0.0; 3], 20));
    w.finish().unwrap();
}

/// [`write_bag`]'s bag opened for our ports, with one port mapped to a topic; the folder
/// holding the bag is kept alive with it.
fn open_bag(mapping: Option<(&str, &str)>) -> (tempfile::TempDir, Result<Replay, String>) {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("bag.mcap");
    write_bag(&path);
    let mapping = mapping
        .map(|(port, topic)| (port.to_string(), topic.to_string()))
        .into_iter()
        .collect::<BTreeMap<_, _>>();
    let replay = Replay::open(&path, &ports(), &mapping);
    (dir, replay)
}

fn replay_all(r: &mut Replay) -> Vec<PointCloud> {
    let mut out = Vec::new();
    while let Some(m) = r.next_message().unwrap() {
        assert_eq!(ports()[m.port].name, "cloud");
        out.push(schemas::decode(&m.bytes).unwrap());
    }
    out
}

#[test]
fn a_ros2_bag_replays_its_first_pointcloud2_topic_and_notes_the_rest() {
    let (_dir, r) = open_bag(None);
    let mut r = r.unwrap();
    let notes = r.notes.join("\n");
    assert!(
        notes.contains("`/tracker/tracks` (ROS 2 visualization_msgs/msg/MarkerArray) not replayed"),
        "{notes}"
    );
    assert!(
        notes.contains("`/imu` (ROS 2 sensor_msgs/msg/Imu) not replayed"),
        "{notes}"
    );
    assert!(
        notes.contains("`/os/points`") && notes.contains("replays `/source/cloud`"),
        "{notes}"
    );
    // Our clouds come back exactly; seq is the index on the channel.
    assert_eq!(replay_all(&mut r), (0..3).map(cloud).collect::<Vec<_>>());
    assert!(r.take_warnings().is_empty());
}

#[test]
fn a_drivers_pointcloud2_is_converted_and_bad_messages_are_skipped_with_their_place() {
    let (_dir, r) = open_bag(Some(("cloud", "/os/points")));
    let mut r = r.unwrap();
    let clouds = replay_all(&mut r);
    assert_eq!(clouds.len(), 1);
    assert_eq!(
        clouds[0].header,
        Header {
            seq: 0,
            stamp_ns: 1_000_000_000,
            frame_id: "os_lidar".into()
        }
    );
    assert_eq!(
        clouds[0].points,
        [Point {
            x: 1.5,
            y: -2.0,
            z: 0.75,
            v: 0.0,
            power: 77.0
        }]
    );
    let w = r.take_warnings();
    assert_eq!(w.len(), 2, "{w:?}");
    assert!(
        w[0].contains("channel `/os/points` message 2 (log time 1100000000 ns): truncated"),
        "{}",
        w[0]
    );
    assert!(
        w[1].contains("channel `/os/points` message 3") && w[1].contains("past point_step 20"),
        "{}",
        w[1]
    );
    assert!(r.summary().contains("2 skipped"), "{}", r.summary());
}

#[test]
fn mapping_a_port_to_a_ros_type_we_do_not_read_is_an_error() {
    let (_dir, r) = open_bag(Some(("tracks", "/tracker/tracks")));
    runtime_sdk::testing::assert_mentions(
        &r.err().unwrap(),
        &[
            "config.channels.tracks: ",
            "holds ROS 2 `visualization_msgs/msg/MarkerArray`",
            "replays `sensor_msgs/msg/PointCloud2` channels only",
        ],
    );
}
