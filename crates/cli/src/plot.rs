//! SVG plots of simulation traces (plotters, SVG backend).

use crate::error::CliError;
use plotters::prelude::*;

/// One curve: label, values (same length as the time vector), dashed or solid.
pub struct Series<'a> {
    /// Legend label.
    pub label: String,
    /// Values.
    pub values: &'a [f64],
    /// Dashed line (references, desired responses).
    pub dashed: bool,
}

const COLORS: [RGBColor; 6] = [
    RGBColor(31, 119, 180),
    RGBColor(214, 39, 40),
    RGBColor(44, 160, 44),
    RGBColor(255, 127, 14),
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
];

/// Writes a stack of panels (one per entry of `panels`, each with its title and curves) to an
/// SVG file.
pub fn write_panels(
    path: &std::path::Path,
    t: &[f64],
    panels: &[(String, Vec<Series<'_>>)],
) -> Result<(), CliError> {
    let err = |e: String| CliError::Output {
        path: path.display().to_string(),
        reason: e,
    };
    let h = 320 * panels.len().max(1) as u32;
    let root = SVGBackend::new(path, (900, h)).into_drawing_area();
    root.fill(&WHITE).map_err(|e| err(e.to_string()))?;
    let areas = root.split_evenly((panels.len().max(1), 1));
    let (t0, t1) = (
        t.first().copied().unwrap_or(0.0),
        t.last().copied().unwrap_or(1.0).max(1e-12),
    );
    for ((title, series), area) in panels.iter().zip(areas.iter()) {
        let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
        for s in series {
            for &v in s.values.iter().filter(|v| v.is_finite()) {
                lo = lo.min(v);
                hi = hi.max(v);
            }
        }
        if !lo.is_finite() {
            lo = -1.0;
            hi = 1.0;
        }
        let pad = 0.05 * (hi - lo).max(1e-9);
        let mut chart = ChartBuilder::on(area)
            .caption(title, ("sans-serif", 18))
            .margin(10)
            .x_label_area_size(35)
            .y_label_area_size(70)
            .build_cartesian_2d(t0..t1, (lo - pad)..(hi + pad))
            .map_err(|e| err(e.to_string()))?;
        chart
            .configure_mesh()
            .x_desc("t [s]")
            .draw()
            .map_err(|e| err(e.to_string()))?;
        for (k, s) in series.iter().enumerate() {
            let color = COLORS[k % COLORS.len()];
            let pts: Vec<(f64, f64)> = t
                .iter()
                .copied()
                .zip(s.values.iter().copied())
                .filter(|(_, v)| v.is_finite())
                .collect();
            let style = ShapeStyle::from(&color).stroke_width(2);
            let anno = if s.dashed {
                chart
                    .draw_series(DashedLineSeries::new(pts, 6, 4, style))
                    .map_err(|e| err(e.to_string()))?
            } else {
                chart
                    .draw_series(LineSeries::new(pts, style))
                    .map_err(|e| err(e.to_string()))?
            };
            anno.label(s.label.clone()).legend(move |(x, y)| {
                PathElement::new(vec![(x, y), (x + 20, y)], color.stroke_width(2))
            });
        }
        chart
            .configure_series_labels()
            .border_style(BLACK)
            .background_style(WHITE.mix(0.8))
            .draw()
            .map_err(|e| err(e.to_string()))?;
    }
    root.present().map_err(|e| err(e.to_string()))?;
    Ok(())
}
