//! The node's logic without the runtime: joining detections with truth and summing each
//! frame's score per scenario.

use crate::config::DetectionEvalConfig;
use crate::report::Report;
use crate::score::{Counts, FrameScore, range_xy, score_frame_seen};
use runtime_sdk::join::SeqPair;
use runtime_sdk::schemas::{Detections, GroundTruth};
use std::collections::BTreeMap;

/// The per-scenario row name: the scenario as the truth names it, `(none)` when empty.
pub fn scenario_row(name: &str) -> String {
    if name.is_empty() {
        "(none)".into()
    } else {
        name.to_string()
    }
}

pub struct Evaluator {
    /// The node's config: the evaluator reads its scoring keys (label, print and report
    /// are the sink's).
    pub config: DetectionEvalConfig,
    join: SeqPair<Detections, GroundTruth>,
    per_scenario: BTreeMap<String, Counts>,
    /// One per range band (all scenarios): TP and FN by the object's range, FP (and
    /// don't-care, confusions) by the detection's.
    per_band: Vec<Counts>,
}

impl Evaluator {
    pub fn new(config: DetectionEvalConfig) -> Evaluator {
        let join = SeqPair::new(config.max_pending);
        let per_band = vec![Counts::default(); config.range_bands.len().saturating_sub(1)];
        Evaluator {
            config,
            join,
            per_scenario: BTreeMap::new(),
            per_band,
        }
    }

    /// The frame's score when this completed a pair.
    pub fn push_detections(&mut self, d: Detections) -> Option<FrameScore> {
        let (d, t) = self.join.push_a(d)?;
        Some(self.evaluate(&d, &t))
    }

    pub fn push_truth(&mut self, t: GroundTruth) -> Option<FrameScore> {
        let (d, t) = self.join.push_b(t)?;
        Some(self.evaluate(&d, &t))
    }

    fn evaluate(&mut self, d: &Detections, t: &GroundTruth) -> FrameScore {
        let score = score_frame_seen(
            &d.detections,
            &t.objects,
            &t.point_labels,
            &self.config.scoring(),
        );
        self.per_scenario
            .entry(scenario_row(&t.scenario))
            .or_default()
            .add(&score.counts);
        self.add_bands(d, t, &score);
        score
    }

    fn add_bands(&mut self, d: &Detections, t: &GroundTruth, score: &FrameScore) {
        if self.per_band.is_empty() {
            return;
        }
        for band in &mut self.per_band {
            band.frames += 1;
        }
        let object_band = |j: usize| self.config.band_of(range_xy(&t.objects[j].position));
        let detection_band = |i: usize| self.config.band_of(range_xy(&d.detections[i].position));
        let mut add = |band: Option<usize>, f: &dyn Fn(&mut Counts)| {
            if let Some(b) = band {
                f(&mut self.per_band[b]);
            }
        };
        for &(_, j, dist) in &score.matches {
            add(object_band(j), &|c| {
                c.tp += 1;
                c.truth += 1;
                c.detections += 1;
                c.sum_error_m += dist;
            });
        }
        for &j in &score.false_negatives {
            add(object_band(j), &|c| {
                c.fn_ += 1;
                c.truth += 1;
            });
        }
        for &i in &score.false_positives {
            add(detection_band(i), &|c| {
                c.fp += 1;
                c.detections += 1;
            });
        }
        for &i in &score.dont_care {
            add(detection_band(i), &|c| {
                c.dont_care += 1;
                c.detections += 1;
            });
        }
        for &(i, _) in &score.confusions {
            add(detection_band(i), &|c| c.confusions += 1);
        }
    }

    pub fn report(&self, label: &str) -> Report {
        let (detections, truths) = self.join.pending();
        Report::new(
            label,
            &self.config,
            &self.per_scenario,
            &self.per_band,
            self.join.evicted,
            (detections + truths) as u64,
        )
    }
}
