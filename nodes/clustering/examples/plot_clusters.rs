//! Draws clustered frames, one column each, coloured by cluster (grey: noise): the
//! README's picture of a real recording next to a simulated one. Input: JSON Lines of
//! `ClusteredCloud` as `jsonl-sink` writes them (wire one to `cluster/clusters`).
//!
//! cargo run --release -p node-clustering --example plot_clusters -- OUT.png \
//!     "TITLE=FILE.jsonl:SEQ" ["TITLE=FILE.jsonl:SEQ" ...]

use plotters::prelude::*;
use plotters::style::{FontStyle, register_font};
use runtime_sdk::schemas::ClusteredCloud;
use std::io::BufRead;

const PALETTE: [RGBColor; 6] = [
    RGBColor(31, 119, 180),
    RGBColor(214, 39, 40),
    RGBColor(44, 160, 44),
    RGBColor(255, 127, 14),
    RGBColor(148, 103, 189),
    RGBColor(23, 190, 207),
];

fn colour(label: i32) -> RGBColor {
    if label < 0 {
        RGBColor(160, 160, 160)
    } else {
        PALETTE[label as usize % PALETTE.len()]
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
    let font = std::fs::read("/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf").map_err(|e| {
        format!("this example needs DejaVuSans.ttf (Debian fonts-dejavu-core): {e}")
    })?;
    register_font(
        "sans-serif",
        FontStyle::Normal,
        Box::leak(font.into_boxed_slice()),
    )
    .map_err(|_| "bad font")?;

    let root = BitMapBackend::new(out, (450 * frames.len() as u32, 810)).into_drawing_area();
    root.fill(&WHITE)?;
    let (top, bottom) = root.split_vertically(500);
    let tops = top.split_evenly((1, frames.len()));
    let sides = bottom.split_evenly((1, frames.len()));
    for (i, (title, c)) in frames.iter().enumerate() {
        let pts: Vec<_> = c.points.iter().zip(&c.labels).collect();
        let caption = format!(
            "{title}: {} points, {} clusters (eps {:.2})",
            c.points.len(),
            c.n_clusters,
            c.eps
        );
        let mut chart = ChartBuilder::on(&tops[i])
            .caption(caption, ("sans-serif", 16))
            .margin(10)
            .x_label_area_size(30)
            .y_label_area_size(40)
            .build_cartesian_2d(-3.5f32..3.5f32, 0f32..8f32)?;
        chart
            .configure_mesh()
            .light_line_style(WHITE)
            .x_desc("x (m)")
            .y_desc("y (m)")
            .draw()?;
        chart.draw_series(
            pts.iter()
                .map(|(p, l)| Circle::new((p.x, p.y), 3, colour(**l).filled())),
        )?;
        let mut side = ChartBuilder::on(&sides[i])
            .caption("side view (grey: noise)", ("sans-serif", 15))
            .margin(10)
            .x_label_area_size(30)
            .y_label_area_size(40)
            .build_cartesian_2d(-3.5f32..3.5f32, -0.5f32..3.0f32)?;
        side.configure_mesh()
            .light_line_style(WHITE)
            .x_desc("x (m)")
            .y_desc("z above the floor (m)")
            .draw()?;
        side.draw_series(
            pts.iter()
                .map(|(p, l)| Circle::new((p.x, p.z), 3, colour(**l).filled())),
        )?;
    }
    root.present()?;
    println!("wrote {out}");
    Ok(())
}
