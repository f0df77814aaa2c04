//! Hand-made frames with counts worked out by hand, the config's errors, the report:
//! the shared frame builders; the tests in the submodules.

mod abi;
mod config;
mod evaluator;
mod masks;
mod scoring;

use crate::config::{CONFIG_DOCS, DetectionEvalConfig};
use crate::evaluator::Evaluator;
use crate::score::{Scoring, score_frame, score_frame_seen, score_frame_with};
use runtime_sdk::evaluator::EvalReport;
use runtime_sdk::prelude::*;

fn det(class: Class, x: f32, y: f32) -> Detection {
    Detection {
        class,
        position: [x, y, 1.0],
        ..Default::default()
    }
}

fn obj(id: u32, class: Class, x: f32, y: f32) -> TruthObject {
    TruthObject {
        id,
        class,
        position: [x, y, 0.9],
        ..Default::default()
    }
}

fn detections(seq: u64, list: Vec<Detection>) -> Detections {
    Detections {
        header: Header {
            seq,
            ..Default::default()
        },
        detections: list,
    }
}

fn truth(seq: u64, scenario: &str, objects: Vec<TruthObject>) -> GroundTruth {
    GroundTruth {
        header: Header {
            seq,
            ..Default::default()
        },
        scenario: scenario.into(),
        objects,
        point_labels: vec![],
    }
}

use Class::{Human, NonHuman};
