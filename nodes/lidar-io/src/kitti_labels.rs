//! KITTI object labels (`label_2/NNNNNN.txt`) and calibration (`calib/NNNNNN.txt`, or
//! the raw-data split's `calib_velo_to_cam.txt` + `calib_cam_to_cam.txt`), turned into
//! ground truth in the LiDAR frame: boxes with a centre, size and yaw, the `TruthObject`s
//! they make, and the id of the box each point lies in.
//!
//! A label line is `type truncated occluded alpha left top right bottom h w l x y z
//! rotation_y [score]`: `x y z` is the bottom centre of the box in the rectified camera
//! frame (x right, y down, z forward), `h w l` its height, width and length (m),
//! `rotation_y` the heading about the camera's y axis. The LiDAR point of a rectified
//! camera point `p` is `Tr_velo_to_cam⁻¹ · R0_rect⁻¹ · p` (both as 4×4 with `[0 0 0 1]`).
//!
//! Every bad input is an error naming the file, the line and the field; nothing panics.

use nalgebra::{Matrix3, Matrix4, Vector3, Vector4};
use runtime_sdk::schemas::{Class, Point, TruthObject};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// The 15 fields of a label line (a 16th, `score`, is optional: detector output).
const FIELDS: [&str; 15] = [
    "type",
    "truncated",
    "occluded",
    "alpha",
    "bbox left",
    "bbox top",
    "bbox right",
    "bbox bottom",
    "height h",
    "width w",
    "length l",
    "location x",
    "location y",
    "location z",
    "rotation_y",
];

/// One line of a label file, as written.
#[derive(Clone, Debug, PartialEq)]
pub struct Label {
    /// 1-based line number in the file; the truth object's id.
    pub line: usize,
    pub kind: String,
    pub truncated: f64,
    pub occluded: f64,
    pub alpha: f64,
    /// left, top, right, bottom (image pixels).
    pub bbox: [f64; 4],
    /// height, width, length (m).
    pub h: f64,
    pub w: f64,
    pub l: f64,
    /// Bottom centre of the box in the rectified camera frame (m).
    pub location: [f64; 3],
    pub rotation_y: f64,
    pub score: Option<f64>,
}

impl Label {
    /// KITTI's `DontCare` regions (and other 2-D-only lines) have no 3-D box: their
    /// dimensions are −1 (and their location −1000).
    pub fn has_box(&self) -> bool {
        !(self.kind == "DontCare" && (self.h < 0.0 || self.w < 0.0 || self.l < 0.0))
    }
}

/// The class a KITTI type scores as: `Pedestrian` is a human; vehicles and `Misc` are
/// not; `Person_sitting`, `Cyclist`, `DontCare` (and any other type) are `Unknown`,
/// "don't care" (a person, but not one a pedestrian detector must find, nor be blamed for).
pub fn class_of(kind: &str) -> Class {
    match kind {
        "Pedestrian" => Class::Human,
        "Car" | "Van" | "Truck" | "Tram" | "Misc" => Class::NonHuman,
        _ => Class::Unknown,
    }
}

fn number(token: &str, name: &str, line: usize, field: &str) -> Result<f64, String> {
    let value: f64 = token
        .parse()
        .map_err(|_| format!("{name}: line {line}: {field}: `{token}` is not a number"))?;
    if !value.is_finite() {
        return Err(format!(
            "{name}: line {line}: {field}: {value} is not a finite number"
        ));
    }
    Ok(value)
}

/// The labels of one `label_2` file's text; blank lines are skipped. `name` (the file)
/// goes into every error.
pub fn parse_labels(text: &str, name: &str) -> Result<Vec<Label>, String> {
    let mut labels = Vec::new();
    for (index, raw) in text.lines().enumerate() {
        let line = index + 1;
        let tokens: Vec<&str> = raw.split_whitespace().collect();
        if tokens.is_empty() {
            continue;
        }
        if tokens.len() != 15 && tokens.len() != 16 {
            return Err(format!(
                "{name}: line {line}: {} fields, expected 15 (type, truncated, occluded, alpha, bbox ×4, h w l, x y z, rotation_y) or 16 (with score)",
                tokens.len()
            ));
        }
        let mut v = [0f64; 15];
        for k in 1..15 {
            v[k] = number(tokens[k], name, line, FIELDS[k])?;
        }
        let score = match tokens.get(15) {
            Some(t) => Some(number(t, name, line, "score")?),
            None => None,
        };
        let label = Label {
            line,
            kind: tokens[0].to_string(),
            truncated: v[1],
            occluded: v[2],
            alpha: v[3],
            bbox: [v[4], v[5], v[6], v[7]],
            h: v[8],
            w: v[9],
            l: v[10],
            location: [v[11], v[12], v[13]],
            rotation_y: v[14],
            score,
        };
        if label.has_box() {
            for (k, value) in [(8, label.h), (9, label.w), (10, label.l)] {
                if value < 0.0 {
                    return Err(format!(
                        "{name}: line {line}: {}: {value} is negative (only DontCare lines may have no box)",
                        FIELDS[k]
                    ));
                }
            }
        }
        labels.push(label);
    }
    Ok(labels)
}

