//! The waterfall of one channel through varying speed: short-time spectra
//! as a colour map (dB) of frequency against time with the order lines of
//! both spools and the impact order N·f1 laid over them, the spool speeds
//! beside it, and below the order-tracked map (order of the inner spool
//! against time), where the impacts stand at order N as a vertical ridge.
//!
//! Colour: amplitude in dB over the 60 dB below each map's strongest cell
//! (its level in dB re 1 signal unit is in the map's caption), on the
//! viridis scale (perceptually uniform, readable in grey). Cells are pooled by their maximum to at
//! most 600 × 300 per map, so ridges survive and an SVG stays a few MB.

use plotters::coord::Shift;
use plotters::prelude::*;

use super::{Figure, drawing, light_legend};
use crate::features::order_tracking::{AngleSignal, ShaftAngle};
use crate::features::waterfall::{OrderMap, Spectrogram, slice_length_s};

/// Dynamic range of the colour scale (dB).
const RANGE_DB: f64 = 60.0;
/// Most cells drawn per map: columns (frequency or order) × rows (time).
const MAX_COLUMNS: usize = 600;
const MAX_ROWS: usize = 300;
/// Spool orders drawn (1×, 2×, 3×).
const SPOOL_ORDERS: [f64; 3] = [1.0, 2.0, 3.0];
/// Default top of the spectrogram over the fastest N·f1 (or, without a
/// blade count, over the fastest spool speed).
const TOP_OVER_IMPACT: f64 = 2.5;
const TOP_OVER_SPEED: f64 = 10.0;
/// Top of the order map over N (or 10 orders without a blade count).
const ORDERS_OVER_N: f64 = 1.5;
const ORDERS_WITHOUT_N: f64 = 10.0;

/// Revolutions per order-map slice wanted at least (1/16 order bins).
const MIN_ORDER_SLICE_REVOLUTIONS: usize = 16;

const INNER: RGBColor = RGBColor(255, 255, 255);
const OUTER: RGBColor = RGBColor(255, 150, 200);
const IMPACT: RGBColor = RGBColor(255, 60, 30);

/// What a waterfall needs: one channel's samples and the tach of each
/// spool, e.g. a simulated response held in memory.
#[derive(Debug, Clone, Copy)]
pub struct WaterfallInput<'a> {
    /// Samples (signal unit), uniformly at `sample_rate_hz` (Hz).
    pub signal: &'a [f64],
    pub sample_rate_hz: f64,
    /// Channel name and signal unit, for the title and the dB reference.
    pub channel: &'a str,
    pub unit: &'a str,
    /// Once-per-revolution pulse times of the inner (lp) spool (s from the
    /// first sample): the speeds and the order-tracked map follow it.
    pub inner_tach_s: &'a [f64],
    /// The same for the outer (hp) spool, if it has a tach.
    pub outer_tach_s: Option<&'a [f64]>,
    /// Blade count N of the inner rotor: the impact order N·f1.
    pub blades: Option<usize>,
    /// Top of the spectrogram (Hz); default 2.5 × the fastest N·f1.
    pub max_frequency_hz: Option<f64>,
    /// Slice length (s); default [`slice_length_s`] for the speeds seen.
    pub slice_s: Option<f64>,
}

/// A computed waterfall, ready to draw ([`super::save`]).
#[derive(Debug, Clone)]
pub struct WaterfallFigure {
    /// Title line.
    pub title: String,
    /// Signal unit (dB reference).
    pub unit: String,
    pub spectrogram: Spectrogram,
    /// Inner and outer spool speed (Hz) at each spectrogram slice.
    pub inner_speed_hz: Vec<f64>,
    pub outer_speed_hz: Option<Vec<f64>>,
    /// Order-tracked map on the inner spool's angle.
    pub orders: OrderMap,
    /// Outer over inner speed at each order-map slice (its orders sit at
    /// k × this ratio on the inner-order axis).
    pub order_ratio: Option<Vec<f64>>,
    pub blades: Option<usize>,
}

