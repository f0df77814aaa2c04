//! Our messages as Foxglove's well-known schemas: a `PointCloud` becomes
//! `foxglove.PointCloud`, `Tracks` and `Detections` become `foxglove.SceneUpdate`s.
//! Plain functions, no server: unit-tested on their own.

use foxglove::messages::{
    ArrowPrimitive, Color, CubePrimitive, KeyValuePair, PackedElementField, Pose, Quaternion,
    SceneEntity, SceneEntityDeletion, SceneUpdate, SpherePrimitive, TextPrimitive, Timestamp,
    Vector3, packed_element_field::NumericType, scene_entity_deletion,
};
pub use runtime_sdk::names::class_name;
use runtime_sdk::schemas::{self, Class, TrackState};
use std::collections::BTreeSet;

/// The cloud's fields, in order, each a little-endian f32 (the layout of `schemas::Point`).
pub const CLOUD_FIELDS: [&str; 5] = ["x", "y", "z", "doppler", "power"];
pub const POINT_STRIDE: u32 = 4 * CLOUD_FIELDS.len() as u32;

/// `stamp_ns` as a Foxglove timestamp; past 2106 (u32 seconds) it saturates.
pub fn timestamp(stamp_ns: u64) -> Timestamp {
    let nsec = (stamp_ns % 1_000_000_000) as u32;
    u32::try_from(stamp_ns / 1_000_000_000)
        .map(|sec| Timestamp::new(sec, nsec))
        .unwrap_or(Timestamp::MAX)
}

pub fn point_cloud(cloud: &schemas::PointCloud) -> foxglove::messages::PointCloud {
    let mut data = Vec::with_capacity(cloud.points.len() * POINT_STRIDE as usize);
    for p in &cloud.points {
        for v in [p.x, p.y, p.z, p.v, p.power] {
            data.extend_from_slice(&v.to_le_bytes());
        }
    }
    foxglove::messages::PointCloud {
        timestamp: Some(timestamp(cloud.header.stamp_ns)),
        frame_id: cloud.header.frame_id.clone(),
        pose: Some(identity()),
        point_stride: POINT_STRIDE,
        fields: CLOUD_FIELDS
            .iter()
            .enumerate()
            .map(|(i, name)| PackedElementField {
                name: (*name).into(),
                offset: 4 * i as u32,
                r#type: NumericType::Float32 as i32,
            })
            .collect(),
        data: data.into(),
    }
}

fn identity() -> Pose {
    at([0.0; 3])
}

fn at(p: [f32; 3]) -> Pose {
    Pose {
        position: Some(vec3(p)),
        orientation: Some(Quaternion {
            w: 1.0,
            ..Default::default()
        }),
    }
}

fn vec3([x, y, z]: [f32; 3]) -> Vector3 {
    Vector3 {
        x: x.into(),
        y: y.into(),
        z: z.into(),
    }
}

/// The viewer's palette (nodes/viewer): humans orange, drones cyan, the rest grey.
pub fn class_color(class: Class, alpha: f64) -> Color {
    let (r, g, b) = match class {
        Class::Human => (1.0, 0.6, 0.2),
        Class::Drone => (0.2, 0.85, 1.0),
        _ => (0.6, 0.6, 0.6),
    };
    Color { r, g, b, a: alpha }
}

fn kv(key: &str, value: impl ToString) -> KeyValuePair {
    KeyValuePair {
        key: key.into(),
        value: value.to_string(),
    }
}

/// The entity id of a track: stable for the track's life, so Foxglove moves it in place.
pub fn track_entity_id(id: u32) -> String {
    format!("track/{id}")
}

/// Rotation that turns +x (the direction of a Foxglove arrow) towards `v`.
pub fn towards(v: [f32; 3]) -> Quaternion {
    let [x, y, z] = v.map(f64::from);
    let yaw = y.atan2(x);
    let pitch = -z.atan2(x.hypot(y));
    let (sy, cy) = (yaw / 2.0).sin_cos();
    let (sp, cp) = (pitch / 2.0).sin_cos();
    // yaw about z, then pitch about the rotated y.
    Quaternion {
        w: cy * cp,
        x: -sy * sp,
        y: cy * sp,
        z: sy * cp,
    }
}

/// Turns successive `Tracks` into scene updates: one entity per track (a box for a human,
/// a ball otherwise, a text label and a 1 s velocity arrow), and a deletion for each track
/// that is gone since the last frame.
#[derive(Default)]
pub struct TrackScene {
    shown: BTreeSet<u32>,
}

