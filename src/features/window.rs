//! Spectral windows as cosine sums in periodic (DFT-even) form,
//! w[n] = Σ_k (−1)^k a_k cos(2π k n / N), with the window's transform near
//! its main lobe, used to correct peak amplitude and frequency between bins.

use std::cell::RefCell;
use std::collections::HashMap;
use std::f64::consts::PI;
use std::rc::Rc;

/// Window samples by (window, length).
type Cache = HashMap<(Window, usize), Rc<WindowSamples>>;

/// Lengths kept per thread: the record, envelope and Welch lengths of a
/// feature run are a handful, but an order spectrum's length (whole
/// revolutions × samples per revolution) differs from record to record, and
/// an unbounded cache grew by one window per record.
const CACHE_CAPACITY: usize = 64;

thread_local! {
    /// Computed once per thread and length.
    static CACHE: RefCell<Cache> = RefCell::new(HashMap::new());
}

/// The samples of a window of one length and the two sums its scalings
/// use: Σw (the amplitude scale) and Σw² (power scale, ENBW). Summed once
/// when computed: two serial sums over a 51 200-sample window on every
/// spectrum were a tenth of the feature table's time.
#[derive(Debug, Clone, PartialEq)]
pub struct WindowSamples {
    pub values: Box<[f64]>,
    /// Σ w[n] (coherent gain × length).
    pub sum: f64,
    /// Σ w[n]².
    pub sum_of_squares: f64,
}

/// A spectral window.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum Window {
    /// No taper: best resolution, 36 % scalloping loss between bins.
    Rectangular,
    /// Hann: the general-purpose default (ENBW 1.5 bins).
    #[default]
    Hann,
    /// Flat-top HFT95 (Heinzel, Rüdiger & Schilling 2002): a tone reads
    /// within ±0.05 % anywhere between bins, sidelobes −95 dB, ENBW 3.81
    /// bins. (MATLAB's `flattopwin` scallops by 0.11 %.)
    FlatTop,
}

impl Window {
    /// Stable lower-case name.
    pub fn name(self) -> &'static str {
        match self {
            Window::Rectangular => "rectangular",
            Window::Hann => "hann",
            Window::FlatTop => "flattop",
        }
    }

    /// Cosine-sum coefficients a_k (all positive; only their ratios matter).
    fn cosine_terms(self) -> &'static [f64] {
        match self {
            Window::Rectangular => &[1.0],
            Window::Hann => &[0.5, 0.5],
            Window::FlatTop => &[1.0, 1.938_337_9, 1.304_520_2, 0.402_827_0, 0.035_066_5],
        }
    }

    /// The `n` window samples and their sums (cached per thread, window
    /// and length).
    ///
    /// ```
    /// use rubsim::features::window::Window;
    /// let w = Window::Hann.samples(8);
    /// assert_eq!(w.values[0], 0.0);
    /// assert!((w.sum - 4.0).abs() < 1e-12 && (w.sum_of_squares - 3.0).abs() < 1e-12);
    /// ```
    pub fn samples(self, n: usize) -> Rc<WindowSamples> {
        CACHE.with(|c| {
            let mut cache = c.borrow_mut();
            if cache.len() >= CACHE_CAPACITY && !cache.contains_key(&(self, n)) {
                cache.clear();
            }
            cache
                .entry((self, n))
                .or_insert_with(|| {
                    let values = self.compute(n);
                    Rc::new(WindowSamples {
                        sum: values.iter().sum(),
                        sum_of_squares: values.iter().map(|w| w * w).sum(),
                        values,
                    })
                })
                .clone()
        })
    }

    fn compute(self, n: usize) -> Box<[f64]> {
        let terms = self.cosine_terms();
        (0..n)
            .map(|i| {
                let phase = 2.0 * PI * i as f64 / n as f64;
                terms
                    .iter()
                    .enumerate()
                    .map(|(k, a)| {
                        let sign = if k % 2 == 0 { 1.0 } else { -1.0 };
                        sign * a * (k as f64 * phase).cos()
                    })
                    .sum()
            })
            .collect()
    }

    /// Offset δ ∈ [0, ½] (bins) of a tone from the larger of two adjacent
    /// bins, from their amplitude ratio r = |W(1−δ)|/|W(δ)| ≤ 1: closed
    /// forms for rectangular (δ = r/(1+r)) and Hann (δ = (2r−1)/(1+r),
    /// Grandke 1983), bisection on [`Window::response`] otherwise. Ratios
    /// outside the window's range (noise) pin δ to an end.
    pub fn bin_offset(self, ratio: f64) -> f64 {
        let delta = match self {
            Window::Rectangular => ratio / (1.0 + ratio),
            Window::Hann => (2.0 * ratio - 1.0) / (1.0 + ratio),
            Window::FlatTop => {
                let (mut lo, mut hi) = (0.0_f64, 0.5_f64);
                for _ in 0..32 {
                    let mid = 0.5 * (lo + hi);
                    if self.response(1.0 - mid) / self.response(mid) < ratio {
                        lo = mid;
                    } else {
                        hi = mid;
                    }
                }
                0.5 * (lo + hi)
            }
        };
        delta.clamp(0.0, 0.5)
    }

    /// |W(δ)| / |W(0)|: the gain for a tone `offset_bins` bins away from a
    /// bin centre (large-N form, W(δ) ∝ Σ a_k [sinc(δ−k) + sinc(δ+k)] / 2;
    /// the relative error is O((δ/N)²)).
    pub fn response(self, offset_bins: f64) -> f64 {
        let terms = self.cosine_terms();
        let sum: f64 = terms
            .iter()
            .enumerate()
            .map(|(k, a)| {
                if k == 0 {
                    a * sinc(offset_bins)
                } else {
                    let k = k as f64;
                    0.5 * a * (sinc(offset_bins - k) + sinc(offset_bins + k))
                }
            })
            .sum();
        (sum / terms[0]).abs()
    }
}

/// Normalised sinc, sin(πx)/(πx).
fn sinc(x: f64) -> f64 {
    if x.abs() < 1e-12 {
        1.0
    } else {
        (PI * x).sin() / (PI * x)
    }
}
