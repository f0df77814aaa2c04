//! Draws a few simulated frames coloured by their truth labels: the README's picture.
//!
//! cargo run --release -p node-radar-sim --example plot_frames -- docs/radar-sim-frames.png

use node_radar_sim::{SimConfig, Simulator};
use plotters::prelude::*;
use plotters::style::{FontStyle, register_font};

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
    let font = std::fs::read("/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf").map_err(|e| {
        format!("this example needs DejaVuSans.ttf (Debian fonts-dejavu-core): {e}")
    })?;
    register_font(
        "sans-serif",
        FontStyle::Normal,
        Box::leak(font.into_boxed_slice()),
    )
    .map_err(|_| "bad font")?;

    let root = BitMapBackend::new(&out, (1350, 810)).into_drawing_area();
    root.fill(&WHITE)?;
    let (top, bottom) = root.split_vertically(500);
    let tops = top.split_evenly((1, 3));
    let sides = bottom.split_evenly((1, 3));
    for (i, (name, seq)) in SCENES.iter().enumerate() {
        let sim = Simulator::new(SimConfig {
            scenario: name.to_string(),
            ..SimConfig::default()
        })?;
        let f = sim.frame(*seq).ok_or("frame out of range")?;
        let classes: Vec<(i32, bool)> = f
            .truth
            .objects
            .iter()
            .map(|o| (o.id as i32, o.class == runtime_sdk::schemas::Class::Human))
            .collect();
        let pts: Vec<_> = f.cloud.points.iter().zip(&f.truth.point_labels).collect();

        let mut chart = ChartBuilder::on(&tops[i])
            .caption(format!("{name}, frame {seq}: top view"), ("sans-serif", 18))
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
                .map(|(p, l)| Circle::new((p.x, p.y), 3, colour(**l, &classes).filled())),
        )?;
        chart.draw_series(
            f.truth
                .objects
                .iter()
                .map(|o| Cross::new((o.position[0], o.position[1]), 7, BLACK.stroke_width(2))),
        )?;

        let mut side = ChartBuilder::on(&sides[i])
            .caption(
                "side view (grey: clutter, ghosts, furniture)",
                ("sans-serif", 15),
            )
            .margin(10)
            .x_label_area_size(30)
            .y_label_area_size(40)
            .build_cartesian_2d(-3.5f32..3.5f32, -1f32..3.5f32)?;
        side.configure_mesh()
            .light_line_style(WHITE)
            .x_desc("x (m)")
            .y_desc("z (m)")
            .draw()?;
        side.draw_series(
            pts.iter()
                .map(|(p, l)| Circle::new((p.x, p.z), 3, colour(**l, &classes).filled())),
        )?;
    }
    root.present()?;
    println!("wrote {out}");
    Ok(())
}
