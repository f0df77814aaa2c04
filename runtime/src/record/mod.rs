//! `runtime record`: run a graph and write the messages of some of its links to an MCAP
//! file (<https://mcap.dev>) that Foxglove opens.
//!
//! One channel per link, topic `node/port`, message encoding `json` (the text of
//! `schemas::to_json_text`: `f32` in shortest form, so `schemas::from_json_text` gives the
//! sent payload back byte for byte), schema encoding `jsonschema` (titled with our schema
//! name), channel metadata `runtime.schema` / `runtime.version` / `runtime.key`. Log and
//! publish time are the message's `header.stamp_ns` (sensor time), sequence its
//! `header.seq` (low 32 bits). Chunks are uncompressed.
//!
//! With `--format ros2` the file is a ROS 2 bag instead, as `ros2 bag record -s mcap`
//! writes one (profile `ros2`, `cdr` messages, `ros2msg` schemas, topic `/node/port`):
//! clouds as sensor_msgs/PointCloud2, tracks as visualization_msgs/MarkerArray, detections
//! as vision_msgs/Detection3DArray. The encoding lives in the `ros2-msgs` crate.
//!
//! Taps on the links hand each message's bytes to a writer thread (the publisher never
//! waits for JSON or the disk, unless the writer falls 4096 messages behind). The file is
//! closed — summary and footer written — when the graph has ended, whether its sources ran
//! out, a node failed, or Ctrl-C stopped it; only a second Ctrl-C (abort) leaves it without
//! a summary (`mcap-source` still replays what it can read of such a file).

mod report;
mod writing;

pub use report::{ChannelReport, Report};
use writing::{Writing, add_channels, open_writer, write_info};

use crate::check::{Plan, suggest};
use crate::exec::Tap;
use crossbeam_channel::Sender;
use std::path::Path;

/// Metadata keys of every channel (`mcap-source` reads the first two).
pub const SCHEMA_KEY: &str = "runtime.schema";
pub const VERSION_KEY: &str = "runtime.version";
pub const KEY_KEY: &str = "runtime.key";
/// Messages queued between the taps and the writer before publishers wait.
const QUEUE: usize = 4096;
const CHUNK_SIZE: u64 = 512 * 1024;

/// How messages are written.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum Format {
    /// Our schemas as JSON with a JSON Schema.
    Json,
    /// A ROS 2 bag: CDR messages of ROS 2 types.
    Ros2,
}

/// A link to record.
#[derive(Clone, Debug, PartialEq)]
pub struct Link {
    /// `node/port`: the MCAP topic.
    pub topic: String,
    /// The Zenoh key, `<graph>/<instance>/<node>/<port>`.
    pub key: String,
    pub schema: String,
    pub version: u32,
}

fn recordable(schema: &str, version: u32, format: Format) -> Result<(), String> {
    if format == Format::Ros2 && ros2_msgs::bag::ros2_type(schema).is_none() {
        return Err(format!(
            "it carries `{schema}`, which has no ROS 2 message (these do: {}); record it with --format json",
            ros2_msgs::bag::supported().join(", ")
        ));
    }
    match schemas::find(schema) {
        Some(ours) if ours.version == version => Ok(()),
        Some(ours) => Err(format!(
            "it carries {schema}@v{version}, and this build's {schema} is v{}",
            ours.version
        )),
        None => Err(format!(
            "it carries `{schema}`, which is not a schema of this build, so it cannot be written as JSON"
        )),
    }
}

/// Resolve `--links`: `node/port` entries (a leading `<graph>/` or `<graph>/<instance>/` is allowed), or `all` for
/// every output of every node. Every problem is reported at once.
pub fn select(plan: &Plan, wanted: &[String], format: Format) -> Result<Vec<Link>, String> {
    let wanted: Vec<&str> = wanted
        .iter()
        .map(|w| w.trim())
        .filter(|w| !w.is_empty())
        .collect();
    if wanted.is_empty() {
        return Err("error: --links: nothing to record\n  fix: name the links as node/port, comma-separated (e.g. --links source/cloud,source/truth), or --links all".into());
    }
    if wanted == ["all"] {
        return all_links(plan, format);
    }
    let mut links: Vec<Link> = Vec::new();
    let mut errors = Vec::new();
    for w in wanted {
        match named_link(plan, w, format) {
            Ok(l) if !links.contains(&l) => links.push(l),
            Ok(_) => {}
            Err(e) => errors.push(e),
        }
    }
    if errors.is_empty() {
        Ok(links)
    } else {
        Err(errors.join("\n"))
    }
}

fn link_of(plan: &Plan, node: &str, port: &crate::plugin::PortInfo) -> Link {
    let g = &plan.graph.graph;
    Link {
        topic: format!("{node}/{}", port.name),
        key: crate::check::link_key(&g.name, &g.instance, node, &port.name),
        schema: port.schema.clone(),
        version: port.version,
    }
}

/// `--links all`: every output this format can hold (the others named and left out).
fn all_links(plan: &Plan, format: Format) -> Result<Vec<Link>, String> {
    let mut links = Vec::new();
    for n in &plan.nodes {
        for port in &n.kind.outputs {
            match recordable(&port.schema, port.version, format) {
                Ok(()) => links.push(link_of(plan, &n.id, port)),
                Err(why) => {
                    tracing::warn!("--links all: not recording `{}/{}`: {why}", n.id, port.name)
                }
            }
        }
    }
    if links.is_empty() {
        return Err("error: --links all: the graph has no output that can be recorded".into());
    }
    Ok(links)
}

