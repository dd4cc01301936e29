//! Modal analysis: undamped modes, damped gyroscopic modes at speed in a
//! reduced basis, whirl direction, Campbell diagram and critical speeds.

pub mod campbell;
pub mod reduced;
pub mod state_space;
pub mod undamped;
pub mod whirl;

pub use campbell::{Campbell, CriticalSpeed, Excitation};
pub use reduced::{Basis, Mode, ReducedSystem, mac};
pub use state_space::{ComplexModes, StateSpaceError};
pub use undamped::UndampedModes;
pub use whirl::Whirl;

/// Basis used unless the caller asks otherwise: undamped modes up to 5 kHz.
pub const DEFAULT_BASIS: Basis = Basis::Cutoff(5000.0);

/// Branches a Campbell diagram follows unless asked otherwise: the 16
/// lowest modes at rest, so backward branches falling from above stay in
/// the picture over the default 0–15 000 rpm range.
pub const DEFAULT_BRANCHES: usize = 16;
