//! Draws a few simulated frames coloured by their truth labels: the README's picture.
//!
//! cargo run --release -p node-radar-sim --example plot_frames -- docs/radar-sim-frames.png

use node_radar_sim::{SimConfig, Simulator};
use plot_kit::plotters::prelude::*;
use plot_kit::{scatter, top_and_side};

const SCENES: [(&str, u64); 3] = [
    ("front-p2-diagonal-up-slow", 40),
    ("above-p2-straight-x-slow", 120),
    ("multi-03", 200),
];

fn colour(label: i32, classes: &[(i32, bool)]) -> RGBColor {
    match classes.iter().find(|(id, _)| *id == label) {
        None => RGBColor(150, 150, 150),
        Some((id, true)) => [RGBColor(31, 119, 180), RGBColor(44, 160, 44)][(*id as usize) % 2],
        Some((id, false)) => [RGBColor(255, 127, 14), RGBColor(214, 39, 40)][(*id as usize) % 2],
    }
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let out = std::env::args()
        .nth(1)
        .unwrap_or_else(|| "radar-sim-frames.png".into());
    top_and_side(&out, SCENES.len(), |i, top, side| {
        let (name, seq) = SCENES[i];
        let sim = Simulator::new(SimConfig {
            scenario: name.to_string(),
            ..SimConfig::default()
        })?;
        let f = sim.frame(seq).ok_or("frame out of range")?;
        let classes: Vec<(i32, bool)> = f
            .truth
            .objects
            .iter()
            .map(|o| (o.id as i32, o.class == runtime_sdk::schemas::Class::Human))
            .collect();
        let pts: Vec<_> = f.cloud.points.iter().zip(&f.truth.point_labels).collect();

        let caption = format!("{name}, frame {seq}: top view");
        let top_dots = pts.iter().map(|(p, l)| ((p.x, p.y), colour(**l, &classes)));
        let mut chart = scatter(top, (&caption, 18), 0f32..8f32, "y (m)", top_dots)?;
        chart.draw_series(
            f.truth
                .objects
                .iter()
                .map(|o| Cross::new((o.position[0], o.position[1]), 7, BLACK.stroke_width(2))),
        )?;

        let side_dots = pts.iter().map(|(p, l)| ((p.x, p.z), colour(**l, &classes)));
        let side_caption = ("side view (grey: clutter, ghosts, furniture)", 15);
        scatter(side, side_caption, -1f32..3.5f32, "z (m)", side_dots)?;
        Ok(())
    })?;
    println!("wrote {out}");
    Ok(())
}
