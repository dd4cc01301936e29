//! Casing accelerometer chain and tachometer: what turns the simulator's
//! clean casing acceleration into what a data acquisition system records.
//! SI units inside (m/s², V, Hz, s, rad); units are named on every field.
//! One job per file:
//!
//! - [`spec`]: the scenario's [`SensorSpec`] and its validation;
//!   [`realisation`]: the per-channel draws ([`SensorRealisation`]).
//! - [`chain`]: [`acquire`], the whole chain in order (resonance,
//!   sensitivity, noise, high-pass, anti-alias, ADC) and the truth.
//! - [`biquad`]: resonance and high-pass sections; [`noise`]: white, pink,
//!   mains; [`fir`]: the anti-alias decimator (reusable); [`adc`]:
//!   clipping and quantisation; [`rates`]: the output-rate ladder.
//! - [`tach`]: once-per-revolution pulse times with jitter.
//! - [`error`]: [`SensorError`], naming field, value and what is allowed.

pub mod adc;
pub mod biquad;
pub mod chain;
pub mod error;
pub mod fir;
pub mod noise;
pub mod rates;
pub mod realisation;
pub mod spec;
pub mod tach;

pub use chain::{Acquired, acquire, acquire_seeded};
pub use error::{Result, SensorError};
pub use fir::{Decimator, lowpass_decimator};
pub use rates::{STANDARD_OUTPUT_RATES_HZ, standard_output_rates};
pub use realisation::SensorRealisation;
pub use spec::{
    AdcSpec, AntiAliasSpec, HighPassSpec, MainsSpec, MountingSpec, NoiseSpec, PeakingSpec,
    ResonanceSpec, SensorSpec,
};
pub use tach::{TachSpec, tach_pulses, tach_pulses_from_angle};

/// Standard gravity, m/s² per g (for µg/√Hz densities).
pub const STANDARD_GRAVITY_M_S2: f64 = 9.80665;
