//! Reading a recording: which channel feeds which output port, then its messages in
//! log-time order, each re-encoded from JSON to the wire encoding.
//!
//! A complete file (with a summary, as `runtime record` writes it) is read through its
//! chunk indexes, in log-time order (file order for equal log times), one chunk in memory
//! at a time. A file without a summary or footer (the recorder was killed, the disk filled
//! up) is read linearly in file order, up to the first record that cannot be read, with a
//! warning: what is readable is replayed.

mod channels;
mod stream;

pub use channels::{ChannelInfo, PortSpec, route};
use mcap::McapError;
use mcap::sans_io::IndexedReader;
use runtime_sdk::schemas;
use std::collections::{BTreeMap, BTreeSet};
use std::path::Path;
pub use stream::Raw;
use stream::{
    Stream, describe_mcap_error, linear, open_file, read_summary, read_up_to, scan, size_limit,
};

/// Channel metadata keys `runtime record` writes: our schema name and version.
pub const SCHEMA_KEY: &str = "runtime.schema";
pub const VERSION_KEY: &str = "runtime.version";
/// The message encoding of recorded channels.
pub const ENCODING: &str = "json";
/// The message encoding of ROS 2 bags; of their types, PointCloud2 is replayed.
pub const CDR: &str = ros2_msgs::bag::MESSAGE_ENCODING;
pub const ROS_CLOUD: &str = ros2_msgs::cloud::TYPE;

/// The order messages come out in.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Order {
    LogTime,
    File,
}

/// An open recording with its ports decided: yields wire-ready messages.
pub struct Replay {
    pub file: String,
    pub channels: Vec<ChannelInfo>,
    pub order: Order,
    /// Messages on the routed channels.
    pub total: u64,
    ports: Vec<PortSpec>,
    routes: BTreeMap<u16, usize>,
    /// Channels of a ROS 2 bag (CDR PointCloud2), decoded with `ros2_msgs`.
    ros: BTreeSet<u16>,
    stream: Stream,
    /// Damaged file (read linearly): a read error ends the stream instead of failing it.
    damaged: bool,
    done: bool,
    /// Messages handed out, per port index.
    pub sent: Vec<u64>,
    /// Messages that did not decode (skipped with a warning).
    pub skipped: u64,
    /// Messages read per channel id (for naming a bad one).
    read: BTreeMap<u16, u64>,
    /// Why the stream ended before the end of the file, if it did.
    pub stopped_early: Option<String>,
    /// What the caller should tell the user (taken with [`Replay::take_warnings`]).
    warnings: Vec<String>,
    /// Channels left out, and how the file is read.
    pub notes: Vec<String>,
}

/// A message ready for an output port: wire encoding (bincode).
#[derive(Debug)]
pub struct Out {
    pub port: usize,
    pub log_time: u64,
    pub bytes: Vec<u8>,
}

impl Replay {
    pub fn open(
        path: &Path,
        ports: &[PortSpec],
        mapping: &BTreeMap<String, String>,
    ) -> Result<Replay, String> {
        let name = path.display().to_string();
        let mut file = open_file(path)?;
        let size = file.metadata().map_err(|e| format!("{name}: {e}"))?.len();
        let mut magic = [0u8; 8];
        let got =
            read_up_to(&mut file, &mut magic).map_err(|e| format!("{name}: cannot read: {e}"))?;
        if got == 0 {
            return Err(format!("{name} is empty, not an MCAP file"));
        }
        if got < magic.len() || magic[..] != *mcap::MAGIC {
            let hint = if magic[0] == b'{' {
                " (a JSON Lines recording replays with `jsonl-source`)"
            } else {
                ""
            };
            return Err(format!(
                "{name} is not an MCAP file: it does not start with the MCAP magic bytes{hint}"
            ));
        }
        let mut warnings = Vec::new();
        let mut notes = Vec::new();
        let summary = match read_summary(&mut file, size) {
            Ok(s) => s,
            Err(e) => {
                warnings.push(format!(
                    "{name}: no valid footer: {}; the recording was not closed (recorder killed, disk full, still being written?): replaying the messages that can be read, in file order",
                    describe_mcap_error(&e)
                ));
                None
            }
        };
        let indexed = summary.filter(|s| {
            let messages = s.stats.as_ref().map(|st| st.message_count);
            !s.chunk_indexes.is_empty() || messages == Some(0)
        });
        let (channels, order, stream, damaged) = match indexed {
            Some(summary) => {
                if let Some(c) = summary
                    .chunk_indexes
                    .iter()
                    .map(|c| c.compression.as_str())
                    .find(|c| !c.is_empty())
                {
                    return Err(format!(
                        "{name}: {}",
                        describe_mcap_error(&McapError::UnsupportedCompression(c.into()))
                    ));
                }
                let counts = summary
                    .stats
                    .as_ref()
                    .map(|s| s.channel_message_counts.clone())
                    .unwrap_or_default();
                let mut channels: Vec<ChannelInfo> = summary
                    .channels
                    .values()
                    .map(|c| ChannelInfo {
                        messages: counts.get(&c.id).copied().unwrap_or(0),
                        ..ChannelInfo::of(c)
                    })
                    .collect();
                channels.sort_by_key(|c| c.id);
                let mut reader = IndexedReader::new(&summary)
                    .map_err(|e| format!("{name}: bad summary: {}", describe_mcap_error(&e)))?;
                reader.record_length_limit = Some(size_limit(size));
                (
                    channels,
                    Order::LogTime,
                    Stream::Indexed {
                        file,
                        reader: Box::new(reader),
                        buf: Vec::new(),
                    },
                    false,
                )
            }
            None => {
                if warnings.is_empty() {
                    notes.push("the file has no summary (chunk indexes): messages are replayed in file order".into());
                }
                let (channels, error) = scan(path)?;
                if let Some(e) = &error {
                    let n: u64 = channels.iter().map(|c| c.messages).sum();
                    if n == 0 {
                        return Err(format!(
                            "{name}: not a readable MCAP file: {}",
                            describe_mcap_error(e)
                        ));
                    }
                    warnings.push(format!(
                        "{name}: only the first {n} messages can be read: then {}",
                        describe_mcap_error(e)
                    ));
                }
                (
                    channels,
                    Order::File,
                    Stream::Linear {
                        reader: Box::new(linear(path)?),
                    },
                    true,
                )
            }
        };
        let (routes, route_notes) = route(&name, &channels, ports, mapping)?;
        notes.extend(route_notes);
        let total = channels
            .iter()
            .filter(|c| routes.contains_key(&c.id))
            .map(|c| c.messages)
            .sum();
        let ros = channels
            .iter()
            .filter(|c| c.is_ros())
            .map(|c| c.id)
            .collect();
        Ok(Replay {
            file: name,
            channels,
            order,
            total,
            ports: ports.to_vec(),
            ros,
            routes,
            stream,
            damaged,
            done: false,
            sent: vec![0; ports.len()],
            skipped: 0,
            read: BTreeMap::new(),
            stopped_early: None,
            warnings,
            notes,
        })
    }

