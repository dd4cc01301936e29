//! A parameter trend: a few measured points per series (markers joined by
//! lines) against a swept parameter, on linear or logarithmic axes. The
//! paper's eccentricity and rubbing-stiffness sweeps (Wang et al. 2019,
//! Figs. 16 and 17) have five and three points whose values span decades,
//! which a plain line chart hides.

use plotters::coord::Shift;
use plotters::coord::ranged1d::ValueFormatter;
use plotters::coord::types::RangedCoordf64;
use plotters::prelude::*;

use super::response::COLORS;
use super::ticks::plain;
use super::{Figure, drawing, light_legend};

/// One measured series of a trend.
pub struct TrendSeries {
    /// Legend label.
    pub label: String,
    /// (parameter, value) points, in the axis units.
    pub points: Vec<(f64, f64)>,
}

/// Series against a swept parameter; units in the axis labels.
pub struct TrendFigure {
    /// Title.
    pub title: String,
    /// x-axis label with unit.
    pub x_label: String,
    /// y-axis label with unit.
    pub y_label: String,
    /// Logarithmic axes (x, y); values must then be > 0.
    pub log: (bool, bool),
    /// Series to draw.
    pub series: Vec<TrendSeries>,
}

impl TrendFigure {
    /// The data range of one coordinate, padded (a factor on a log axis);
    /// `top` extra room above for the legend, as a share of the span.
    fn range(&self, pick: fn(&(f64, f64)) -> f64, log: bool, top: f64) -> (f64, f64) {
        let values = self.series.iter().flat_map(|s| s.points.iter().map(pick));
        let (lo, hi) = values.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
            (a.min(v), b.max(v))
        });
        if !(lo.is_finite() && hi.is_finite()) {
            return (1.0, 10.0);
        }
        if log {
            (lo / 1.5, hi * 1.5 * (hi / lo).powf(top))
        } else {
            let span = (hi - lo).max(1e-9 * hi.abs().max(1.0));
            (lo - 0.08 * span, hi + (0.08 + top) * span)
        }
    }

    fn chart<DB, X, Y>(
        &self,
        root: &DrawingArea<DB, Shift>,
        x: X,
        y: Y,
        spans: (f64, f64),
    ) -> anyhow::Result<()>
    where
        DB: DrawingBackend,
        X: Ranged<ValueType = f64> + ValueFormatter<f64>,
        Y: Ranged<ValueType = f64> + ValueFormatter<f64>,
    {
        let mut chart = ChartBuilder::on(root)
            .caption(&self.title, ("sans-serif", 24))
            .margin(20)
            .x_label_area_size(50)
            .y_label_area_size(90)
            .build_cartesian_2d(x, y)
            .map_err(drawing)?;
        let label = |v: f64, log: bool, span: f64| {
            if !log {
                return plain(v, span);
            }
            // A log axis labels 1, 2 and 5 × 10^n only (the others crowd),
            // each with the decimals of its own magnitude.
            let mantissa = v / 10f64.powf(v.log10().floor());
            let labelled = [1.0, 2.0, 5.0, 10.0]
                .iter()
                .any(|m| (mantissa / m - 1.0).abs() < 1e-6);
            if labelled { plain(v, v) } else { String::new() }
        };
        let (log_x, log_y) = self.log;
        chart
            .configure_mesh()
            .x_desc(&self.x_label)
            .y_desc(&self.y_label)
            .axis_desc_style(("sans-serif", 18))
            .label_style(("sans-serif", 14))
            .x_label_formatter(&|v| label(*v, log_x, spans.0))
            .y_label_formatter(&|v| label(*v, log_y, spans.1))
            .draw()
            .map_err(drawing)?;
        for (i, s) in self.series.iter().enumerate() {
            let color = COLORS[i % COLORS.len()];
            chart
                .draw_series(LineSeries::new(s.points.clone(), color.stroke_width(2)))
                .map_err(drawing)?
                .label(&s.label)
                .legend(move |(x, y)| {
                    PathElement::new(vec![(x, y), (x + 20, y)], color.stroke_width(2))
                });
            chart
                .draw_series(s.points.iter().map(|&p| Circle::new(p, 5, color.filled())))
                .map_err(drawing)?;
        }
        light_legend(&mut chart, SeriesLabelPosition::UpperLeft, 14)
    }
}

impl Figure for TrendFigure {
    fn size(&self) -> (u32, u32) {
        (1000, 700)
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> anyhow::Result<()> {
        root.fill(&WHITE).map_err(drawing)?;
        let (x0, x1) = self.range(|p| p.0, self.log.0, 0.0);
        let top = 0.04 * (self.series.len() as f64 + 1.0);
        let (y0, y1) = self.range(|p| p.1, self.log.1, top);
        let spans = (x1 - x0, y1 - y0);
        let lin = |a: f64, b: f64| -> RangedCoordf64 { (a..b).into() };
        let log = |a: f64, b: f64| -> LogCoord<f64> { (a..b).log_scale().into() };
        match self.log {
            (false, false) => self.chart(root, lin(x0, x1), lin(y0, y1), spans),
            (true, false) => self.chart(root, log(x0, x1), lin(y0, y1), spans),
            (false, true) => self.chart(root, lin(x0, x1), log(y0, y1), spans),
            (true, true) => self.chart(root, log(x0, x1), log(y0, y1), spans),
        }
    }
}
