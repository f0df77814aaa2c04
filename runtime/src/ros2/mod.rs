//! Graph links as ROS 2 topics over rmw_zenoh (the graph's `ros2:` section).
//!
//! rmw_zenoh (ROS 2's Zenoh middleware) maps a topic onto a plain Zenoh key expression
//! carrying CDR, and announces nodes, publishers and subscriptions with liveliness tokens
//! (rmw_zenoh's docs/design.md). So the runtime can speak ROS 2 without linking ROS: this
//! module declares those keys and tokens on the runtime's own Zenoh session, converts our
//! links to CDR (the `ros2-msgs` crate) on the way out, and ROS PointCloud2 topics to our
//! `PointCloud` links on the way in.
//!
//! It is a bridge in the runtime, not a node kind, because nodes must not depend on
//! Zenoh (their crates build in seconds against the SDK): a node could only hand bytes
//! to the runtime anyway, and the topic, its liveliness tokens and the session's id are
//! the runtime's.
//!
//! - [`names`]: ROS 2 name rules, resolving a topic against the namespace.
//! - [`wire`]: key expressions, liveliness tokens, QoS string, attachments (rmw_zenoh's format).
//! - [`plan`]: the `ros2:` section checked and resolved (`runtime check` reports its errors).
//! - [`bridge`]: the running part.

pub mod bridge;
pub mod names;
pub mod plan;
pub mod wire;

#[cfg(test)]
mod tests;

use serde::{Deserialize, Serialize};

/// The graph's `ros2:` section: one ROS 2 node (the runtime) with a publisher per
/// `publish` entry and a subscription per `subscribe` entry.
#[derive(Clone, Debug, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct Ros2Spec {
    /// ROS_DOMAIN_ID of the topics, 0..=232; unset: the `ROS_DOMAIN_ID` environment
    /// variable, else 0 (what ROS 2 does).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub domain_id: Option<u32>,
    /// The node's namespace; relative topic names resolve against it.
    #[serde(default = "root_namespace")]
    pub namespace: String,
    /// The ROS node the runtime appears as (`ros2 node list`).
    #[serde(default = "default_node_name")]
    pub node_name: String,
    /// QoS of every topic below that sets none of its own.
    #[serde(default)]
    pub qos: QosSpec,
    #[serde(default)]
    pub publish: Vec<PublishSpec>,
    #[serde(default)]
    pub subscribe: Vec<SubscribeSpec>,
}

fn root_namespace() -> String {
    "/".into()
}

fn default_node_name() -> String {
    "runtime".into()
}

/// One of our links published as a topic; its ROS type follows from the link's schema.
#[derive(Clone, Debug, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct PublishSpec {
    /// `node/port`: an output of a node of the graph.
    pub from: String,
    /// ROS topic name: absolute (`/tracks`), relative to `namespace` (`tracks`), or
    /// private (`~/tracks`, under the node's name).
    pub topic: String,
    #[serde(default)]
    pub qos: QosSpec,
}

/// A ROS `sensor_msgs/msg/PointCloud2` topic made a link of the graph.
#[derive(Clone, Debug, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct SubscribeSpec {
    pub topic: String,
    /// `name/port`: the link nodes take as input (`inputs: { in: ros/points }`); `name`
    /// must not be a node id of the graph.
    #[serde(rename = "as")]
    pub link: String,
    /// End the link's stream after this many seconds without a message (unset: it runs
    /// until Ctrl-C or a failure stops the graph).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub timeout_s: Option<f64>,
    #[serde(default)]
    pub qos: QosSpec,
}

/// ROS 2 QoS; unset keys fall back to the section's `qos`, then to rmw_zenoh's defaults
/// (reliable, volatile, keep_last, depth 10 as rclcpp's default profile asks).
#[derive(Clone, Debug, Default, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct QosSpec {
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub reliability: Option<Reliability>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub durability: Option<Durability>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub history: Option<History>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub depth: Option<u32>,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum Reliability {
    Reliable,
    BestEffort,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum Durability {
    Volatile,
    TransientLocal,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, schemars::JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum History {
    KeepLast,
    KeepAll,
}
