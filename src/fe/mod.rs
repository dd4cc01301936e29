//! Finite elements: beam and rigid-mass matrices, and global assembly.

pub mod assembly;
pub mod beam;

pub use assembly::SystemMatrices;
