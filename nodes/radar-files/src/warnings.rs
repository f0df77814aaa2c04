//! Bounded warnings and per-reason counters, shared by the readers and the recorder.
//!
//! A broken multi-GB file can have a bad line every few bytes: only the first
//! [`WARNING_LIMIT`] warnings are kept and printed, the rest are only counted.

use std::collections::BTreeMap;
use std::fmt;

/// Warnings printed (and kept) before the rest are only counted.
pub const WARNING_LIMIT: usize = 20;

#[derive(Debug, Default)]
pub struct Warnings {
    shown: Vec<String>,
    suppressed: u64,
    /// `Some(prefix)`: print each shown warning to stderr as `prefix: text`.
    echo: Option<String>,
}

impl Warnings {
    /// Collects warnings without printing them (tests, fuzzing).
    pub fn quiet() -> Warnings {
        Warnings::default()
    }

    /// Also print every shown warning to stderr, prefixed by `prefix` (the node kind),
    /// starting with those given before (a reader warns about its header as it opens).
    pub fn echo_to_stderr(&mut self, prefix: &str) {
        for text in &self.shown {
            runtime_sdk::tracing::warn!("{prefix}: {text}");
        }
        self.echo = Some(prefix.to_string());
    }

    pub fn warn(&mut self, text: String) {
        if self.shown.len() >= WARNING_LIMIT {
            self.suppressed += 1;
            return;
        }
        if let Some(prefix) = &self.echo {
            runtime_sdk::tracing::warn!("{prefix}: {text}");
        }
        self.shown.push(text);
    }

    /// The warnings that were shown (at most [`WARNING_LIMIT`]).
    pub fn shown(&self) -> &[String] {
        &self.shown
    }

    pub fn total(&self) -> u64 {
        self.shown.len() as u64 + self.suppressed
    }

    /// A line for the end-of-stream summary when some warnings were not shown.
    pub fn suppressed_note(&self) -> Option<String> {
        (self.suppressed > 0)
            .then(|| format!("{} more warnings not shown (only the first {WARNING_LIMIT} are)", self.suppressed))
    }
}

/// Counts per reason, printed as `3 invalid JSON, 1 too many points`.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Tally(BTreeMap<&'static str, u64>);

impl Tally {
    pub fn add(&mut self, reason: &'static str) {
        *self.0.entry(reason).or_insert(0) += 1;
    }

    pub fn total(&self) -> u64 {
        self.0.values().sum()
    }

    pub fn get(&self, reason: &str) -> u64 {
        self.0.get(reason).copied().unwrap_or(0)
    }
}

impl fmt::Display for Tally {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let parts: Vec<String> = self.0.iter().map(|(reason, n)| format!("{n} {reason}")).collect();
        f.write_str(&parts.join(", "))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn only_the_first_warnings_are_kept_the_rest_counted() {
        let mut w = Warnings::quiet();
        for i in 0..25 {
            w.warn(format!("w{i}"));
        }
        assert_eq!(w.shown().len(), WARNING_LIMIT);
        assert_eq!(w.total(), 25);
        assert!(w.suppressed_note().unwrap().starts_with("5 more warnings"));
    }

    #[test]
    fn tally_lists_reasons_with_counts() {
        let mut t = Tally::default();
        t.add("invalid JSON");
        t.add("invalid JSON");
        t.add("too many points");
        assert_eq!(t.to_string(), "2 invalid JSON, 1 too many points");
        assert_eq!(t.total(), 3);
    }
}
