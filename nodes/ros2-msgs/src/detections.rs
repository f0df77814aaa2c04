//! Our `Detections` → `vision_msgs/msg/Detection3DArray` (vision_msgs 4.x, Humble on).
//!
//! Per detection: one hypothesis (class name as in our JSON, e.g. `Human`, and the score),
//! its pose at the detection's position with a zero covariance (we estimate none), a
//! box of the detection's extent, and the cluster id as `id`.

use crate::cdr::Writer;
use crate::header::{self, EncodeError};
use schemas::{Detection, Detections};

pub const TYPE: &str = "vision_msgs/msg/Detection3DArray";

fn pose(w: &mut Writer, position: [f32; 3]) {
    for v in position {
        w.f64(f64::from(v));
    }
    for v in [0.0, 0.0, 0.0, 1.0] {
        w.f64(v);
    }
}

fn write_detection(w: &mut Writer, d: &Detection, h: &schemas::Header) -> Result<(), EncodeError> {
    header::write(w, h)?;
    w.len(1);
    w.string(&format!("{:?}", d.class));
    w.f64(f64::from(d.score));
    pose(w, d.position);
    for _ in 0..36 {
        w.f64(0.0);
    }
    pose(w, d.position);
    for v in d.extent {
        w.f64(f64::from(v));
    }
    w.string(&d.cluster_id.to_string());
    Ok(())
}

pub fn encode(detections: &Detections) -> Result<Vec<u8>, EncodeError> {
    let mut w = Writer::new();
    header::write(&mut w, &detections.header)?;
    w.len(detections.detections.len());
    for d in &detections.detections {
        write_detection(&mut w, d, &detections.header)?;
    }
    Ok(w.finish())
}
