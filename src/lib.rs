//! rubsim: synthetic blade-casing rub vibration data from the
//! dual-rotor-blade-casing (DRBC) finite-element model of Wang, Liu, Jiang
//! and Behdinan (MSSP 118, 2019). SI units throughout.

pub mod atomic;
pub mod bounded_read;
pub mod cli;
pub mod dataset;
mod dot;
pub mod fe;
pub mod features;
pub(crate) mod fft;
pub mod input;
pub mod limits;
pub mod modal;
pub mod model;
pub mod plot;
pub mod record;
pub mod reproduce;
pub mod rub;
pub mod sensor;
pub mod sim;
pub mod units;
