//! `viewer`: a live 2-D tracking view in the browser. A sink: Tracks (and optionally the
//! cloud and the detections) in; a page, `/state` and an SSE stream out, on loopback by
//! default. See README.md.

pub mod server;
pub mod state;

use runtime_sdk::prelude::*;
use serde::{Deserialize, Serialize};
use std::net::{IpAddr, SocketAddr};
use std::time::Duration;

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct ViewerConfig {
    pub bind: String,
    pub port: u16,
    pub allow_remote: bool,
    pub area: [f32; 4],
    /// The graph's scene; when set, its x/y bounds are the area drawn.
    pub scene: Option<runtime_sdk::scene::Scene>,
    pub trail: usize,
    pub max_fps: f64,
    pub linger_s: f64,
    pub max_points: usize,
}

impl Default for ViewerConfig {
    fn default() -> Self {
        ViewerConfig {
            bind: "127.0.0.1".into(),
            port: 8090,
            allow_remote: false,
            // radar-sim's tracking area: the radar at the origin looking along +y, walkers
            // and drones inside x ∈ [−2.5, 2.5], y up to 7 m (nodes/radar-sim/README.md).
            area: [-2.5, 2.5, 0.0, 7.0],
            scene: None,
            trail: 20,
            max_fps: 30.0,
            linger_s: 0.0,
            max_points: 5000,
        }
    }
}

impl ViewerConfig {
    pub const DOCS: &'static [(&'static str, &'static str)] = &[
        (
            "bind",
            "IP address to listen on; only loopback (127.0.0.1, ::1, localhost) unless allow_remote",
        ),
        (
            "port",
            "TCP port of the page (0 = any free port; the URL is printed on stderr)",
        ),
        (
            "allow_remote",
            "allow a non-loopback bind: anyone who reaches it sees the tracks (no authentication)",
        ),
        (
            "area",
            "[xmin, xmax, ymin, ymax] in metres: the part of the sensor frame drawn (seen from above)",
        ),
        runtime_sdk::scene::Scene::DOCS_OVERRIDING_AREA,
        ("trail", "positions kept per track for its trail (0 = none)"),
        (
            "max_fps",
            "at most this many pushes per second to the browsers (the graph may run faster)",
        ),
        (
            "linger_s",
            "keep serving the final picture this long after end of stream (0 = close at once)",
        ),
        (
            "max_points",
            "cloud points sent per frame (larger clouds are thinned evenly)",
        ),
    ];

    /// The address to listen on; `localhost` is taken as 127.0.0.1. Loopback only unless
    /// `allow_remote`.
    pub fn bind_ip(&self) -> Result<IpAddr, NodeError> {
        runtime_sdk::listen::bind_ip(
            &self.bind,
            self.allow_remote,
            "the viewer has no authentication, so anyone who can reach it would see the live tracks",
        )
    }

    /// `area`, or the scene's x/y bounds when a scene is given.
    pub fn effective_area(&self) -> [f32; 4] {
        match &self.scene {
            Some(s) => [s.x[0], s.x[1], s.y[0], s.y[1]],
            None => self.area,
        }
    }

    pub fn check(&self) -> Result<(), NodeError> {
        self.bind_ip()?;
        let [x0, x1, y0, y1] = self.area;
        if !(self.area.iter().all(|v| v.is_finite())
            && x0 < x1
            && y0 < y1
            && x1 - x0 <= 1e4
            && y1 - y0 <= 1e4)
        {
            return Err(NodeError::new(format!(
                "config.area: must be [xmin, xmax, ymin, ymax] in metres with xmin < xmax, ymin < ymax \
                 (at most 10 km across), got {:?}",
                self.area
            )));
        }
        if let Some(scene) = &self.scene {
            scene.check("config.scene")?;
        }
        if self.trail > 1000 {
            return Err(NodeError::new(format!(
                "config.trail: at most 1000 positions, got {}",
                self.trail
            )));
        }
        if !(self.max_fps.is_finite() && self.max_fps > 0.0 && self.max_fps <= 1000.0) {
            return Err(NodeError::new(format!(
                "config.max_fps: must be in (0, 1000], got {}",
                self.max_fps
            )));
        }
        if !(self.linger_s.is_finite() && (0.0..=86_400.0).contains(&self.linger_s)) {
            return Err(NodeError::new(format!(
                "config.linger_s: must be 0 to 86400 seconds, got {}",
                self.linger_s
            )));
        }
        if !(1..=1_000_000).contains(&self.max_points) {
            return Err(NodeError::new(format!(
                "config.max_points: must be 1 to 1000000, got {}",
                self.max_points
            )));
        }
        Ok(())
    }
}

pub struct Viewer {
    server: server::Server,
    linger: Duration,
}

impl Viewer {
    pub fn addr(&self) -> SocketAddr {
        self.server.addr()
    }

    pub fn url(&self) -> String {
        format!("http://{}/", self.addr())
    }

    pub fn push_tracks(&self, tracks: &Tracks) {
        self.server.update(|s| s.push_tracks(tracks));
    }

    pub fn push_cloud(&self, cloud: &PointCloud) {
        self.server.update(|s| s.push_cloud(cloud));
    }

    pub fn push_detections(&self, detections: &Detections) {
        self.server.update(|s| s.push_detections(detections));
    }

    /// End of stream: tell the browsers, keep serving for `linger_s`, then close.
    pub fn end(&mut self) {
        self.server.end();
        runtime_sdk::listen::linger("viewer", &self.url(), self.linger);
        self.server.shutdown();
    }
}

impl Node for Viewer {
    node_spec!(config: ViewerConfig, kind: "viewer",
        description: "live 2-D tracking view in the browser (tiny HTTP server + SSE, loopback by default)",
        inputs: [
            Port::of::<Tracks>("tracks"),
            Port::of::<PointCloud>("cloud").optional(),
            Port::of::<Detections>("detections").optional(),
        ],
        docs: ViewerConfig::DOCS, validate: check);
    fn new(config: ViewerConfig) -> Result<Self, NodeError> {
        let state = state::ViewState::new(config.effective_area(), config.trail, config.max_points);
        let server = server::Server::start(config.bind_ip()?, config.port, state, config.max_fps)
            .map_err(NodeError)?;
        let viewer = Viewer {
            server,
            linger: Duration::from_secs_f64(config.linger_s),
        };
        let all = if viewer.addr().ip().is_unspecified() {
            " (all interfaces)"
        } else {
            ""
        };
        runtime_sdk::tracing::info!("viewer: {}{all}", viewer.url());
        Ok(viewer)
    }
    fn on_input(&mut self, input: Input<'_>, _out: &mut Output<'_>) -> Result<(), NodeError> {
        match input.port {
            "tracks" => self.push_tracks(&input.decode()?),
            "cloud" => self.push_cloud(&input.decode()?),
            "detections" => self.push_detections(&input.decode()?),
            other => return Err(NodeError::new(format!("no input port `{other}`"))),
        }
        Ok(())
    }
    fn finish(&mut self, _out: &mut Output<'_>) -> Result<(), NodeError> {
        self.end();
        Ok(())
    }
}

runtime_sdk::export_nodes!(Viewer);

#[cfg(test)]
mod tests;
