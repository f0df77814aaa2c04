//! Reading a line of bounded size: a multi-GB file without newlines must not end up in
//! memory.

use std::io::{self, BufRead};

pub(crate) struct LineEnd {
    /// Length of the whole line without the newline; `buf` holds at most `limit` bytes.
    pub len: usize,
    pub newline: bool,
}

/// Reads one line into `buf` (newline excluded), keeping at most `limit` bytes of it and
/// skipping the rest. `None` at end of input.
pub(crate) fn read_bounded_line(
    input: &mut impl BufRead,
    buf: &mut Vec<u8>,
    limit: usize,
) -> io::Result<Option<LineEnd>> {
    buf.clear();
    let mut len = 0usize;
    let mut started = false;
    loop {
        let chunk = match input.fill_buf() {
            Ok(chunk) => chunk,
            Err(e) if e.kind() == io::ErrorKind::Interrupted => continue,
            Err(e) => return Err(e),
        };
        if chunk.is_empty() {
            return Ok(started.then_some(LineEnd { len, newline: false }));
        }
        started = true;
        let newline_at = chunk.iter().position(|&b| b == b'\n');
        let part = &chunk[..newline_at.unwrap_or(chunk.len())];
        let room = limit.saturating_sub(buf.len());
        buf.extend_from_slice(&part[..part.len().min(room)]);
        len = len.saturating_add(part.len());
        let used = part.len() + usize::from(newline_at.is_some());
        input.consume(used);
        if newline_at.is_some() {
            return Ok(Some(LineEnd { len, newline: true }));
        }
    }
}
