//! The blade-casing rub model (Wang et al. 2019, Sections 2.2–2.3): clearance with local casing
//! dents, blade tip offsets and clearance closure over time, and the
//! Hunt–Crossley normal force with Coulomb friction acting
//! between the blade tips and the casing. Pure functions of the kinematics,
//! so they can be tested without a simulation.

pub mod clearance;
pub mod closure;
pub mod contact;

pub use clearance::{Clearance, Dent, DentProfile};
pub use closure::Closure;
pub use contact::{BladeAngle, BladeForce, ContactLaw, DampingRate, TipGap};
