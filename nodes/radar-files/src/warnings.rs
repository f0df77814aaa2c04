//! Bounded warnings, shared by the readers and the recorder, and their per-reason
//! counter ([`Tally`], the SDK's).
//!
//! A broken multi-GB file can have a bad line every few bytes: only the first
//! [`WARNING_LIMIT`] warnings are kept and printed, the rest are only counted.

pub use runtime_sdk::tally::Tally;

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
}
