//! The recorder thread: one MCAP writer, a channel per link, messages written as they
//! come (JSON of our schemas, or CDR for `--format ros2`).

use super::{
    CHUNK_SIZE, ChannelReport, Format, Item, KEY_KEY, Link, Report, SCHEMA_KEY, VERSION_KEY,
};
use crate::check::Plan;
use crate::envelope::{self, Envelope};
use crossbeam_channel::Receiver;
use std::collections::BTreeMap;
use std::fs::File;
use std::io::BufWriter;
use std::path::{Path, PathBuf};

pub(super) type Writer = mcap::Writer<BufWriter<File>>;

pub(super) struct Writing {
    pub(super) writer: mcap::Writer<BufWriter<File>>,
    pub(super) path: PathBuf,
    pub(super) links: Vec<Link>,
    pub(super) ids: Vec<u16>,
    pub(super) format: Format,
    pub(super) reports: Vec<ChannelReport>,
    pub(super) rejected: u64,
    pub(super) warned: bool,
    /// The first write error; later messages are drained, not written.
    pub(super) failed: Option<String>,
}

impl Writing {
    fn warn_once(&mut self, msg: String) {
        self.rejected += 1;
        if !self.warned {
            self.warned = true;
            tracing::warn!("record: {msg} (further ones are only counted)");
        }
    }

    fn on_message(&mut self, i: usize, bytes: &[u8]) {
        let link = &self.links[i];
        let (schema, version, payload) = match envelope::decode(bytes) {
            Ok(Envelope::Data {
                schema,
                version,
                payload,
                ..
            }) => (schema, version, payload),
            Ok(Envelope::EndOfStream) => return,
            Err(e) => return self.warn_once(format!("`{}`: {e}", link.topic)),
        };
        if schema != link.schema || version != link.version {
            let msg = format!(
                "`{}` carried {schema}@v{version}, not {}@v{}",
                link.topic, link.schema, link.version
            );
            return self.warn_once(msg);
        }
        let decoded = schemas::header_of(schema, payload)
            .map_err(|e| e.to_string())
            .and_then(|h| match self.format {
                Format::Json => schemas::to_json_text(schema, version, payload)
                    .map(|json| (h, json.into_bytes()))
                    .map_err(|e| e.to_string()),
                Format::Ros2 => {
                    ros2_msgs::bag::to_cdr(schema, version, payload).map(|cdr| (h, cdr))
                }
            });
        let (header, data) = match decoded {
            Ok(x) => x,
            Err(e) => return self.warn_once(format!("`{}`: {e}", link.topic)),
        };
        if self.failed.is_some() {
            return;
        }
        let h = mcap::records::MessageHeader {
            channel_id: self.ids[i],
            sequence: header.seq as u32,
            log_time: header.stamp_ns,
            publish_time: header.stamp_ns,
        };
        match self.writer.write_to_known_channel(&h, &data) {
            Ok(()) => {
                self.reports[i].messages += 1;
                self.reports[i].bytes += data.len() as u64;
            }
            Err(e) => {
                let msg = format!("cannot write {}: {}", self.path.display(), mcap_error(&e));
                tracing::error!("record: {msg}; the rest of the run is not recorded");
                self.failed = Some(msg);
            }
        }
    }

    pub(super) fn run(mut self, rx: Receiver<Item>) -> Result<Report, String> {
        while let Ok(item) = rx.recv() {
            match item {
                Item::Data(i, bytes) => self.on_message(i, &bytes),
                Item::Stop => break,
            }
        }
        let finished = self.writer.finish().map_err(|e| mcap_error(&e));
        let close = finished.and_then(|_| {
            let file = self
                .writer
                .into_inner()
                .into_inner()
                .map_err(|e| e.error().to_string())?;
            file.sync_all().map_err(|e| e.to_string())
        });
        if let Some(msg) = self.failed {
            return Err(msg);
        }
        close.map_err(|e| format!("cannot finish {}: {e}", self.path.display()))?;
        let file_bytes = std::fs::metadata(&self.path).map(|m| m.len()).unwrap_or(0);
        Ok(Report {
            path: self.path,
            channels: self.reports,
            file_bytes,
            rejected: self.rejected,
        })
    }
}

fn mcap_error(e: &mcap::McapError) -> String {
    match e {
        mcap::McapError::Io(io) => io.to_string(),
        other => other.to_string(),
    }
}

/// A new MCAP file at `path` (its folder made).
pub(super) fn open_writer(path: &Path, format: Format) -> Result<Writer, String> {
    if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir)
            .map_err(|e| format!("cannot create the folder {}: {e}", dir.display()))?;
    }
    let file = File::create(path).map_err(|e| format!("cannot create the file: {e}"))?;
    mcap::WriteOptions::new()
        .compression(None)
        .chunk_size(Some(CHUNK_SIZE))
        .profile(match format {
            Format::Json => "",
            Format::Ros2 => ros2_msgs::bag::PROFILE,
        })
        .create(BufWriter::new(file))
        .map_err(|e| mcap_error(&e))
}

/// The recording's `runtime` metadata: graph, graph file, links, runtime version.
pub(super) fn write_info(
    writer: &mut Writer,
    plan: &Plan,
    graph_file: &Path,
    links: &[Link],
) -> Result<(), String> {
    let mut info = BTreeMap::new();
    info.insert("graph".to_string(), plan.graph.graph.name.clone());
    info.insert("graph_file".to_string(), graph_file.display().to_string());
    info.insert(
        "links".to_string(),
        links
            .iter()
            .map(|l| l.topic.as_str())
            .collect::<Vec<_>>()
            .join(","),
    );
    info.insert(
        "runtime_version".to_string(),
        env!("CARGO_PKG_VERSION").to_string(),
    );
    writer
        .write_metadata(&mcap::records::Metadata {
            name: "runtime".into(),
            metadata: info,
        })
        .map_err(|e| mcap_error(&e))
}

/// A channel per link (and a schema per message type): its id, in link order.
pub(super) fn add_channels(
    writer: &mut Writer,
    links: &[Link],
    format: Format,
) -> Result<Vec<u16>, String> {
    let mut schema_ids: BTreeMap<String, u16> = BTreeMap::new();
    let mut ros_schema_ids = BTreeMap::new();
    let mut ids = Vec::new();
    for l in links {
        if format == Format::Ros2 {
            // Only the Zenoh key: the channel's schema is the ROS type, not ours.
            let meta = BTreeMap::from([(KEY_KEY.to_string(), l.key.clone())]);
            let id = ros2_msgs::bag::add_channel(
                writer,
                &mut ros_schema_ids,
                &l.topic,
                &l.schema,
                &meta,
            )?;
            ids.push(id);
            continue;
        }
        let schema_id = match schema_ids.get(&l.schema) {
            Some(&id) => id,
            None => {
                let body = schemas::json_schema(&l.schema)
                    .unwrap_or_else(|| serde_json::json!({ "type": "object", "title": l.schema }));
                let id = writer
                    .add_schema(&l.schema, "jsonschema", body.to_string().as_bytes())
                    .map_err(|e| mcap_error(&e))?;
                schema_ids.insert(l.schema.clone(), id);
                id
            }
        };
        let mut meta = BTreeMap::new();
        meta.insert(SCHEMA_KEY.to_string(), l.schema.clone());
        meta.insert(VERSION_KEY.to_string(), l.version.to_string());
        meta.insert(KEY_KEY.to_string(), l.key.clone());
        ids.push(
            writer
                .add_channel(schema_id, &l.topic, "json", &meta)
                .map_err(|e| mcap_error(&e))?,
        );
    }
    Ok(ids)
}
