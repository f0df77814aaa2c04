//! The terminal progress bar of a simulator source (feature `progress`): frames sent, the
//! scenario running as its message, and a line when the source finishes.

use crate::{NodeError, Output, Poll};
use indicatif::{ProgressBar, ProgressStyle};
use schemas::{GroundTruth, PointCloud};

pub struct FrameProgress {
    bar: ProgressBar,
    kind: &'static str,
}

impl FrameProgress {
    /// A bar over `total` frames, labelled with the node kind; `None` unless `show`.
    pub fn new(show: bool, kind: &'static str, total: u64) -> Option<FrameProgress> {
        show.then(|| {
            let bar = ProgressBar::new(total);
            let style = ProgressStyle::with_template(&format!(
                "{kind} {{bar:40}} {{pos}}/{{len}} frames, {{per_sec}}, eta {{eta}} ({{msg}})"
            ));
            if let Ok(style) = style {
                bar.set_style(style);
            }
            FrameProgress { bar, kind }
        })
    }

    /// A line above the bar.
    pub fn println(&self, line: String) {
        self.bar.println(line);
    }

    /// One frame sent; `starts` names the scenario when the frame is its first.
    pub fn frame(&self, starts: Option<String>) {
        self.bar.inc(1);
        if let Some(scenario) = starts {
            self.bar.set_message(scenario);
        }
    }

    /// Clears the bar and logs `kind: N frames of M scenario(s)`.
    pub fn finish(self, frames: u64, scenarios: usize) {
        self.bar.finish_and_clear();
        crate::tracing::info!("{}: {frames} frames of {scenarios} scenario(s)", self.kind);
    }
}

/// A simulator source's frame count and bar: what every simulator does per frame (send
/// `cloud` and `truth`, count it, name a new scenario on the bar) and at the end.
pub struct FrameSource {
    /// The seq of the next frame: the frames sent so far.
    pub seq: u64,
    progress: Option<FrameProgress>,
}

impl FrameSource {
    /// From seq 0, with a bar over `total` frames when `show`.
    pub fn new(show: bool, kind: &'static str, total: u64) -> FrameSource {
        FrameSource {
            seq: 0,
            progress: FrameProgress::new(show, kind, total),
        }
    }

    /// The bar, when shown (for lines above it).
    pub fn bar(&self) -> Option<&FrameProgress> {
        self.progress.as_ref()
    }

    /// Sends frame `seq` and counts it; `starts_scenario`: the frame is its scenario's
    /// first, so the bar names the scenario.
    pub fn send(
        &mut self,
        out: &mut Output<'_>,
        cloud: &PointCloud,
        truth: &GroundTruth,
        starts_scenario: bool,
    ) -> Result<Poll, NodeError> {
        out.send("cloud", cloud)?;
        out.send("truth", truth)?;
        self.seq += 1;
        if let Some(bar) = &self.progress {
            bar.frame(starts_scenario.then(|| truth.scenario.clone()));
        }
        Ok(Poll::Ready)
    }

    /// End of stream: clears the bar and logs the frames sent of `scenarios`.
    pub fn finish(&mut self, scenarios: usize) -> Result<(), NodeError> {
        if let Some(bar) = self.progress.take() {
            bar.finish(self.seq, scenarios);
        }
        Ok(())
    }
}
