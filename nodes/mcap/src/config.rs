//! `mcap-source`'s config. `check` has no side effects (`runtime check` calls it); opening
//! the file is `new`'s job.

use runtime_sdk::NodeError;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::path::PathBuf;

/// How fast the recording is re-emitted.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Speed {
    /// Sleep to reproduce the gaps between the recorded log times.
    #[default]
    Recorded,
    /// As fast as downstream allows.
    Max,
}

/// Unknown keys are not refused, only warned about (see [`McapSourceConfig::ignored`]): a
/// graph's source turned into a replay with `--set nodes.source.plugin=mcap-source` keeps
/// its old plugin's keys (`scenario`, `frames`, …). The warning suggests our key for one
/// that looks like a typo of it.
#[derive(Clone, Debug, Default, Serialize, Deserialize)]
#[serde(default)]
pub struct McapSourceConfig {
    /// Recording to replay (written by `runtime record`).
    pub path: PathBuf,
    pub speed: Speed,
    /// Output port → recorded topic. Empty: every channel of the file goes to the port of
    /// its schema (the first channel of each schema).
    pub channels: BTreeMap<String, String>,
    /// A progress line on stderr every N messages (0 = off).
    pub progress_every: u64,
    /// Keys that are not ours.
    #[serde(flatten, skip_serializing)]
    pub ignored: BTreeMap<String, serde::de::IgnoredAny>,
}

const KEYS: [&str; 4] = ["path", "speed", "channels", "progress_every"];

/// Levenshtein distance, for spotting typos of our keys.
fn distance(a: &str, b: &str) -> usize {
    let b: Vec<char> = b.chars().collect();
    let mut row: Vec<usize> = (0..=b.len()).collect();
    for (i, ca) in a.chars().enumerate() {
        let mut prev = row[0];
        row[0] = i + 1;
        for (j, cb) in b.iter().enumerate() {
            let cur = row[j + 1];
            row[j + 1] = (prev + usize::from(ca != *cb)).min(row[j] + 1).min(cur + 1);
            prev = cur;
        }
    }
    row[b.len()]
}

impl McapSourceConfig {
    /// `ports`: the node's output port names.
    pub fn check(&self, ports: &[&str]) -> Result<(), NodeError> {
        if self.path.as_os_str().is_empty() {
            return Err(NodeError::new(
                "config.path: missing; set the recording to replay, e.g. `path: out/run.mcap` (written by `runtime record`)",
            ));
        }
        for (port, topic) in &self.channels {
            if !ports.contains(&port.as_str()) {
                return Err(NodeError::new(format!(
                    "config.channels: `{port}` is not an output port of mcap-source (its ports: {})",
                    ports.join(", ")
                )));
            }
            if topic.trim().is_empty() {
                return Err(NodeError::new(format!(
                    "config.channels.{port}: empty; set the recorded topic, e.g. `{port}: source/{port}`"
                )));
            }
        }
        Ok(())
    }

    /// The warning about keys that are not ours, if there are any.
    pub fn ignored_warning(&self) -> Option<String> {
        if self.ignored.is_empty() {
            return None;
        }
        let keys: Vec<String> = self
            .ignored
            .keys()
            .map(|k| {
                match KEYS
                    .iter()
                    .find(|ours| distance(k, ours) <= 1.max(ours.len() / 4))
                {
                    Some(ours) => format!("`{k}` (did you mean `{ours}`?)"),
                    None => format!("`{k}`"),
                }
            })
            .collect();
        Some(format!(
            "config keys {} are not mcap-source's ({}): ignored (left over from the node's plugin before `--set nodes.<id>.plugin=mcap-source`?)",
            keys.join(", "),
            KEYS.join(", ")
        ))
    }

    pub const DOCS: &'static [(&'static str, &'static str)] = &[
        (
            "path",
            "MCAP recording to replay (required), e.g. one written by `runtime record`",
        ),
        (
            "speed",
            "recorded: reproduce the gaps between log times; max: as fast as downstream allows",
        ),
        (
            "channels",
            "output port → recorded topic, e.g. { cloud: denoise/cloud }; empty: each channel to the port of its schema",
        ),
        (
            "progress_every",
            "progress line on stderr every N messages (0 = off)",
        ),
    ];
}