/// `key: numbers...` lines of a calibration file, each with its line number; values are
/// kept as text until a key is asked for (the raw-data files hold dates and such).
struct CalibText<'a> {
    name: String,
    keys: BTreeMap<&'a str, (usize, &'a str)>,
}

impl<'a> CalibText<'a> {
    fn parse(text: &'a str, name: &str) -> Result<CalibText<'a>, String> {
        let mut keys = BTreeMap::new();
        for (index, raw) in text.lines().enumerate() {
            if raw.trim().is_empty() {
                continue;
            }
            let Some((key, values)) = raw.split_once(':') else {
                return Err(format!(
                    "{name}: line {}: no `key:` in `{}` (calibration lines are `KEY: numbers...`)",
                    index + 1,
                    raw.trim()
                ));
            };
            keys.insert(key.trim(), (index + 1, values));
        }
        Ok(CalibText {
            name: name.to_string(),
            keys,
        })
    }

    /// The `rows × cols` matrix under `key` (row-major, as KITTI writes them).
    fn matrix(&self, key: &str, rows: usize, cols: usize) -> Result<Vec<f64>, String> {
        let name = &self.name;
        let Some(&(line, values)) = self.keys.get(key) else {
            let have: Vec<&str> = self.keys.keys().copied().collect();
            return Err(format!(
                "{name}: no `{key}:` line (the file has: {})",
                have.join(", ")
            ));
        };
        let tokens: Vec<&str> = values.split_whitespace().collect();
        if tokens.len() != rows * cols {
            return Err(format!(
                "{name}: line {line}: {key} has {} numbers, expected {} ({rows}×{cols})",
                tokens.len(),
                rows * cols
            ));
        }
        tokens
            .iter()
            .enumerate()
            .map(|(k, t)| number(t, name, line, &format!("{key}[{k}]")))
            .collect()
    }

    /// Checks the size of the keys the object split defines, when present.
    fn check_known(&self) -> Result<(), String> {
        for (key, rows, cols) in [
            ("P0", 3, 4),
            ("P1", 3, 4),
            ("P2", 3, 4),
            ("P3", 3, 4),
            ("Tr_imu_to_velo", 3, 4),
        ] {
            if self.keys.contains_key(key) {
                self.matrix(key, rows, cols)?;
            }
        }
        Ok(())
    }
}

fn mat3(values: &[f64]) -> Matrix3<f64> {
    Matrix3::from_row_slice(values)
}

/// A 3×4 `[R | t]` as a 4×4 homogeneous matrix.
fn homogeneous(r: &Matrix3<f64>, t: &Vector3<f64>) -> Matrix4<f64> {
    let mut m = Matrix4::identity();
    m.fixed_view_mut::<3, 3>(0, 0).copy_from(r);
    m.fixed_view_mut::<3, 1>(0, 3).copy_from(t);
    m
}

/// The rectified camera frame → LiDAR frame transform of one calibration.
#[derive(Clone, Debug, PartialEq)]
pub struct Calib {
    /// `Tr_velo_to_cam⁻¹ · R0_rect⁻¹` (4×4).
    pub rect_to_velo: Matrix4<f64>,
}

impl Calib {
    fn new(
        r0_rect: Matrix3<f64>,
        tr_velo_to_cam: Matrix4<f64>,
        r0_name: &str,
        tr_name: &str,
    ) -> Result<Calib, String> {
        let r0_inv = r0_rect
            .try_inverse()
            .filter(|m| m.iter().all(|v| v.is_finite()))
            .ok_or_else(|| format!("{r0_name} is not invertible"))?;
        let tr_inv = tr_velo_to_cam
            .try_inverse()
            .filter(|m| m.iter().all(|v| v.is_finite()))
            .ok_or_else(|| format!("{tr_name} is not invertible"))?;
        let r0_inv4 = homogeneous(&r0_inv, &Vector3::zeros());
        Ok(Calib {
            rect_to_velo: tr_inv * r0_inv4,
        })
    }

