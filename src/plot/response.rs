//! Figures of a simulated response: time waveform, orbit, and
//! log-amplitude spectrum with a zoom panel.

use plotters::coord::Shift;
use plotters::coord::types::RangedCoordf64;
use plotters::prelude::*;

use super::ticks::plain;
use super::{Figure, drawing, light_legend};

/// Series colours, in order (cycled beyond the last).
pub(super) const COLORS: [RGBColor; 8] = [
    RGBColor(31, 119, 180),
    RGBColor(214, 39, 40),
    RGBColor(44, 160, 44),
    RGBColor(148, 103, 189),
    RGBColor(255, 127, 14),
    RGBColor(140, 86, 75),
    RGBColor(227, 119, 194),
    RGBColor(23, 190, 207),
];

/// A named series (x, y) for a line plot.
pub struct Series {
    /// Legend label.
    pub label: String,
    /// Points.
    pub points: Vec<(f64, f64)>,
}

/// A line chart with labelled axes (units in the labels).
pub struct LineFigure {
    /// Title.
    pub title: String,
    /// x-axis label with unit.
    pub x_label: String,
    /// y-axis label with unit.
    pub y_label: String,
    /// Series to draw.
    pub series: Vec<Series>,
    /// Equal axis scales (for orbits).
    pub square: bool,
}

impl LineFigure {
    fn ranges(&self) -> ((f64, f64), (f64, f64)) {
        let pts = self.series.iter().flat_map(|s| s.points.iter());
        let (mut x0, mut x1, mut y0, mut y1) = (
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::INFINITY,
            f64::NEG_INFINITY,
        );
        for &(x, y) in pts {
            (x0, x1, y0, y1) = (x0.min(x), x1.max(x), y0.min(y), y1.max(y));
        }
        if self.square {
            let r = x0.abs().max(x1.abs()).max(y0.abs()).max(y1.abs()) * 1.05;
            return ((-r, r), (-r, r));
        }
        let pad = 0.05 * (y1 - y0).max(f64::MIN_POSITIVE);
        ((x0, x1.max(x0 + f64::EPSILON)), (y0 - pad, y1 + pad))
    }
}

impl Figure for LineFigure {
    fn size(&self) -> (u32, u32) {
        if self.square { (800, 800) } else { (1200, 600) }
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> anyhow::Result<()> {
        root.fill(&WHITE).map_err(drawing)?;
        let ((x0, x1), (y0, y1)) = self.ranges();
        let mut chart = ChartBuilder::on(root)
            .caption(&self.title, ("sans-serif", 24))
            .margin(20)
            .x_label_area_size(50)
            .y_label_area_size(90)
            .build_cartesian_2d(x0..x1, y0..y1)
            .map_err(drawing)?;
        chart
            .configure_mesh()
            .x_desc(&self.x_label)
            .y_desc(&self.y_label)
            .axis_desc_style(("sans-serif", 18))
            .label_style(("sans-serif", 14))
            .x_label_formatter(&|x| plain(*x, x1 - x0))
            .y_label_formatter(&|y| plain(*y, y1 - y0))
            .draw()
            .map_err(drawing)?;
        for (i, s) in self.series.iter().enumerate() {
            let color = COLORS[i % COLORS.len()];
            line(&mut chart, s.points.iter().copied(), &s.label, color)?;
        }
        light_legend(&mut chart, SeriesLabelPosition::UpperRight, 14)
    }
}

/// Amplitude spectra in dB over a full range and a zoom range.
pub struct SpectrumFigure {
    /// Title.
    pub title: String,
    /// Unit of the amplitudes (the dB reference is 1 of this unit).
    pub unit: String,
    /// (label, frequency (Hz), amplitude) per series.
    pub series: Vec<(String, Vec<(f64, f64)>)>,
    /// Panels, top to bottom: (caption, frequency range (Hz)), e.g. the
    /// full range and a zoom.
    pub panels: Vec<(String, (f64, f64))>,
}

impl Figure for SpectrumFigure {
    fn size(&self) -> (u32, u32) {
        (1200, 500 * self.panels.len().max(1) as u32)
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> anyhow::Result<()> {
        root.fill(&WHITE).map_err(drawing)?;
        let areas = root.split_evenly((self.panels.len().max(1), 1));
        for (area, (what, (f0, f1))) in areas.iter().zip(&self.panels) {
            let (f0, f1) = (*f0, *f1);
            let db = |a: f64| 20.0 * a.max(1e-300).log10();
            let in_range: Vec<Vec<(f64, f64)>> = self
                .series
                .iter()
                .map(|(_, pts)| {
                    pts.iter()
                        .filter(|p| p.0 >= f0 && p.0 <= f1)
                        .map(|&(f, a)| (f, db(a)))
                        .collect()
                })
                .collect();
            let top_db = in_range
                .iter()
                .flatten()
                .map(|p| p.1)
                .fold(f64::NEG_INFINITY, f64::max);
            let (y0, y1) = (top_db - 120.0, top_db + 5.0);
            let mut chart = ChartBuilder::on(area)
                .caption(format!("{} ({what})", self.title), ("sans-serif", 22))
                .margin(15)
                .x_label_area_size(45)
                .y_label_area_size(80)
                .build_cartesian_2d(f0..f1, y0..y1)
                .map_err(drawing)?;
            chart
                .configure_mesh()
                .x_desc("frequency (Hz)")
                .y_desc(format!("amplitude (dB re 1 {})", self.unit))
                .axis_desc_style(("sans-serif", 16))
                .label_style(("sans-serif", 13))
                .x_label_formatter(&|x| format!("{x:.0}"))
                .y_label_formatter(&|y| format!("{y:.0}"))
                .draw()
                .map_err(drawing)?;
            for (i, ((label, _), pts)) in self.series.iter().zip(in_range).enumerate() {
                let color = COLORS[i % COLORS.len()];
                line(
                    &mut chart,
                    pts.into_iter().map(|(f, d)| (f, d.max(y0))),
                    label,
                    color,
                )?;
            }
            light_legend(&mut chart, SeriesLabelPosition::UpperRight, 13)?;
        }
        Ok(())
    }
}

/// A chart of these figures: both axes f64.
type Chart<'a, DB> = ChartContext<'a, DB, Cartesian2d<RangedCoordf64, RangedCoordf64>>;

/// One labelled line series.
fn line<'a, DB: DrawingBackend + 'a>(
    chart: &mut Chart<'a, DB>,
    points: impl Iterator<Item = (f64, f64)>,
    label: &str,
    color: RGBColor,
) -> anyhow::Result<()> {
    chart
        .draw_series(LineSeries::new(points, color.stroke_width(1)))
        .map_err(drawing)?
        .label(label)
        .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], color.stroke_width(2)));
    Ok(())
}
