//! Message types shared by every node.
//!
//! Every message type implements [`Message`], which gives it a schema id and a version.
//! Both are part of each port declaration and of the wire envelope, so a mismatch is
//! caught when a graph is checked and, for foreign publishers, when a message arrives.
//! Bump a type's `VERSION` whenever its encoded layout changes.

mod codec;
pub mod envelope;
pub mod fuzzing;
mod messages;

pub use codec::{
    CodecError, MAX_MESSAGE_BYTES, decode, decode_prefix, encode, encode_into, encoded_len,
};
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
pub const ANY: SchemaId = SchemaId {
    name: "any",
    version: 0,
};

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

        /// The inverse of [`to_json_text`]: JSON text of the named schema → the typed message
        /// → its encoded payload. `f32` values written by `to_json_text` come back bit for
        /// bit (serde_json's `float_roundtrip` parses straight to the nearest `f32`).
        /// Fails when the schema is unknown, its version differs from ours, or the JSON does
        /// not hold a message of that schema (the error names the field).
        pub fn from_json_text(name: &str, version: u32, json: &str) -> Result<Vec<u8>, CodecError> {
            $(
                if name == <$ty as Message>::SCHEMA.name {
                    let ours = <$ty as Message>::SCHEMA.version;
                    if version != ours {
                        return Err(CodecError::Version { schema: name.to_string(), got: version, ours });
                    }
                    let msg: $ty = serde_json::from_str(json).map_err(|e| CodecError::Decode(e.to_string()))?;
                    return encode(&msg);
                }
            )*
            Err(CodecError::UnknownSchema(name.to_string()))
        }

        /// A JSON Schema (draft 2020-12) of the JSON that [`to_json_text`] writes for the named
        /// schema, titled with its name: every field with its JSON type, derived from the
        /// type's default value (so array items are described only for fixed-size arrays).
        /// For viewers such as Foxglove; `None` for an unknown schema.
        pub fn json_schema(name: &str) -> Option<serde_json::Value> {
            $(
                if name == <$ty as Message>::SCHEMA.name {
                    let value = serde_json::to_value(<$ty>::default()).ok()?;
                    let mut schema = json_schema_of(&value);
                    let id = <$ty as Message>::SCHEMA;
                    schema["$schema"] = "https://json-schema.org/draft/2020-12/schema".into();
                    schema["title"] = id.name.into();
                    schema["description"] = format!("{id} (runtime schema, shortest-form f32 numbers)").into();
                    return Some(schema);
                }
            )*
            None
        }

        /// The header of a payload of a registered schema, read from its first bytes only
        /// (every registered message starts with its header); the rest is not checked.
        pub fn peek_header(name: &str, payload: &[u8]) -> Result<Header, CodecError> {
            if find(name).is_none() {
                return Err(CodecError::UnknownSchema(name.to_string()));
            }
            decode_prefix(payload)
        }

        /// The header of a payload of the named schema (decodes the whole payload).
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

registry!(
    PointCloud,
    GroundTruth,
    ClusteredCloud,
    ClusterFeatures,
    Detections,
    Tracks,
    Metrics,
    ClusterVectors
);

/// [`to_json_text`], parsed.
pub fn to_json(name: &str, version: u32, payload: &[u8]) -> Result<serde_json::Value, CodecError> {
    serde_json::from_str(&to_json_text(name, version, payload)?)
        .map_err(|e| CodecError::Decode(e.to_string()))
}

/// The JSON Schema of one JSON value, by its shape.
fn json_schema_of(value: &serde_json::Value) -> serde_json::Value {
    use serde_json::{Value, json};
    match value {
        Value::Null => json!({}),
        Value::Bool(_) => json!({ "type": "boolean" }),
        Value::Number(n) if n.is_f64() => json!({ "type": "number" }),
        Value::Number(_) => json!({ "type": "integer" }),
        Value::String(_) => json!({ "type": "string" }),
        Value::Array(items) => match items.first() {
            Some(first) => {
                json!({ "type": "array", "items": json_schema_of(first), "minItems": items.len(), "maxItems": items.len() })
            }
            None => json!({ "type": "array" }),
        },
        Value::Object(fields) => {
            let properties: serde_json::Map<String, Value> = fields
                .iter()
                .map(|(k, v)| (k.clone(), json_schema_of(v)))
                .collect();
            let required: Vec<&String> = fields.keys().collect();
            json!({ "type": "object", "properties": properties, "required": required })
        }
    }
}

/// Look a schema up by name.
pub fn find(name: &str) -> Option<SchemaId> {
    ALL.iter().copied().find(|s| s.name == name)
}

#[cfg(test)]
mod tests;
