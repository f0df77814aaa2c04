//! Checks on labelled clouds that several nodes share.

use crate::NodeError;
use schemas::ClusteredCloud;

/// A cluster label per point, else an error naming the seq, `what` the cloud is (e.g.
/// "clusters message", "`ground`") and both counts: pairing them up would attribute
/// points to the wrong clusters.
pub fn check_labels(cloud: &ClusteredCloud, what: &str) -> Result<(), NodeError> {
    if cloud.labels.len() == cloud.points.len() {
        Ok(())
    } else {
        Err(NodeError::new(format!(
            "seq {}: {what} has {} labels for {} points",
            cloud.header.seq,
            cloud.labels.len(),
            cloud.points.len()
        )))
    }
}
