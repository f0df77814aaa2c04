//! Reading a recording: which channel feeds which output port, then its messages in
//! log-time order, each re-encoded from JSON to the wire encoding.
//!
//! A complete file (with a summary, as `runtime record` writes it) is read through its
//! chunk indexes, in log-time order (file order for equal log times), one chunk in memory
//! at a time. A file without a summary or footer (the recorder was killed, the disk filled
//! up) is read linearly in file order, up to the first record that cannot be read, with a
//! warning: what is readable is replayed.

use mcap::sans_io::{
    IndexedReadEvent, IndexedReader, SummaryReadEvent, SummaryReader, SummaryReaderOptions,
};
use mcap::{McapError, Summary};
use runtime_sdk::schemas::{self, Message, PointCloud, SchemaId};
use std::collections::{BTreeMap, BTreeSet};
use std::fs::File;
use std::io::{BufReader, Read, Seek, SeekFrom};
use std::path::Path;

/// Channel metadata keys `runtime record` writes: our schema name and version.
pub const SCHEMA_KEY: &str = "runtime.schema";
pub const VERSION_KEY: &str = "runtime.version";
/// The message encoding of recorded channels.
pub const ENCODING: &str = "json";
/// The message encoding of ROS 2 bags; of their types, PointCloud2 is replayed.
pub const CDR: &str = ros2_msgs::bag::MESSAGE_ENCODING;
pub const ROS_CLOUD: &str = ros2_msgs::cloud::TYPE;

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
    fn of(ch: &mcap::Channel<'_>) -> ChannelInfo {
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

/// One message as stored: its channel, log time and data (JSON text).
pub struct Raw {
    pub channel: u16,
    pub log_time: u64,
    pub data: Vec<u8>,
}

enum Stream {
    /// Through the summary's chunk indexes, in log-time order.
    Indexed {
        file: File,
        reader: Box<IndexedReader>,
        buf: Vec<u8>,
    },
    /// Record by record, in file order.
    Linear {
        reader: Box<mcap::io::MessageReader<BufReader<File>>>,
    },
}

impl Stream {
    fn next(&mut self) -> Result<Option<Raw>, McapError> {
        match self {
            Stream::Indexed { file, reader, buf } => loop {
                let event = match reader.next_event() {
                    None => return Ok(None),
                    Some(event) => event?,
                };
                match event {
                    IndexedReadEvent::ReadChunkRequest { offset, length } => {
                        file.seek(SeekFrom::Start(offset))?;
                        buf.resize(length, 0);
                        file.read_exact(buf).map_err(|e| match e.kind() {
                            std::io::ErrorKind::UnexpectedEof => McapError::UnexpectedEof,
                            _ => e.into(),
                        })?;
                        reader.insert_chunk_record_data(offset, buf)?;
                    }
                    IndexedReadEvent::Message { header, data } => {
                        return Ok(Some(Raw {
                            channel: header.channel_id,
                            log_time: header.log_time,
                            data: data.to_vec(),
                        }));
                    }
                }
            },
            Stream::Linear { reader } => match reader.next() {
                None => Ok(None),
                Some(Err(e)) => Err(e),
                Some(Ok(m)) => Ok(Some(Raw {
                    channel: m.channel.id,
                    log_time: m.log_time,
                    data: m.data.into_owned(),
                })),
            },
        }
    }
}

fn open_file(path: &Path) -> Result<File, String> {
    File::open(path).map_err(|e| {
        format!(
            "config.path: cannot open {} for reading: {e}",
            path.display()
        )
    })
}

/// Read the summary section, if the file has a footer that points to one.
fn read_summary(file: &mut File, size: u64) -> Result<Option<Summary>, McapError> {
    let mut reader =
        SummaryReader::new_with_options(SummaryReaderOptions::default().with_file_size(size));
    while let Some(event) = reader.next_event() {
        match event? {
            SummaryReadEvent::ReadRequest(n) => {
                let got = file.read(reader.insert(n))?;
                reader.notify_read(got);
            }
            SummaryReadEvent::SeekRequest(to) => {
                let pos = file.seek(to)?;
                reader.notify_seeked(pos);
            }
        }
    }
    Ok(reader.finish())
}

fn describe_mcap_error(e: &McapError) -> String {
    match e {
        McapError::UnexpectedEof => "it ends in the middle of a record (cut off?)".into(),
        McapError::BadMagic => {
            "it does not end with the MCAP magic bytes (cut off, or not closed?)".into()
        }
        McapError::BadFooter => "it has no footer record before its end magic".into(),
        McapError::UnsupportedCompression(c) => format!(
            "its chunks are compressed with `{c}`, and this mcap-source is built without compression (`runtime record` writes uncompressed chunks)"
        ),
        McapError::Io(io) => format!("{e}: {io}"),
        McapError::RecordTooLarge { opcode, len } => {
            format!(
                "a record (opcode {opcode:#04x}) claims {len} bytes, more than the file has (corrupt?)"
            )
        }
        other => other.to_string(),
    }
}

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

/// Fill `buf` as far as the file goes.
fn read_up_to(file: &mut File, buf: &mut [u8]) -> std::io::Result<usize> {
    let mut got = 0;
    while got < buf.len() {
        match file.read(&mut buf[got..]) {
            Ok(0) => break,
            Ok(n) => got += n,
            Err(e) if e.kind() == std::io::ErrorKind::Interrupted => {}
            Err(e) => return Err(e),
        }
    }
    Ok(got)
}

/// No record is longer than the file: a corrupt length is an error, not a huge allocation
/// (or, in mcap 0.26, an overflowing slice index).
fn size_limit(size: u64) -> usize {
    usize::try_from(size).unwrap_or(usize::MAX)
}

/// A reader of the whole file, record by record.
fn linear(path: &Path) -> Result<mcap::io::MessageReader<BufReader<File>>, String> {
    let file = open_file(path)?;
    let size = file
        .metadata()
        .map_err(|e| format!("{}: {e}", path.display()))?
        .len();
    let options =
        mcap::sans_io::LinearReaderOptions::default().with_record_length_limit(size_limit(size));
    Ok(mcap::io::MessageReader::new_with_options(
        BufReader::new(file),
        options,
    ))
}

/// A file without a usable summary: find its channels (those with messages) and count
/// their messages by reading it once; also returns the error that stopped the reading.
fn scan(path: &Path) -> Result<(Vec<ChannelInfo>, Option<McapError>), String> {
    let mut channels: BTreeMap<u16, ChannelInfo> = BTreeMap::new();
    let mut error = None;
    for m in linear(path)? {
        match m {
            Ok(m) => {
                channels
                    .entry(m.channel.id)
                    .or_insert_with(|| ChannelInfo::of(&m.channel))
                    .messages += 1
            }
            Err(e) => {
                error = Some(e);
                break;
            }
        }
    }
    Ok((channels.into_values().collect(), error))
}