    /// An object split calibration file (`P0..P3`, `R0_rect`, `Tr_velo_to_cam`, ...).
    pub fn parse_object(text: &str, name: &str) -> Result<Calib, String> {
        let c = CalibText::parse(text, name)?;
        c.check_known()?;
        let r0 = mat3(&c.matrix("R0_rect", 3, 3)?);
        let tr = c.matrix("Tr_velo_to_cam", 3, 4)?;
        let tr = Matrix4::from_row_slice(&[&tr[..], &[0.0, 0.0, 0.0, 1.0]].concat());
        Calib::new(
            r0,
            tr,
            &format!("{name}: R0_rect"),
            &format!("{name}: Tr_velo_to_cam"),
        )
    }

    /// The raw-data split: `calib_velo_to_cam.txt` (`R:` 3×3, `T:` 3×1) and
    /// `calib_cam_to_cam.txt` (`R_rect_00:` 3×3).
    pub fn parse_raw(
        velo_to_cam: &str,
        velo_name: &str,
        cam_to_cam: &str,
        cam_name: &str,
    ) -> Result<Calib, String> {
        let v = CalibText::parse(velo_to_cam, velo_name)?;
        let r = mat3(&v.matrix("R", 3, 3)?);
        let t = Vector3::from_column_slice(&v.matrix("T", 3, 1)?);
        let c = CalibText::parse(cam_to_cam, cam_name)?;
        let r0 = mat3(&c.matrix("R_rect_00", 3, 3)?);
        Calib::new(
            r0,
            homogeneous(&r, &t),
            &format!("{cam_name}: R_rect_00"),
            &format!("{velo_name}: R|T"),
        )
    }

    /// A rectified camera point in the LiDAR frame.
    pub fn to_velo(&self, p: [f64; 3]) -> [f64; 3] {
        let q = self.rect_to_velo * Vector4::new(p[0], p[1], p[2], 1.0);
        [q[0], q[1], q[2]]
    }

    /// A rectified camera direction in the LiDAR frame (rotation part only).
    pub fn direction_to_velo(&self, d: [f64; 3]) -> [f64; 3] {
        let q = self.rect_to_velo * Vector4::new(d[0], d[1], d[2], 0.0);
        [q[0], q[1], q[2]]
    }
}

/// A box in the LiDAR frame.
#[derive(Clone, Debug, PartialEq)]
pub struct LidarBox {
    /// The label's line number.
    pub id: u32,
    pub class: Class,
    /// Centre of the box (m).
    pub centre: [f64; 3],
    /// Length (along the heading), width, height (m).
    pub size: [f64; 3],
    /// Heading about the LiDAR's z axis (rad, from +x towards +y). For KITTI's
    /// calibrations this is `−rotation_y − π/2`.
    pub yaw: f64,
}

impl LidarBox {
    /// The label's box in the LiDAR frame: centre = calib · (x, y − h/2, z); the heading
    /// (cos ry, 0, −sin ry) in the camera frame carried into the LiDAR frame.
    pub fn from_label(label: &Label, calib: &Calib) -> LidarBox {
        let [x, y, z] = label.location;
        let centre = calib.to_velo([x, y - label.h / 2.0, z]);
        let ry = label.rotation_y;
        let d = calib.direction_to_velo([ry.cos(), 0.0, -ry.sin()]);
        LidarBox {
            id: label.line as u32,
            class: class_of(&label.kind),
            centre,
            size: [label.l, label.w, label.h],
            yaw: d[1].atan2(d[0]),
        }
    }

    /// The size of the axis-aligned box around the rotated one (x, y, z).
    pub fn axis_aligned_extent(&self) -> [f64; 3] {
        let (s, c) = self.yaw.sin_cos();
        let [l, w, h] = self.size;
        [l * c.abs() + w * s.abs(), l * s.abs() + w * c.abs(), h]
    }

    /// Whether `p` is inside the box grown by `margin` on every side.
    pub fn contains(&self, p: [f64; 3], margin: f64) -> bool {
        let (s, c) = self.yaw.sin_cos();
        let dx = p[0] - self.centre[0];
        let dy = p[1] - self.centre[1];
        let along = dx * c + dy * s;
        let across = -dx * s + dy * c;
        along.abs() <= self.size[0] / 2.0 + margin
            && across.abs() <= self.size[1] / 2.0 + margin
            && (p[2] - self.centre[2]).abs() <= self.size[2] / 2.0 + margin
    }

