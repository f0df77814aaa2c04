//! The wire envelope every link message carries on Zenoh: what it is (data or end of
//! stream) and which schema it uses, so a receiver can refuse a foreign publisher's
//! mismatched messages. Layout (little endian):
//! `magic u8 | kind u8 | schema version u32 | schema name len u16 | name | payload`.

const MAGIC: u8 = 0xD7;
const DATA: u8 = 0;
const EOS: u8 = 1;
const FIXED: usize = 1 + 1 + 4 + 2;

#[derive(Debug, PartialEq)]
pub enum Envelope<'a> {
    Data { schema: &'a str, version: u32, payload: &'a [u8] },
    EndOfStream,
}

/// Encode a data message, copying the payload once.
pub fn data(schema: &str, version: u32, payload: &[u8]) -> Vec<u8> {
    let mut buf = Vec::with_capacity(FIXED + schema.len() + payload.len());
    buf.push(MAGIC);
    buf.push(DATA);
    buf.extend_from_slice(&version.to_le_bytes());
    buf.extend_from_slice(&(schema.len() as u16).to_le_bytes());
    buf.extend_from_slice(schema.as_bytes());
    buf.extend_from_slice(payload);
    buf
}

pub fn end_of_stream() -> Vec<u8> {
    vec![MAGIC, EOS, 0, 0, 0, 0, 0, 0]
}

pub fn decode(bytes: &[u8]) -> Result<Envelope<'_>, String> {
    if bytes.len() < FIXED || bytes[0] != MAGIC {
        return Err(format!("not a runtime message ({} bytes without the envelope header)", bytes.len()));
    }
    match bytes[1] {
        EOS => Ok(Envelope::EndOfStream),
        DATA => {
            let version = u32::from_le_bytes(bytes[2..6].try_into().unwrap());
            let name_len = u16::from_le_bytes(bytes[6..8].try_into().unwrap()) as usize;
            let rest = &bytes[FIXED..];
            if rest.len() < name_len {
                return Err("truncated envelope".into());
            }
            let schema = std::str::from_utf8(&rest[..name_len]).map_err(|_| "schema name is not UTF-8".to_string())?;
            Ok(Envelope::Data { schema, version, payload: &rest[name_len..] })
        }
        k => Err(format!("unknown envelope kind {k}")),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn round_trip() {
        let bytes = data("PointCloud", 1, b"abc");
        assert_eq!(decode(&bytes).unwrap(), Envelope::Data { schema: "PointCloud", version: 1, payload: b"abc" });
        assert_eq!(decode(&end_of_stream()).unwrap(), Envelope::EndOfStream);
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
