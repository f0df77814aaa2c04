//! PNG bar charts for `compare` and `sweep` (plotters, bitmap backend, no system libraries).

use plotters::prelude::*;
use plotters::style::{FontStyle, register_font};
use std::path::Path;
use std::sync::OnceLock;

/// One chart panel: bars grouped by `groups`, one bar per series in each group.
pub struct Panel<'a> {
    pub title: &'a str,
    pub groups: &'a [String],
    /// `values[group][series]`; `None` draws no bar.
    pub values: Vec<Vec<Option<f64>>>,
}

const COLOURS: [RGBColor; 6] = [
    RGBColor(31, 119, 180),
    RGBColor(255, 127, 14),
    RGBColor(44, 160, 44),
    RGBColor(214, 39, 40),
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
];

/// Fonts tried in order; `RUNTIME_FONT` (a .ttf path) comes first.
const FONTS: [&str; 3] = [
    "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf",
    "/usr/share/fonts/truetype/liberation/LiberationSans-Regular.ttf",
    "/usr/share/fonts/TTF/DejaVuSans.ttf",
];

/// plotters draws text only with a registered font; we register one TTF from the system.
fn font() -> Result<(), String> {
    static LOADED: OnceLock<Result<(), String>> = OnceLock::new();
    LOADED
        .get_or_init(|| {
            let env = std::env::var("RUNTIME_FONT").ok();
            let candidates = env.iter().map(String::as_str).chain(FONTS);
            let bytes = candidates.clone().find_map(|p| std::fs::read(p).ok()).ok_or_else(|| {
                let tried: Vec<&str> = candidates.collect();
                format!("charts need a TrueType font; none of {} exists (install Debian's fonts-dejavu-core, or set RUNTIME_FONT=/path/font.ttf)", tried.join(", "))
            })?;
            register_font("sans-serif", FontStyle::Normal, Box::leak(bytes.into_boxed_slice()))
                .map_err(|_| "the font file is not a TrueType font".to_string())
        })
        .clone()
}

/// Draws `panels` side by side with a legend of `series`, writing a PNG to `path`.
pub fn bars(path: &Path, title: &str, series: &[String], panels: &[Panel]) -> Result<(), String> {
    font()?;
    if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir)
            .map_err(|e| format!("cannot create {}: {e}", dir.display()))?;
    }
    // Panels in rows of at most PER_ROW, each as wide as the widest.
    const PER_ROW: usize = 4;
    let panel_width = panels
        .iter()
        .map(|p| (90 + p.groups.len() * (series.len() * 34 + 30)).max(300))
        .max()
        .unwrap_or(300) as u32;
    let rows = panels.len().div_ceil(PER_ROW).max(1) as u32;
    let width = (panel_width * panels.len().clamp(1, PER_ROW) as u32).max(480);
    let legend_rows = series.len().div_ceil(4) as u32;
    let head_height = 40 + 22 * legend_rows;
    let draw = || -> Result<(), Box<dyn std::error::Error>> {
        let root = BitMapBackend::new(path, (width, head_height + 400 * rows)).into_drawing_area();
        root.fill(&WHITE)?;
        let (head, body) = root.split_vertically(head_height);
        head.draw(&Text::new(title.to_string(), (12, 8), ("sans-serif", 20)))?;
        for (i, name) in series.iter().enumerate() {
            let (x, y) = (12 + 260 * (i % 4) as i32, 40 + 22 * (i / 4) as i32);
            head.draw(&Rectangle::new(
                [(x, y), (x + 14, y + 14)],
                COLOURS[i % COLOURS.len()].filled(),
            ))?;
            head.draw(&Text::new(name.clone(), (x + 20, y), ("sans-serif", 15)))?;
        }
        for (row, chunk) in body
            .split_evenly((rows as usize, 1))
            .iter()
            .zip(panels.chunks(PER_ROW))
        {
            let mut rest = row.clone();
            for panel in chunk {
                let (area, right) = rest.split_horizontally(panel_width);
                rest = right;
                draw_panel(&area, panel, series.len())?;
            }
        }
        root.present()?;
        Ok(())
    };
    draw().map_err(|e| format!("cannot draw {}: {e}", path.display()))
}

fn draw_panel<DB: DrawingBackend>(
    area: &DrawingArea<DB, plotters::coord::Shift>,
    p: &Panel,
    n_series: usize,
) -> Result<(), Box<dyn std::error::Error>>
where
    DB::ErrorType: 'static,
{
    // The axis always holds 0, so that bars start from it.
    let (bottom, top) = p
        .values
        .iter()
        .flatten()
        .flatten()
        .fold((0.0f64, 0.0f64), |(lo, hi), &v| (lo.min(v), hi.max(v)));
    let span = (top - bottom).max(1e-9);
    let slots = p.groups.len() * (n_series + 1);
    let mut chart = ChartBuilder::on(area)
        .caption(p.title, ("sans-serif", 17))
        .margin(12)
        .x_label_area_size(34)
        .y_label_area_size(52)
        .build_cartesian_2d(0..slots, bottom..top + 0.12 * span)?;
    let groups = p.groups.to_vec();
    chart
        .configure_mesh()
        .disable_x_mesh()
        .x_labels(slots)
        .x_label_formatter(&|slot| {
            let (g, k) = (slot / (n_series + 1), slot % (n_series + 1));
            if k == n_series / 2 {
                groups.get(g).cloned().unwrap_or_default()
            } else {
                String::new()
            }
        })
        .draw()?;
    for (g, row) in p.values.iter().enumerate() {
        for (s, v) in row.iter().enumerate() {
            let Some(v) = *v else { continue };
            let x = g * (n_series + 1) + s;
            let colour = COLOURS[s % COLOURS.len()];
            chart.draw_series(std::iter::once(Rectangle::new(
                [(x, 0.0f64.max(bottom)), (x + 1, v)],
                colour.filled(),
            )))?;
            let label = crate::compare::format_value(Some(v));
            chart.draw_series(std::iter::once(Text::new(
                label,
                (x, v + 0.02 * span),
                ("sans-serif", 12),
            )))?;
        }
    }
    Ok(())
}
