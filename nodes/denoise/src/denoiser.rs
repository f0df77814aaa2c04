//! The node's logic without the runtime: filter clouds as they come, join each with its
//! truth by `header.seq` (either may arrive first), and keep the run's tally.

use crate::align::{FrameMap, Tally, align};
use crate::config::DenoiseConfig;
use crate::pipeline::Pipeline;
use runtime_sdk::join::Pending;
use runtime_sdk::prelude::*;

pub struct Denoiser {
    pipeline: Pipeline,
    clouds: Pending<FrameMap>,
    truths: Pending<GroundTruth>,
    max_pending: usize,
    truths_seen: u64,
    tally: Tally,
}

/// What a cloud turns into at once.
#[derive(Clone, Debug, PartialEq)]
pub struct CloudOutputs {
    /// The kept points, header copied.
    pub cloud: PointCloud,
    /// Every input point in input order: 0 = kept, −1 = removed.
    pub labels: ClusteredCloud,
}

impl Denoiser {
    /// From a validated config.
    pub fn new(config: &DenoiseConfig) -> Self {
        Denoiser {
            pipeline: Pipeline::new(config),
            clouds: Pending::with_optional_partner(config.max_pending),
            truths: Pending::new(config.max_pending),
            max_pending: config.max_pending,
            truths_seen: 0,
            tally: Tally::default(),
        }
    }

    /// Filter one cloud and remember its mapping until its truth comes (see [`Self::join`]).
    pub fn on_cloud(&mut self, cloud: PointCloud) -> CloudOutputs {
        let filtered = self.pipeline.run(&cloud.points);
        let labels = filtered.labels();
        let n_clusters = u32::from(labels.contains(&0));
        let map = FrameMap {
            kept_as: filtered.kept_as,
            n_out: filtered.points.len(),
        };
        self.tally.add_frame(&map);
        self.clouds.insert(cloud.header.seq, map);
        let header = cloud.header;
        CloudOutputs {
            labels: ClusteredCloud {
                header: header.clone(),
                points: cloud.points,
                labels,
                n_clusters,
                eps: 0.0,
            },
            cloud: PointCloud {
                header,
                points: filtered.points,
            },
        }
    }

    /// Remember a truth; its aligned version if its cloud came already.
    pub fn on_truth(&mut self, truth: GroundTruth) -> Result<Option<GroundTruth>, NodeError> {
        self.truths_seen += 1;
        self.clouds.partner_seen();
        let seq = truth.header.seq;
        self.truths.insert(seq, truth);
        self.join(seq)
    }

    /// The aligned truth of frame `seq` once both its cloud and its truth are here (both
    /// are then forgotten, also when they do not match, which is an error).
    pub fn join(&mut self, seq: u64) -> Result<Option<GroundTruth>, NodeError> {
        if !(self.clouds.contains(seq) && self.truths.contains(seq)) {
            return Ok(None);
        }
        let (Some(map), Some(truth)) = (self.clouds.take(seq), self.truths.take(seq)) else {
            return Ok(None);
        };
        let aligned = align(&map, &truth).map_err(NodeError::new)?;
        self.tally.add_truth(&map, &truth.point_labels);
        Ok(Some(aligned))
    }

    pub fn tally(&self) -> &Tally {
        &self.tally
    }

    /// The finish paragraph; `None` when no truth was ever seen.
    pub fn summary(&self) -> Option<String> {
        if self.truths_seen == 0 {
            return None;
        }
        let t = &self.tally;
        let percent =
            |share: Option<f64>| share.map_or("n/a".to_string(), |s| format!("{:.1} %", 100.0 * s));
        let (noise_removed, object_kept) = t.shares();
        let out_share =
            percent((t.points_in > 0).then(|| t.points_out as f64 / t.points_in as f64));
        Some(format!(
            "denoise: {} frames, {} points in, {} out ({out_share}). By the truth of {} matched frames: {} of {} noise points \
             removed, {} of {} object points kept. Unmatched: {} clouds and {} truths evicted (max_pending {}), {} clouds and \
             {} truths still waiting at the end.",
            t.frames,
            t.points_in,
            t.points_out,
            t.truth_frames,
            percent(noise_removed),
            t.noise_points,
            percent(object_kept),
            t.object_points,
            self.clouds.evicted(),
            self.truths.evicted(),
            self.max_pending,
            self.clouds.len(),
            self.truths.len(),
        ))
    }
}
