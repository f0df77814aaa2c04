//! Small PNGs: learning curves of each model's best run and its test confusion matrix,
//! one figure per split with a panel per model.

use std::path::Path;

use plotters::prelude::*;
use plotters::style::{FontStyle, register_font};

use crate::data::{CLASSES, N_CLASSES};
use crate::metrics::Confusion;
use crate::train::Curve;

type Err = Box<dyn std::error::Error>;

/// Registers DejaVu Sans once (plotters' ab_glyph backend has no system font lookup).
pub fn register() -> Result<(), Err> {
    let font = std::fs::read("/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf")
        .map_err(|e| format!("plots need DejaVuSans.ttf (Debian fonts-dejavu-core): {e}"))?;
    register_font(
        "sans-serif",
        FontStyle::Normal,
        Box::leak(font.into_boxed_slice()),
    )
    .map_err(|_| "bad font")?;
    Ok(())
}

/// Train / validation loss per epoch (left axis) for each `(model, curve)`.
pub fn curves(path: &Path, title: &str, runs: &[(&str, &Curve)]) -> Result<(), Err> {
    let root = BitMapBackend::new(path, (300 * runs.len() as u32, 260)).into_drawing_area();
    root.fill(&WHITE)?;
    let root = root.titled(title, ("sans-serif", 16))?;
    for (area, (name, c)) in root.split_evenly((1, runs.len())).iter().zip(runs) {
        let n = c.train_loss.len().max(2);
        let top = c
            .train_loss
            .iter()
            .chain(&c.val_loss)
            .fold(0f32, |a, &b| a.max(b))
            .max(1e-3)
            * 1.05;
        let mut chart = ChartBuilder::on(area)
            .caption(*name, ("sans-serif", 14))
            .margin(6)
            .x_label_area_size(26)
            .y_label_area_size(36)
            .build_cartesian_2d(0f32..(n - 1) as f32, 0f32..top)?;
        chart
            .configure_mesh()
            .x_desc("epoch")
            .x_labels(n.min(8))
            .x_label_formatter(&|v| format!("{v:.0}"))
            .label_style(("sans-serif", 11))
            .disable_mesh()
            .draw()?;
        for (data, color, label) in [
            (&c.train_loss, BLUE, "train loss"),
            (&c.val_loss, RED, "val loss"),
        ] {
            chart
                .draw_series(LineSeries::new(
                    data.iter().enumerate().map(|(i, &v)| (i as f32, v)),
                    color.stroke_width(2),
                ))?
                .label(label)
                .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 14, y)], color));
        }
        chart
            .configure_series_labels()
            .label_font(("sans-serif", 11))
            .background_style(WHITE.mix(0.8))
            .draw()?;
    }
    root.present()?;
    Ok(())
}

/// Row-normalised confusion matrices (truth down, prediction across) with counts. Labels
/// are drawn as text in the chart so they sit at the cell centres.
pub fn confusions(path: &Path, title: &str, runs: &[(&str, &Confusion)]) -> Result<(), Err> {
    let root = BitMapBackend::new(path, (270 * runs.len() as u32, 250)).into_drawing_area();
    root.fill(&WHITE)?;
    let root = root.titled(title, ("sans-serif", 16))?;
    let k = N_CLASSES as f32;
    let font = |size| ("sans-serif", size).into_font().color(&BLACK);
    for (area, (name, c)) in root.split_evenly((1, runs.len())).iter().zip(runs) {
        let mut chart = ChartBuilder::on(area)
            .caption(
                format!("{name}: rows truth, columns predicted"),
                ("sans-serif", 12),
            )
            .margin(4)
            .build_cartesian_2d(-0.9f32..k, -0.35f32..k)?;
        for (i, &class) in CLASSES.iter().enumerate() {
            let row_y = k - i as f32 - 0.45; // row i from the top
            chart.draw_series(std::iter::once(Text::new(class, (-0.85, row_y), font(11))))?;
            chart.draw_series(std::iter::once(Text::new(
                class,
                (i as f32 + 0.25, -0.05),
                font(11),
            )))?;
        }
        for t in 0..N_CLASSES {
            let row: usize = c.m[t].iter().sum();
            for p in 0..N_CLASSES {
                let f = if row == 0 {
                    0.0
                } else {
                    c.m[t][p] as f64 / row as f64
                };
                let (x, y) = (p as f32, k - 1.0 - t as f32);
                let shade = RGBColor(255 - (f * 200.0) as u8, 255 - (f * 140.0) as u8, 255);
                chart.draw_series(std::iter::once(Rectangle::new(
                    [(x, y), (x + 0.97, y + 0.97)],
                    shade.filled(),
                )))?;
                let label = format!("{f:.2} ({})", c.m[t][p]);
                chart.draw_series(std::iter::once(Text::new(
                    label,
                    (x + 0.08, y + 0.6),
                    font(11),
                )))?;
            }
        }
    }
    root.present()?;
    Ok(())
}
