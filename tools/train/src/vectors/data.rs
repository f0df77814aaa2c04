//! The `vector-dataset` CSV: key columns, then any number of value columns `v0..v<w-1>`
//! (the width is taken from the header). Labels: 1 human, 0 non-human, −1 noise; noise is
//! merged into non-human (class 0): a noise cluster that passed the person-size check is a
//! false candidate, and "not a person" is the answer the classifier should give for it.

use std::path::Path;

pub const CLASSES: [&str; 2] = ["non-human", "human"];

pub struct VectorSet {
    /// The value columns' names, in order (`v0`, `v1`, …).
    pub names: Vec<String>,
    pub scenarios: Vec<String>,
    /// Per row: index into `scenarios`.
    pub scenario: Vec<usize>,
    pub seq: Vec<u64>,
    /// Per row: 0 non-human, 1 human.
    pub class: Vec<u32>,
    /// Rows whose label was −1 (counted as non-human).
    pub noise_rows: usize,
    /// Row-major, `width()` values per row.
    pub x: Vec<f32>,
}

impl VectorSet {
    pub fn width(&self) -> usize {
        self.names.len()
    }
    pub fn len(&self) -> usize {
        self.class.len()
    }

    pub fn load(path: &Path) -> Result<VectorSet, String> {
        let text = std::fs::read_to_string(path).map_err(|e| format!("{}: {e}", path.display()))?;
        VectorSet::parse(&text).map_err(|e| format!("{}: {e}", path.display()))
    }

    /// Errors name the line (1-based) and column.
    pub fn parse(text: &str) -> Result<VectorSet, String> {
        let mut lines = text.lines();
        let header: Vec<String> = split(lines.next().ok_or("empty file (no header line)")?, 1)?;
        let col = |name: &str| {
            header
                .iter()
                .position(|h| h == name)
                .ok_or(format!("line 1: no column `{name}`"))
        };
        let (c_scen, c_seq, c_label) = (col("scenario")?, col("seq")?, col("label")?);
        let first = header
            .iter()
            .position(|h| h == "v0")
            .ok_or("line 1: no value column `v0`")?;
        let names: Vec<String> = header[first..].to_vec();
        for (i, n) in names.iter().enumerate() {
            if *n != format!("v{i}") {
                return Err(format!(
                    "line 1: value column {} is `{n}`, expected `v{i}` (values must be the last columns, in order)",
                    first + i + 1
                ));
            }
        }
        let mut set = VectorSet {
            names,
            scenarios: vec![],
            scenario: vec![],
            seq: vec![],
            class: vec![],
            noise_rows: 0,
            x: vec![],
        };
        for (i, line) in lines.enumerate() {
            let lineno = i + 2;
            if line.trim().is_empty() {
                continue;
            }
            let f = split(line, lineno)?;
            if f.len() != header.len() {
                return Err(format!(
                    "line {lineno}: {} fields, the header has {}",
                    f.len(),
                    header.len()
                ));
            }
            let bad = |c: usize, why: &str| {
                format!("line {lineno}, column `{}`: `{}` {why}", header[c], f[c])
            };
            let label: i64 = f[c_label]
                .parse()
                .map_err(|_| bad(c_label, "is not an integer"))?;
            let class = match label {
                1 => 1,
                0 => 0,
                -1 => {
                    set.noise_rows += 1;
                    0
                }
                _ => {
                    return Err(bad(
                        c_label,
                        "is not a label (-1 noise, 0 non-human, 1 human)",
                    ));
                }
            };
            let seq: u64 = f[c_seq]
                .parse()
                .map_err(|_| bad(c_seq, "is not a frame number"))?;
            for (c, text) in f.iter().enumerate().skip(first) {
                let v: f32 = text.parse().map_err(|_| bad(c, "is not a number"))?;
                if !v.is_finite() {
                    return Err(bad(c, "is not finite"));
                }
                set.x.push(v);
            }
            let name = &f[c_scen];
            let s = match set.scenarios.iter().position(|n| n == name) {
                Some(s) => s,
                None => {
                    set.scenarios.push(name.clone());
                    set.scenarios.len() - 1
                }
            };
            set.scenario.push(s);
            set.seq.push(seq);
            set.class.push(class);
        }
        if set.class.is_empty() {
            return Err("no data rows".into());
        }
        Ok(set)
    }

