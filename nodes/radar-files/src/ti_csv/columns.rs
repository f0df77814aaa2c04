//! Finding our fields in the header row: by name or by index, and, for `timestamp:
//! auto`, the visualizer's time columns.

use super::TiCsvOptions;
use crate::config::{ColumnRef, SPLIT_NAMES, TimestampColumns, TimestampUnit};

/// Where a frame's time is read from.
#[derive(Clone, Debug, PartialEq)]
pub(super) enum StampColumns {
    None,
    One {
        index: usize,
        unit: TimestampUnit,
    },
    /// year, month, day, hour, minute, second.
    Split([usize; 6]),
}

/// Positions of our fields in a row.
pub(super) struct ColumnIndex {
    pub frame: usize,
    /// x, y, z, v, power.
    pub values: [usize; 5],
    pub stamps: StampColumns,
    /// How messages name each column: "column `X`", or "column 6" when it has no name.
    pub labels: Vec<String>,
    /// Fields a row has: the header's, or more when an index points at a column whose
    /// blank name was the header's last.
    pub fields: usize,
    /// Said once when the reader starts (a column taken for power by elimination).
    pub note: Option<String>,
}

impl ColumnIndex {
    /// How messages name the time source: "`Abs Time`", "the time in `y`, `m`, …".
    pub fn stamp_label(&self) -> String {
        match &self.stamps {
            StampColumns::None => "no timestamp column".into(),
            StampColumns::One { index, .. } => self.labels[*index].trim_start_matches("column ").into(),
            StampColumns::Split(indexes) => {
                let names: Vec<&str> = indexes.iter().map(|&i| self.labels[i].trim_start_matches("column ")).collect();
                format!("the time in {}", names.join(", "))
            }
        }
    }
}

fn normalize_header(name: &[u8]) -> String {
    let text = String::from_utf8_lossy(name);
    text.trim().trim_start_matches('\u{feff}').trim().trim_matches('"').trim().to_string()
}

pub(super) fn find_columns(
    name: &str,
    header: &csv::ByteRecord,
    options: &TiCsvOptions,
) -> Result<ColumnIndex, String> {
    let mut names: Vec<String> = header.iter().map(normalize_header).collect();
    let raw_count = names.len();
    // A delimiter at the end of the header row gives an empty last name: not a column,
    // unless an index points at it.
    while names.len() > 1 && names.last().is_some_and(String::is_empty) {
        names.pop();
    }
    let lower: Vec<String> = names.iter().map(|n| n.to_lowercase()).collect();
    let mut problems = Vec::new();
    // Some visualizer exports leave the intensity column's name blank: when the power
    // column is not found by name and exactly one column has no name, that one is it.
    let blank: Vec<usize> = (0..names.len()).filter(|&i| names[i].is_empty()).collect();
    let mut note = None;
    let power_by_elimination = match (&options.columns.power, &blank[..]) {
        (ColumnRef::Name(wanted), [i]) if !lower.contains(&wanted.trim().to_lowercase()) => {
            note = Some(format!(
                "{name}: no column `{}`; column {i} has no header name and is read as power (set `columns.power: {i}` to say so, or the right column)",
                wanted.trim()
            ));
            Some(*i)
        }
        _ => None,
    };
    let mut lookup = |key: String, column: &ColumnRef| -> usize {
        match column {
            ColumnRef::Index(i) if *i < raw_count => *i,
            ColumnRef::Index(i) => {
                problems.push((key, format!("index {i} is past the last column ({} in the header)", raw_count)));
                0
            }
            ColumnRef::Name(wanted) => {
                let wanted_lower = wanted.trim().to_lowercase();
                lower.iter().position(|n| *n == wanted_lower).unwrap_or_else(|| {
                    problems.push((key, format!("`{}` not found", wanted.trim())));
                    0
                })
            }
        }
    };
    let [frame, x, y, z, v, power] = options.columns.fields().map(|(key, c)| match power_by_elimination {
        Some(i) if key == "power" => i,
        _ => lookup(format!("columns.{key}"), c),
    });
    let stamps = match &options.columns.timestamp {
        TimestampColumns::None => StampColumns::None,
        TimestampColumns::Auto => auto_stamps(&lower),
        TimestampColumns::One(c) => {
            StampColumns::One { index: lookup("columns.timestamp".into(), c), unit: TimestampUnit::Auto }
        }
        TimestampColumns::Split(cs) => {
            let mut indexes = [0; 6];
            for (i, c) in cs.iter().enumerate() {
                indexes[i] = lookup(format!("columns.timestamp[{i}]"), c);
            }
            StampColumns::Split(indexes)
        }
    };
    if !problems.is_empty() {
        return Err(missing_message(name, &names, raw_count, &problems, options.delimiter));
    }
    // `Abs Time` is the visualizer's epoch seconds; other columns are ms unless told.
    let stamps = match stamps {
        StampColumns::One { index, .. } => {
            let unit = match options.timestamp_unit {
                TimestampUnit::Auto if lower.get(index).is_some_and(|n| n == "abs time") => TimestampUnit::S,
                TimestampUnit::Auto => TimestampUnit::Ms,
                unit => unit,
            };
            StampColumns::One { index, unit }
        }
        other => other,
    };
    let mut used = vec![frame, x, y, z, v, power];
    match &stamps {
        StampColumns::One { index, .. } => used.push(*index),
        StampColumns::Split(indexes) => used.extend(indexes),
        StampColumns::None => {}
    }
    let fields = used.iter().map(|i| i + 1).max().unwrap_or(0).max(names.len());
    names.resize(fields, String::new());
    let labels = names
        .iter()
        .enumerate()
        .map(|(i, n)| if n.is_empty() { format!("column {i}") } else { format!("column `{n}`") })
        .collect();
    Ok(ColumnIndex { frame, values: [x, y, z, v, power], stamps, labels, fields, note })
}

