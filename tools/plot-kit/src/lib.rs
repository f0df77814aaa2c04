//! Pictures of radar frames for the READMEs: a PNG of frames side by side,
//! each a top view above a side view, as the clustering and radar-sim examples draw them.

use plotters::coord::Shift;
use plotters::coord::types::RangedCoordf32;
use plotters::prelude::*;
use plotters::style::{FontStyle, register_font};
use std::error::Error;
use std::ops::Range;

/// The examples draw with this version of plotters, so they need no dependency of their own.
pub use plotters;

pub type Area<'a> = DrawingArea<BitMapBackend<'a>, Shift>;
pub type Chart<'a, 'b> =
    ChartContext<'a, BitMapBackend<'b>, Cartesian2d<RangedCoordf32, RangedCoordf32>>;
type Result<T> = std::result::Result<T, Box<dyn Error>>;

/// Writes `out`: `columns` columns of 450 × 810 px, column `i` drawn by `draw(i, top, side)`
/// into its top view (500 px high) and the side view below it.
pub fn top_and_side(
    out: &str,
    columns: usize,
    mut draw: impl FnMut(usize, &Area, &Area) -> Result<()>,
) -> Result<()> {
    // plotters' ab_glyph text has no font lookup of its own.
    let font = std::fs::read("/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf").map_err(|e| {
        format!("this example needs DejaVuSans.ttf (Debian fonts-dejavu-core): {e}")
    })?;
    register_font(
        "sans-serif",
        FontStyle::Normal,
        Box::leak(font.into_boxed_slice()),
    )
    .map_err(|_| "bad font")?;

    let root = BitMapBackend::new(out, (450 * columns as u32, 810)).into_drawing_area();
    root.fill(&WHITE)?;
    let (top, bottom) = root.split_vertically(500);
    let tops = top.split_evenly((1, columns));
    let sides = bottom.split_evenly((1, columns));
    for i in 0..columns {
        draw(i, &tops[i], &sides[i])?;
    }
    root.present()?;
    Ok(())
}

/// `points` as dots on `area`: x across (−3.5 to 3.5 m), the other coordinate up over
/// `up`, named `up_desc`. The chart is returned for what else is to go on it.
pub fn scatter<'a, 'b>(
    area: &'a Area<'b>,
    caption: (&str, u32),
    up: Range<f32>,
    up_desc: &str,
    points: impl IntoIterator<Item = ((f32, f32), RGBColor)>,
) -> Result<Chart<'a, 'b>> {
    let mut chart = ChartBuilder::on(area)
        .caption(caption.0, ("sans-serif", caption.1))
        .margin(10)
        .x_label_area_size(30)
        .y_label_area_size(40)
        .build_cartesian_2d(-3.5f32..3.5f32, up)?;
    chart
        .configure_mesh()
        .light_line_style(WHITE)
        .x_desc("x (m)")
        .y_desc(up_desc)
        .draw()?;
    chart.draw_series(
        points
            .into_iter()
            .map(|(at, colour)| Circle::new(at, 3, colour.filled())),
    )?;
    Ok(chart)
}