impl WaterfallInput<'_> {
    /// Computes the spectrogram, the speeds and the order map.
    ///
    /// ```
    /// use rubsim::features::synthetic::SpeedProfile;
    /// use rubsim::plot::WaterfallInput;
    /// let fs = 4096.0;
    /// let ramp = SpeedProfile::Ramp { start_hz: 20.0, end_hz: 30.0, duration_s: 4.0 };
    /// let mut x = vec![0.0; 4 * 4096];
    /// ramp.add_order(&mut x, fs, 1.0, 1.0);
    /// let tach = ramp.pulses(4.0);
    /// let input = WaterfallInput {
    ///     signal: &x, sample_rate_hz: fs, channel: "casing", unit: "m/s^2",
    ///     inner_tach_s: &tach, outer_tach_s: None, blades: Some(6),
    ///     max_frequency_hz: None, slice_s: None,
    /// };
    /// let figure = input.figure().unwrap();
    /// assert!(figure.spectrogram.times_s.len() > 10);
    /// // rubsim::plot::save(std::path::Path::new("waterfall.png"), &figure)
    /// ```
    pub fn figure(&self) -> anyhow::Result<WaterfallFigure> {
        let fs = self.sample_rate_hz;
        let inner = ShaftAngle::from_pulses("inner_tach_s", self.inner_tach_s)?;
        let outer = (self.outer_tach_s)
            .map(|p| ShaftAngle::from_pulses("outer_tach_s", p))
            .transpose()?;
        let (inner_slow, inner_fast) = inner.speed_range_hz();
        let outer_range = outer.as_ref().map(ShaftAngle::speed_range_hz);
        let slowest = outer_range.map_or(inner_slow, |(lo, _)| lo.min(inner_slow));
        let fastest = outer_range.map_or(inner_fast, |(_, hi)| hi.max(inner_fast));
        let top_inner_order = self.blades.map_or(3.0, |n| n as f64);
        let sweep = (top_inner_order * inner.sweep_rate_hz_per_s()).max(
            outer
                .as_ref()
                .map_or(0.0, |o| SPOOL_ORDERS[2] * o.sweep_rate_hz_per_s()),
        );
        let record_s = self.signal.len() as f64 / fs;
        let slice_s = (self.slice_s).unwrap_or_else(|| slice_length_s(slowest, sweep, record_s));
        let max_frequency_hz = self.max_frequency_hz.unwrap_or_else(|| {
            let top = self.blades.map_or(TOP_OVER_SPEED * fastest, |n| {
                TOP_OVER_IMPACT * n as f64 * inner_fast
            });
            top.min(0.5 * fs)
        });
        let spectrogram = Spectrogram::new(self.signal, fs, slice_s, max_frequency_hz)?;
        let speeds = |a: &ShaftAngle| spectrogram.times_s.iter().map(|&t| a.speed_hz(t)).collect();
        let max_order = self
            .blades
            .map_or(ORDERS_WITHOUT_N, |n| ORDERS_OVER_N * n as f64);
        let resampled = AngleSignal::new(self.signal, fs, &inner, max_order)?;
        let mean_inner_hz = inner.revolution_count() as f64 / (inner.span_s().1 - inner.span_s().0);
        // The slice's revolutions, but at least 16 (1/16 order between
        // bins) while that leaves 4 slices: in the angle domain nothing
        // smears, so resolution in order costs nothing but time.
        let revolutions = inner.revolution_count();
        let slice_revolutions = ((slice_s * mean_inner_hz).round() as usize)
            .max(MIN_ORDER_SLICE_REVOLUTIONS.min(revolutions / 4))
            .clamp(4, revolutions.max(4));
        let orders = OrderMap::new(&resampled, &inner, slice_revolutions, max_order)?;
        let order_ratio = outer.as_ref().map(|o| {
            (orders.times_s.iter())
                .map(|&t| o.speed_hz(t) / inner.speed_hz(t))
                .collect()
        });
        Ok(WaterfallFigure {
            title: format!(
                "{}: waterfall, Hann {:.0} ms slices every {:.0} ms, Δf = {:.2} Hz",
                self.channel,
                1e3 * spectrogram.slice_s,
                1e3 * spectrogram.hop_s,
                spectrogram.resolution_hz
            ),
            unit: self.unit.to_owned(),
            inner_speed_hz: speeds(&inner),
            outer_speed_hz: outer.as_ref().map(speeds),
            spectrogram,
            orders,
            order_ratio,
            blades: self.blades,
        })
    }
}

