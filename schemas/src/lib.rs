//! Message types shared by every node.
//!
//! Every message type implements [`Message`], which gives it a schema id and a version.
//! Both are part of each port declaration and of the wire envelope, so a mismatch is
//! caught when a graph is checked and, for foreign publishers, when a message arrives.
//! Bump a type's `VERSION` whenever its encoded layout changes.

mod codec;
mod messages;

pub use codec::{CodecError, decode, encode};
pub use messages::*;

use serde::{Serialize, de::DeserializeOwned};

/// A schema's identity: a dotted name and a layout version.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct SchemaId {
    pub name: &'static str,
    pub version: u32,
}

impl std::fmt::Display for SchemaId {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}@v{}", self.name, self.version)
    }
}

/// A type that travels on a link.
pub trait Message: Serialize + DeserializeOwned + 'static {
    const SCHEMA: SchemaId;
    fn header(&self) -> &Header;
}

/// The schema name an input port uses to accept any message (generic sinks, taps).
pub const ANY: SchemaId = SchemaId { name: "any", version: 0 };

macro_rules! registry {
    ($($ty:ty),* $(,)?) => {
        /// Every schema this crate defines.
        pub const ALL: &[SchemaId] = &[$(<$ty as Message>::SCHEMA),*];

        /// Decode a payload of the named schema into JSON text, for taps, logs and viewers.
        /// `f32` fields are written in their shortest form (`0.1`, not `0.10000000149011612`).
        /// Fails when the schema is unknown or its version differs from ours.
        pub fn to_json_text(name: &str, version: u32, payload: &[u8]) -> Result<String, CodecError> {
            $(
                if name == <$ty as Message>::SCHEMA.name {
                    let ours = <$ty as Message>::SCHEMA.version;
                    if version != ours {
                        return Err(CodecError::Version { schema: name.to_string(), got: version, ours });
                    }
                    let msg: $ty = decode(payload)?;
                    return serde_json::to_string(&msg).map_err(|e| CodecError::Decode(e.to_string()));
                }
            )*
            Err(CodecError::UnknownSchema(name.to_string()))
        }

        /// The header of a payload of the named schema.
        pub fn header_of(name: &str, payload: &[u8]) -> Result<Header, CodecError> {
            $(
                if name == <$ty as Message>::SCHEMA.name {
                    let msg: $ty = decode(payload)?;
                    return Ok(msg.header().clone());
                }
            )*
            Err(CodecError::UnknownSchema(name.to_string()))
        }
    };
}

registry!(PointCloud, GroundTruth, ClusteredCloud, ClusterFeatures, Detections, Tracks, Metrics);

/// [`to_json_text`], parsed.
pub fn to_json(name: &str, version: u32, payload: &[u8]) -> Result<serde_json::Value, CodecError> {
    serde_json::from_str(&to_json_text(name, version, payload)?).map_err(|e| CodecError::Decode(e.to_string()))
}

/// Look a schema up by name.
pub fn find(name: &str) -> Option<SchemaId> {
    ALL.iter().copied().find(|s| s.name == name)
}

#[cfg(test)]
mod tests;
