//! Truth alignment: a frame's `GroundTruth` rewritten to describe the denoised cloud,
//! and the running tally of what the filter removed, judged by that truth.

use runtime_sdk::schemas::GroundTruth;

/// What a frame's filtering did, kept until its truth arrives.
#[derive(Clone, Debug, PartialEq)]
pub struct FrameMap {
    /// Per input point: the output point it was kept as, `None` if removed.
    pub kept_as: Vec<Option<usize>>,
    pub n_out: usize,
}

/// Truth labels < 0 (−1) are noise (clutter, ghosts, static reflectors); labels >= 0
/// are object ids (radar-sim numbers its objects from 1).
fn is_object(label: i32) -> bool {
    label >= 0
}

/// Per output point, the majority truth label of the input points it was kept as;
/// ties go to the smaller label value (so noise, −1, wins a tie with an object).
fn majority_labels(map: &FrameMap, labels: &[i32]) -> Vec<i32> {
    let mut pairs: Vec<(usize, i32)> = map
        .kept_as
        .iter()
        .zip(labels)
        .filter_map(|(out, &l)| out.map(|o| (o, l)))
        .collect();
    pairs.sort_unstable();
    let mut result = vec![-1; map.n_out];
    let mut best: Option<(usize, i32, usize)> = None; // (output, label, votes)
    let mut run = 0;
    for (i, &(out, label)) in pairs.iter().enumerate() {
        run = if i > 0 && pairs[i - 1] == (out, label) {
            run + 1
        } else {
            1
        };
        // Strictly more votes: a later (larger) label never wins a tie.
        let better = match best {
            Some((o, _, votes)) if o == out => run > votes,
            _ => true,
        };
        if better {
            best = Some((out, label, run));
            if let Some(slot) = result.get_mut(out) {
                *slot = label;
            }
        }
    }
    result
}

/// The truth of the denoised cloud: `point_labels` per output point, all else copied.
/// Errors when the truth does not describe the cloud the map came from.
pub fn align(map: &FrameMap, truth: &GroundTruth) -> Result<GroundTruth, String> {
    if truth.point_labels.len() != map.kept_as.len() {
        return Err(format!(
            "truth for seq {} has {} point_labels but its cloud has {} points",
            truth.header.seq,
            truth.point_labels.len(),
            map.kept_as.len()
        ));
    }
    let point_labels = majority_labels(map, &truth.point_labels);
    Ok(GroundTruth {
        header: truth.header.clone(),
        scenario: truth.scenario.clone(),
        objects: truth.objects.clone(),
        point_labels,
    })
}

/// Counts over the whole run, for the finish summary.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Tally {
    pub frames: u64,
    pub points_in: u64,
    pub points_out: u64,
    pub truth_frames: u64,
    pub noise_points: u64,
    pub noise_removed: u64,
    pub object_points: u64,
    pub object_kept: u64,
}

impl Tally {
    pub fn add_frame(&mut self, map: &FrameMap) {
        self.frames += 1;
        self.points_in += map.kept_as.len() as u64;
        self.points_out += map.n_out as u64;
    }

    /// A matched frame (labels already checked to be as many as the map's points).
    pub fn add_truth(&mut self, map: &FrameMap, labels: &[i32]) {
        self.truth_frames += 1;
        for (kept, &label) in map.kept_as.iter().zip(labels) {
            if is_object(label) {
                self.object_points += 1;
                self.object_kept += kept.is_some() as u64;
            } else {
                self.noise_points += 1;
                self.noise_removed += kept.is_none() as u64;
            }
        }
    }

    /// Share of noise points removed and of object points kept (None when there were none).
    pub fn shares(&self) -> (Option<f64>, Option<f64>) {
        let share = |part: u64, whole: u64| (whole > 0).then(|| part as f64 / whole as f64);
        (
            share(self.noise_removed, self.noise_points),
            share(self.object_kept, self.object_points),
        )
    }
}
