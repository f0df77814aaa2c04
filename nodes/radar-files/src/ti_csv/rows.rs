//! One CSV row read: its fields' text, the frame number, the point (or the all-zero
//! placeholder) and the timestamp, each error naming the column.

use super::columns::StampColumns;
use super::{TiCsvReader, stamps};
use crate::config::TimestampUnit;
use runtime_sdk::schemas::Point;
use std::io::Read;

pub(super) struct Row {
    pub frame_no: u64,
    /// `None`: the all-zero "no objects" placeholder.
    pub point: Option<Point>,
    pub stamp_ns: Option<u64>,
}

impl<R: Read> TiCsvReader<R> {
    pub(super) fn parse_row(&self) -> Result<Row, (&'static str, String)> {
        let record = &self.record;
        let columns = &self.columns;
        let expected = columns.fields;
        // Tolerate trailing empty fields (a delimiter at the end of each row).
        let extra_empty = record.iter().skip(expected).all(|f| field_text(f).is_some_and(str::is_empty));
        if record.len() < expected || !extra_empty {
            return Err(("wrong field count", format!("row has {} fields, the header has {expected}", record.len())));
        }
        let text = |index: usize| -> Result<&str, (&'static str, String)> {
            field_text(record.get(index).unwrap_or_default())
                .ok_or_else(|| ("not UTF-8", format!("{} is not valid UTF-8", columns.labels[index])))
        };
        let frame_text = text(columns.frame)?;
        let frame_no = parse_frame_number(frame_text).ok_or_else(|| {
            let column = &columns.labels[columns.frame];
            ("bad frame number", format!("{column}: `{frame_text}` is not a frame number (a non-negative integer)"))
        })?;
        let mut values = [0f32; 5];
        for (value, &index) in values.iter_mut().zip(&columns.values) {
            let t = text(index)?;
            let column = &columns.labels[index];
            let number: f64 = t.parse().map_err(|_| ("not a number", format!("{column}: `{t}` is not a number")))?;
            *value = number as f32;
            if !value.is_finite() {
                return Err(("non-finite number", format!("{column}: `{t}` is not a finite f32 number")));
            }
        }
        let stamp_ns = match &columns.stamps {
            StampColumns::None => None,
            StampColumns::One { index, unit } => {
                let t = text(*index)?;
                let bad = || {
                    let column = &columns.labels[*index];
                    ("bad timestamp", format!("{column}: `{t}` is not a timestamp in {}", unit_words(*unit)))
                };
                Some(stamps::parse_stamp(t, unit.ns()).ok_or_else(bad)?)
            }
            StampColumns::Split(indexes) => {
                let mut fields = [""; 6];
                for (field, &index) in fields.iter_mut().zip(indexes) {
                    *field = text(index)?;
                }
                let bad = || {
                    let label = columns.stamp_label();
                    ("bad timestamp", format!("{label}: `{}` is not a date and time", fields.join(" ")))
                };
                Some(stamps::parse_date_time(fields).ok_or_else(bad)?)
            }
        };
        let [x, y, z, v, power] = values;
        let point = (values != [0.0; 5]).then_some(Point { x, y, z, v, power });
        Ok(Row { frame_no, point, stamp_ns })
    }
}

fn unit_words(unit: TimestampUnit) -> &'static str {
    match unit {
        TimestampUnit::S => "seconds",
        TimestampUnit::Ms | TimestampUnit::Auto => "milliseconds",
        TimestampUnit::Us => "microseconds",
        TimestampUnit::Ns => "nanoseconds",
    }
}

/// Field text without surrounding blanks or quotes; `None` if not UTF-8.
pub(super) fn field_text(field: &[u8]) -> Option<&str> {
    let text = std::str::from_utf8(field).ok()?;
    Some(text.trim().trim_matches('"').trim())
}

/// `12` or `12.0`; frame numbers are non-negative integers.
fn parse_frame_number(text: &str) -> Option<u64> {
    if let Ok(n) = text.parse::<u64>() {
        return Some(n);
    }
    let f: f64 = text.parse().ok()?;
    (f.is_finite() && f >= 0.0 && f.fract() == 0.0 && f < 2f64.powi(53)).then_some(f as u64)
}
