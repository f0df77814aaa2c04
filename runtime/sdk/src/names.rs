//! Lower-case names of the message enums, as sinks and viewers write them (CSV columns,
//! JSON, labels): `human`, `non-human`, `confirmed`, …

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
