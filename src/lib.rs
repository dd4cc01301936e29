//! rubsim: synthetic blade-casing rub vibration data from the
//! dual-rotor-blade-casing (DRBC) finite-element model of Wang, Liu, Jiang
//! and Behdinan (MSSP 118, 2019). SI units throughout.

pub mod fe;
pub mod features;
