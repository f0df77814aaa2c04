//! The one place that knows how messages are encoded, so the encoding can be swapped.

use serde::{Serialize, de::DeserializeOwned};

/// Why a payload could not be encoded or decoded.
#[derive(Debug, Clone, PartialEq)]
pub enum CodecError {
    Encode(String),
    Decode(String),
    /// The payload decoded but bytes were left over: almost always a schema mismatch.
    Trailing {
        used: usize,
        len: usize,
    },
    UnknownSchema(String),
    Version {
        schema: String,
        got: u32,
        ours: u32,
    },
}

impl std::fmt::Display for CodecError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            CodecError::Encode(e) => write!(f, "cannot encode message: {e}"),
            CodecError::Decode(e) => write!(f, "cannot decode message: {e}"),
            CodecError::Trailing { used, len } => write!(
                f,
                "message decoded from {used} of its {len} bytes; the sender uses another schema"
            ),
            CodecError::UnknownSchema(s) => write!(f, "unknown schema `{s}`"),
            CodecError::Version { schema, got, ours } => {
                write!(
                    f,
                    "schema `{schema}` version {got} differs from this build's version {ours}"
                )
            }
        }
    }
}

impl std::error::Error for CodecError {}

/// Largest message a payload may claim to hold (bytes). Without a limit, a foreign
/// publisher's few bytes claiming a 2^40-byte string made bincode allocate it and abort the
/// process (found by the `wire` fuzz corpus). A 1M-point cloud is 20 MB.
pub const MAX_MESSAGE_BYTES: usize = 256 << 20;

type Config = bincode::config::Configuration<
    bincode::config::LittleEndian,
    bincode::config::Varint,
    bincode::config::Limit<MAX_MESSAGE_BYTES>,
>;

fn config() -> Config {
    bincode::config::standard().with_limit::<MAX_MESSAGE_BYTES>()
}

/// Encode a message to bytes.
pub fn encode<T: Serialize>(msg: &T) -> Result<Vec<u8>, CodecError> {
    let bytes = bincode::serde::encode_to_vec(msg, config())
        .map_err(|e| CodecError::Encode(e.to_string()))?;
    within_limit(bytes.len())?;
    Ok(bytes)
}

/// bincode's limit binds decoding only: a sender refuses here what no receiver would take.
fn within_limit(len: usize) -> Result<usize, CodecError> {
    if len > MAX_MESSAGE_BYTES {
        return Err(CodecError::Encode(format!(
            "the message is {len} bytes, more than the {MAX_MESSAGE_BYTES}-byte limit of a link message"
        )));
    }
    Ok(len)
}

/// The length of `msg`'s encoding, found by a counting pass that writes nothing: for a
/// sender that encodes into a buffer of exactly that size ([`encode_into`]), such as a
/// shared-memory one.
pub fn encoded_len<T: Serialize>(msg: &T) -> Result<usize, CodecError> {
    let mut count = bincode::enc::write::SizeWriter::default();
    bincode::serde::encode_into_writer(msg, &mut count, config())
        .map_err(|e| CodecError::Encode(e.to_string()))?;
    within_limit(count.bytes_written)
}

/// Encode `msg` into `buf`, which must be exactly [`encoded_len`] bytes: the same bytes as
/// [`encode`].
pub fn encode_into<T: Serialize>(msg: &T, buf: &mut [u8]) -> Result<(), CodecError> {
    let written = bincode::serde::encode_into_slice(msg, &mut *buf, config())
        .map_err(|e| CodecError::Encode(e.to_string()))?;
    if written != buf.len() {
        return Err(CodecError::Encode(format!(
            "the message took {written} bytes of a {}-byte buffer",
            buf.len()
        )));
    }
    Ok(())
}

/// Decode only the start of a payload as `T` (e.g. the [`Header`](crate::Header) every
/// registered message begins with), leaving the rest unread: cheap enough for every message.
pub fn decode_prefix<T: DeserializeOwned>(bytes: &[u8]) -> Result<T, CodecError> {
    bincode::serde::decode_from_slice(bytes, config())
        .map(|(msg, _)| msg)
        .map_err(|e| CodecError::Decode(e.to_string()))
}

/// Decode a message, refusing payloads with trailing bytes.
pub fn decode<T: DeserializeOwned>(bytes: &[u8]) -> Result<T, CodecError> {
    let (msg, used) = bincode::serde::decode_from_slice(bytes, config())
        .map_err(|e| CodecError::Decode(e.to_string()))?;
    if used != bytes.len() {
        return Err(CodecError::Trailing {
            used,
            len: bytes.len(),
        });
    }
    Ok(msg)
}