impl TrackScene {
    pub fn update(&mut self, tracks: &schemas::Tracks) -> SceneUpdate {
        let stamp = timestamp(tracks.header.stamp_ns);
        let now: BTreeSet<u32> = tracks.tracks.iter().map(|t| t.id).collect();
        let deletions = self
            .shown
            .difference(&now)
            .map(|&id| SceneEntityDeletion {
                timestamp: Some(stamp),
                r#type: scene_entity_deletion::Type::MatchingId as i32,
                id: track_entity_id(id),
            })
            .collect();
        self.shown = now;
        let entities = tracks
            .tracks
            .iter()
            .map(|t| track_entity(t, stamp, &tracks.header.frame_id))
            .collect();
        SceneUpdate {
            deletions,
            entities,
        }
    }
}

fn track_entity(t: &schemas::Track, stamp: Timestamp, frame_id: &str) -> SceneEntity {
    let (alpha, state) = match t.state {
        TrackState::Confirmed => (0.9, "confirmed"),
        TrackState::Tentative => (0.45, "tentative"),
        TrackState::Coasting => (0.25, "coasting"),
    };
    let color = class_color(t.class, alpha);
    let class = class_name(t.class);
    let mut label = format!("#{} {class}", t.id);
    if t.state != TrackState::Confirmed {
        label += &format!(" ({state})");
    }
    let mut e = SceneEntity {
        timestamp: Some(stamp),
        frame_id: frame_id.into(),
        id: track_entity_id(t.id),
        metadata: vec![
            kv("class", class),
            kv("state", state),
            kv("age", t.age),
            kv("hits", t.hits),
        ],
        ..Default::default()
    };
    if t.class == Class::Human {
        // A person-sized box centred on the track (its z is about the body's centre).
        e.cubes.push(CubePrimitive {
            pose: Some(at(t.position)),
            size: Some(vec3([0.5, 0.5, 1.7])),
            color: Some(color),
        });
    } else {
        e.spheres.push(SpherePrimitive {
            pose: Some(at(t.position)),
            size: Some(vec3([0.4; 3])),
            color: Some(color),
        });
    }
    let [x, y, z] = t.position;
    e.texts.push(TextPrimitive {
        pose: Some(at([x, y, z + 1.1])),
        billboard: true,
        font_size: 14.0,
        scale_invariant: true,
        color: Some(Color {
            r: 1.0,
            g: 1.0,
            b: 1.0,
            a: 1.0,
        }),
        text: label,
    });
    let speed = f64::from(t.velocity.iter().map(|v| v * v).sum::<f32>().sqrt());
    // Below 5 cm/s the direction is noise; a still track gets no arrow.
    if speed.is_finite() && speed >= 0.05 {
        let head = speed.min(0.2);
        e.arrows.push(ArrowPrimitive {
            pose: Some(Pose {
                position: Some(vec3(t.position)),
                orientation: Some(towards(t.velocity)),
            }),
            shaft_length: (speed - head).max(0.0),
            shaft_diameter: 0.04,
            head_length: head,
            head_diameter: 0.12,
            color: Some(color),
        });
    }
    e
}

/// One box per detection (its extent, at its position) with a "class score" label. The
/// detections of a frame replace the previous frame's: the update starts with "delete all".
pub fn detections_scene(d: &schemas::Detections) -> SceneUpdate {
    let stamp = timestamp(d.header.stamp_ns);
    let entities = d
        .detections
        .iter()
        .enumerate()
        .map(|(i, det)| {
            let [x, y, z] = det.position;
            let top = z + det.extent[2].max(0.0) / 2.0 + 0.2;
            SceneEntity {
                timestamp: Some(stamp),
                frame_id: d.header.frame_id.clone(),
                id: format!("detection/{i}"),
                metadata: vec![
                    kv("class", class_name(det.class)),
                    kv("score", det.score),
                    kv("cluster_id", det.cluster_id),
                ],
                cubes: vec![CubePrimitive {
                    pose: Some(at(det.position)),
                    // Degenerate (single-point) clusters still get a visible box.
                    size: Some(vec3(det.extent.map(|e| e.max(0.05)))),
                    color: Some(class_color(det.class, 0.3)),
                }],
                texts: vec![TextPrimitive {
                    pose: Some(at([x, y, top])),
                    billboard: true,
                    font_size: 12.0,
                    scale_invariant: true,
                    color: Some(class_color(det.class, 1.0)),
                    text: format!("{} {:.2}", class_name(det.class), det.score),
                }],
                ..Default::default()
            }
        })
        .collect();
    SceneUpdate {
        deletions: vec![SceneEntityDeletion {
            timestamp: Some(stamp),
            r#type: scene_entity_deletion::Type::All as i32,
            id: String::new(),
        }],
        entities,
    }
}
