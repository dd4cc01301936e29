//! The Campbell diagram: whirl branches (forward solid, backward dashed),
//! the 1× lines of both spools, and the critical speeds marked.

use plotters::coord::Shift;
use plotters::prelude::*;

use super::{Figure, drawing, light_legend};
use crate::modal::{Campbell, Excitation, Whirl};
use crate::units::hz_from_rpm;

const FORWARD: RGBColor = RGBColor(31, 119, 180);
const BACKWARD: RGBColor = RGBColor(214, 39, 40);
const OUTER_LINE: RGBColor = RGBColor(120, 120, 120);

/// A Campbell diagram ready to draw.
pub struct CampbellFigure<'a> {
    /// The computed diagram.
    pub campbell: &'a Campbell,
    /// Title line (model name).
    pub title: String,
}

impl Figure for CampbellFigure<'_> {
    fn size(&self) -> (u32, u32) {
        (1200, 800)
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> anyhow::Result<()> {
        let c = self.campbell;
        root.fill(&WHITE).map_err(drawing)?;
        let (x0, x1) = (
            *c.speeds_rpm.first().unwrap_or(&0.0),
            *c.speeds_rpm.last().unwrap_or(&1.0),
        );
        let f_max = c
            .branches
            .iter()
            .flat_map(|b| b.points.iter().map(|p| p.frequency_hz))
            .fold(hz_from_rpm(x1) * c.ratio.max(1.0), f64::max)
            * 1.05;
        let mut chart = ChartBuilder::on(root)
            .caption(
                format!("Campbell diagram: {} (κ = Ω2/Ω1 = {})", self.title, c.ratio),
                ("sans-serif", 26),
            )
            .margin(20)
            .x_label_area_size(55)
            .y_label_area_size(75)
            .build_cartesian_2d(x0..x1.max(x0 + 1.0), 0.0..f_max)
            .map_err(drawing)?;
        chart
            .configure_mesh()
            .x_desc("inner-spool speed Ω1 (rpm)")
            .y_desc("whirl frequency (Hz)")
            .axis_desc_style(("sans-serif", 20))
            .label_style(("sans-serif", 16))
            .x_label_formatter(&|x| format!("{x:.0}"))
            .y_label_formatter(&|y| format!("{y:.0}"))
            .draw()
            .map_err(drawing)?;

        let mut forward_labelled = false;
        let mut backward_labelled = false;
        for b in &c.branches {
            let pts: Vec<(f64, f64)> = b
                .points
                .iter()
                .map(|p| (p.speed_rpm, p.frequency_hz))
                .collect();
            let series = match b.whirl {
                Whirl::Forward => chart.draw_series(LineSeries::new(pts, FORWARD.stroke_width(2))),
                Whirl::Backward | Whirl::Mixed => {
                    chart.draw_series(DashedLineSeries::new(pts, 8, 5, BACKWARD.stroke_width(2)))
                }
            }
            .map_err(drawing)?;
            let first = match b.whirl {
                Whirl::Forward => !std::mem::replace(&mut forward_labelled, true),
                Whirl::Backward | Whirl::Mixed => !std::mem::replace(&mut backward_labelled, true),
            };
            if first {
                let (label, color) = match b.whirl {
                    Whirl::Forward => ("forward whirl", FORWARD),
                    Whirl::Backward | Whirl::Mixed => ("backward whirl", BACKWARD),
                };
                series.label(label).legend(move |(x, y)| {
                    PathElement::new(vec![(x, y), (x + 20, y)], color.stroke_width(2))
                });
            }
        }

        for (excitation, order) in [(Excitation::Inner1x, 1.0), (Excitation::Outer1x, c.ratio)] {
            let line = vec![(x0, order * hz_from_rpm(x0)), (x1, order * hz_from_rpm(x1))];
            let (label, color) = match excitation {
                Excitation::Inner1x => ("1× inner spool (Ω1)", BLACK),
                Excitation::Outer1x => ("1× outer spool (Ω2 = κΩ1)", OUTER_LINE),
            };
            chart
                .draw_series(LineSeries::new(line, color.stroke_width(1)))
                .map_err(drawing)?
                .label(label)
                .legend(move |(x, y)| {
                    PathElement::new(vec![(x, y), (x + 20, y)], color.stroke_width(1))
                });
        }

        let marks: Vec<_> = c
            .critical_speeds
            .iter()
            .filter(|k| k.whirl == Whirl::Forward)
            .collect();
        chart
            .draw_series(
                marks
                    .iter()
                    .map(|k| Circle::new((k.speed_rpm, k.frequency_hz), 6, BLACK.filled())),
            )
            .map_err(drawing)?
            .label("critical speed (forward whirl on a 1× line)")
            .legend(|(x, y)| Circle::new((x + 10, y), 5, BLACK.filled()));
        chart
            .draw_series(marks.iter().map(|k| {
                Text::new(
                    format!("{:.0} rpm", k.speed_rpm),
                    (k.speed_rpm, k.frequency_hz + 0.015 * f_max),
                    ("sans-serif", 15),
                )
            }))
            .map_err(drawing)?;
        light_legend(&mut chart, SeriesLabelPosition::UpperLeft, 16)
    }
}
