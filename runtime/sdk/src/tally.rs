//! Counts per reason, for what a reader skips: printed as `3 invalid JSON, 1 too many
//! points` (`none` when nothing was counted).

use std::collections::BTreeMap;
use std::fmt;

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
        if self.0.is_empty() {
            return f.write_str("none");
        }
        let parts: Vec<String> = self
            .0
            .iter()
            .map(|(reason, n)| format!("{n} {reason}"))
            .collect();
        f.write_str(&parts.join(", "))
    }
}

#[cfg(test)]
mod tests {
    use super::Tally;

    #[test]
    fn counts_per_reason_in_name_order() {
        let mut t = Tally::default();
        assert_eq!((t.total(), t.to_string()), (0, "none".to_string()));
        t.add("too many points");
        t.add("invalid JSON");
        t.add("invalid JSON");
        assert_eq!(
            (t.total(), t.get("invalid JSON"), t.get("other")),
            (3, 2, 0)
        );
        assert_eq!(t.to_string(), "2 invalid JSON, 1 too many points");
    }
}
