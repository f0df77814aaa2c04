//! The node's logic without the runtime: joining detections with truth and summing each
//! frame's score per scenario.

use crate::report::Report;
use crate::score::{Counts, FrameScore, Scoring, range_xy, score_frame_seen};
use runtime_sdk::join::SeqPair;
use runtime_sdk::schemas::{Class, Detections, GroundTruth};
use std::collections::BTreeMap;

#[derive(Clone, Debug, PartialEq)]
pub struct Settings {
    pub class: Class,
    /// Metres: the largest XY distance between a detection and the object it finds.
    pub gate: f64,
    pub max_pending: usize,
    /// Azimuth limits in degrees; objects and detections outside are not scored.
    pub fov_deg: Option<[f64; 2]>,
    /// XY range limit in metres; beyond it, not scored.
    pub max_range: Option<f64>,
    /// Ascending XY range edges (m): one row per band `[e_i, e_i+1)` (the last closed).
    pub range_bands: Vec<f64>,
    /// `Unknown` truth objects are don't-care.
    pub dont_care: bool,
    /// Target objects with fewer labelled points are not scored (0 = off).
    pub min_points: u32,
}

impl Default for Settings {
    fn default() -> Self {
        Settings {
            class: Class::Human,
            gate: 0.5,
            max_pending: 1000,
            fov_deg: None,
            max_range: None,
            range_bands: Vec::new(),
            dont_care: false,
            min_points: 0,
        }
    }
}

impl Settings {
    pub fn scoring(&self) -> Scoring {
        Scoring {
            class: self.class,
            gate: self.gate,
            fov_deg: self.fov_deg,
            max_range: self.max_range,
            dont_care: self.dont_care,
            min_points: self.min_points,
        }
    }

    /// The band of a range: `[e_i, e_i+1)`, the last band closed; `None` outside.
    pub fn band_of(&self, range: f64) -> Option<usize> {
        let e = &self.range_bands;
        if e.len() < 2 || !(range >= e[0] && range <= e[e.len() - 1]) {
            return None;
        }
        Some(
            e.windows(2)
                .position(|w| range < w[1])
                .unwrap_or(e.len() - 2),
        )
    }
}

/// The per-scenario row name: the scenario as the truth names it, `(none)` when empty.
pub fn scenario_row(name: &str) -> String {
    if name.is_empty() {
        "(none)".into()
    } else {
        name.to_string()
    }
}

pub struct Evaluator {
    pub settings: Settings,
    join: SeqPair<Detections, GroundTruth>,
    per_scenario: BTreeMap<String, Counts>,
    /// One per range band (all scenarios): TP and FN by the object's range, FP (and
    /// don't-care, confusions) by the detection's.
    per_band: Vec<Counts>,
}

impl Evaluator {
    pub fn new(settings: Settings) -> Evaluator {
        let join = SeqPair::new(settings.max_pending);
        let per_band = vec![Counts::default(); settings.range_bands.len().saturating_sub(1)];
        Evaluator {
            settings,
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
            &self.settings.scoring(),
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
        let object_band = |j: usize| self.settings.band_of(range_xy(&t.objects[j].position));
        let detection_band = |i: usize| self.settings.band_of(range_xy(&d.detections[i].position));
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
            &self.settings,
            &self.per_scenario,
            &self.per_band,
            self.join.evicted,
            (detections + truths) as u64,
        )
    }
}