/// A map to draw: cell values (dB) per time row and x column; column c
/// spans x from c · `x_step` − `half_bin` to (c + 1) · `x_step` − `half_bin`
/// (its first bin's centre minus half a bin to its last bin's plus half);
/// rows are centred on `times_s`, `row_s` high.
struct Map {
    db: Vec<Vec<f64>>,
    x_step: f64,
    half_bin: f64,
    times_s: Vec<f64>,
    row_s: f64,
}

impl Map {
    /// `amplitudes` (signal unit) in dB, pooled by the maximum to at most
    /// `MAX_COLUMNS` × `MAX_ROWS`.
    fn pooled(amplitudes: &[Vec<f64>], x_step: f64, times_s: &[f64], row_s: f64) -> Map {
        let columns = amplitudes.first().map_or(0, Vec::len);
        let (cg, rg) = (
            columns.div_ceil(MAX_COLUMNS),
            amplitudes.len().div_ceil(MAX_ROWS),
        );
        let db = (amplitudes.chunks(rg.max(1)))
            .map(|rows| {
                (0..columns.div_ceil(cg.max(1)))
                    .map(|c| {
                        let peak = (rows.iter())
                            .flat_map(|r| r[c * cg..((c + 1) * cg).min(columns)].iter())
                            .fold(0.0_f64, |m, &a| m.max(a));
                        20.0 * peak.max(1e-300).log10()
                    })
                    .collect()
            })
            .collect();
        let times_s = (times_s.chunks(rg.max(1)))
            .map(|t| 0.5 * (t[0] + t[t.len() - 1]))
            .collect();
        Map {
            db,
            x_step: x_step * cg.max(1) as f64,
            half_bin: 0.5 * x_step,
            times_s,
            row_s: row_s * rg.max(1) as f64,
        }
    }

    fn top_db(&self) -> f64 {
        self.db
            .iter()
            .flatten()
            .fold(f64::NEG_INFINITY, |m, &d| m.max(d))
    }
}

/// Viridis (matplotlib's default map), 9 stops; `v` in [0, 1].
fn viridis(v: f64) -> RGBColor {
    const STOPS: [(u8, u8, u8); 9] = [
        (68, 1, 84),
        (71, 44, 122),
        (59, 81, 139),
        (44, 113, 142),
        (33, 144, 141),
        (39, 173, 129),
        (92, 200, 99),
        (170, 220, 50),
        (253, 231, 37),
    ];
    let x = v.clamp(0.0, 1.0) * (STOPS.len() - 1) as f64;
    let i = (x.floor() as usize).min(STOPS.len() - 2);
    let w = x - i as f64;
    let mix = |a: u8, b: u8| (a as f64 + (b as f64 - a as f64) * w).round() as u8;
    let (a, b) = (STOPS[i], STOPS[i + 1]);
    RGBColor(mix(a.0, b.0), mix(a.1, b.1), mix(a.2, b.2))
}

/// Tick label of `v` on an axis spanning `span`: two decimals more than
/// the span's leading digit, trailing zeros dropped ("0.5", "1", "1.5").
fn tick(v: f64, span: f64) -> String {
    let decimals = (2.0 - span.log10().floor()).max(0.0) as usize;
    let text = format!("{v:.decimals$}");
    let text = if text.contains('.') {
        text.trim_end_matches('0').trim_end_matches('.')
    } else {
        &text
    };
    if text == "-0" {
        "0".into()
    } else {
        text.into()
    }
}

type Chart<'a, DB> = ChartContext<
    'a,
    DB,
    Cartesian2d<plotters::coord::types::RangedCoordf64, plotters::coord::types::RangedCoordf64>,
>;

