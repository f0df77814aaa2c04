//! The end-of-stream report: one row per scenario and `all`, as a table, JSON and `Metrics`.

use crate::config::DetectionEvalConfig;
use crate::score::Counts;
use runtime_sdk::evaluator::EvalReport;
use runtime_sdk::schemas::Metrics;
use serde::Serialize;
use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::ops::Deref;

/// What a scenario row and a range band both give: the counts and the figures from them.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Scores {
    #[serde(flatten)]
    pub counts: Counts,
    pub precision: f64,
    pub recall: f64,
    pub f1: f64,
    pub mean_error_m: f64,
}

impl Scores {
    fn of(c: &Counts) -> Scores {
        Scores {
            counts: c.clone(),
            precision: c.precision(),
            recall: c.recall(),
            f1: c.f1(),
            mean_error_m: c.mean_error_m(),
        }
    }

    /// The table cells a scenario row and a range band share: `truth dets TP FP FN`, and
    /// `prec recall F1 err m`.
    fn cells(&self) -> (String, String) {
        let c = &self.counts;
        (
            format!(
                "{:>6} {:>6} {:>6} {:>6} {:>6}",
                c.truth, c.detections, c.tp, c.fp, c.fn_
            ),
            format!(
                "{:>6.3} {:>6.3} {:>6.3} {:>6.3}",
                self.precision, self.recall, self.f1, self.mean_error_m
            ),
        )
    }

    /// The figures for `Metrics`, in the order a comparison lists them. A scenario row
    /// passes its exact ratio and also gives confusions and frames; a range band has no
    /// exact ratio and gives neither (its frames are every scored frame).
    fn figures(&self, exact_ratio: Option<f64>) -> Vec<(&'static str, f64)> {
        let c = &self.counts;
        let row = exact_ratio.is_some();
        let mut f = vec![
            ("precision", self.precision),
            ("recall", self.recall),
            ("f1", self.f1),
            ("mean_error_m", self.mean_error_m),
        ];
        f.extend(exact_ratio.map(|e| ("exact_ratio", e)));
        f.extend([
            ("tp", c.tp as f64),
            ("fp", c.fp as f64),
            ("fn", c.fn_ as f64),
        ]);
        if row {
            f.push(("confusions", c.confusions as f64));
        }
        f.extend([
            ("truth", c.truth as f64),
            ("detections", c.detections as f64),
        ]);
        if row {
            f.push(("frames", c.frames as f64));
        }
        f
    }
}

#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Row {
    pub scenario: String,
    #[serde(flatten)]
    pub scores: Scores,
    pub exact_ratio: f64,
}

impl Row {
    fn new(scenario: &str, c: &Counts) -> Row {
        Row {
            scenario: scenario.to_string(),
            scores: Scores::of(c),
            exact_ratio: c.exact_ratio(),
        }
    }
}

/// A row reads as its scores (`row.precision`, `row.counts.tp`): one level of fields, as
/// in its JSON. So does a band.
impl Deref for Row {
    type Target = Scores;
    fn deref(&self) -> &Scores {
        &self.scores
    }
}

#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Report {
    pub label: String,
    /// The target class, as the config names it.
    pub class: String,
    pub gate_m: f64,
    /// Messages pushed out of a full join buffer, or replaced by a later one of the same seq.
    pub evicted: u64,
    /// Messages still waiting for their partner at end of stream (not evaluated).
    pub unmatched_at_end: u64,
    /// One row per scenario (alphabetical), then `all`.
    pub rows: Vec<Row>,
    /// Field of view (azimuth degrees), when set.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub fov_deg: Option<[f64; 2]>,
    /// XY range limit (m), when set.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub max_range_m: Option<f64>,
    /// Whether `Unknown` truth objects are don't-care (only written when they are).
    #[serde(skip_serializing_if = "std::ops::Not::not")]
    pub dont_care: bool,
    /// Target objects with fewer labelled points were not scored (only written when set).
    #[serde(skip_serializing_if = "crate::score::is_zero")]
    pub min_points: u32,
    /// One row per range band (all scenarios together), when `range_bands` is set.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub bands: Vec<BandRow>,
}

/// A range band's figures: TP and FN by the truth object's XY range, FP by the
/// detection's. `frames` is every scored frame; there is no exact ratio per band.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct BandRow {
    /// `"0-10"`: the band's edges in metres.
    pub band: String,
    pub min_m: f64,
    pub max_m: f64,
    #[serde(flatten)]
    pub scores: Scores,
}

impl BandRow {
    fn new(min_m: f64, max_m: f64, c: &Counts) -> BandRow {
        BandRow {
            band: format!("{min_m}-{max_m}"),
            min_m,
            max_m,
            scores: Scores::of(c),
        }
    }
}

impl Deref for BandRow {
    type Target = Scores;
    fn deref(&self) -> &Scores {
        &self.scores
    }
}

