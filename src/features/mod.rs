//! Feature extractors: what a diagnostician computes on a casing signal.
//! SI units (s, Hz, the signal's own unit), stable feature names, errors
//! instead of clamping. One job per file:
//!
//! - [`spectrum`], [`window`]: amplitude-correct windowed spectrum with
//!   sub-bin peak correction; [`welch`]: PSD in unit²/Hz.
//! - [`filter_bank`], [`envelope`], [`kurtogram`]: band-pass, Hilbert
//!   envelope, envelope spectrum, fast kurtogram; [`band_choice`]: the
//!   envelope band where the expected impact lines stand out most.
//! - [`impact`]: impact frequency and its harmonics; [`bands`]: dual-spool
//!   sideband bands and energy ratios; [`orders`]: order labels and tach
//!   speeds; [`order_tracking`]: shaft angle from the tach, angular
//!   resampling and order spectra (computed order tracking).
//! - [`waterfall`]: short-time spectra and order-tracked maps against time.
//! - [`octave_bands`]: mean square, spectral kurtosis and burst ratio per
//!   octave band.
//! - [`time_domain`]: RMS, kurtosis, crest factor and kin; [`framing`]:
//!   per-window frames.
//! - [`extract()`]: all of them into a [`FeatureSet`]; [`table`]: CSV and
//!   sidecar JSON; [`synthetic`]: known-truth test signals.
//! - [`recording_rows`]: context and rows of one recording;
//!   [`row_table`]: the keyed CSV of many recordings.

pub mod band_choice;
pub mod bands;
pub mod envelope;
pub mod error;
pub mod extract;
pub mod feature_set;
pub mod filter_bank;
pub mod framing;
pub mod impact;
pub mod kurtogram;
pub mod octave_bands;
pub mod order_tracking;
pub mod orders;
pub mod peaks;
pub mod recording_rows;
pub mod row_table;
pub mod spectrum;
pub mod synthetic;
pub mod table;
pub mod time_domain;
pub mod waterfall;
pub mod welch;
pub mod window;

pub use error::{FeatureError, Result};
pub use extract::{Context, Settings, extract, extract_frames};
pub use feature_set::{Feature, FeatureSet};
