//! `tracks-truth`: the tracks of a recording without positions, as `GroundTruth`, so that
//! `feature-dataset` can label its clusters by them. RadHAR holds one person and no
//! truth: on it, the person's confirmed track says which clusters are the person (the
//! ones the classifier called Noise included) and which are the room's clutter.

use runtime_sdk::prelude::*;
use runtime_sdk::schemas::{Class, TrackState, TruthObject};
use serde::{Deserialize, Serialize};

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct TracksTruthConfig {
    /// The `scenario` of every message (names the rows of a dataset or an evaluator).
    pub scenario: String,
    /// Tracks of these classes become objects.
    pub classes: Vec<Class>,
}

impl Default for TracksTruthConfig {
    fn default() -> Self {
        TracksTruthConfig {
            scenario: "tracks".into(),
            classes: vec![Class::Human],
        }
    }
}

impl TracksTruthConfig {
    pub fn check(&self) -> Result<(), NodeError> {
        if self.classes.is_empty() {
            return Err(NodeError::new(
                "config.classes: empty; name the classes whose tracks are objects, e.g. `classes: [Human]`",
            ));
        }
        Ok(())
    }
}

/// One frame's tracks as truth: each established (confirmed or coasting) track of a
/// chosen class is an object at its filtered position. Coasting ones count: those are the
/// frames where the classifier called the person Noise (the tracker's `take_noise`).
/// `None` when no track qualifies: nothing then says whether the person was there, and
/// labelling every cluster of the frame noise would call the person noise.
pub fn truth_of(tracks: &Tracks, config: &TracksTruthConfig) -> Option<GroundTruth> {
    let objects: Vec<TruthObject> = tracks
        .tracks
        .iter()
        .filter(|t| t.state != TrackState::Tentative && config.classes.contains(&t.class))
        .map(|t| TruthObject {
            id: t.id,
            class: t.class,
            position: t.position,
            velocity: t.velocity,
            extent: [0.0; 3],
        })
        .collect();
    (!objects.is_empty()).then(|| GroundTruth {
        header: tracks.header.clone(),
        scenario: config.scenario.clone(),
        objects,
        point_labels: Vec::new(),
    })
}

pub struct TracksTruth {
    config: TracksTruthConfig,
}

impl Node for TracksTruth {
    node_spec!(config: TracksTruthConfig, kind: "tracks-truth",
        description: "tracks → GroundTruth (confirmed and coasting tracks of the chosen classes as objects; frames without one are not sent), to label a recording without positions by its tracks",
        inputs: [Port::of::<Tracks>("tracks")], outputs: [Port::of::<GroundTruth>("truth")],
        docs: [
            ("scenario", "the scenario name of every message (default \"tracks\")"),
            ("classes", "tracks of these classes become objects (default [Human]; not empty)"),
        ], validate: check);
    fn new(config: TracksTruthConfig) -> Result<Self, NodeError> {
        config.check()?;
        Ok(TracksTruth { config })
    }
    fn on_input(&mut self, input: Input<'_>, out: &mut Output<'_>) -> Result<(), NodeError> {
        match truth_of(&input.decode()?, &self.config) {
            Some(truth) => out.send("truth", &truth),
            None => Ok(()),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use runtime_sdk::schemas::{Header, Track};

    fn track(id: u32, class: Class, state: TrackState) -> Track {
        Track {
            id,
            class,
            state,
            position: [id as f32, 2.0, 1.0],
            ..Default::default()
        }
    }

    #[test]
    fn confirmed_tracks_of_the_classes_become_objects_with_the_header() {
        let tracks = Tracks {
            header: Header {
                seq: 7,
                stamp_ns: 700,
                frame_id: "radar".into(),
            },
            tracks: vec![
                track(1, Class::Human, TrackState::Confirmed),
                track(2, Class::Human, TrackState::Coasting),
                track(3, Class::Drone, TrackState::Confirmed),
                track(4, Class::Human, TrackState::Tentative),
            ],
        };
        let t = truth_of(&tracks, &TracksTruthConfig::default()).expect("two Human tracks");
        assert_eq!(t.header, tracks.header);
        assert_eq!(t.scenario, "tracks");
        let ids: Vec<u32> = t.objects.iter().map(|o| o.id).collect();
        assert_eq!(
            ids,
            [1, 2],
            "confirmed and coasting, not tentative or Drone"
        );
        assert_eq!(t.objects[0].position, [1.0, 2.0, 1.0]);
        assert!(t.point_labels.is_empty());
        let both = TracksTruthConfig {
            classes: vec![Class::Human, Class::Drone],
            ..Default::default()
        };
        assert_eq!(truth_of(&tracks, &both).unwrap().objects.len(), 3);
    }

    #[test]
    fn a_frame_without_an_established_track_gives_no_truth() {
        let tracks = Tracks {
            header: Header::default(),
            tracks: vec![
                track(4, Class::Human, TrackState::Tentative),
                track(5, Class::Noise, TrackState::Confirmed),
            ],
        };
        assert_eq!(truth_of(&tracks, &TracksTruthConfig::default()), None);
    }

    #[test]
    fn bad_config_is_named() {
        let err = TracksTruthConfig {
            classes: vec![],
            ..Default::default()
        }
        .check()
        .unwrap_err();
        assert!(err.to_string().contains("config.classes"), "{err}");
        let err = runtime_sdk::testing::parse_error::<TracksTruthConfig>(r#"{"clases": []}"#);
        assert!(err.contains("unknown field `clases`"), "{err}");
    }
}
