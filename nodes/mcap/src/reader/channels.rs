//! The file's channels as far as replaying goes, and which channel feeds which output
//! port (`route`).

use super::{CDR, ENCODING, ROS_CLOUD, SCHEMA_KEY, VERSION_KEY};
use runtime_sdk::schemas::{self, Message, PointCloud, SchemaId};
use std::collections::BTreeMap;

/// An output port: its name and schema.
#[derive(Clone, Copy, Debug)]
pub struct PortSpec {
    pub name: &'static str,
    pub schema: SchemaId,
}

/// A channel of the file, as far as replaying it goes.
#[derive(Clone, Debug, PartialEq)]
pub struct ChannelInfo {
    pub id: u16,
    pub topic: String,
    pub encoding: String,
    /// Our schema name: the channel's `runtime.schema` metadata, else its MCAP schema's name.
    pub schema: Option<String>,
    /// The channel's `runtime.version` metadata.
    pub version: Option<u32>,
    /// Messages on the channel (from the summary, or counted while scanning a damaged file).
    pub messages: u64,
}

impl ChannelInfo {
    pub(super) fn of(ch: &mcap::Channel<'_>) -> ChannelInfo {
        let mcap_schema = ch.schema.as_ref().map(|s| s.name.clone());
        // A ROS 2 channel's schema is its ROS type, whatever metadata it carries.
        let schema = match ch.message_encoding.as_str() {
            CDR => mcap_schema,
            _ => ch.metadata.get(SCHEMA_KEY).cloned().or(mcap_schema),
        };
        ChannelInfo {
            id: ch.id,
            topic: ch.topic.clone(),
            encoding: ch.message_encoding.clone(),
            schema: schema.filter(|s| !s.is_empty()),
            version: ch
                .metadata
                .get(VERSION_KEY)
                .and_then(|v| v.trim().parse().ok()),
            messages: 0,
        }
    }

    /// A ROS 2 bag's channel (CDR).
    pub fn is_ros(&self) -> bool {
        self.encoding == CDR
    }

    /// `` `source/cloud` (PointCloud@v1) ``
    pub fn describe(&self) -> String {
        if self.is_ros() {
            let ty = self.schema.as_deref().unwrap_or("no schema");
            return format!("`{}` (ROS 2 {ty})", self.topic);
        }
        match (&self.schema, self.version) {
            (Some(s), Some(v)) => format!("`{}` ({s}@v{v})", self.topic),
            (Some(s), None) => format!("`{}` ({s}, no version)", self.topic),
            _ => format!("`{}` (no schema)", self.topic),
        }
    }
}

/// The schema of a channel's messages, or why they cannot be replayed.
fn replayable(file: &str, ch: &ChannelInfo) -> Result<SchemaId, String> {
    let topic = &ch.topic;
    if ch.is_ros() {
        return match ch.schema.as_deref() {
            Some(ROS_CLOUD) => Ok(PointCloud::SCHEMA),
            other => Err(format!(
                "{file}: channel `{topic}` holds ROS 2 `{}`; of ROS 2 bags, mcap-source replays `{ROS_CLOUD}` channels only",
                other.unwrap_or("(no schema)")
            )),
        };
    }
    if ch.encoding != ENCODING {
        return Err(format!(
            "{file}: channel `{topic}` has message encoding `{}`; mcap-source replays `{ENCODING}` channels (as `runtime record` writes them) and `{CDR}` channels of `{ROS_CLOUD}` (ROS 2 bags)",
            ch.encoding
        ));
    }
    let Some(name) = &ch.schema else {
        return Err(format!(
            "{file}: channel `{topic}` names no schema (no `{SCHEMA_KEY}` metadata, no MCAP schema), so its messages cannot be decoded"
        ));
    };
    let Some(ours) = schemas::find(name) else {
        let known: Vec<&str> = schemas::ALL.iter().map(|s| s.name).collect();
        return Err(format!(
            "{file}: channel `{topic}` holds schema `{name}`, which this build does not know (it knows {})",
            known.join(", ")
        ));
    };
    match ch.version {
        None => Err(format!(
            "{file}: channel `{topic}` ({name}) has no `{VERSION_KEY}` metadata, so its layout is unknown (this build's {name} is v{}); was it written by `runtime record`?",
            ours.version
        )),
        Some(v) if v != ours.version => Err(format!(
            "{file}: channel `{topic}` holds {name}@v{v}, but this build's {name} is v{}: replay it with the build that recorded it, or record it again",
            ours.version
        )),
        Some(_) => Ok(ours),
    }
}

