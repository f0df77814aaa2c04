//! The Foxglove SDK's WebSocket server and the three channels the node logs to.

use crate::encode::{self, TrackScene};
use foxglove::messages::{PointCloud, SceneUpdate};
use foxglove::{Channel, Context, FoxgloveError, WebSocketServer, WebSocketServerHandle};
use runtime_sdk::schemas;
use std::net::{IpAddr, SocketAddr};
use std::sync::Arc;

pub const CLOUD_TOPIC: &str = "/cloud";
pub const TRACKS_TOPIC: &str = "/tracks";
pub const DETECTIONS_TOPIC: &str = "/detections";

pub struct Live {
    handle: Option<WebSocketServerHandle>,
    addr: SocketAddr,
    // A context of its own: two foxglove nodes in one process must not share channels
    // (the SDK's default context is global).
    _context: Arc<Context>,
    cloud: Channel<PointCloud>,
    tracks: Channel<SceneUpdate>,
    detections: Channel<SceneUpdate>,
    scene: TrackScene,
}

impl Live {
    /// Listens on `ip:port` (port 0 = any free port). Errors name the config key.
    pub fn start(ip: IpAddr, port: u16) -> Result<Live, String> {
        let context = Context::new();
        // Channels before the server, so a client's first `advertise` lists all three.
        let cloud = context.channel_builder(CLOUD_TOPIC).build();
        let tracks = context.channel_builder(TRACKS_TOPIC).build();
        let detections = context.channel_builder(DETECTIONS_TOPIC).build();
        // The SDK joins host and port as text: an IPv6 address needs its brackets.
        let host = match ip {
            IpAddr::V4(v4) => v4.to_string(),
            IpAddr::V6(v6) => format!("[{v6}]"),
        };
        let wanted = SocketAddr::new(ip, port);
        let handle = WebSocketServer::new()
            .name("runtime")
            .context(&context)
            .bind(host, port)
            .start_blocking()
            .map_err(|e| match &e {
                FoxgloveError::Bind(io) => {
                    runtime_sdk::listen::listen_error(wanted, io, "another Foxglove server")
                }
                other => format!("cannot start the Foxglove server on {wanted}: {other}"),
            })?;
        Ok(Live {
            addr: SocketAddr::new(ip, handle.port()),
            handle: Some(handle),
            _context: context,
            cloud,
            tracks,
            detections,
            scene: TrackScene::default(),
        })
    }

    pub fn addr(&self) -> SocketAddr {
        self.addr
    }

    /// `ws://host:port`, what Foxglove's "Open connection" asks for.
    pub fn url(&self) -> String {
        format!("ws://{}", self.addr)
    }

    pub fn clients(&self) -> usize {
        self.handle.as_ref().map_or(0, |h| h.client_count())
    }

    // Logging never blocks: the SDK queues per client and drops the oldest for slow ones.
    // Encoding is skipped while nobody is subscribed, except for the track scene, whose
    // deletions depend on the previous frame.
    pub fn cloud(&self, cloud: &schemas::PointCloud) {
        if self.cloud.has_sinks() {
            self.cloud.log(&encode::point_cloud(cloud));
        }
    }

    pub fn tracks(&mut self, tracks: &schemas::Tracks) {
        let update = self.scene.update(tracks);
        self.tracks.log(&update);
    }

    pub fn detections(&self, detections: &schemas::Detections) {
        if self.detections.has_sinks() {
            self.detections.log(&encode::detections_scene(detections));
        }
    }

    /// Closes the connections and waits for the server's tasks. Idempotent.
    pub fn stop(&mut self) {
        if let Some(h) = self.handle.take() {
            h.stop().wait_blocking();
        }
    }
}

impl Drop for Live {
    fn drop(&mut self) {
        self.stop();
    }
}
