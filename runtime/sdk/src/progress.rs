//! The terminal progress bar of a simulator source (feature `progress`): frames sent, the
//! scenario running as its message, and a line when the source finishes.

use indicatif::{ProgressBar, ProgressStyle};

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