impl Figure for WaterfallFigure {
    fn size(&self) -> (u32, u32) {
        (1600, 1400)
    }

    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> anyhow::Result<()> {
        root.fill(&WHITE).map_err(drawing)?;
        let root = root.margin(12, 0, 0, 0);
        let root = root
            .titled(&self.title, ("sans-serif", 26))
            .map_err(drawing)?;
        let s = &self.spectrogram;
        let o = &self.orders;
        let spectra = Map::pooled(&s.amplitudes, s.resolution_hz, &s.times_s, s.hop_s);
        let order_row_s = o
            .times_s
            .windows(2)
            .map(|w| w[1] - w[0])
            .fold(0.0, f64::max);
        let orders = Map::pooled(&o.amplitudes, o.resolution_orders, &o.times_s, order_row_s);

        let (width, height) = root.dim_in_pixel();
        let (upper, lower) = root.split_vertically(height / 2);
        let side = 300;
        let (spectrum_area, speed_area) = upper.split_horizontally(width - side);
        let (order_area, bar_area) = lower.split_horizontally(width - side);
        let times = (
            s.times_s[0] - 0.5 * s.hop_s,
            s.times_s[s.times_s.len() - 1] + 0.5 * s.hop_s,
        );
        self.draw_spectrogram(&spectrum_area, &spectra, times)?;
        self.draw_speeds(&speed_area, times)?;
        self.draw_orders(&order_area, &orders, times)?;
        draw_colour_bar(&bar_area)
    }
}

impl WaterfallFigure {
    /// What 0 dB of `map`'s colours is.
    fn reference(&self, map: &Map) -> String {
        format!("0 dB = {:.1} dB re 1 {}", map.top_db(), self.unit)
    }

    fn draw_spectrogram<DB: DrawingBackend>(
        &self,
        area: &DrawingArea<DB, Shift>,
        map: &Map,
        times: (f64, f64),
    ) -> anyhow::Result<()> {
        let s = &self.spectrogram;
        let f_max = (s.amplitudes[0].len() - 1) as f64 * s.resolution_hz;
        let khz = f_max >= 2000.0;
        let scale = if khz { 1e-3 } else { 1.0 };
        let mut chart = map_panel(
            area,
            format!("short-time spectra; {}", self.reference(map)),
            (
                f_max,
                if khz {
                    "frequency (kHz)"
                } else {
                    "frequency (Hz)"
                },
                &|f| tick(f * scale, f_max * scale),
            ),
            times,
            map,
        )?;
        let spool_lines = |speeds: &[f64]| -> Vec<Vec<(f64, f64)>> {
            SPOOL_ORDERS
                .iter()
                .map(|k| {
                    (speeds.iter().zip(&s.times_s))
                        .map(|(f, &t)| (k * f, t))
                        .collect()
                })
                .collect()
        };
        let mut lines = vec![LineFamily {
            label: "1×, 2×, 3× inner spool (f1, from the lp tach)".to_owned(),
            colour: INNER,
            dashed: false,
            lines: spool_lines(&self.inner_speed_hz),
        }];
        if let Some(outer) = &self.outer_speed_hz {
            lines.push(LineFamily {
                label: "1×, 2×, 3× outer spool (f2, from the hp tach)".to_owned(),
                colour: OUTER,
                dashed: true,
                lines: spool_lines(outer),
            });
        }
        if let Some(n) = self.blades {
            let impact = (self.inner_speed_hz.iter().zip(&s.times_s))
                .map(|(f, &t)| (n as f64 * f, t))
                .collect();
            lines.push(LineFamily {
                label: format!("N·f1 = {n}× inner: blade impacts"),
                colour: IMPACT,
                dashed: true,
                lines: vec![impact],
            });
        }
        draw_lines(&mut chart, lines)?;
        legend(&mut chart)
    }

