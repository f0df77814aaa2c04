//! CDR as ROS 2 writes it (OMG DDS-XTypes "XCDR1" plain CDR, what Fast DDS and Cyclone
//! DDS put on the wire for ROS 2 types): a 4-byte encapsulation header, then the fields in
//! declaration order, each primitive aligned to its own size (at most 8) counted from the
//! first byte *after* the header. Strings are a uint32 length that counts a terminating
//! NUL, the bytes and the NUL; sequences are a uint32 element count and the elements;
//! fixed arrays are the elements only.

use std::fmt;

/// Encapsulation header of little-endian plain CDR (`CDR_LE`), options 0.
pub const CDR_LE: [u8; 4] = [0x00, 0x01, 0x00, 0x00];
const HEADER_LEN: usize = 4;

/// Why bytes are not the CDR message they should be, and where.
#[derive(Clone, Debug, PartialEq)]
pub struct CdrError {
    /// Offset in the message (the encapsulation header included).
    pub offset: usize,
    pub what: String,
}

impl fmt::Display for CdrError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{} (at byte {})", self.what, self.offset)
    }
}

impl std::error::Error for CdrError {}

/// Builds one little-endian CDR message.
pub struct Writer {
    buf: Vec<u8>,
}

impl Default for Writer {
    fn default() -> Self {
        Writer::new()
    }
}

/// CDR aligns each number to its own size (from the start of the body, after the
/// encapsulation header) and writes it little-endian.
macro_rules! write_aligned {
    ($($t:ident),*) => {$(
        pub fn $t(&mut self, v: $t) {
            self.align(std::mem::size_of::<$t>());
            self.buf.extend_from_slice(&v.to_le_bytes());
        }
    )*};
}

impl Writer {
    pub fn new() -> Writer {
        Writer {
            buf: CDR_LE.to_vec(),
        }
    }

    pub fn finish(self) -> Vec<u8> {
        self.buf
    }

    fn align(&mut self, n: usize) {
        while !(self.buf.len() - HEADER_LEN).is_multiple_of(n) {
            self.buf.push(0);
        }
    }

    pub fn u8(&mut self, v: u8) {
        self.buf.push(v);
    }
    pub fn bool(&mut self, v: bool) {
        self.buf.push(u8::from(v));
    }
    write_aligned!(u32, i32, f32, f64);
    /// A sequence's element count. Our messages never reach 2³² elements (the wire
    /// envelope is limited far below that), so the cast cannot truncate.
    pub fn len(&mut self, n: usize) {
        self.u32(n as u32);
    }
    pub fn string(&mut self, s: &str) {
        self.len(s.len() + 1);
        self.buf.extend_from_slice(s.as_bytes());
        self.buf.push(0);
    }
    /// `uint8[]`
    pub fn bytes(&mut self, b: &[u8]) {
        self.len(b.len());
        self.buf.extend_from_slice(b);
    }
}

/// Reads one CDR message, little- or big-endian (its header says which), naming the
/// field that does not fit when the bytes run out.
pub struct Reader<'a> {
    data: &'a [u8],
    pos: usize,
    little: bool,
}

impl<'a> Reader<'a> {
    pub fn new(data: &'a [u8]) -> Result<Reader<'a>, CdrError> {
        if data.len() < HEADER_LEN {
            return Err(CdrError {
                offset: 0,
                what: format!(
                    "{} bytes: too short for the 4-byte CDR encapsulation header",
                    data.len()
                ),
            });
        }
        let little = match [data[0], data[1]] {
            [0x00, 0x01] => true,
            [0x00, 0x00] => false,
            [a, b] => {
                return Err(CdrError {
                    offset: 0,
                    what: format!(
                        "encapsulation {a:02x} {b:02x} is not plain CDR (00 01 little-endian or 00 00 big-endian); XCDR2 and parameter lists are not read"
                    ),
                });
            }
        };
        Ok(Reader {
            data,
            pos: HEADER_LEN,
            little,
        })
    }

    pub fn offset(&self) -> usize {
        self.pos
    }

    pub fn error(&self, what: impl Into<String>) -> CdrError {
        CdrError {
            offset: self.pos,
            what: what.into(),
        }
    }

    fn take<const N: usize>(&mut self, field: &str, ty: &str) -> Result<[u8; N], CdrError> {
        let align = N.min(8);
        let mut at = self.pos;
        while !(at - HEADER_LEN).is_multiple_of(align) {
            at += 1;
        }
        let end = at + N;
        if end > self.data.len() {
            return Err(self.error(format!(
                "truncated: `{field}` ({ty}) needs bytes {at}..{end}, the message has {}",
                self.data.len()
            )));
        }
        self.pos = end;
        Ok(self.data[at..end].try_into().expect("N bytes"))
    }

    pub fn u8(&mut self, field: &str) -> Result<u8, CdrError> {
        Ok(self.take::<1>(field, "uint8")?[0])
    }
    pub fn bool(&mut self, field: &str) -> Result<bool, CdrError> {
        match self.take::<1>(field, "bool")?[0] {
            0 => Ok(false),
            1 => Ok(true),
            b => {
                self.pos -= 1;
                Err(self.error(format!("`{field}` (bool) is {b}, not 0 or 1")))
            }
        }
    }
    pub fn u32(&mut self, field: &str) -> Result<u32, CdrError> {
        let b = self.take::<4>(field, "uint32")?;
        Ok(if self.little {
            u32::from_le_bytes(b)
        } else {
            u32::from_be_bytes(b)
        })
    }
    pub fn i32(&mut self, field: &str) -> Result<i32, CdrError> {
        Ok(self.u32(field)? as i32)
    }

    /// A sequence's element count, refused when even `min_size`-byte elements could not
    /// fit in what is left (a corrupt count must not become a huge allocation).
    pub fn len(&mut self, field: &str, min_size: usize) -> Result<usize, CdrError> {
        let n = self.u32(field)? as usize;
        let left = self.data.len() - self.pos;
        if n.saturating_mul(min_size.max(1)) > left {
            return Err(self.error(format!(
                "truncated: `{field}` claims {n} elements, only {left} bytes are left"
            )));
        }
        Ok(n)
    }

    pub fn string(&mut self, field: &str) -> Result<String, CdrError> {
        let n = self.len(field, 1)?;
        if n == 0 {
            return Err(self.error(format!(
                "`{field}` (string) has length 0: a CDR string counts its terminating NUL"
            )));
        }
        let bytes = &self.data[self.pos..self.pos + n];
        if bytes[n - 1] != 0 {
            return Err(self.error(format!("`{field}` (string) does not end with a NUL")));
        }
        let s = std::str::from_utf8(&bytes[..n - 1])
            .map_err(|e| self.error(format!("`{field}` (string) is not UTF-8: {e}")))?;
        self.pos += n;
        Ok(s.to_string())
    }

    /// `uint8[]`
    pub fn bytes(&mut self, field: &str) -> Result<&'a [u8], CdrError> {
        let n = self.len(field, 1)?;
        let b = &self.data[self.pos..self.pos + n];
        self.pos += n;
        Ok(b)
    }
}
