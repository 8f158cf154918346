//! The integration tests of `mtran-sim`, one test binary (each file a module, `common/` what
//! they share).

mod common;
mod determinism;
mod docking;
mod gaits;
mod stance;
mod validity;