    fn draw_speeds<DB: DrawingBackend>(
        &self,
        area: &DrawingArea<DB, Shift>,
        times: (f64, f64),
    ) -> anyhow::Result<()> {
        let rpm = |f: &[f64]| -> Vec<f64> { f.iter().map(|f| 60.0 * f).collect() };
        let inner = rpm(&self.inner_speed_hz);
        let outer = self.outer_speed_hz.as_deref().map(rpm);
        let all = inner.iter().chain(outer.iter().flatten());
        let (lo, hi) = all.fold((f64::INFINITY, 0.0_f64), |(lo, hi), &v| {
            (lo.min(v), hi.max(v))
        });
        let pad = (0.05 * (hi - lo)).max(0.01 * hi);
        let (lo, hi) = (lo - pad, hi + pad);
        let mut chart = ChartBuilder::on(area)
            .caption("spool speeds", ("sans-serif", 20))
            .margin(12)
            .x_label_area_size(50)
            .y_label_area_size(10)
            .build_cartesian_2d(lo..hi, times.0..times.1)
            .map_err(drawing)?;
        chart
            .configure_mesh()
            .x_desc("speed (rpm)")
            .x_labels(4)
            .axis_desc_style(("sans-serif", 18))
            .label_style(("sans-serif", 15))
            .x_label_formatter(&|v| format!("{v:.0}"))
            .y_label_formatter(&|_| String::new())
            .draw()
            .map_err(drawing)?;
        let t = &self.spectrogram.times_s;
        let mut series = vec![("inner (lp)", RGBColor(0, 0, 0), inner)];
        if let Some(outer) = outer {
            series.push(("outer (hp)", RGBColor(200, 40, 120), outer));
        }
        for (label, colour, values) in series {
            chart
                .draw_series(LineSeries::new(
                    values.into_iter().zip(t.iter().copied()),
                    colour.stroke_width(2),
                ))
                .map_err(drawing)?
                .label(label)
                .legend(move |(x, y)| {
                    PathElement::new(vec![(x, y), (x + 20, y)], colour.stroke_width(2))
                });
        }
        light_legend(&mut chart, SeriesLabelPosition::LowerRight, 15)
    }

    fn draw_orders<DB: DrawingBackend>(
        &self,
        area: &DrawingArea<DB, Shift>,
        map: &Map,
        times: (f64, f64),
    ) -> anyhow::Result<()> {
        let o = &self.orders;
        let top = (o.amplitudes[0].len() - 1) as f64 * o.resolution_orders;
        let mut chart = map_panel(
            area,
            format!(
                "order-tracked (resampled to the inner-spool angle): {} revolutions per slice, Δorder = 1/{}; {}",
                o.slice_revolutions,
                o.slice_revolutions,
                self.reference(map)
            ),
            (
                top,
                "order of the inner spool (cycles per revolution)",
                &|v| tick(v, top),
            ),
            times,
            map,
        )?;
        let vertical = |k: f64| vec![(k, times.0), (k, times.1)];
        let mut lines = vec![LineFamily {
            label: "1×, 2×, 3× inner spool".to_owned(),
            colour: INNER,
            dashed: false,
            lines: SPOOL_ORDERS.iter().map(|&k| vertical(k)).collect(),
        }];
        if let Some(ratio) = &self.order_ratio {
            lines.push(LineFamily {
                label: "1×, 2×, 3× outer spool (k f2/f1)".to_owned(),
                colour: OUTER,
                dashed: true,
                lines: SPOOL_ORDERS
                    .iter()
                    .map(|k| {
                        (ratio.iter().zip(&o.times_s))
                            .map(|(r, &t)| (k * r, t))
                            .collect()
                    })
                    .collect(),
            });
        }
        if let Some(n) = self.blades {
            lines.push(LineFamily {
                label: format!("order N = {n}: blade impacts"),
                colour: IMPACT,
                dashed: true,
                lines: vec![vertical(n as f64)],
            });
        }
        draw_lines(&mut chart, lines)?;
        legend(&mut chart)
    }
}

/// The map's cells as filled rectangles, coloured by dB below its
/// strongest cell.
/// A map panel: `caption` above, x from 0 to `x.0` described by `x.1`
/// with tick labels `x.2`, time (s) over `times` up the y axis, the cells
/// of `map` drawn; the lines go on top.
fn map_panel<'a, DB: DrawingBackend + 'a>(
    area: &'a DrawingArea<DB, Shift>,
    caption: String,
    x: (f64, &str, &dyn Fn(f64) -> String),
    times: (f64, f64),
    map: &Map,
) -> anyhow::Result<Chart<'a, DB>> {
    let (x_top, x_desc, x_tick) = x;
    let mut chart = ChartBuilder::on(area)
        .caption(caption, ("sans-serif", 20))
        .margin(12)
        .x_label_area_size(50)
        .y_label_area_size(70)
        .build_cartesian_2d(0.0..x_top, times.0..times.1)
        .map_err(drawing)?;
    let time_span = times.1 - times.0;
    chart
        .configure_mesh()
        .disable_mesh()
        .x_desc(x_desc)
        .y_desc("time (s)")
        .axis_desc_style(("sans-serif", 18))
        .label_style(("sans-serif", 15))
        .x_label_formatter(&|v| x_tick(*v))
        .y_label_formatter(&|t| tick(*t, time_span))
        .draw()
        .map_err(drawing)?;
    draw_cells(&mut chart, map)?;
    Ok(chart)
}

