//! Bounding record size for the `csv` crate, which grows a record for as long as a line
//! goes on.

use super::MAX_LINE_BYTES;
use std::collections::VecDeque;
use std::io::{self, Read};

/// Passes input through, dropping every byte of a line past [`MAX_LINE_BYTES`] and
/// remembering which lines were cut, so that a record's size stays bounded.
pub(super) struct LineCap<R> {
    inner: R,
    line: u64,
    line_len: usize,
    cutting: bool,
    /// 1-based numbers of cut lines the reader has not looked at yet.
    cut: VecDeque<u64>,
}

impl<R> LineCap<R> {
    pub(super) fn new(inner: R) -> Self {
        LineCap { inner, line: 1, line_len: 0, cutting: false, cut: VecDeque::new() }
    }

    /// Whether the record starting on `line` was cut (forgets earlier lines).
    pub(super) fn was_cut(&mut self, line: u64) -> bool {
        while self.cut.front().is_some_and(|&l| l < line) {
            self.cut.pop_front();
        }
        self.cut.front() == Some(&line)
    }
}

impl<R: Read> Read for LineCap<R> {
    fn read(&mut self, buf: &mut [u8]) -> io::Result<usize> {
        loop {
            let n = self.inner.read(buf)?;
            if n == 0 {
                return Ok(0);
            }
            let mut kept = 0;
            for i in 0..n {
                let byte = buf[i];
                if byte == b'\n' {
                    self.line += 1;
                    self.line_len = 0;
                    self.cutting = false;
                } else if self.line_len < MAX_LINE_BYTES {
                    self.line_len += 1;
                } else {
                    if !self.cutting {
                        self.cutting = true;
                        self.cut.push_back(self.line);
                    }
                    continue;
                }
                buf[kept] = byte;
                kept += 1;
            }
            // A read that was all dropped bytes must not look like end of input.
            if kept > 0 {
                return Ok(kept);
            }
        }
    }
}
