//! Plain tick labels: as many decimals as the axis span needs and no
//! exponent (`1.95`, `0.004`, `1200`), so a reader sees the value in the
//! axis unit without decoding `1.950e0`. The caller picks the unit
//! (mm, ms, kHz, …) so that the values stay readable.

/// The label of `value` on an axis spanning `span` (same unit): decimals
/// for about ten ticks across the span, at most 6; `-0` prints as `0`.
///
/// ```
/// use rubsim::plot::ticks::plain;
/// assert_eq!(plain(1.95, 0.1), "1.95");
/// assert_eq!(plain(1200.0, 1200.0), "1200");
/// assert_eq!(plain(-0.0001, 0.04), "0.000");
/// ```
pub fn plain(value: f64, span: f64) -> String {
    let step = (span.abs() / 10.0).max(f64::MIN_POSITIVE);
    let decimals = (-step.log10().floor()).clamp(0.0, 6.0) as usize;
    let text = format!("{value:.decimals$}");
    if text
        .trim_start_matches('-')
        .chars()
        .all(|c| c == '0' || c == '.')
    {
        text.trim_start_matches('-').to_string()
    } else {
        text
    }
}
