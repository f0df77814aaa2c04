//! The node kinds' configs. `check` has no side effects (`runtime check` calls it);
//! opening files is `new`'s job.

mod ti;

pub use ti::{ColumnRef, SPLIT_NAMES, TiColumns, TiCsvConfig, TimestampColumns, TimestampUnit, ti_default_sensor};

use runtime_sdk::NodeError;
use runtime_sdk::sensor::{Axes, SensorConfig};
use serde::de::{Deserializer, Error as _};
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

/// A `sensor:` block laid over a source's own defaults. Plain `#[serde(default)]` would
/// fill the keys left out from `SensorConfig::default()` instead, so that setting only
/// `height` on a TI CSV source would silently switch its power units from linear to dB.
pub(crate) fn sensor_over<'de, D: Deserializer<'de>>(base: SensorConfig, d: D) -> Result<SensorConfig, D::Error> {
    let serde_json::Value::Object(given) = serde_json::Value::deserialize(d)? else {
        return Err(D::Error::custom("must be a map of sensor keys, e.g. `sensor: { height: 1.2, pitch: -10 }`"));
    };
    let mut merged = serde_json::to_value(base).map_err(D::Error::custom)?;
    if let serde_json::Value::Object(map) = &mut merged {
        map.extend(given);
    }
    serde_json::from_value(merged).map_err(D::Error::custom)
}

/// `config.path` is set; `example` ends the hint "set the file to …".
pub(crate) fn require_path(path: &Path, example: &str) -> Result<(), NodeError> {
    runtime_sdk::checks::path_set(path, &format!("set the file to {example}")).map_err(NodeError::new)
}

/// The keys the file sources share, in this order: `max_points`, `period_ms` (`None` for a
/// source without one) and `sensor`.
pub(crate) fn check_source(max_points: usize, period_ms: Option<f64>, sensor: &SensorConfig) -> Result<(), NodeError> {
    if max_points == 0 {
        return Err(NodeError::new("config.max_points: must be at least 1"));
    }
    if let Some(period_ms) = period_ms
        && !(period_ms.is_finite() && period_ms > 0.0)
    {
        return Err(NodeError::new(format!(
            "config.period_ms: must be a positive number of milliseconds, got {period_ms}"
        )));
    }
    sensor.check("config.sensor")
}

/// Milliseconds to nanoseconds for a checked, positive period.
pub(crate) fn period_ns(period_ms: f64) -> u64 {
    (period_ms * 1e6).round() as u64
}

#[derive(Clone, Debug, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct RecordingSinkConfig {
    /// Recording to write (replaced); parent folders are created.
    pub path: PathBuf,
    /// Flush after every line instead of only at end of stream.
    pub flush_each: bool,
    /// Wait for truth to join each cloud by seq. Off: write clouds as they arrive.
    pub with_truth: bool,
    /// Clouds (and truths) waiting for their partner before the oldest is given up.
    pub max_pending: usize,
    /// A progress line on stderr every N frames (0 = off).
    pub progress_every: u64,
}

impl Default for RecordingSinkConfig {
    fn default() -> Self {
        RecordingSinkConfig {
            path: PathBuf::new(),
            flush_each: false,
            with_truth: true,
            max_pending: 1000,
            progress_every: 5000,
        }
    }
}

impl RecordingSinkConfig {
    pub fn check(&self) -> Result<(), NodeError> {
        require_path(&self.path, "write, e.g. `path: recordings/walk.jsonl`")?;
        if self.max_pending == 0 {
            return Err(NodeError::new("config.max_pending: must be at least 1 frame"));
        }
        Ok(())
    }

    pub const DOCS: &'static [(&'static str, &'static str)] = &[
        ("path", "recording (JSON Lines) to write (required); replaced; parent folders are created"),
        ("flush_each", "flush after every line instead of at end of stream"),
        ("with_truth", "join each cloud with the truth of the same seq; false: write clouds at once"),
        ("max_pending", "frames waiting for their partner before the oldest cloud is written without truth"),
        ("progress_every", "progress line on stderr every N frames (0 = off)"),
    ];
}