/// One `--links` entry (`node/port`, or with the graph and instance in front).
fn named_link(plan: &Plan, w: &str, format: Format) -> Result<Link, String> {
    let (graph, instance) = (&plan.graph.graph.name, &plan.graph.graph.instance);
    let parts: Vec<&str> = w.split('/').collect();
    let (node, port) = match parts.as_slice() {
        [node, port] => (*node, *port),
        [g, node, port] if g == graph => (*node, *port),
        [g, i, node, port] if g == graph && i == instance => (*node, *port),
        _ => {
            return Err(format!(
                "error: --links: `{w}` is not `node/port`\n  fix: write each link as node_id/output_port, e.g. source/cloud"
            ));
        }
    };
    let ids = || plan.nodes.iter().map(|n| n.id.as_str());
    let Some(n) = plan.nodes.iter().find(|n| n.id == node) else {
        let fix = match suggest(node, ids()) {
            Some(s) => format!("did you mean `{s}/{port}`?"),
            None => format!("nodes: {}", ids().collect::<Vec<_>>().join(", ")),
        };
        return Err(format!(
            "error: --links: `{w}`: there is no node `{node}`\n  fix: {fix}"
        ));
    };
    let Some((_, out)) = n.kind.output(port) else {
        let outputs: Vec<&str> = n.kind.outputs.iter().map(|p| p.name.as_str()).collect();
        let fix = if let Some(input) = n.inputs.iter().find(|i| i.port.name == port) {
            format!(
                "`{port}` is an input of `{node}`: record the output that feeds it, `{}/{}`",
                input.from_node, input.from_port
            )
        } else {
            match suggest(port, outputs.iter().copied()) {
                Some(s) => format!("did you mean `{node}/{s}`?"),
                None if outputs.is_empty() => format!("`{node}` is a sink: it has no outputs"),
                None => format!("its outputs: {}", outputs.join(", ")),
            }
        };
        return Err(format!(
            "error: --links: `{w}`: node `{node}` ({}) has no output port `{port}`\n  fix: {fix}",
            n.kind.name
        ));
    };
    recordable(&out.schema, out.version, format)
        .map_err(|why| format!("error: --links: `{w}`: cannot record it: {why}"))?;
    Ok(link_of(plan, node, out))
}

enum Item {
    Data(usize, Vec<u8>),
    Stop,
}

/// The writer thread and the sender its taps use.
pub struct Recorder {
    tx: Sender<Item>,
    links: Vec<Link>,
    thread: std::thread::JoinHandle<Result<Report, String>>,
}

impl Recorder {
    /// Create the file (replacing it; parent folders are created) with one channel per link.
    pub fn start(
        path: &Path,
        links: Vec<Link>,
        plan: &Plan,
        graph_file: &Path,
        format: Format,
    ) -> Result<Recorder, String> {
        let what = |e: &dyn std::fmt::Display| format!("-o {}: {e}", path.display());
        if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
            std::fs::create_dir_all(dir)
                .map_err(|e| what(&format!("cannot create the folder {}: {e}", dir.display())))?;
        }
        let mut writer = open_writer(path, format).map_err(|e| what(&e))?;
        write_info(&mut writer, plan, graph_file, &links).map_err(|e| what(&e))?;
        let ids = add_channels(&mut writer, &links, format).map_err(|e| what(&e))?;
        let reports = links
            .iter()
            .map(|l| ChannelReport {
                topic: l.topic.clone(),
                schema: match (format, ros2_msgs::bag::ros2_type(&l.schema)) {
                    (Format::Ros2, Some(ty)) => format!("{}@v{} as {ty}", l.schema, l.version),
                    _ => format!("{}@v{}", l.schema, l.version),
                },
                ..Default::default()
            })
            .collect();
        let writing = Writing {
            writer,
            path: path.to_path_buf(),
            links: links.clone(),
            ids,
            format,
            reports,
            rejected: 0,
            warned: false,
            failed: None,
        };
        let (tx, rx) = crossbeam_channel::bounded(QUEUE);
        let thread = std::thread::Builder::new()
            .name("record".into())
            .spawn(move || writing.run(rx))
            .map_err(|e| format!("cannot start the recorder thread: {e}"))?;
        Ok(Recorder { tx, links, thread })
    }

    /// One tap per link, for [`crate::exec::run_placed`].
    pub fn taps(&self) -> Vec<Tap> {
        self.links
            .iter()
            .enumerate()
            .map(|(i, l)| {
                let tx = self.tx.clone();
                Tap {
                    key: l.key.clone(),
                    on_message: Box::new(move |bytes: &[u8]| {
                        let _ = tx.send(Item::Data(i, bytes.to_vec()));
                    }),
                }
            })
            .collect()
    }

    /// After the run: write what is queued, then the summary and footer.
    pub fn finish(self) -> Result<Report, String> {
        let _ = self.tx.send(Item::Stop);
        drop(self.tx);
        self.thread
            .join()
            .map_err(|_| "the recorder thread panicked (a runtime bug)".to_string())?
    }
}
