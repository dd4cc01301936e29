//! Modal analysis: undamped modes, damped gyroscopic modes at speed in a
//! reduced basis, whirl direction, Campbell diagram and critical speeds.

pub mod campbell;
pub mod continuation;
pub mod reduced;
pub mod state_space;
pub mod undamped;
pub mod whirl;

pub use campbell::{Campbell, CriticalSpeed, Excitation};
pub use continuation::{Anchor, Modes, NearModes};
pub use reduced::{Basis, Mode, ReducedSystem, mac};
pub use state_space::{ComplexModes, StateSpaceError};
pub use undamped::UndampedModes;
pub use whirl::Whirl;

/// Why a modal solve gave no answer. Inputs in the ranges the model file
/// allows should never get here; these errors are the backstop that turns
/// a numerical failure into a message instead of a panic.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ModalError {
    /// A system matrix holds NaN or an infinity (values out of range).
    #[error("the {0} matrix is not finite (a value of the model is too large or too small)")]
    NotFinite(&'static str),
    /// The mass matrix is not positive definite in floating point.
    #[error(
        "the mass matrix is not positive definite in floating point (lengths, diameters and \
         densities of very different magnitudes)"
    )]
    MassNotDefinite,
    /// The eigensolver did not converge.
    #[error("the {0} eigenproblem did not converge (values of very different magnitudes)")]
    NoConvergence(&'static str),
    /// Fewer modes than branches remain at some speed.
    #[error(
        "at {speed_rpm} rpm only {found} modes (damping ratio < 0.5) remain for {branches} \
         branches: ask for fewer branches"
    )]
    TooFewModes {
        /// Inner-spool speed (rpm).
        speed_rpm: f64,
        /// Modes found.
        found: usize,
        /// Branches followed.
        branches: usize,
    },
}

/// Basis used unless the caller asks otherwise: undamped modes up to 5 kHz.
pub const DEFAULT_BASIS: Basis = Basis::Cutoff(5000.0);

/// Branches a Campbell diagram follows unless asked otherwise: the 16
/// lowest modes at rest, so backward branches falling from above stay in
/// the picture over the default 0–15 000 rpm range.
pub const DEFAULT_BRANCHES: usize = 16;
