//! The four kinds without the runtime: what one cloud turns into, and the run's tally
//! for the finish summary. Non-finite points are dropped (filters: not in `cloud`,
//! label −1; clusterers: kept in place with label −1) and counted, never an error.

use crate::background::{Background, BackgroundParams, Frame};
use crate::euclidean::{ClusterParams, Clusters, euclidean_clusters};
use crate::points::Finite;
use crate::ransac::{RansacParams, fit_ground};
use crate::region_growing::{RegionParams, region_growing};
use runtime_sdk::prelude::*;
use std::time::{Duration, Instant};

/// What a cloud turns into at once.
#[derive(Clone, Debug, PartialEq)]
pub enum Processed {
    /// Filters: the kept points, and all input points labelled 0 kept / −1 removed.
    Filtered {
        cloud: PointCloud,
        labels: ClusteredCloud,
    },
    /// Clusterers: all input points with their cluster labels.
    Clustered(ClusteredCloud),
}

impl Processed {
    /// Per input point: is it in the output cloud (what the truth is aligned to).
    pub fn kept(&self) -> Vec<bool> {
        match self {
            Processed::Filtered { labels, .. } => labels.labels.iter().map(|&l| l == 0).collect(),
            Processed::Clustered(clusters) => vec![true; clusters.points.len()],
        }
    }
}

pub trait Stage {
    fn process(&mut self, cloud: PointCloud) -> Result<Processed, NodeError>;
    /// The finish paragraph.
    fn summary(&self) -> String;
}

/// Split a cloud by `keep` per finite point.
fn filtered(cloud: PointCloud, finite: &Finite, keep: &[bool]) -> Processed {
    let kept = finite.to_input(keep, false);
    let points = cloud
        .points
        .iter()
        .zip(&kept)
        .filter(|(_, k)| **k)
        .map(|(p, _)| *p)
        .collect();
    let labels: Vec<i32> = kept.iter().map(|&k| if k { 0 } else { -1 }).collect();
    let n_clusters = u32::from(kept.contains(&true));
    let header = cloud.header;
    Processed::Filtered {
        cloud: PointCloud {
            header: header.clone(),
            points,
        },
        labels: ClusteredCloud {
            header,
            points: cloud.points,
            labels,
            n_clusters,
            eps: 0.0,
        },
    }
}

fn clustered(cloud: PointCloud, finite: &Finite, clusters: &Clusters, eps: f32) -> Processed {
    let labels = finite.to_input(&clusters.labels, -1);
    Processed::Clustered(ClusteredCloud {
        header: cloud.header,
        points: cloud.points,
        labels,
        n_clusters: clusters.n_clusters as u32,
        eps,
    })
}

/// kiddo's trees index points as u32.
fn check_len(finite: &Finite, seq: u64) -> Result<(), NodeError> {
    if finite.xyz.len() > u32::MAX as usize {
        return Err(NodeError::new(format!(
            "cloud seq {seq}: {} points, at most {} supported",
            finite.xyz.len(),
            u32::MAX
        )));
    }
    Ok(())
}

#[derive(Default)]
struct Tally {
    frames: u64,
    points: u64,
    non_finite: u64,
    time: Duration,
}

impl Tally {
    fn add(&mut self, finite: &Finite, started: Instant) {
        self.frames += 1;
        self.points += finite.n_input as u64;
        self.non_finite += finite.dropped() as u64;
        self.time += started.elapsed();
    }

    /// One frame of a stage: `work` on the cloud and its finite points, timed and counted
    /// (a frame `work` refuses is not counted).
    fn frame(
        &mut self,
        cloud: PointCloud,
        work: impl FnOnce(PointCloud, &Finite) -> Result<Processed, NodeError>,
    ) -> Result<Processed, NodeError> {
        let started = Instant::now();
        let finite = Finite::of(&cloud.points);
        let processed = work(cloud, &finite)?;
        self.add(&finite, started);
        Ok(processed)
    }

    fn line(&self) -> String {
        let ms = if self.frames > 0 {
            self.time.as_secs_f64() * 1e3 / self.frames as f64
        } else {
            0.0
        };
        format!(
            "{} frames, {} points ({} non-finite dropped), {ms:.2} ms per frame",
            self.frames, self.points, self.non_finite
        )
    }
}

pub struct GroundStage {
    params: RansacParams,
    tally: Tally,
    inlier_share_sum: f64,
    no_plane: u64,
}

