//! `foxglove`: live Foxglove. A sink that serves the Foxglove WebSocket protocol with the
//! official SDK: clouds as `foxglove.PointCloud` on `/cloud`, tracks and detections as
//! `foxglove.SceneUpdate` on `/tracks` and `/detections`, on loopback by default.
//! See README.md.

pub mod encode;
pub mod server;

use runtime_sdk::prelude::*;
use serde::{Deserialize, Serialize};
use std::net::IpAddr;
use std::time::Duration;

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct FoxgloveConfig {
    pub bind: String,
    pub port: u16,
    pub allow_remote: bool,
    pub linger_s: f64,
}

impl Default for FoxgloveConfig {
    fn default() -> Self {
        FoxgloveConfig {
            bind: "127.0.0.1".into(),
            // Foxglove's default connection is ws://localhost:8765.
            port: 8765,
            allow_remote: false,
            linger_s: 0.0,
        }
    }
}

impl FoxgloveConfig {
    pub const DOCS: &'static [(&'static str, &'static str)] = &[
        (
            "bind",
            "IP address to listen on; only loopback (127.0.0.1, ::1, localhost) unless allow_remote",
        ),
        (
            "port",
            "TCP port of the WebSocket server (0 = any free port; the URL is printed on stderr)",
        ),
        (
            "allow_remote",
            "allow a non-loopback bind: anyone who reaches it sees the data (no authentication)",
        ),
        (
            "linger_s",
            "keep the server open this long after end of stream (0 = close at once)",
        ),
    ];

    pub fn bind_ip(&self) -> Result<IpAddr, NodeError> {
        runtime_sdk::listen::bind_ip(
            &self.bind,
            self.allow_remote,
            "the Foxglove server has no authentication, so anyone who can reach it would see the live data",
        )
    }

    pub fn check(&self) -> Result<(), NodeError> {
        self.bind_ip()?;
        if !(self.linger_s.is_finite() && (0.0..=86_400.0).contains(&self.linger_s)) {
            return Err(NodeError::new(format!(
                "config.linger_s: must be 0 to 86400 seconds, got {}",
                self.linger_s
            )));
        }
        Ok(())
    }
}

pub struct Foxglove {
    live: server::Live,
    linger: Duration,
}

impl Foxglove {
    pub fn live(&self) -> &server::Live {
        &self.live
    }

    pub fn live_mut(&mut self) -> &mut server::Live {
        &mut self.live
    }

    /// End of stream: keep serving for `linger_s`, then close.
    pub fn end(&mut self) {
        runtime_sdk::listen::linger("foxglove", &self.live.url(), self.linger);
        self.live.stop();
    }
}

impl Node for Foxglove {
    node_spec!(config: FoxgloveConfig, kind: "foxglove",
        description: "live Foxglove: cloud, tracks and detections over the Foxglove WebSocket protocol (loopback by default)",
        // All optional: a raw LiDAR cloud alone is worth looking at. Same ports as `viewer`,
        // so either can be swapped in with `--set nodes.viewer.plugin=foxglove`.
        inputs: [
            Port::of::<Tracks>("tracks").optional(),
            Port::of::<PointCloud>("cloud").optional(),
            Port::of::<Detections>("detections").optional(),
        ],
        docs: FoxgloveConfig::DOCS, validate: check);
    fn new(config: FoxgloveConfig) -> Result<Self, NodeError> {
        let live = server::Live::start(config.bind_ip()?, config.port).map_err(NodeError)?;
        let all = if live.addr().ip().is_unspecified() {
            " (all interfaces)"
        } else {
            ""
        };
        runtime_sdk::tracing::info!(
            "foxglove: {}{all} (Foxglove: Open connection → Foxglove WebSocket)",
            live.url()
        );
        Ok(Foxglove {
            live,
            linger: Duration::from_secs_f64(config.linger_s),
        })
    }
    fn on_input(&mut self, input: Input<'_>, _out: &mut Output<'_>) -> Result<(), NodeError> {
        match input.port {
            "tracks" => self.live.tracks(&input.decode()?),
            "cloud" => self.live.cloud(&input.decode()?),
            "detections" => self.live.detections(&input.decode()?),
            other => return Err(NodeError::new(format!("no input port `{other}`"))),
        }
        Ok(())
    }
    fn finish(&mut self, _out: &mut Output<'_>) -> Result<(), NodeError> {
        self.end();
        Ok(())
    }
}

runtime_sdk::export_nodes!(Foxglove);

#[cfg(test)]
mod tests;
