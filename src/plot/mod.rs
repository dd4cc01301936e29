//! Figures as PNG or SVG, chosen by the output file's extension.
//!
//! Text needs a font: DejaVu Sans (the `dejavu` crate) is embedded and
//! registered once, so plots render the same on every machine.

mod campbell;
mod response;
pub mod ticks;
mod trend;
pub mod waterfall;

pub use campbell::CampbellFigure;
pub use response::{LineFigure, Series, SpectrumFigure};
pub use trend::{TrendFigure, TrendSeries};
pub use waterfall::{WaterfallFigure, WaterfallInput};

use std::path::Path;
use std::sync::Once;

use plotters::coord::Shift;
use plotters::prelude::*;

/// Something drawable on any plotters backend.
pub trait Figure {
    /// Pixel size (width, height).
    fn size(&self) -> (u32, u32);
    /// Draws onto `root`.
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> anyhow::Result<()>;
}

/// The legend box most figures use: white, framed, at `position`, in a
/// font of `size` px.
pub(crate) fn light_legend<'a, DB, CT>(
    chart: &mut ChartContext<'a, DB, CT>,
    position: SeriesLabelPosition,
    size: u32,
) -> anyhow::Result<()>
where
    DB: DrawingBackend + 'a,
    CT: plotters::coord::CoordTranslate,
{
    chart
        .configure_series_labels()
        .position(position)
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .label_font(("sans-serif", size))
        .draw()
        .map_err(drawing)
}

/// Image formats, chosen by file extension.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Format {
    /// `.png`
    Png,
    /// `.svg`
    Svg,
}

/// The image format of an output path, or an error naming what is allowed.
pub fn format_of(path: &Path) -> anyhow::Result<Format> {
    let ext = path
        .extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase);
    match ext.as_deref() {
        Some("png") => Ok(Format::Png),
        Some("svg") => Ok(Format::Svg),
        _ => anyhow::bail!(
            "{}: output file extension: allowed: .png or .svg",
            path.display()
        ),
    }
}

/// Writes a figure to `path`, `.png` or `.svg`, atomically (only a new
/// path or a regular file is replaced; see [`crate::atomic`]).
pub fn save(path: &Path, figure: &impl Figure) -> anyhow::Result<()> {
    let format = format_of(path)?;
    crate::atomic::write_with(path, |temp| draw_to(temp, format, figure)).map_err(|e| {
        if e.is::<crate::atomic::WriteError>() {
            e
        } else {
            anyhow::anyhow!("{}: cannot write the plot: {e}", path.display())
        }
    })
}

/// Draws a figure into the file `path` in `format`.
fn draw_to(path: &Path, format: Format, figure: &impl Figure) -> anyhow::Result<()> {
    register_font();
    let written = match format {
        Format::Png => {
            let root = BitMapBackend::new(path, figure.size()).into_drawing_area();
            figure.draw(&root)?;
            root.present().map_err(|e| e.to_string())
        }
        Format::Svg => {
            let root = SVGBackend::new(path, figure.size()).into_drawing_area();
            figure.draw(&root)?;
            root.present().map_err(|e| e.to_string())
        }
    };
    written.map_err(anyhow::Error::msg)
}

/// Turns a plotters drawing error into an anyhow error.
fn drawing<E: std::error::Error + Send + Sync>(e: DrawingAreaErrorKind<E>) -> anyhow::Error {
    anyhow::anyhow!("drawing failed: {e}")
}

fn register_font() {
    static ONCE: Once = Once::new();
    ONCE.call_once(|| {
        plotters::style::register_font("sans-serif", FontStyle::Normal, dejavu::sans::regular())
            .unwrap_or_else(|_| panic!("the embedded DejaVu Sans font is a valid font"));
    });
}
