//! What rmw_zenoh puts on Zenoh for a topic, byte for byte (its docs/design.md and
//! `liveliness_utils.cpp`, `attachment_helpers.cpp`, `qos.cpp`):
//!
//! - data: `<domain>/<fully qualified name without the leading />/<DDS type>/<type hash>`,
//!   CDR payload, attachment = seq (i64 LE) | source timestamp ns (i64 LE) | 16 (the
//!   GID's length, one byte) | the 16-byte GID;
//! - liveliness: `@ros2_lv/<domain>/<zid>/<node id>/<entity id>/<NN|MP|MS>/<enclave>/
//!   <namespace>/<node>[/<topic>/<DDS type>/<type hash>/<qos>]`, names mangled (`/` → `%`);
//! - the GID of an entity: XXH3-128 of its liveliness key expression, low 64 bits first.

use super::{Durability, History, Reliability};

/// The hermetic prefix of every rmw_zenoh liveliness token.
pub const ADMIN_SPACE: &str = "@ros2_lv";
/// The SROS enclave of a node started without one.
pub const DEFAULT_ENCLAVE: &str = "/";

/// `/` → `%`, so that a name fits in one key chunk.
pub fn mangle(name: &str) -> String {
    name.replace('/', "%")
}

/// The key expression of a topic's data.
pub fn topic_keyexpr(domain: u32, fqn: &str, dds_type: &str, hash: &str) -> String {
    // rmw_zenoh strips one leading and one trailing slash.
    let name = fqn.strip_prefix('/').unwrap_or(fqn);
    let name = name.strip_suffix('/').unwrap_or(name);
    format!("{domain}/{name}/{dds_type}/{hash}")
}

/// The ROS node the liveliness tokens describe.
#[derive(Clone, Debug)]
pub struct NodeInfo {
    pub domain: u32,
    /// The Zenoh session id, as Zenoh prints it.
    pub zid: String,
    /// The node's id within the session (rmw_zenoh counts entities per context).
    pub node_id: u32,
    pub enclave: String,
    pub namespace: String,
    pub name: String,
}

impl NodeInfo {
    fn prefix(&self, entity_id: u32, kind: &str) -> String {
        format!(
            "{ADMIN_SPACE}/{}/{}/{}/{entity_id}/{kind}/{}/{}/{}",
            self.domain,
            self.zid,
            self.node_id,
            mangle(&self.enclave),
            mangle(&self.namespace),
            mangle(&self.name)
        )
    }

    /// The node's `NN` token (its entity id is its node id).
    pub fn node_token(&self) -> String {
        self.prefix(self.node_id, "NN")
    }

    /// A publisher's (`MP`) or subscription's (`MS`) token.
    pub fn entity_token(&self, entity_id: u32, kind: EntityKind, topic: &TopicInfo) -> String {
        format!(
            "{}/{}/{}/{}/{}",
            self.prefix(entity_id, kind.code()),
            mangle(&topic.fqn),
            mangle(&topic.dds_type),
            mangle(&topic.hash),
            qos_keyexpr(&topic.qos)
        )
    }
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum EntityKind {
    Publisher,
    Subscription,
}

impl EntityKind {
    pub fn code(self) -> &'static str {
        match self {
            EntityKind::Publisher => "MP",
            EntityKind::Subscription => "MS",
        }
    }
}

/// One topic of the bridge, resolved.
#[derive(Clone, Debug, PartialEq)]
pub struct TopicInfo {
    /// Fully qualified name, e.g. `/radar/tracks`.
    pub fqn: String,
    /// e.g. `sensor_msgs/msg/PointCloud2`.
    pub ros_type: String,
    /// e.g. `sensor_msgs::msg::dds_::PointCloud2_`.
    pub dds_type: String,
    /// `RIHS01_…`.
    pub hash: String,
    pub qos: Qos,
}

impl TopicInfo {
    pub fn keyexpr(&self, domain: u32) -> String {
        topic_keyexpr(domain, &self.fqn, &self.dds_type, &self.hash)
    }
}

