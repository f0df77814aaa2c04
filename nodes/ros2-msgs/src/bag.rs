//! ROS 2 bags in MCAP, as `ros2 bag record -s mcap` writes them (the MCAP `ros2` profile):
//! header profile `ros2`, channels with message encoding `cdr`, schemas named with the
//! full ROS type (`sensor_msgs/msg/PointCloud2`) in `ros2msg` encoding, and channel
//! metadata `offered_qos_profiles` (the profile requires it; rosbag2 replays with it).

use crate::{cloud, defs, detections, markers};
use schemas::{Detections, Message, PointCloud, Tracks};
use std::collections::BTreeMap;
use std::io::{Seek, Write};

pub const PROFILE: &str = "ros2";
pub const MESSAGE_ENCODING: &str = "cdr";
pub const SCHEMA_ENCODING: &str = "ros2msg";
pub const QOS_KEY: &str = "offered_qos_profiles";

/// What a sensor driver offers and `ros2 bag` records for it: reliable, volatile, keep
/// last 10 (rmw's default profile), with rosbag2's spelling of "infinite" durations.
pub const QOS: &str = "- history: 1
  depth: 10
  reliability: 1
  durability: 2
  deadline:
    sec: 2147483647
    nsec: 4294967295
  lifespan:
    sec: 2147483647
    nsec: 4294967295
  liveliness: 1
  liveliness_lease_duration:
    sec: 2147483647
    nsec: 4294967295
  avoid_ros_namespace_conventions: false
";

/// The ROS 2 type our schema is written as, if it has one.
pub fn ros2_type(schema: &str) -> Option<&'static str> {
    match schema {
        s if s == PointCloud::SCHEMA.name => Some(cloud::TYPE),
        s if s == Tracks::SCHEMA.name => Some(markers::TYPE),
        s if s == Detections::SCHEMA.name => Some(detections::TYPE),
        _ => None,
    }
}

/// Our schemas that have a ROS 2 type, for error messages.
pub fn supported() -> [&'static str; 3] {
    [
        PointCloud::SCHEMA.name,
        Tracks::SCHEMA.name,
        Detections::SCHEMA.name,
    ]
}

/// A ROS 2 topic name for one of our links: `source/cloud` → `/source/cloud`. ROS names
/// allow letters, digits, `_` and `/`, and a segment must not start with a digit: other
/// characters become `_`, and such segments get a leading `_`.
pub fn topic(link: &str) -> String {
    let mut out = String::new();
    for segment in link.split('/').filter(|s| !s.is_empty()) {
        out.push('/');
        if segment.starts_with(|c: char| c.is_ascii_digit()) {
            out.push('_');
        }
        out.extend(segment.chars().map(|c| {
            if c.is_ascii_alphanumeric() || c == '_' {
                c
            } else {
                '_'
            }
        }));
    }
    if out.is_empty() { "/_".into() } else { out }
}

/// A payload of our wire encoding (bincode) → the CDR message of its ROS 2 type.
pub fn to_cdr(schema: &str, version: u32, payload: &[u8]) -> Result<Vec<u8>, String> {
    fn typed<M: Message>(version: u32, payload: &[u8]) -> Result<M, String> {
        if version != M::SCHEMA.version {
            return Err(format!(
                "{}@v{version} is not this build's {}",
                M::SCHEMA.name,
                M::SCHEMA
            ));
        }
        schemas::decode(payload).map_err(|e| e.to_string())
    }
    let encoded = match schema {
        s if s == PointCloud::SCHEMA.name => cloud::encode(&typed(version, payload)?),
        s if s == Tracks::SCHEMA.name => markers::encode(&typed(version, payload)?),
        s if s == Detections::SCHEMA.name => detections::encode(&typed(version, payload)?),
        other => {
            return Err(format!(
                "`{other}` has no ROS 2 message (these do: {})",
                supported().join(", ")
            ));
        }
    };
    encoded.map_err(|e| e.to_string())
}

/// Add the schema (once per type, remembered in `schemas`) and a channel for one of our
/// links to a ROS 2 bag. `extra` goes into the channel metadata next to the QoS.
pub fn add_channel<W: Write + Seek>(
    writer: &mut mcap::Writer<W>,
    schema_ids: &mut BTreeMap<&'static str, u16>,
    link: &str,
    schema: &str,
    extra: &BTreeMap<String, String>,
) -> Result<u16, String> {
    let ty = ros2_type(schema).ok_or_else(|| {
        format!(
            "`{link}` carries {schema}, which has no ROS 2 message (these do: {})",
            supported().join(", ")
        )
    })?;
    let id = match schema_ids.get(ty) {
        Some(&id) => id,
        None => {
            let text = defs::ros2msg(ty).expect("every ros2_type has a definition (tested)");
            let id = writer
                .add_schema(ty, SCHEMA_ENCODING, text.as_bytes())
                .map_err(|e| e.to_string())?;
            schema_ids.insert(ty, id);
            id
        }
    };
    let mut meta = extra.clone();
    meta.insert(QOS_KEY.to_string(), QOS.to_string());
    writer
        .add_channel(id, &topic(link), MESSAGE_ENCODING, &meta)
        .map_err(|e| e.to_string())
}

/// mcap write options for a ROS 2 bag: the `ros2` profile, uncompressed chunks.
pub fn write_options() -> mcap::WriteOptions {
    mcap::WriteOptions::new().compression(None).profile(PROFILE)
}