    /// The channels feeding `port`.
    pub fn sources_of(&self, port: usize) -> Vec<&ChannelInfo> {
        self.channels
            .iter()
            .filter(|c| self.routes.get(&c.id) == Some(&port))
            .collect()
    }

    pub fn take_warnings(&mut self) -> Vec<String> {
        std::mem::take(&mut self.warnings)
    }

    fn topic(&self, id: u16) -> &str {
        self.channels
            .iter()
            .find(|c| c.id == id)
            .map_or("?", |c| c.topic.as_str())
    }

    /// The next message for a port, in order; `None` at the end (and on every call after).
    pub fn next_message(&mut self) -> Result<Option<Out>, String> {
        while !self.done {
            let raw = match self.stream.next() {
                Ok(Some(raw)) => raw,
                Ok(None) => {
                    self.done = true;
                    break;
                }
                Err(e) if self.damaged => {
                    self.done = true;
                    self.stopped_early = Some(describe_mcap_error(&e));
                    break;
                }
                Err(e) => {
                    self.done = true;
                    return Err(format!(
                        "{}: cannot read: {}",
                        self.file,
                        describe_mcap_error(&e)
                    ));
                }
            };
            let n = self.read.entry(raw.channel).or_default();
            *n += 1;
            let n = *n;
            let Some(&port) = self.routes.get(&raw.channel) else {
                continue;
            };
            let schema = self.ports[port].schema;
            let bytes = if self.ros.contains(&raw.channel) {
                // ROS 2 headers have no seq: the message's index on its channel is.
                ros2_msgs::cloud::to_cloud(&raw.data, n - 1)
                    .and_then(|c| schemas::encode(&c).map_err(|e| e.to_string()))
            } else {
                std::str::from_utf8(&raw.data)
                    .map_err(|e| format!("not UTF-8 text: {e}"))
                    .and_then(|json| {
                        schemas::from_json_text(schema.name, schema.version, json)
                            .map_err(|e| e.to_string())
                    })
            };
            match bytes {
                Ok(bytes) => {
                    self.sent[port] += 1;
                    return Ok(Some(Out {
                        port,
                        log_time: raw.log_time,
                        bytes,
                    }));
                }
                Err(e) => {
                    self.skipped += 1;
                    let topic = self.topic(raw.channel).to_string();
                    self.warnings.push(format!(
                        "{}: channel `{topic}` message {n} (log time {} ns): {e}; skipped",
                        self.file, raw.log_time
                    ));
                }
            }
        }
        Ok(None)
    }

    /// What was replayed, for the end-of-stream line.
    pub fn summary(&self) -> String {
        let sent: u64 = self.sent.iter().sum();
        let order = match self.order {
            Order::LogTime => "log-time order",
            Order::File => "file order",
        };
        let per_port: Vec<String> = self
            .ports
            .iter()
            .enumerate()
            .filter(|(i, _)| !self.sources_of(*i).is_empty())
            .map(|(i, p)| {
                let from: Vec<&str> = self
                    .sources_of(i)
                    .iter()
                    .map(|c| c.topic.as_str())
                    .collect();
                format!("{} {} ← {}", p.name, self.sent[i], from.join(" + "))
            })
            .collect();
        let mut out = format!(
            "{}: {sent} messages replayed in {order} ({})",
            self.file,
            per_port.join(", ")
        );
        if self.skipped > 0 {
            out += &format!(", {} skipped (did not decode)", self.skipped);
        }
        if let Some(why) = &self.stopped_early {
            out += &format!("; the rest of the file cannot be read: {why}");
        }
        out
    }
}
