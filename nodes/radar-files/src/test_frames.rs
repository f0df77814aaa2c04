//! What the readers' tests share: reading a whole input, and the frames' seqs and sizes.

use runtime_sdk::schemas::PointCloud;

/// Every item `next` gives until its end (`Ok(None)`); an error fails the test.
pub(crate) fn read_to_end<T, E: std::fmt::Debug>(mut next: impl FnMut() -> Result<Option<T>, E>) -> Vec<T> {
    std::iter::from_fn(|| next().unwrap()).collect()
}

/// Each frame's (seq, number of points).
pub(crate) fn seqs_and_sizes(frames: &[PointCloud]) -> Vec<(u64, usize)> {
    frames.iter().map(|f| (f.header.seq, f.points.len())).collect()
}
