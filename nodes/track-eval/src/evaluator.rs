//! The node's logic without the runtime: joining tracks with truth by seq, cutting the
//! stream into sequences (one per scenario run), scoring each frame and summing the
//! figures per scenario type.

use crate::TrackEvalConfig;
use crate::clear_mot::{ClearMot, ClearMotCounts};
use crate::frame::Frame;
use crate::gospa::{self, Gospa, GospaSums};
use crate::idf1::{IdAccumulator, IdCounts};
use crate::report::Report;
use runtime_sdk::join::SeqPair;
use runtime_sdk::schemas::{GroundTruth, Tracks};
use std::collections::BTreeMap;

pub use runtime_sdk::names::scenario_type;

/// Everything measured over some frames; adds up across sequences.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Totals {
    pub sequences: u64,
    pub frames: u64,
    pub clear: ClearMotCounts,
    pub ids: IdCounts,
    pub gospa: GospaSums,
}

runtime_sdk::add_up!(Totals {
    sequences,
    frames,
    clear,
    ids,
    gospa,
});

/// One contiguous run of frames of one scenario. Track and truth ids are only compared
/// within it: a scenario's object 1 is not the next scenario's object 1.
struct Sequence {
    scenario: String,
    last_seq: u64,
    frames: u64,
    clear: ClearMot,
    ids: IdAccumulator,
    gospa: GospaSums,
}

impl Sequence {
    fn totals(&self) -> Totals {
        Totals {
            sequences: 1,
            frames: self.frames,
            clear: self.clear.counts(),
            ids: self.ids.counts(),
            gospa: self.gospa.clone(),
        }
    }
}

/// What one evaluated frame gave.
#[derive(Clone, Debug, PartialEq)]
pub struct FrameResult {
    pub seq: u64,
    /// Whether this frame started a new sequence.
    pub new_sequence: bool,
    /// CLEAR-MOT's (truth index, track index) pairs.
    pub matches: Vec<(usize, usize)>,
    pub gospa: Gospa,
}

pub struct Evaluator {
    /// The node's config: the evaluator reads its scoring keys (label, print and report
    /// are the sink's).
    pub config: TrackEvalConfig,
    /// Tracks and truths waiting for their partner of the same seq.
    pending: SeqPair<Tracks, GroundTruth>,
    current: Option<Sequence>,
    /// Finished sequences, summed per scenario type.
    closed: BTreeMap<String, Totals>,
    pub skipped_duplicate_ids: u64,
}

impl Evaluator {
    pub fn new(config: TrackEvalConfig) -> Evaluator {
        Evaluator {
            pending: SeqPair::new(config.max_pending),
            config,
            current: None,
            closed: BTreeMap::new(),
            skipped_duplicate_ids: 0,
        }
    }

    /// Returns the frame's result if it completed a pair and was evaluated.
    pub fn push_tracks(&mut self, t: Tracks) -> Option<FrameResult> {
        let (t, truth) = self.pending.push_a(t)?;
        self.evaluate(&t, &truth)
    }

    pub fn push_truth(&mut self, truth: GroundTruth) -> Option<FrameResult> {
        let (t, truth) = self.pending.push_b(truth)?;
        self.evaluate(&t, &truth)
    }

    /// Messages still waiting for their partner.
    pub fn pending(&self) -> usize {
        self.pending.waiting()
    }

    /// Messages pushed out of a full buffer, or replaced by a later one of the same seq.
    pub fn evicted(&self) -> u64 {
        self.pending.evicted
    }

    /// Frames are scored in the order they are joined, which is seq order as long as each
    /// input arrives in seq order (however the two interleave). A frame of another scenario
    /// than the previous one, or with a lower seq (a replay), starts a new sequence.
    fn evaluate(&mut self, tracks: &Tracks, truth: &GroundTruth) -> Option<FrameResult> {
        let seq = truth.header.seq;
        let frame = Frame::from_messages(truth, tracks, self.config.class);
        if let Some((what, id)) = frame.duplicate_id() {
            if self.skipped_duplicate_ids == 0 {
                runtime_sdk::tracing::warn!(
                    "track-eval: seq {seq}: {what} id {id} occurs twice; frame skipped (further ones are only counted)"
                );
            }
            self.skipped_duplicate_ids += 1;
            return None;
        }
        let new_sequence = self
            .current
            .as_ref()
            .is_none_or(|s| s.scenario != truth.scenario || seq < s.last_seq);
        if new_sequence {
            self.close_sequence();
            let gate = self.config.gate;
            self.current = Some(Sequence {
                scenario: truth.scenario.clone(),
                last_seq: seq,
                frames: 0,
                clear: ClearMot::new(gate),
                ids: IdAccumulator::new(gate),
                gospa: GospaSums::default(),
            });
        }
        let s = self.current.as_mut()?;
        s.last_seq = seq;
        s.frames += 1;
        let d = frame.distances(self.config.dims);
        let matches = s.clear.frame(&frame, &d);
        s.ids.frame(&frame, &d);
        let g = gospa::gospa(&d, self.config.gospa_c, self.config.gospa_p);
        s.gospa.push(&g);
        Some(FrameResult {
            seq,
            new_sequence,
            matches,
            gospa: g,
        })
    }

    fn close_sequence(&mut self) {
        if let Some(s) = self.current.take() {
            let row = self.row_of(&s.scenario);
            self.closed.entry(row).or_default().add(&s.totals());
        }
    }

    fn row_of(&self, scenario: &str) -> String {
        if self.config.rows_by_scenario() && !scenario.is_empty() {
            scenario.to_string()
        } else {
            scenario_type(scenario)
        }
    }

    /// Totals per scenario type (alphabetical), the running sequence included.
    pub fn totals(&self) -> BTreeMap<String, Totals> {
        let mut all = self.closed.clone();
        if let Some(s) = &self.current {
            all.entry(self.row_of(&s.scenario))
                .or_default()
                .add(&s.totals());
        }
        all
    }

    pub fn report(&self, label: &str) -> Report {
        Report::new(
            label,
            &self.config,
            &self.totals(),
            [
                self.skipped_duplicate_ids,
                self.evicted(),
                self.pending() as u64,
            ],
        )
    }
}

#[cfg(test)]
mod tests;
