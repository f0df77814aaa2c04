//! What a recording holds, as the table `runtime record` prints after the run.

use std::path::PathBuf;

/// What was recorded on one link.
#[derive(Clone, Debug, Default)]
pub struct ChannelReport {
    pub topic: String,
    pub schema: String,
    pub messages: u64,
    /// Message bytes written (JSON or CDR).
    pub bytes: u64,
}

pub struct Report {
    pub path: PathBuf,
    pub channels: Vec<ChannelReport>,
    pub file_bytes: u64,
    /// Messages of another schema than the link's (foreign publishers) or that did not
    /// decode: not written.
    pub rejected: u64,
}

impl Report {
    pub fn messages(&self) -> u64 {
        self.channels.iter().map(|c| c.messages).sum()
    }

    pub fn table(&self) -> String {
        let total = self.messages();
        let mut out = format!(
            "recorded {} ({}, {} channels, {total} messages)\n",
            self.path.display(),
            human(self.file_bytes),
            self.channels.len()
        );
        let width = self
            .channels
            .iter()
            .map(|c| c.topic.len())
            .max()
            .unwrap_or(0);
        for c in &self.channels {
            out += &format!(
                "  {:<width$}  {:>8} messages  {:>10}  {}\n",
                c.topic,
                c.messages,
                human(c.bytes),
                c.schema
            );
        }
        if self.rejected > 0 {
            out += &format!(
                "  {} messages not recorded (another schema than the link's, or undecodable)\n",
                self.rejected
            );
        }
        out
    }
}

fn human(bytes: u64) -> String {
    match bytes {
        b if b < 1024 => format!("{b} B"),
        b if b < 1024 * 1024 => format!("{:.1} KiB", b as f64 / 1024.0),
        b => format!("{:.1} MiB", b as f64 / (1024.0 * 1024.0)),
    }
}
