//! Kinect skeleton CSVs as truth for a radar recording (the MARS data set's
//! `*_kinect_data_test.csv`): one row per radar frame, in the radar file's frame order;
//! one column per joint and axis, named `<Joint>_X`, `<Joint>_Y`, `<Joint>_Z` (MARS writes
//! all X columns, then all Y, then all Z). The person's position is the mean of the chosen
//! joints (default: the torso — SpineBase, SpineMid, SpineShoulder), in the radar's axes.
//!
//! Bad rows (wrong field count, a value that is not a finite number) are warned about with
//! `file:line` and counted; the frame gets no object (not a wrong one).

use crate::warnings::{Tally, Warnings};
use std::io::{self, BufRead};

/// The torso: where a radar sees most of a person, and steady while arms and legs swing.
pub const TORSO: [&str; 3] = ["SpineBase", "SpineMid", "SpineShoulder"];

pub struct KinectReader<R: BufRead> {
    input: R,
    name: String,
    /// Per chosen joint: the column of its X, Y and Z.
    columns: Vec<[usize; 3]>,
    fields: usize,
    line_no: u64,
    line: String,
    pub rows_read: u64,
    pub skipped: Tally,
    pub warnings: Warnings,
}

impl<R: BufRead> KinectReader<R> {
    /// Reads the header; errors name the file and the joints that are missing.
    pub fn new(mut input: R, name: impl Into<String>, joints: &[String]) -> Result<Self, String> {
        let name = name.into();
        let mut header = String::new();
        input.read_line(&mut header).map_err(|e| format!("{name}: cannot read the header row: {e}"))?;
        let names: Vec<String> =
            header.trim_start_matches('\u{feff}').trim_end().split(',').map(|s| s.trim().to_lowercase()).collect();
        if names.len() < 3 {
            return Err(format!(
                "{name}: the header row has {} columns; expected <Joint>_X, _Y, _Z columns",
                names.len()
            ));
        }
        let mut columns = Vec::new();
        let mut missing = Vec::new();
        for joint in joints {
            let find = |axis: &str| names.iter().position(|n| *n == format!("{}_{axis}", joint.to_lowercase()));
            match (find("x"), find("y"), find("z")) {
                (Some(x), Some(y), Some(z)) => columns.push([x, y, z]),
                _ => missing.push(joint.as_str()),
            }
        }
        if !missing.is_empty() || columns.is_empty() {
            let have: Vec<&str> = names.iter().filter_map(|n| n.strip_suffix("_x")).collect();
            return Err(format!(
                "{name}: no columns {}_X/_Y/_Z for joint(s) {}; the file has joints {}",
                missing.first().copied().unwrap_or("?"),
                missing.join(", "),
                have.join(", ")
            ));
        }
        Ok(KinectReader {
            input,
            name,
            columns,
            fields: names.len(),
            line_no: 1,
            line: String::new(),
            rows_read: 0,
            skipped: Tally::default(),
            warnings: Warnings::quiet(),
        })
    }

    /// The next row: `Some(Some(position))`, `Some(None)` for a bad row (warned), `None` at
    /// end of file.
    pub fn next_row(&mut self) -> io::Result<Option<Option<[f32; 3]>>> {
        Ok(self.next_joints()?.map(|row| row.map(|joints| mean(&joints))))
    }

    /// The next row's chosen joints, each on its own and as read (f64), in the order they
    /// were asked for: `Some(None)` for a bad row (warned), `None` at end of file.
    pub fn next_joints(&mut self) -> io::Result<Option<Option<Vec<[f64; 3]>>>> {
        loop {
            self.line.clear();
            if self.input.read_line(&mut self.line)? == 0 {
                return Ok(None);
            }
            self.line_no += 1;
            if self.line.trim().is_empty() {
                continue;
            }
            self.rows_read += 1;
            return Ok(Some(match self.parse() {
                Ok(p) => Some(p),
                Err((reason, message)) => {
                    self.skipped.add(reason);
                    self.warnings.warn(format!("{}:{}: {message}; that frame has no truth", self.name, self.line_no));
                    None
                }
            }));
        }
    }

    fn parse(&self) -> Result<Vec<[f64; 3]>, (&'static str, String)> {
        let fields: Vec<&str> = self.line.trim_end().split(',').collect();
        if fields.len() != self.fields {
            return Err((
                "wrong field count",
                format!("row has {} fields, the header has {}", fields.len(), self.fields),
            ));
        }
        let mut joints = Vec::with_capacity(self.columns.len());
        for cols in &self.columns {
            let mut joint = [0f64; 3];
            for (axis, &c) in cols.iter().enumerate() {
                let t = fields[c].trim();
                let v: f64 =
                    t.parse().map_err(|_| ("not a number", format!("field {} `{t}` is not a number", c + 1)))?;
                if !v.is_finite() || v.abs() > 1e4 {
                    return Err(("not a position", format!("field {} `{t}` is not a position in metres", c + 1)));
                }
                joint[axis] = v;
            }
            joints.push(joint);
        }
        Ok(joints)
    }

