//! The dataset's CSV format: one row per cluster, the columns of [`header`].

pub use runtime_sdk::dataset::quoted;
use runtime_sdk::schemas::{FeatureSet, N_FEATURES};
use std::fmt::Write as _;

/// The columns before the features, which follow in the feature set's order.
pub const KEY_COLUMNS: [&str; 7] = [
    "scenario",
    "seq",
    "stamp_ns",
    "cluster_id",
    "object_id",
    "label",
    "purity",
];

/// The header line (without the newline) of the paper's set.
pub fn header() -> String {
    header_of(FeatureSet::Paper)
}

/// The header line (without the newline). Built from the set's names so that the file
/// and the model input contract cannot drift apart: `train` reads the set from it.
pub fn header_of(set: FeatureSet) -> String {
    let mut columns: Vec<&str> = KEY_COLUMNS.to_vec();
    columns.extend(set.names());
    columns.join(",")
}

/// One cluster of one frame.
#[derive(Clone, Debug, PartialEq)]
pub struct Row<'a> {
    pub scenario: &'a str,
    pub seq: u64,
    pub stamp_ns: u64,
    pub cluster_id: i32,
    pub object_id: i32,
    pub label: i32,
    pub purity: f32,
    pub values: &'a [f32; N_FEATURES],
}

/// The row as a line (without the newline). f32 are written by `Display`, which is the
/// shortest text that parses back to the same f32 (`0.1`, not `0.100000001`), never in
/// exponent notation.
pub fn line(row: &Row<'_>) -> String {
    let mut s = quoted(row.scenario);
    let _ = write!(
        s,
        ",{},{},{},{},{},{}",
        row.seq, row.stamp_ns, row.cluster_id, row.object_id, row.label, row.purity
    );
    for v in row.values {
        let _ = write!(s, ",{v}");
    }
    s
}
