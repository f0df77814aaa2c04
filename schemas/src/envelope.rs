//! The wire envelope every link message carries on Zenoh: what it is (data or end of
//! stream) and which schema it uses, so a receiver can refuse a foreign publisher's
//! mismatched messages. Layout (little endian):
//! `magic u8 | kind u8 | sent ns u64 | schema version u32 | schema name len u16 | name | payload`.
//! `sent ns` is the publisher's wall clock (ns since the Unix epoch) when the message left
//! the node: receivers use it for link latency (across hosts only as good as their clocks).

const MAGIC: u8 = 0xD7;
const DATA: u8 = 0;
const EOS: u8 = 1;
const FIXED: usize = 1 + 1 + 8 + 4 + 2;

#[derive(Debug, PartialEq)]
pub enum Envelope<'a> {
    Data {
        schema: &'a str,
        version: u32,
        sent_ns: u64,
        payload: &'a [u8],
    },
    EndOfStream,
}

/// Encode a data message, copying the payload once.
pub fn data(schema: &str, version: u32, payload: &[u8]) -> Vec<u8> {
    let mut buf = Vec::with_capacity(FIXED + schema.len() + payload.len());
    buf.push(MAGIC);
    buf.push(DATA);
    buf.extend_from_slice(&now_ns().to_le_bytes());
    buf.extend_from_slice(&version.to_le_bytes());
    buf.extend_from_slice(&(schema.len() as u16).to_le_bytes());
    buf.extend_from_slice(schema.as_bytes());
    buf.extend_from_slice(payload);
    buf
}

/// Length of a data message's encoding (envelope and payload).
pub fn data_len(schema: &str, payload_len: usize) -> usize {
    FIXED + schema.len() + payload_len
}

/// Encode a data message into `buf` (exactly [`data_len`] bytes, e.g. a shared-memory
/// buffer), copying the payload once. Same bytes as [`data`].
pub fn write_data(buf: &mut [u8], schema: &str, version: u32, payload: &[u8]) {
    data_head(buf, schema, version, payload.len());
    // Stamped before the copy, as `data` is: the copy is part of the hop.
    stamp_sent(buf);
    buf[data_len(schema, 0)..].copy_from_slice(payload);
}

/// Write a data message's envelope into the start of `buf` (exactly [`data_len`] bytes
/// for a `payload_len`-byte payload) and return the payload part, for a sender that
/// encodes the payload in place (zero-copy); the send-time bytes are left as they are
/// (a reused shared-memory buffer holds an old stamp) until [`stamp_sent`].
pub fn data_head<'a>(
    buf: &'a mut [u8],
    schema: &str,
    version: u32,
    payload_len: usize,
) -> &'a mut [u8] {
    assert_eq!(
        buf.len(),
        data_len(schema, payload_len),
        "envelope buffer size"
    );
    let (head, rest) = buf.split_at_mut(FIXED);
    head[0] = MAGIC;
    head[1] = DATA;
    head[10..14].copy_from_slice(&version.to_le_bytes());
    head[14..16].copy_from_slice(&(schema.len() as u16).to_le_bytes());
    let (name, body) = rest.split_at_mut(schema.len());
    name.copy_from_slice(schema.as_bytes());
    body
}

/// Set a data message's send time (the receiver's link latency starts there) to now.
pub fn stamp_sent(buf: &mut [u8]) {
    buf[2..10].copy_from_slice(&now_ns().to_le_bytes());
}

pub fn end_of_stream() -> Vec<u8> {
    let mut buf = vec![MAGIC, EOS];
    buf.resize(FIXED, 0);
    buf
}

/// Wall clock, ns since the Unix epoch.
pub fn now_ns() -> u64 {
    std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map_or(0, |d| d.as_nanos() as u64)
}

pub fn decode(bytes: &[u8]) -> Result<Envelope<'_>, String> {
    if bytes.len() < FIXED || bytes[0] != MAGIC {
        return Err(format!(
            "not a runtime message ({} bytes without the envelope header)",
            bytes.len()
        ));
    }
    match bytes[1] {
        EOS => Ok(Envelope::EndOfStream),
        DATA => {
            let sent_ns = u64::from_le_bytes(bytes[2..10].try_into().unwrap());
            let version = u32::from_le_bytes(bytes[10..14].try_into().unwrap());
            let name_len = u16::from_le_bytes(bytes[14..16].try_into().unwrap()) as usize;
            let rest = &bytes[FIXED..];
            if rest.len() < name_len {
                return Err("truncated envelope".into());
            }
            let schema = std::str::from_utf8(&rest[..name_len])
                .map_err(|_| "schema name is not UTF-8".to_string())?;
            Ok(Envelope::Data {
                schema,
                version,
                sent_ns,
                payload: &rest[name_len..],
            })
        }
        k => Err(format!("unknown envelope kind {k}")),
    }
}

/// A data message's schema, version and payload; `None` for an end of stream and for
/// bytes that are no envelope (what a receiver that only wants data skips).
pub fn decode_data(bytes: &[u8]) -> Option<(&str, u32, &[u8])> {
    match decode(bytes) {
        Ok(Envelope::Data {
            schema,
            version,
            payload,
            ..
        }) => Some((schema, version, payload)),
        _ => None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn round_trip() {
        let before = now_ns();
        let bytes = data("PointCloud", 1, b"abc");
        let Envelope::Data {
            schema,
            version,
            sent_ns,
            payload,
        } = decode(&bytes).unwrap()
        else {
            panic!()
        };
        assert_eq!((schema, version, payload), ("PointCloud", 1, &b"abc"[..]));
        assert!(sent_ns >= before && sent_ns <= now_ns());
        assert_eq!(decode(&end_of_stream()).unwrap(), Envelope::EndOfStream);
    }

    #[test]
    fn write_data_gives_the_bytes_of_data() {
        let payload: Vec<u8> = (0..5000u32).map(|i| (i * 7) as u8).collect();
        let vec = data("PointCloud", 3, &payload);
        let mut buf = vec![0u8; data_len("PointCloud", payload.len())];
        write_data(&mut buf, "PointCloud", 3, &payload);
        assert_eq!(buf.len(), vec.len());
        // Equal but for the send time (bytes 2..10).
        assert_eq!(buf[..2], vec[..2]);
        assert_eq!(buf[10..], vec[10..]);
        let Envelope::Data { sent_ns, .. } = decode(&buf).unwrap() else {
            panic!()
        };
        assert!(sent_ns > 0);
    }

    #[test]
    fn garbage_is_an_error() {
        assert!(decode(b"").is_err());
        assert!(decode(b"hello world").is_err());
        let mut bytes = data("PointCloud", 1, b"");
        bytes.truncate(10);
        assert!(decode(&bytes).is_err());
    }
}