    pub fn summary(&self) -> String {
        let bad = self.skipped.total();
        let mut s = format!("{}: {} rows read, {bad} without truth", self.name, self.rows_read);
        if bad > 0 {
            s += &format!(" ({})", self.skipped);
        }
        s
    }
}

/// The joints' mean, rounded to f32 once.
fn mean(joints: &[[f64; 3]]) -> [f32; 3] {
    let mut sum = [0f64; 3];
    for j in joints {
        for (s, &v) in sum.iter_mut().zip(j) {
            *s += v;
        }
    }
    sum.map(|s| (s / joints.len().max(1) as f64) as f32)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn reader<'a>(text: &'a str, joints: &[&str]) -> Result<KinectReader<&'a [u8]>, String> {
        let joints: Vec<String> = joints.iter().map(|j| j.to_string()).collect();
        KinectReader::new(text.as_bytes(), "k.csv", &joints)
    }

    const HEADER: &str = "SpineBase_X,SpineMid_X,Head_X,SpineBase_Y,SpineMid_Y,Head_Y,SpineBase_Z,SpineMid_Z,Head_Z\n";

    #[test]
    fn the_torso_mean_of_each_row() {
        let text = format!("{HEADER}0.1,0.3,9,1.9,2.1,9,-0.1,0.3,9\n\n0,0,0,2,2,2,0,0,0\n");
        let mut r = reader(&text, &["SpineBase", "SpineMid"]).unwrap();
        let p = r.next_row().unwrap().unwrap().unwrap();
        assert!((p[0] - 0.2).abs() < 1e-6 && (p[1] - 2.0).abs() < 1e-6 && (p[2] - 0.1).abs() < 1e-6, "{p:?}");
        assert_eq!(r.next_row().unwrap(), Some(Some([0.0, 2.0, 0.0])));
        assert_eq!(r.next_row().unwrap(), None);
        assert_eq!(r.summary(), "k.csv: 2 rows read, 0 without truth");
    }

    #[test]
    fn each_joint_on_its_own_in_the_order_asked_for() {
        let text = format!("{HEADER}0.1,0.3,9,1.9,2.1,8,-0.1,0.3,7\n0,x,0,2,2,nan,0,0,0\n");
        let mut r = reader(&text, &["Head", "SpineBase"]).unwrap();
        assert_eq!(r.next_joints().unwrap(), Some(Some(vec![[9.0, 8.0, 7.0], [0.1, 1.9, -0.1]])));
        // A bad value of a chosen joint (Head's Y) makes a bad row; SpineMid's is not read.
        assert_eq!(r.next_joints().unwrap(), Some(None));
        assert_eq!(r.warnings.shown(), ["k.csv:3: field 6 `nan` is not a position in metres; that frame has no truth"]);
        assert_eq!(r.next_joints().unwrap(), None);
    }

    #[test]
    fn bad_rows_are_frames_without_truth_with_file_and_line() {
        let text = format!("{HEADER}0,0,0,2,2,2,0,0,0\n0,0,0,2,2\n0,x,0,2,2,2,0,0,0\n0,0,0,2,2,2,0,inf,0\n");
        let mut r = reader(&text, &["SpineMid"]).unwrap();
        assert!(r.next_row().unwrap().unwrap().is_some());
        for _ in 0..3 {
            assert_eq!(r.next_row().unwrap(), Some(None));
        }
        assert_eq!(
            r.warnings.shown(),
            [
                "k.csv:3: row has 5 fields, the header has 9; that frame has no truth",
                "k.csv:4: field 2 `x` is not a number; that frame has no truth",
                "k.csv:5: field 8 `inf` is not a position in metres; that frame has no truth",
            ]
        );
        assert_eq!(
            r.summary(),
            "k.csv: 4 rows read, 3 without truth (1 not a number, 1 not a position, 1 wrong field count)"
        );
    }

    #[test]
    fn a_missing_joint_names_the_joints_the_file_has() {
        let err = reader(HEADER, &["SpineMid", "Pelvis"]).err().unwrap();
        assert_eq!(
            err,
            "k.csv: no columns Pelvis_X/_Y/_Z for joint(s) Pelvis; the file has joints spinebase, spinemid, head"
        );
        assert!(reader("", &["SpineMid"]).err().unwrap().contains("expected <Joint>_X"));
    }
}