impl Report {
    pub fn new(
        label: &str,
        s: &DetectionEvalConfig,
        per_scenario: &BTreeMap<String, Counts>,
        per_band: &[Counts],
        evicted: u64,
        unmatched_at_end: u64,
    ) -> Report {
        let mut all = Counts::default();
        let mut rows = Vec::new();
        for (scenario, c) in per_scenario {
            all.add(c);
            rows.push(Row::new(scenario, c));
        }
        rows.push(Row::new("all", &all));
        Report {
            label: label.into(),
            class: format!("{:?}", s.class),
            gate_m: s.gate,
            evicted,
            unmatched_at_end,
            rows,
            fov_deg: s.fov_deg,
            max_range_m: s.max_range,
            dont_care: s.dont_care,
            min_points: s.min_points,
            bands: per_band
                .iter()
                .enumerate()
                .map(|(b, c)| BandRow::new(s.range_bands[b], s.range_bands[b + 1], c))
                .collect(),
        }
    }

    pub fn all(&self) -> &Row {
        self.rows.last().expect("the `all` row is always there")
    }

    fn scenario_metrics(&self) -> Metrics {
        Metrics::from_rows(
            &self.label,
            self.rows
                .iter()
                .map(|r| (r.scenario.as_str(), r.figures(Some(r.exact_ratio)))),
        )
    }
}

impl EvalReport for Report {
    fn table(&self) -> String {
        let mut mask = String::new();
        if let Some([lo, hi]) = self.fov_deg {
            let _ = write!(mask, ", field of view {lo}° to {hi}°");
        }
        if let Some(max) = self.max_range_m {
            let _ = write!(mask, ", max range {max} m");
        }
        if self.dont_care {
            mask.push_str(", Unknown objects are don't-care");
        }
        if self.min_points > 0 {
            let _ = write!(
                mask,
                ", objects with < {} points not scored",
                self.min_points
            );
        }
        let mut s = format!(
            "{} (class {}, gate {} m{mask})\n",
            self.label, self.class, self.gate_m
        );
        let width = self
            .rows
            .iter()
            .map(|r| r.scenario.len())
            .max()
            .unwrap_or(0)
            .max(8);
        let _ = writeln!(
            s,
            "{:<width$} {:>6} {:>6} {:>6} {:>6} {:>6} {:>6} {:>7} {:>6} {:>6} {:>6} {:>6} {:>6}",
            "scenario",
            "frames",
            "truth",
            "dets",
            "TP",
            "FP",
            "FN",
            "confuse",
            "prec",
            "recall",
            "F1",
            "err m",
            "exact"
        );
        for r in &self.rows {
            let (counts, scores) = r.cells();
            let _ = writeln!(
                s,
                "{:<width$} {:>6} {counts} {:>7} {scores} {:>6.3}",
                r.scenario, r.counts.frames, r.counts.confusions, r.exact_ratio
            );
        }
        let _ = writeln!(
            s,
            "confuse = false positives on an object of another class; exact = share of frames whose detections and objects pair one to one within the gate; non-finite detections: {}, evicted: {}, unmatched at end: {}",
            self.all().counts.non_finite,
            self.evicted,
            self.unmatched_at_end
        );
        let all = &self.all().counts;
        if self.dont_care || self.min_points > 0 {
            let _ = writeln!(
                s,
                "detections excused by a don't-care object: {}",
                all.dont_care
            );
        }
        if self.min_points > 0 {
            let _ = writeln!(
                s,
                "target objects with fewer than {} labelled points (not scored): {}; frames without point labels (scored in full): {}",
                self.min_points, all.sparse_truth, all.unlabelled_frames
            );
        }
        if self.fov_deg.is_some() || self.max_range_m.is_some() {
            let _ = writeln!(
                s,
                "outside the field of view / range (not scored): {} truth objects, {} detections",
                all.outside_truth, all.outside_detections
            );
        }
        if !self.bands.is_empty() {
            let _ = writeln!(
                s,
                "{:<12} {:>6} {:>6} {:>6} {:>6} {:>6} {:>6} {:>6} {:>6} {:>6}",
                "range m", "truth", "dets", "TP", "FP", "FN", "prec", "recall", "F1", "err m"
            );
            for b in &self.bands {
                let (counts, scores) = b.cells();
                let _ = writeln!(s, "{:<12} {counts} {scores}", b.band);
            }
            let _ = writeln!(
                s,
                "range bands: TP and FN by the truth object's XY range, FP by the detection's"
            );
        }
        s
    }

    /// `all` as `<name>`, each scenario as `<name>/<scenario>`, overall figures first;
    /// then each range band as `<name>/range:<min>-<max>`.
    fn metrics(&self) -> Metrics {
        let mut m = self.scenario_metrics();
        let bands: Vec<(String, &BandRow)> = self
            .bands
            .iter()
            .map(|b| (format!("range:{}", b.band), b))
            .collect();
        let band_metrics = Metrics::from_rows(
            &self.label,
            bands
                .iter()
                .map(|(name, b)| (name.as_str(), b.figures(None))),
        );
        m.values.extend(band_metrics.values);
        m
    }
}