/// A resolved QoS profile (deadline, lifespan and liveliness are always rmw_zenoh's
/// defaults: infinite, infinite, automatic).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Qos {
    pub reliability: Reliability,
    pub durability: Durability,
    pub history: History,
    pub depth: u32,
}

/// rmw_zenoh's `QoS::default_qos()`: what an empty field of the QoS string means.
const DEFAULT: Qos = Qos {
    reliability: Reliability::Reliable,
    durability: Durability::Volatile,
    history: History::KeepLast,
    depth: 42,
};

/// rmw_zenoh's `qos_to_keyexpr`: `reliability:durability:history,depth:deadline s,ns:
/// lifespan s,ns:liveliness,lease s,lease ns`, each field empty when it equals the
/// default and otherwise the rmw enum's number. A depth of 0 means the default depth
/// (`best_available_qos` replaces it before the token is made).
pub fn qos_keyexpr(q: &Qos) -> String {
    let field = |differs: bool, value: u32| {
        if differs {
            value.to_string()
        } else {
            String::new()
        }
    };
    // rmw_qos_*_policy_e values.
    let reliability = match q.reliability {
        Reliability::Reliable => 1,
        Reliability::BestEffort => 2,
    };
    let durability = match q.durability {
        Durability::TransientLocal => 1,
        Durability::Volatile => 2,
    };
    let history = match q.history {
        History::KeepLast => 1,
        History::KeepAll => 2,
    };
    let depth = if q.depth == 0 { DEFAULT.depth } else { q.depth };
    format!(
        "{}:{}:{},{}:,:,:,,",
        field(q.reliability != DEFAULT.reliability, reliability),
        field(q.durability != DEFAULT.durability, durability),
        field(q.history != DEFAULT.history, history),
        field(depth != DEFAULT.depth, depth),
    )
}

/// An entity's GID: XXH3-128 of its liveliness key expression, the low 64 bits then the
/// high 64 bits, each in the machine's (little-endian) byte order, as rmw_zenoh copies them.
pub fn gid(liveliness_keyexpr: &str) -> [u8; 16] {
    xxhash_rust::xxh3::xxh3_128(liveliness_keyexpr.as_bytes()).to_le_bytes()
}

/// The attachment of every sample rmw_zenoh publishes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Attachment {
    /// Per publisher, from 1.
    pub sequence_number: i64,
    /// Nanoseconds since the Unix epoch when the message was published.
    pub source_timestamp: i64,
    pub source_gid: [u8; 16],
}

pub const ATTACHMENT_LEN: usize = 8 + 8 + 1 + 16;

impl Attachment {
    /// zenoh-ext's serialisation of (i64, i64, [u8; 16]): the array after its length
    /// as a LEB128 varint (one byte for 16).
    pub fn encode(&self) -> Vec<u8> {
        let mut out = Vec::with_capacity(ATTACHMENT_LEN);
        out.extend_from_slice(&self.sequence_number.to_le_bytes());
        out.extend_from_slice(&self.source_timestamp.to_le_bytes());
        out.push(16);
        out.extend_from_slice(&self.source_gid);
        out
    }

    pub fn decode(bytes: &[u8]) -> Result<Attachment, String> {
        if bytes.len() != ATTACHMENT_LEN {
            return Err(format!(
                "an rmw_zenoh attachment has {ATTACHMENT_LEN} bytes, this one {}",
                bytes.len()
            ));
        }
        if bytes[16] != 16 {
            return Err(format!(
                "the GID length byte is {}, rmw_zenoh writes 16",
                bytes[16]
            ));
        }
        let i64_at = |at: usize| {
            let mut b = [0u8; 8];
            b.copy_from_slice(&bytes[at..at + 8]);
            i64::from_le_bytes(b)
        };
        let mut source_gid = [0u8; 16];
        source_gid.copy_from_slice(&bytes[17..]);
        Ok(Attachment {
            sequence_number: i64_at(0),
            source_timestamp: i64_at(8),
            source_gid,
        })
    }
}
