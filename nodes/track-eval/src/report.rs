//! The end-of-stream report: rows per scenario type and `all`, as a table, as JSON and as
//! named figures.

use crate::TrackEvalConfig;
use crate::clear_mot::ClearMotCounts;
use crate::evaluator::Totals;
use runtime_sdk::evaluator::EvalReport;
use runtime_sdk::schemas::Metrics;
use serde::Serialize;
use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::ops::Deref;

/// One line of the table / JSON. Means and ratios are 0 when undefined (see README.md).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Row {
    pub scenario: String,
    pub sequences: u64,
    pub frames: u64,
    #[serde(flatten)]
    pub clear: ClearMotCounts,
    pub mostly_tracked_ratio: f64,
    pub mostly_lost_ratio: f64,
    pub mota: f64,
    pub motp_m: f64,
    pub mean_error_m: f64,
    pub rms_error_m: f64,
    pub idtp: u64,
    pub idfp: u64,
    pub idfn: u64,
    pub idp: f64,
    pub idr: f64,
    pub idf1: f64,
    /// Mean per-frame GOSPA, metres.
    pub gospa: f64,
    /// Mean per-frame parts of GOSPA^p (m² for p = 2); they add up to the mean of GOSPA^p.
    pub gospa_localisation: f64,
    pub gospa_missed: f64,
    pub gospa_false: f64,
}

impl Row {
    pub fn new(scenario: &str, t: &Totals) -> Row {
        let per_frame = |sum: f64| {
            if t.frames == 0 {
                0.0
            } else {
                sum / t.frames as f64
            }
        };
        let c = &t.clear;
        Row {
            scenario: scenario.to_string(),
            sequences: t.sequences,
            frames: t.frames,
            clear: c.clone(),
            mostly_tracked_ratio: c.mostly_tracked_ratio(),
            mostly_lost_ratio: c.mostly_lost_ratio(),
            mota: c.mota(),
            motp_m: c.motp(),
            mean_error_m: c.mean_error(),
            rms_error_m: c.rms_error(),
            idtp: t.ids.idtp,
            idfp: t.ids.idfp,
            idfn: t.ids.idfn,
            idp: t.ids.idp(),
            idr: t.ids.idr(),
            idf1: t.ids.idf1(),
            gospa: per_frame(t.gospa.total),
            gospa_localisation: per_frame(t.gospa.localisation),
            gospa_missed: per_frame(t.gospa.missed),
            gospa_false: per_frame(t.gospa.false_),
        }
    }
}

/// A row reads as one level of fields (`row.id_switches`), as in its JSON.
impl Deref for Row {
    type Target = ClearMotCounts;
    fn deref(&self) -> &ClearMotCounts {
        &self.clear
    }
}

#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Report {
    pub label: String,
    pub gate_m: f64,
    pub dims: usize,
    pub gospa_c: f64,
    pub gospa_p: f64,
    pub gospa_alpha: f64,
    /// Frames with a truth or track id twice (not evaluated).
    pub skipped_duplicate_ids: u64,
    /// Messages pushed out of a full join buffer, or replaced by a later one with the same seq.
    pub evicted: u64,
    /// Messages still waiting for their partner at end of stream.
    pub unmatched_at_end: u64,
    /// One row per scenario type (alphabetical), then `all`.
    pub rows: Vec<Row>,
}

impl Report {
    /// `counters` = [skipped_duplicate_ids, evicted, unmatched_at_end].
    pub fn new(
        label: &str,
        s: &TrackEvalConfig,
        totals: &BTreeMap<String, Totals>,
        counters: [u64; 3],
    ) -> Report {
        let mut all = Totals::default();
        let mut rows = Vec::new();
        for (kind, t) in totals {
            all.add(t);
            rows.push(Row::new(kind, t));
        }
        rows.push(Row::new("all", &all));
        Report {
            label: label.to_string(),
            gate_m: s.gate,
            dims: s.dims,
            gospa_c: s.gospa_c,
            gospa_p: s.gospa_p,
            gospa_alpha: 2.0,
            skipped_duplicate_ids: counters[0],
            evicted: counters[1],
            unmatched_at_end: counters[2],
            rows,
        }
    }
}

impl EvalReport for Report {
    fn table(&self) -> String {
        let mut s = format!("{}\n", self.label);
        let _ = writeln!(
            s,
            "{:<10} {:>7} {:>7} {:>7} {:>6} {:>5} {:>5} {:>9} {:>6} {:>6} {:>6} {:>6} {:>6} {:>6}",
            "scenario",
            "frames",
            "MOTA",
            "MOTP m",
            "IDF1",
            "IDSW",
            "frag",
            "MT/PT/ML",
            "err m",
            "rms m",
            "GOSPA",
            "loc²",
            "miss²",
            "false²"
        );
        for r in &self.rows {
            let mt = format!(
                "{}/{}/{}",
                r.mostly_tracked, r.partially_tracked, r.mostly_lost
            );
            let _ = writeln!(
                s,
                "{:<10} {:>7} {:>7.3} {:>7.3} {:>6.3} {:>5} {:>5} {:>9} {:>6.3} {:>6.3} {:>6.3} {:>6.3} {:>6.3} {:>6.3}",
                r.scenario,
                r.frames,
                r.mota,
                r.motp_m,
                r.idf1,
                r.id_switches,
                r.fragmentations,
                mt,
                r.mean_error_m,
                r.rms_error_m,
                r.gospa,
                r.gospa_localisation,
                r.gospa_missed,
                r.gospa_false
            );
        }
        let _ = writeln!(
            s,
            "gate {} m ({}-D); GOSPA c = {} m, p = {}, alpha = 2 (parts in units of GOSPA^p); skipped (duplicate ids): {}, evicted: {}, unmatched at end: {}",
            self.gate_m,
            self.dims,
            self.gospa_c,
            self.gospa_p,
            self.skipped_duplicate_ids,
            self.evicted,
            self.unmatched_at_end
        );
        s
    }

    /// The figures for `runtime compare` / `runtime sweep`: the `all` row as `<name>`, each
    /// scenario type's row as `<name>/<type>`, overall figures first.
    fn metrics(&self) -> Metrics {
        Metrics::from_rows(
            &self.label,
            self.rows.iter().map(|r| {
                (
                    r.scenario.as_str(),
                    [
                        ("mota", r.mota),
                        ("motp_m", r.motp_m),
                        ("idf1", r.idf1),
                        ("idp", r.idp),
                        ("idr", r.idr),
                        ("id_switches", r.id_switches as f64),
                        ("fragmentations", r.fragmentations as f64),
                        ("mostly_tracked", r.mostly_tracked as f64),
                        ("partially_tracked", r.partially_tracked as f64),
                        ("mostly_lost", r.mostly_lost as f64),
                        ("mostly_tracked_ratio", r.mostly_tracked_ratio),
                        ("mostly_lost_ratio", r.mostly_lost_ratio),
                        ("trajectories", r.trajectories as f64),
                        ("misses", r.misses as f64),
                        ("false_positives", r.false_positives as f64),
                        ("mean_error_m", r.mean_error_m),
                        ("rms_error_m", r.rms_error_m),
                        ("gospa", r.gospa),
                        ("gospa_localisation", r.gospa_localisation),
                        ("gospa_missed", r.gospa_missed),
                        ("gospa_false", r.gospa_false),
                        ("frames", r.frames as f64),
                    ],
                )
            }),
        )
    }
}