    pub fn class_counts(&self, idx: &[usize]) -> [usize; 2] {
        let mut n = [0; 2];
        for &i in idx {
            n[self.class[i] as usize] += 1;
        }
        n
    }

    pub fn row(&self, i: usize) -> &[f32] {
        &self.x[i * self.width()..(i + 1) * self.width()]
    }
}

/// Fields of one CSV line, RFC 4180 quotes honoured (no newlines inside fields).
fn split(line: &str, lineno: usize) -> Result<Vec<String>, String> {
    let mut fields = vec![String::new()];
    let mut chars = line.trim_end_matches('\r').chars().peekable();
    let mut quoted = false;
    while let Some(c) = chars.next() {
        let field = fields.last_mut().expect("one field at least");
        match (c, quoted) {
            ('"', true) if chars.peek() == Some(&'"') => {
                chars.next();
                field.push('"');
            }
            ('"', true) => quoted = false,
            ('"', false) if field.is_empty() => quoted = true,
            (',', false) => fields.push(String::new()),
            (c, _) => field.push(c),
        }
    }
    if quoted {
        return Err(format!("line {lineno}: unterminated quote"));
    }
    Ok(fields)
}

#[cfg(test)]
mod tests {
    use super::*;

    const HEAD: &str = "scenario,seq,cluster_id,object_id,label,purity,v0,v1,v2";

    #[test]
    fn any_width_is_read_and_noise_counts_as_non_human() {
        let set = VectorSet::parse(&format!(
            "{HEAD}\n\"a,b\",3,0,1,1,1,0,1,0.5\nb,4,1,-1,-1,1,0,0,0\nb,5,1,2,0,1,1,1,1\n"
        ))
        .unwrap();
        assert_eq!((set.width(), set.len(), set.noise_rows), (3, 3, 1));
        assert_eq!(set.scenarios, ["a,b", "b"]);
        assert_eq!(set.class, [1, 0, 0]);
        assert_eq!(set.row(0), [0.0, 1.0, 0.5]);
        assert_eq!(set.class_counts(&[0, 1, 2]), [2, 1]);
    }

    #[test]
    fn bad_input_names_line_and_column() {
        let cases = [
            (
                format!("{HEAD}\na,3,0,1,7,1,0,1,0\n"),
                "line 2, column `label`: `7` is not a label",
            ),
            (
                format!("{HEAD}\na,3,0,1,1,1,0,x,0\n"),
                "line 2, column `v1`: `x` is not a number",
            ),
            (
                format!("{HEAD}\na,3,0,1,1,1,0,NaN,0\n"),
                "line 2, column `v1`: `NaN` is not finite",
            ),
            (
                format!("{HEAD}\na,3,0,1,1,1,0,1\n"),
                "line 2: 8 fields, the header has 9",
            ),
            (
                format!("{HEAD}\n\"a,3,0,1,1,1,0,1,1\n"),
                "line 2: unterminated quote",
            ),
            (
                "scenario,seq,label,v0,v2\n".to_string(),
                "value column 5 is `v2`, expected `v1`",
            ),
            ("scenario,seq,v0\n".to_string(), "no column `label`"),
            (format!("{HEAD}\n"), "no data rows"),
            (String::new(), "empty file"),
        ];
        for (text, want) in cases {
            let err = VectorSet::parse(&text).err().unwrap();
            assert!(err.contains(want), "{text:?}: {err}");
        }
    }
}
