//! Our `Tracks` → `visualization_msgs/msg/MarkerArray`, what RViz and Foxglove draw.
//!
//! The array starts with a DELETEALL marker, so that tracks that ended vanish instead of
//! staying drawn forever (markers without a lifetime persist). Then, per track, a SPHERE
//! in namespace `tracks` and a TEXT_VIEW_FACING label above it in `track_labels`, both
//! with the track id as marker id: a marker follows its track from frame to frame.

use crate::cdr::Writer;
use crate::header::{self, EncodeError};
use schemas::{Class, Header, Track, TrackState, Tracks};

pub const TYPE: &str = "visualization_msgs/msg/MarkerArray";
pub const NS_BODY: &str = "tracks";
pub const NS_LABEL: &str = "track_labels";

pub const SPHERE: i32 = 2;
pub const TEXT_VIEW_FACING: i32 = 9;
pub const ADD: i32 = 0;
pub const DELETEALL: i32 = 3;

/// Diameter of a track's sphere (m): about a person's width.
const BODY: f64 = 0.5;
/// Height of a label's letters (m), and how far above the track's centre it floats.
const LABEL: f64 = 0.25;
const LABEL_ABOVE: f64 = 0.6;

struct Marker<'a> {
    header: &'a Header,
    ns: &'a str,
    id: i32,
    kind: i32,
    action: i32,
    position: [f64; 3],
    scale: [f64; 3],
    color: [f32; 4],
    text: String,
}

fn write_marker(w: &mut Writer, m: &Marker<'_>) -> Result<(), EncodeError> {
    header::write(w, m.header)?;
    w.string(m.ns);
    w.i32(m.id);
    w.i32(m.kind);
    w.i32(m.action);
    for v in m.position {
        w.f64(v);
    }
    for v in [0.0, 0.0, 0.0, 1.0] {
        w.f64(v);
    }
    for v in m.scale {
        w.f64(v);
    }
    for v in m.color {
        w.f32(v);
    }
    // lifetime 0: until replaced or deleted; frame_locked false.
    w.i32(0);
    w.u32(0);
    w.bool(false);
    w.len(0); // points
    w.len(0); // colors
    w.string(""); // texture_resource
    // texture: an empty CompressedImage (zero stamp, no frame).
    w.i32(0);
    w.u32(0);
    w.string("");
    w.string("");
    w.bytes(&[]);
    w.len(0); // uv_coordinates
    w.string(&m.text);
    w.string(""); // mesh_resource
    w.string(""); // mesh_file.filename
    w.bytes(&[]); // mesh_file.data
    w.bool(false);
    Ok(())
}

fn color(t: &Track) -> [f32; 4] {
    match t.state {
        TrackState::Confirmed => match t.class {
            Class::Human => [0.1, 0.8, 0.2, 0.8],
            _ => [0.2, 0.5, 1.0, 0.8],
        },
        TrackState::Tentative => [1.0, 0.8, 0.1, 0.5],
        TrackState::Coasting => [0.6, 0.6, 0.6, 0.5],
    }
}

fn label(t: &Track) -> String {
    let state = match t.state {
        TrackState::Tentative => "tentative",
        TrackState::Confirmed => "confirmed",
        TrackState::Coasting => "coasting",
    };
    format!("{} {:?} {state}", t.id, t.class)
}

pub fn encode(tracks: &Tracks) -> Result<Vec<u8>, EncodeError> {
    let mut w = Writer::new();
    let h = &tracks.header;
    w.len(1 + 2 * tracks.tracks.len());
    write_marker(
        &mut w,
        &Marker {
            header: h,
            ns: NS_BODY,
            id: 0,
            kind: SPHERE,
            action: DELETEALL,
            position: [0.0; 3],
            scale: [0.0; 3],
            color: [0.0; 4],
            text: String::new(),
        },
    )?;
    for t in &tracks.tracks {
        let id = i32::try_from(t.id).map_err(|_| {
            EncodeError(format!(
                "track id {} does not fit a Marker id (int32)",
                t.id
            ))
        })?;
        let [x, y, z] = t.position.map(f64::from);
        write_marker(
            &mut w,
            &Marker {
                header: h,
                ns: NS_BODY,
                id,
                kind: SPHERE,
                action: ADD,
                position: [x, y, z],
                scale: [BODY; 3],
                color: color(t),
                text: String::new(),
            },
        )?;
        write_marker(
            &mut w,
            &Marker {
                header: h,
                ns: NS_LABEL,
                id,
                kind: TEXT_VIEW_FACING,
                action: ADD,
                position: [x, y, z + LABEL_ABOVE],
                // Text markers use only scale.z, the letters' height.
                scale: [0.0, 0.0, LABEL],
                color: [1.0, 1.0, 1.0, 1.0],
                text: label(t),
            },
        )?;
    }
    Ok(w.finish())
}