    pub fn truth_object(&self) -> TruthObject {
        TruthObject {
            id: self.id,
            class: self.class,
            position: self.centre.map(|v| v as f32),
            velocity: [0.0; 3],
            extent: self.axis_aligned_extent().map(|v| v as f32),
        }
    }
}

/// The boxes of a label file in the LiDAR frame (lines without a 3-D box left out).
pub fn boxes(labels: &[Label], calib: &Calib) -> Vec<LidarBox> {
    labels
        .iter()
        .filter(|l| l.has_box())
        .map(|l| LidarBox::from_label(l, calib))
        .collect()
}

/// Per point the id of the first box (in file order) that holds it within `margin`,
/// else −1.
pub fn point_labels(points: &[Point], boxes: &[LidarBox], margin: f64) -> Vec<i32> {
    points
        .iter()
        .map(|p| {
            let q = [p.x as f64, p.y as f64, p.z as f64];
            boxes
                .iter()
                .find(|b| b.contains(q, margin))
                .map_or(-1, |b| b.id as i32)
        })
        .collect()
}

/// Where a frame's calibration comes from.
#[derive(Clone, Debug, PartialEq)]
pub enum CalibSource {
    /// One calibration for every frame (a file, or the raw-data split's folder).
    Fixed(Calib),
    /// The object split: `<folder>/<frame stem>.txt` per frame.
    PerFrame(PathBuf),
}

fn read_text(path: &Path, key: &str) -> Result<String, String> {
    std::fs::read_to_string(path)
        .map_err(|e| format!("config.{key}: cannot read {}: {e}", path.display()))
}

impl CalibSource {
    /// `calib` is a file (an object split calibration, or `calib_velo_to_cam.txt` with
    /// `calib_cam_to_cam.txt` beside it), or a folder: with `calib_velo_to_cam.txt` the
    /// raw-data split, else one `<stem>.txt` per frame.
    pub fn open(path: &Path) -> Result<CalibSource, String> {
        let meta = std::fs::metadata(path)
            .map_err(|e| format!("config.calib: cannot read {}: {e}", path.display()))?;
        let raw_folder = if meta.is_dir() {
            path.join("calib_velo_to_cam.txt")
                .is_file()
                .then(|| path.to_path_buf())
        } else if path
            .file_name()
            .is_some_and(|n| n == "calib_velo_to_cam.txt")
        {
            path.parent().map(Path::to_path_buf)
        } else {
            let text = read_text(path, "calib")?;
            return Ok(CalibSource::Fixed(Calib::parse_object(
                &text,
                &path.display().to_string(),
            )?));
        };
        match raw_folder {
            Some(dir) => {
                let velo = dir.join("calib_velo_to_cam.txt");
                let cam = dir.join("calib_cam_to_cam.txt");
                Ok(CalibSource::Fixed(Calib::parse_raw(
                    &read_text(&velo, "calib")?,
                    &velo.display().to_string(),
                    &read_text(&cam, "calib")?,
                    &cam.display().to_string(),
                )?))
            }
            None => Ok(CalibSource::PerFrame(path.to_path_buf())),
        }
    }

    /// The calibration of the frame with this file stem.
    pub fn for_frame(&self, stem: &str) -> Result<Calib, String> {
        match self {
            CalibSource::Fixed(c) => Ok(c.clone()),
            CalibSource::PerFrame(dir) => {
                let (path, text) = read_frame_file(dir, stem, "calibration")?;
                Calib::parse_object(&text, &path)
            }
        }
    }
}

/// The truth of one frame: its boxes in the LiDAR frame.
pub fn read_frame_boxes(
    labels_dir: &Path,
    calib: &CalibSource,
    stem: &str,
) -> Result<Vec<LidarBox>, String> {
    let (path, text) = read_frame_file(labels_dir, stem, "label file")?;
    let labels = parse_labels(&text, &path)?;
    Ok(boxes(&labels, &calib.for_frame(stem)?))
}

/// The text of `<dir>/<stem>.txt`, with its path for errors; `what` names the file in
/// the error (`frame 000001: cannot read its label file …`).
fn read_frame_file(dir: &Path, stem: &str, what: &str) -> Result<(String, String), String> {
    let path = dir.join(format!("{stem}.txt"));
    let text = std::fs::read_to_string(&path).map_err(|e| {
        format!(
            "frame {stem}: cannot read its {what} {}: {e}",
            path.display()
        )
    })?;
    Ok((path.display().to_string(), text))
}

#[cfg(test)]
pub(crate) mod tests;
