//! The vector dataset's CSV format: one row per cluster, the [`KEY_COLUMNS`], then the
//! vector's values as `v0..v<width-1>`.

pub use runtime_sdk::dataset::quoted;
use std::fmt::Write as _;

pub const KEY_COLUMNS: [&str; 6] = [
    "scenario",
    "seq",
    "cluster_id",
    "object_id",
    "label",
    "purity",
];

/// The header line (without the newline) for vectors of `width` values.
pub fn header(width: usize) -> String {
    let mut s = KEY_COLUMNS.join(",");
    for i in 0..width {
        let _ = write!(s, ",v{i}");
    }
    s
}

/// One cluster of one frame.
#[derive(Clone, Debug, PartialEq)]
pub struct Row<'a> {
    pub scenario: &'a str,
    pub seq: u64,
    pub cluster_id: i32,
    pub object_id: i32,
    pub label: i32,
    pub purity: f32,
    pub values: &'a [f32],
}

/// The row as a line (without the newline). f32 by `Display`: the shortest text that
/// parses back to the same value (`1`, `0.25`), never in exponent notation.
pub fn line(row: &Row<'_>) -> String {
    let mut s = quoted(row.scenario);
    let _ = write!(
        s,
        ",{},{},{},{},{}",
        row.seq, row.cluster_id, row.object_id, row.label, row.purity
    );
    for v in row.values {
        let _ = write!(s, ",{v}");
    }
    s
}
