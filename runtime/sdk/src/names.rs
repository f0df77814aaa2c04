//! Lower-case names of the message enums, as sinks and viewers write them (CSV columns,
//! JSON, labels): `human`, `non-human`, `confirmed`, …; and the scenario type evaluators
//! group their rows by.

use schemas::{Class, TrackState};

pub fn class_name(class: Class) -> &'static str {
    match class {
        Class::Unknown => "unknown",
        Class::Noise => "noise",
        Class::Human => "human",
        Class::Drone => "drone",
        Class::NonHuman => "non-human",
    }
}

pub fn state_name(state: TrackState) -> &'static str {
    match state {
        TrackState::Tentative => "tentative",
        TrackState::Confirmed => "confirmed",
        TrackState::Coasting => "coasting",
    }
}

/// Scenario type: the scenario name up to its first `-` (`human-w1-circle-slow` → `human`,
/// `multi-03` → `multi`); an empty name → `(none)`. Every evaluator groups by this rule.
pub fn scenario_type(name: &str) -> String {
    let t = name.split('-').next().unwrap_or("");
    if t.is_empty() {
        "(none)".into()
    } else {
        t.to_string()
    }
}