fn hint_map(ports: &[PortSpec]) -> String {
    format!(
        "map the ports to replay with `channels: {{ {}: <topic> }}` (other channels are then ignored)",
        ports.first().map_or("cloud", |p| p.name)
    )
}

/// Decide which channel feeds which port (by index into `ports`). Returns the routes and
/// notes about channels left out.
pub fn route(
    file: &str,
    channels: &[ChannelInfo],
    ports: &[PortSpec],
    mapping: &BTreeMap<String, String>,
) -> Result<(BTreeMap<u16, usize>, Vec<String>), String> {
    let mut routes = BTreeMap::new();
    let mut notes = Vec::new();
    let topics = || {
        let mut t: Vec<String> = channels.iter().map(|c| c.describe()).collect();
        t.dedup();
        if t.is_empty() {
            "none".to_string()
        } else {
            t.join(", ")
        }
    };
    if mapping.is_empty() {
        for ch in channels {
            // A robot's bag holds many ROS types (tf, imu, images …): leave them out
            // rather than refuse the bag.
            if ch.is_ros() && ch.schema.as_deref() != Some(ROS_CLOUD) {
                notes.push(format!(
                    "channel {} not replayed: of ROS 2 types, only {ROS_CLOUD} is read",
                    ch.describe()
                ));
                continue;
            }
            let schema =
                replayable(file, ch).map_err(|e| format!("{e}\n  fix: {}", hint_map(ports)))?;
            let Some(port) = ports.iter().position(|p| p.schema == schema) else {
                notes.push(format!(
                    "channel {} not replayed: no output port sends {}",
                    ch.describe(),
                    schema.name
                ));
                continue;
            };
            if let Some((_, &taken)) = routes.iter().find(|(_, p)| **p == port) {
                let first = channels
                    .iter()
                    .find(|c| routes.get(&c.id) == Some(&taken))
                    .map_or("?", |c| c.topic.as_str());
                notes.push(format!(
                    "channel {} not replayed: output `{}` replays `{first}` (map it with `channels: {{ {}: {} }}`)",
                    ch.describe(),
                    ports[port].name,
                    ports[port].name,
                    ch.topic
                ));
                continue;
            }
            routes.insert(ch.id, port);
        }
        if routes.is_empty() {
            let wanted: Vec<String> = ports.iter().map(|p| p.schema.to_string()).collect();
            return Err(format!(
                "{file}: nothing to replay: no channel holds a schema of an output port ({}); its channels: {}",
                wanted.join(", "),
                topics()
            ));
        }
    } else {
        for (port_name, topic) in mapping {
            let Some(port) = ports.iter().position(|p| p.name == port_name) else {
                return Err(format!(
                    "config.channels: `{port_name}` is not an output port"
                ));
            };
            let matching: Vec<&ChannelInfo> =
                channels.iter().filter(|c| &c.topic == topic).collect();
            if matching.is_empty() {
                return Err(format!(
                    "config.channels.{port_name}: topic `{topic}` is not in {file}; its topics: {}",
                    topics()
                ));
            }
            for ch in matching {
                let schema = replayable(file, ch)
                    .map_err(|e| format!("config.channels.{port_name}: {e}"))?;
                let want = ports[port].schema;
                if schema != want {
                    return Err(format!(
                        "config.channels.{port_name}: channel `{topic}` holds {schema}, but output `{port_name}` sends {want}"
                    ));
                }
                routes.insert(ch.id, port);
            }
        }
        let ignored: Vec<&str> = channels
            .iter()
            .filter(|c| !routes.contains_key(&c.id))
            .map(|c| c.topic.as_str())
            .collect();
        if !ignored.is_empty() {
            notes.push(format!(
                "not replayed (not in config.channels): {}",
                ignored.join(", ")
            ));
        }
    }
    Ok((routes, notes))
}
