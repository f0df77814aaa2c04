//! Draws clustered frames, one column each, coloured by cluster (grey: noise): the
//! README's picture of a real recording next to a simulated one. Input: JSON Lines of
//! `ClusteredCloud` as `jsonl-sink` writes them (wire one to `cluster/clusters`).
//!
//! cargo run --release -p node-clustering --example plot_clusters -- OUT.png \
//!     "TITLE=FILE.jsonl:SEQ" ["TITLE=FILE.jsonl:SEQ" ...]

use plot_kit::plotters::prelude::*;
use plot_kit::{scatter, top_and_side};
use runtime_sdk::schemas::ClusteredCloud;
use std::io::BufRead;

/// Plotters' accessible palette: 22 colours before one repeats (a crowded frame
/// has more clusters than a six-colour table tells apart).
fn colour(label: i32) -> RGBColor {
    if label < 0 {
        RGBColor(160, 160, 160)
    } else {
        let (r, g, b) = Palette99::COLORS[label as usize % Palette99::COLORS.len()];
        RGBColor(r, g, b)
    }
}

/// `TITLE=FILE:SEQ` → the frame with that seq.
fn frame(spec: &str) -> Result<(String, ClusteredCloud), String> {
    let (title, rest) = spec
        .split_once('=')
        .ok_or(format!("`{spec}`: expected TITLE=FILE.jsonl:SEQ"))?;
    let (file, seq) = rest
        .rsplit_once(':')
        .ok_or(format!("`{spec}`: expected TITLE=FILE.jsonl:SEQ"))?;
    let seq: u64 = seq
        .parse()
        .map_err(|_| format!("`{spec}`: `{seq}` is not a seq number"))?;
    let input = std::fs::File::open(file).map_err(|e| format!("{file}: {e}"))?;
    for (i, line) in std::io::BufReader::new(input).lines().enumerate() {
        let line = line.map_err(|e| format!("{file}: {e}"))?;
        let value: serde_json::Value =
            serde_json::from_str(&line).map_err(|e| format!("{file}:{}: {e}", i + 1))?;
        if value["seq"].as_u64() == Some(seq) {
            let cloud = serde_json::from_value(value["msg"].clone())
                .map_err(|e| format!("{file}:{}: {e}", i + 1))?;
            return Ok((title.to_string(), cloud));
        }
    }
    Err(format!("{file}: no frame with seq {seq}"))
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let [out, specs @ ..] = &args[..] else {
        return Err("usage: plot_clusters OUT.png TITLE=FILE.jsonl:SEQ ...".into());
    };
    let frames = specs
        .iter()
        .map(|s| frame(s))
        .collect::<Result<Vec<_>, _>>()?;
    if frames.is_empty() {
        return Err("give at least one TITLE=FILE.jsonl:SEQ".into());
    }
    top_and_side(out, frames.len(), |i, top, side| {
        let (title, c) = &frames[i];
        let pts: Vec<_> = c.points.iter().zip(&c.labels).collect();
        let caption = format!(
            "{title}: {} points, {} clusters (eps {:.2})",
            c.points.len(),
            c.n_clusters,
            c.eps
        );
        let top_dots = pts.iter().map(|(p, l)| ((p.x, p.y), colour(**l)));
        scatter(top, (&caption, 16), 0f32..8f32, "y (m)", top_dots)?;
        let side_dots = pts.iter().map(|(p, l)| ((p.x, p.z), colour(**l)));
        let side_caption = ("side view (grey: noise)", 15);
        scatter(
            side,
            side_caption,
            -0.5f32..3.0f32,
            "z above the floor (m)",
            side_dots,
        )?;
        Ok(())
    })?;
    println!("wrote {out}");
    Ok(())
}