/// `Abs Time`, else six consecutive columns named as in [`SPLIT_NAMES`], else none.
fn auto_stamps(lower: &[String]) -> StampColumns {
    if let Some(index) = lower.iter().position(|n| n == "abs time") {
        return StampColumns::One { index, unit: TimestampUnit::Auto };
    }
    let split = lower.windows(6).position(|w| w.iter().zip(SPLIT_NAMES).all(|(n, names)| names.contains(&n.as_str())));
    match split {
        Some(start) => StampColumns::Split(std::array::from_fn(|i| start + i)),
        None => StampColumns::None,
    }
}

/// Header columns listed in an error, at most.
const MAX_LISTED: usize = 40;

fn missing_message(
    name: &str,
    names: &[String],
    raw_count: usize,
    problems: &[(String, String)],
    delimiter: u8,
) -> String {
    // A junk "header" can have thousands of long names: the message stays readable.
    let mut listed: Vec<String> = (0..raw_count.min(MAX_LISTED))
        .map(|i| match names.get(i).filter(|n| !n.is_empty()) {
            Some(n) if n.chars().count() > 40 => {
                format!("{i} `{}…`", n.chars().take(40).collect::<String>())
            }
            Some(n) => format!("{i} `{n}`"),
            None => format!("{i} (no name)"),
        })
        .collect();
    if raw_count > MAX_LISTED {
        listed.push(format!("… ({} more)", raw_count - MAX_LISTED));
    }
    let what: Vec<String> = problems.iter().map(|(key, problem)| format!("{key}: {problem}")).collect();
    let mut s = format!("{name}: {}; the header row has {}", what.join(", "), listed.join(", "));
    let blank: Vec<usize> =
        (0..raw_count).filter(|&i| names.get(i).is_none_or(String::is_empty)).take(MAX_LISTED).collect();
    let key = &problems[0].0;
    match blank[..] {
        [] if names.len() == 1 => {
            s += &format!(" (only one column: is the delimiter right? it is {:?})", delimiter as char);
        }
        [] => {}
        [i] => s += &format!("; column {i} has no header name: set `{key}: {i}`"),
        _ => {
            let list: Vec<String> = blank.iter().map(usize::to_string).collect();
            s += &format!(
                "; columns {} have no header name: set `{key}` to the index of the one that holds it",
                list.join(", ")
            );
        }
    }
    s + "; set config.columns to the names used or to 0-based indexes"
}