impl GroundStage {
    pub fn new(params: RansacParams) -> Self {
        GroundStage {
            params,
            tally: Tally::default(),
            inlier_share_sum: 0.0,
            no_plane: 0,
        }
    }
}

impl Stage for GroundStage {
    fn process(&mut self, cloud: PointCloud) -> Result<Processed, NodeError> {
        self.tally.frame(cloud, |cloud, finite| {
            let fit = fit_ground(&finite.xyz, &self.params);
            self.no_plane += fit.plane.is_none() as u64;
            if !finite.xyz.is_empty() {
                self.inlier_share_sum += fit.n_ground as f64 / finite.xyz.len() as f64;
            }
            let keep: Vec<bool> = fit.is_ground.iter().map(|g| !g).collect();
            Ok(filtered(cloud, finite, &keep))
        })
    }

    fn summary(&self) -> String {
        let mean = if self.tally.frames > 0 {
            100.0 * self.inlier_share_sum / self.tally.frames as f64
        } else {
            0.0
        };
        format!(
            "ground-ransac: {}; mean ground (inlier) share {mean:.1} %, {} frames without a plane",
            self.tally.line(),
            self.no_plane
        )
    }
}

pub struct BackgroundStage {
    model: Background,
    pass_while_learning: bool,
    tally: Tally,
    removed: u64,
}

impl BackgroundStage {
    pub fn new(params: BackgroundParams, pass_while_learning: bool) -> Self {
        BackgroundStage {
            model: Background::new(params),
            pass_while_learning,
            tally: Tally::default(),
            removed: 0,
        }
    }
}

impl Stage for BackgroundStage {
    fn process(&mut self, cloud: PointCloud) -> Result<Processed, NodeError> {
        self.tally.frame(cloud, |cloud, finite| {
            let keep = match self.model.frame(&finite.xyz) {
                Frame::Learning => vec![self.pass_while_learning; finite.xyz.len()],
                Frame::Judged(is_background) => {
                    self.removed += is_background.iter().filter(|b| **b).count() as u64;
                    is_background.iter().map(|b| !b).collect()
                }
            };
            Ok(filtered(cloud, finite, &keep))
        })
    }

    fn summary(&self) -> String {
        format!(
            "background-subtract: {}; {} background cells, {} points removed as background after learning{}",
            self.tally.line(),
            self.model.background_cells(),
            self.removed,
            if self.model.is_learning() {
                " (still learning at the end)"
            } else {
                ""
            }
        )
    }
}

/// A clustering of finite points, parameters bound.
type Algorithm = Box<dyn Fn(&[[f32; 3]]) -> Clusters + Send>;

/// Euclidean clustering and region growing differ only in the algorithm.
pub struct ClusterStage {
    kind: &'static str,
    eps: f32,
    algorithm: Algorithm,
    tally: Tally,
    clusters: u64,
}

impl ClusterStage {
    pub fn euclidean(params: ClusterParams) -> Self {
        let eps = params.tolerance;
        Self::with(
            "euclidean-cluster",
            eps,
            Box::new(move |xyz| euclidean_clusters(xyz, &params)),
        )
    }

    pub fn region_growing(params: RegionParams) -> Self {
        // No distance threshold: region growing is bounded by k, not eps.
        Self::with(
            "region-growing",
            0.0,
            Box::new(move |xyz| region_growing(xyz, &params)),
        )
    }

    fn with(kind: &'static str, eps: f32, algorithm: Algorithm) -> Self {
        ClusterStage {
            kind,
            eps,
            algorithm,
            tally: Tally::default(),
            clusters: 0,
        }
    }
}

impl Stage for ClusterStage {
    fn process(&mut self, cloud: PointCloud) -> Result<Processed, NodeError> {
        self.tally.frame(cloud, |cloud, finite| {
            check_len(finite, cloud.header.seq)?;
            let clusters = (self.algorithm)(&finite.xyz);
            self.clusters += clusters.n_clusters as u64;
            Ok(clustered(cloud, finite, &clusters, self.eps))
        })
    }

    fn summary(&self) -> String {
        let mean = if self.tally.frames > 0 {
            self.clusters as f64 / self.tally.frames as f64
        } else {
            0.0
        };
        format!(
            "{}: {}; {mean:.1} clusters per frame",
            self.kind,
            self.tally.line()
        )
    }
}