#[derive(Clone, Debug, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct JsonlSourceConfig {
    /// Recording to read.
    pub path: PathBuf,
    /// Frame id for lines without one.
    pub frame_id: String,
    /// Stop after this many frames (0 = all).
    pub max_frames: u64,
    /// Frames with more points are skipped with a warning.
    pub max_points: usize,
    /// Frame period for lines without `stamp_ns`: stamp = seq × period.
    pub period_ms: f64,
    /// Recordings are in the pipeline frame already: the default is the identity.
    pub sensor: SensorConfig,
}

impl Default for JsonlSourceConfig {
    fn default() -> Self {
        JsonlSourceConfig {
            path: PathBuf::new(),
            frame_id: "radar".into(),
            max_frames: 0,
            max_points: 100_000,
            period_ms: 100.0,
            sensor: SensorConfig::default(),
        }
    }
}

impl JsonlSourceConfig {
    pub fn check(&self) -> Result<(), NodeError> {
        require_path(&self.path, "read, e.g. `path: recordings/walk.jsonl`")?;
        check_source(self.max_points, Some(self.period_ms), &self.sensor)
    }

    pub const DOCS: &'static [(&'static str, &'static str)] = &[
        ("path", "recording (JSON Lines) to read (required)"),
        ("frame_id", "frame id for lines without `frame_id`"),
        ("max_frames", "stop after this many frames (0 = all)"),
        ("max_points", "frames with more points are skipped with a warning"),
        ("period_ms", "for lines without `stamp_ns`: stamp = seq × period"),
        (
            "sensor",
            "mounting and units (default: the identity, recordings are in the pipeline frame): {x, y, height, \
             yaw, pitch, roll, axes, power_units, power_scale, power_offset, invert_doppler}",
        ),
    ];
}

/// Key names in the `rostopic echo` blocks; a key nested under another is written with
/// dots (`header.seq`).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct RosFields {
    pub x: String,
    pub y: String,
    pub z: String,
    pub v: String,
    pub power: String,
    /// 0 starts a new frame (so does a point id that does not increase).
    pub point_id: String,
}

impl Default for RosFields {
    fn default() -> Self {
        RosFields {
            x: "x".into(),
            y: "y".into(),
            z: "z".into(),
            v: "velocity".into(),
            power: "intensity".into(),
            point_id: "point_id".into(),
        }
    }
}

impl RosFields {
    /// (config key, block key).
    pub fn all(&self) -> [(&'static str, &str); 6] {
        [
            ("x", &self.x),
            ("y", &self.y),
            ("z", &self.z),
            ("v", &self.v),
            ("power", &self.power),
            ("point_id", &self.point_id),
        ]
    }
}

#[derive(Clone, Debug, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct RostopicSourceConfig {
    /// `rostopic echo` text of a ti_mmwave_rospkg point topic.
    pub path: PathBuf,
    pub fields: RosFields,
    pub frame_id: String,
    /// Frames with more points are skipped with a warning.
    pub max_points: usize,
    #[serde(deserialize_with = "ros_sensor")]
    pub sensor: SensorConfig,
}

/// ti_mmwave_rospkg publishes ROS REP 103 axes (x boresight, y left) and intensity in dB.
pub fn ros_default_sensor() -> SensorConfig {
    SensorConfig { axes: Axes::Ros, ..SensorConfig::default() }
}

fn ros_sensor<'de, D: Deserializer<'de>>(d: D) -> Result<SensorConfig, D::Error> {
    sensor_over(ros_default_sensor(), d)
}

impl Default for RostopicSourceConfig {
    fn default() -> Self {
        RostopicSourceConfig {
            path: PathBuf::new(),
            fields: RosFields::default(),
            frame_id: "radar".into(),
            max_points: 100_000,
            sensor: ros_default_sensor(),
        }
    }
}

impl RostopicSourceConfig {
    pub fn check(&self) -> Result<(), NodeError> {
        require_path(&self.path, "read, e.g. `path: radhar/train_walk_1.txt`")?;
        for (key, name) in self.fields.all() {
            if name.trim().is_empty() {
                return Err(NodeError::new(format!(
                    "config.fields.{key}: empty; set the key of that value in the blocks (e.g. `fields.power: snr`)"
                )));
            }
        }
        check_source(self.max_points, None, &self.sensor)
    }