fn draw_cells<'a, DB: DrawingBackend + 'a>(
    chart: &mut Chart<'a, DB>,
    map: &Map,
) -> anyhow::Result<()> {
    let top_db = map.top_db();
    let cells = map.db.iter().zip(&map.times_s).flat_map(|(row, &t)| {
        row.iter().enumerate().map(move |(c, &db)| {
            let x0 = (c as f64 * map.x_step - map.half_bin).max(0.0);
            let colour = viridis((db - top_db + RANGE_DB) / RANGE_DB);
            Rectangle::new(
                [
                    (x0, t - 0.5 * map.row_s),
                    (
                        (c + 1) as f64 * map.x_step - map.half_bin,
                        t + 0.5 * map.row_s,
                    ),
                ],
                colour.filled(),
            )
        })
    });
    chart.draw_series(cells).map_err(drawing)?;
    Ok(())
}

/// Order lines of one kind, named once in the legend.
struct LineFamily {
    label: String,
    colour: RGBColor,
    dashed: bool,
    /// Polylines (x, time s).
    lines: Vec<Vec<(f64, f64)>>,
}

/// Overlays the line families.
fn draw_lines<'a, DB: DrawingBackend + 'a>(
    chart: &mut Chart<'a, DB>,
    families: Vec<LineFamily>,
) -> anyhow::Result<()> {
    for LineFamily {
        label,
        colour,
        dashed,
        lines,
    } in families
    {
        // Thin and a little transparent: the ridge under a line stays visible.
        let style = colour.mix(0.8).stroke_width(if dashed { 2 } else { 1 });
        for (i, line) in lines.into_iter().enumerate() {
            let drawn = if dashed {
                chart.draw_series(DashedLineSeries::new(line, 10, 6, style))
            } else {
                chart.draw_series(LineSeries::new(line, style))
            }
            .map_err(drawing)?;
            if i == 0 {
                drawn.label(label.clone()).legend(move |(x, y)| {
                    PathElement::new(vec![(x, y), (x + 24, y)], colour.stroke_width(3))
                });
            }
        }
    }
    Ok(())
}

/// The legend, upper left, on a dark box so the white and pink line
/// samples show.
fn legend<'a, DB: DrawingBackend + 'a>(chart: &mut Chart<'a, DB>) -> anyhow::Result<()> {
    chart
        .configure_series_labels()
        .position(SeriesLabelPosition::UpperLeft)
        .background_style(RGBColor(40, 40, 40).mix(0.85))
        .border_style(WHITE)
        .label_font(("sans-serif", 16).into_font().color(&WHITE))
        .draw()
        .map_err(drawing)
}

/// The colour scale: dB below each map's strongest cell, over `RANGE_DB`
/// (the captions give each map's 0 dB in the signal unit).
fn draw_colour_bar<DB: DrawingBackend>(area: &DrawingArea<DB, Shift>) -> anyhow::Result<()> {
    let (lo, hi) = (-RANGE_DB, 0.0);
    let mut chart = ChartBuilder::on(area)
        .caption("dB re each map's 0 dB", ("sans-serif", 18))
        .margin_top(40)
        .margin_bottom(60)
        .margin_left(60)
        .margin_right(150)
        .y_label_area_size(60)
        .build_cartesian_2d(0.0..1.0, lo..hi)
        .map_err(drawing)?;
    chart
        .configure_mesh()
        .disable_mesh()
        .disable_x_axis()
        .label_style(("sans-serif", 15))
        .y_label_formatter(&|v| format!("{v:.0}"))
        .draw()
        .map_err(drawing)?;
    let steps = 120;
    let step = RANGE_DB / steps as f64;
    chart
        .draw_series((0..steps).map(|i| {
            let db = lo + i as f64 * step;
            Rectangle::new(
                [(0.0, db), (1.0, db + step)],
                viridis((i as f64 + 0.5) / steps as f64).filled(),
            )
        }))
        .map_err(drawing)?;
    Ok(())
}
