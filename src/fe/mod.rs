//! Finite elements: beam, disk and support matrices, and global assembly.

pub mod beam;