    pub const DOCS: &'static [(&'static str, &'static str)] = &[
        ("path", "`rostopic echo` text of a ti_mmwave_rospkg point topic (required)"),
        ("fields", "block keys of x, y, z, v (velocity), power (intensity), point_id; nested keys with dots"),
        ("frame_id", "frame id written into every header"),
        ("max_points", "frames with more points are skipped with a warning"),
        (
            "sensor",
            "mounting and units (default: axes ros, power_units db): {x, y, height, yaw, pitch, roll, axes, \
             power_units, power_scale, power_offset, invert_doppler}",
        ),
    ];
}

#[cfg(test)]
mod tests {
    use super::*;
    use runtime_sdk::sensor::PowerUnits;

    #[test]
    fn missing_path_and_bad_values_are_refused_with_the_key() {
        let err = RecordingSinkConfig::default().check().unwrap_err();
        assert!(err.0.starts_with("config.path: missing;"), "{err}");
        assert!(JsonlSourceConfig::default().check().unwrap_err().0.starts_with("config.path: missing;"));
        assert!(TiCsvConfig::default().check().unwrap_err().0.starts_with("config.path: missing;"));

        let path = PathBuf::from("x");
        let bad = JsonlSourceConfig { path: path.clone(), period_ms: 0.0, ..Default::default() };
        assert!(bad.check().unwrap_err().0.contains("config.period_ms"));
        let bad = TiCsvConfig { path: path.clone(), delimiter: ";;".into(), ..Default::default() };
        assert!(bad.check().unwrap_err().0.contains("config.delimiter"));
        let columns = TiColumns { x: " ".into(), ..TiColumns::default() };
        let bad = TiCsvConfig { path, columns, ..Default::default() };
        assert!(bad.check().unwrap_err().0.contains("config.columns.x"));
    }

    /// A config as the runtime parses it (errors name the key path) and checks it.
    fn load<C: serde::de::DeserializeOwned>(json: &str, check: fn(&C) -> Result<(), NodeError>) -> Result<C, String> {
        let config: C = runtime_sdk::export::parse_config(json).map_err(|e| e.0)?;
        check(&config).map_err(|e| e.0)?;
        Ok(config)
    }

    #[test]
    fn bad_sensor_values_name_the_key_in_every_source() {
        let ti = |json: &str| load::<TiCsvConfig>(json, TiCsvConfig::check).err().unwrap();
        let jsonl = |json: &str| load::<JsonlSourceConfig>(json, JsonlSourceConfig::check).err().unwrap();
        let ros = |json: &str| load::<RostopicSourceConfig>(json, RostopicSourceConfig::check).err().unwrap();
        let err = ti(r#"{"path":"a.csv","sensor":{"pitch":120}}"#);
        assert!(err.starts_with("config.sensor.pitch: must be within ±90 degrees, got 120"), "{err}");
        let err = jsonl(r#"{"path":"a.jsonl","sensor":{"height":150}}"#);
        assert!(err.starts_with("config.sensor.height: 150 m above the floor is not a mounting height"), "{err}");
        let err = ros(r#"{"path":"a.txt","sensor":{"power_scale":0}}"#);
        assert!(err.starts_with("config.sensor.power_scale: must not be 0"), "{err}");
        let err = ti(r#"{"path":"a.csv","sensor":{"hieght":1.2}}"#);
        assert!(err.starts_with("config.sensor: unknown field `hieght`"), "{err}");
        let err = ros(r#"{"path":"a.txt","sensor":{"axes":"enu"}}"#);
        assert!(err.starts_with("config.sensor: unknown variant `enu`, expected `ti` or `ros`"), "{err}");
        let err = jsonl(r#"{"path":"a.jsonl","sensor":{"power_units":"dbm"}}"#);
        assert!(err.starts_with("config.sensor.power_units: unknown variant `dbm`"), "{err}");
        let err = ti(r#"{"path":"a.csv","sensor":3}"#);
        assert!(err.starts_with("config.sensor: must be a map of sensor keys"), "{err}");
    }

    #[test]
    fn a_partial_sensor_block_keeps_the_sources_own_defaults() {
        let ti = load::<TiCsvConfig>(r#"{"path":"a.csv","sensor":{"height":1.2,"pitch":-10}}"#, TiCsvConfig::check);
        let ti = ti.unwrap().sensor;
        assert_eq!((ti.height, ti.pitch, ti.power_units, ti.axes), (1.2, -10.0, PowerUnits::Linear, Axes::Ti));
        let ros = load::<RostopicSourceConfig>(r#"{"path":"a.txt","sensor":{"yaw":90}}"#, RostopicSourceConfig::check);
        let ros = ros.unwrap().sensor;
        assert_eq!((ros.yaw, ros.axes, ros.power_units), (90.0, Axes::Ros, PowerUnits::Db));
        let jsonl = load::<JsonlSourceConfig>(r#"{"path":"a.jsonl"}"#, JsonlSourceConfig::check).unwrap();
        assert_eq!(jsonl.sensor, SensorConfig::default());
        assert_eq!(TiCsvConfig::default().sensor.power_units, PowerUnits::Linear);
    }

    #[test]
    fn columns_are_names_or_indexes_and_timestamps_auto_none_one_or_six() {
        let ti = |json: &str| load::<TiCsvConfig>(json, TiCsvConfig::check);
        let c = ti(r#"{"path":"a","columns":{"power":6,"v":"Velocity","timestamp":"Abs Time"},"timestamp_unit":"s"}"#)
            .unwrap();
        assert_eq!((c.columns.power, c.columns.v), (ColumnRef::Index(6), "Velocity".into()));
        assert_eq!((c.columns.timestamp, c.timestamp_unit), ("Abs Time".into(), TimestampUnit::S));
        for (text, expected) in [
            (r#""auto""#, TimestampColumns::Auto),
            (r#""none""#, TimestampColumns::None),
            (r#""""#, TimestampColumns::None),
            ("7", TimestampColumns::One(7.into())),
        ] {
            let c = ti(&format!(r#"{{"path":"a","columns":{{"timestamp":{text}}}}}"#)).unwrap();
            assert_eq!(c.columns.timestamp, expected, "{text}");
        }
        let c = ti(r#"{"path":"a","columns":{"timestamp":["y",7,"d","h","m","s"]}}"#).unwrap();
        let TimestampColumns::Split(split) = &c.columns.timestamp else { panic!("{:?}", c.columns.timestamp) };
        assert_eq!((&split[0], &split[1]), (&"y".into(), &ColumnRef::Index(7)));
        assert_eq!(TiCsvConfig::default().columns.timestamp, TimestampColumns::Auto);

        let err = ti(r#"{"path":"a","columns":{"power":-1}}"#).unwrap_err();
        assert!(err.starts_with("config.columns.power: column index -1: indexes count from 0"), "{err}");
        let err = ti(r#"{"path":"a","columns":{"power":6.5}}"#).unwrap_err();
        assert!(err.contains("expected a CSV header name (string) or a 0-based column index (integer)"), "{err}");
        let err = ti(r#"{"path":"a","columns":{"timestamp":["y","m","d"]}}"#).unwrap_err();
        assert!(err.starts_with("config.columns.timestamp: a list of date/time columns has 6 entries"), "{err}");
        let err = ti(r#"{"path":"a","columns":{"power":""}}"#).unwrap_err();
        assert!(
            err.starts_with(
                "config.columns.power: empty; set the CSV header name of that column, or its 0-based index"
            ),
            "{err}"
        );
        let err = ti(r#"{"path":"a","timestamp_unit":"min"}"#).unwrap_err();
        assert!(err.starts_with("config.timestamp_unit: unknown variant `min`"), "{err}");
        let err = ti(r#"{"path":"a","timestamp_unit":"ms","columns":{"timestamp":[0,1,2,3,4,5]}}"#).unwrap_err();
        assert!(err.starts_with("config.timestamp_unit: applies to one timestamp column"), "{err}");

        // The defaults serialize to what parses back.
        let json = serde_json::to_string(&TiCsvConfig { path: "a".into(), ..TiCsvConfig::default() }).unwrap();
        assert_eq!(ti(&json).unwrap().columns, TiColumns::default());
    }

    #[test]
    fn rostopic_fields_are_configurable_and_not_empty() {
        let ros = |json: &str| load::<RostopicSourceConfig>(json, RostopicSourceConfig::check);
        let c = ros(r#"{"path":"a","fields":{"power":"snr"}}"#).unwrap();
        assert_eq!((c.fields.power.as_str(), c.fields.v.as_str()), ("snr", "velocity"));
        let err = ros(r#"{"path":"a","fields":{"x":" "}}"#).unwrap_err();
        assert!(err.starts_with("config.fields.x: empty"), "{err}");
        let err = ros(r#"{"path":"a","fields":{"speed":"v"}}"#).unwrap_err();
        assert!(err.starts_with("config.fields.speed: unknown field"), "{err}");
        assert!(ros("{}").unwrap_err().starts_with("config.path: missing;"));
    }

    #[test]
    fn configs_parse_from_json_and_refuse_unknown_keys() {
        let c: TiCsvConfig =
            serde_json::from_str(r#"{"path":"a.csv","columns":{"v":"Velocity"},"delimiter":";"}"#).unwrap();
        assert_eq!((&c.columns.v, &c.columns.x), (&"Velocity".into(), &"X".into()));
        assert_eq!(c.delimiter_byte().unwrap(), b';');
        assert!(serde_json::from_str::<TiCsvConfig>(r#"{"columns":{"speed":"V"}}"#).is_err());
        assert!(serde_json::from_str::<RecordingSinkConfig>(r#"{"paht":"x"}"#).is_err());
    }
}

/// `kinect-truth`: the skeleton file and the radar recording its rows belong to.
#[derive(Clone, Debug, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct KinectTruthConfig {
    /// The Kinect CSV (`<Joint>_X/_Y/_Z` columns, one row per radar frame).
    pub path: PathBuf,
    /// The radar recording, configured as for `ti-csv-source` (its `sensor` block moves
    /// the joints too).
    pub radar: TiCsvConfig,
    /// Joints whose mean is the person's position.
    pub joints: Vec<String>,
    /// Scenario name of every frame; empty: the radar file's name.
    pub scenario: String,
    /// Box size (x, y, z) of the person, m.
    pub extent: [f32; 3],
    /// Added to every joint before the sensor block: where the skeleton's frame is off
    /// the radar's, when that is known (a calibration; MARS states none), m.
    pub offset: [f32; 3],
}

impl Default for KinectTruthConfig {
    fn default() -> Self {
        KinectTruthConfig {
            path: PathBuf::new(),
            radar: TiCsvConfig::default(),
            joints: crate::kinect::TORSO.map(String::from).to_vec(),
            scenario: String::new(),
            extent: [0.5, 0.5, 1.8],
            offset: [0.0; 3],
        }
    }
}

/// A truth sensor further than this from the radar is a mistake in the config.
const MAX_KINECT_OFFSET: f32 = 10.0;

impl KinectTruthConfig {
    pub fn check(&self) -> Result<(), NodeError> {
        require_path(&self.path, "read, e.g. `path: mars/subject3_kinect_data_test.csv`")?;
        if self.radar.path.as_os_str().is_empty() {
            return Err(NodeError::new(
                "config.radar.path: missing; set the radar recording whose frames the rows belong to, e.g. `radar: { path: mars/subject3_radar_data_test.csv }`",
            ));
        }
        self.radar.check().map_err(|e| NodeError::new(e.0.replacen("config.", "config.radar.", 1)))?;
        if self.joints.is_empty() || self.joints.iter().any(|j| j.trim().is_empty()) {
            return Err(NodeError::new(
                "config.joints: list one or more joint names, e.g. [SpineBase, SpineMid, SpineShoulder]",
            ));
        }
        if !self.extent.iter().all(|v| v.is_finite() && *v > 0.0) {
            return Err(NodeError::new(format!("config.extent: must be three sizes > 0 m, got {:?}", self.extent)));
        }
        if !self.offset.iter().all(|v| v.is_finite() && v.abs() <= MAX_KINECT_OFFSET) {
            return Err(NodeError::new(format!(
                "config.offset: must be three finite distances within ±{MAX_KINECT_OFFSET} m, got {:?}",
                self.offset
            )));
        }
        Ok(())
    }

    pub const DOCS: &'static [(&'static str, &'static str)] = &[
        ("path", "Kinect skeleton CSV, one row per radar frame (required)"),
        (
            "radar",
            "the radar recording the rows belong to, as ti-csv-source's config (path required; its sensor block moves the joints too)",
        ),
        (
            "joints",
            "joints whose mean is the person's position (default: the torso, SpineBase, SpineMid, SpineShoulder)",
        ),
        ("scenario", "scenario name of every frame (empty: the radar file's name)"),
        ("extent", "[x, y, z] box size of the person, m"),
        (
            "offset",
            "[x, y, z] m added to every joint before the sensor block, when the skeleton's frame is known to be off the radar's (default 0: the file's frame is the radar's)",
        ),
    ];
}
