//! railfmu: railway shock absorbers, oscillation dampers and draft gears as FMI 2.0
//! Co-Simulation units (Manashkin, Myamlin, Prikhodko, 2007).
//!
//! * [`models`]: the physics, plain Rust, one module per model family;
//! * [`coupling`]: the one interface (q, v, S, …) shared by all coupling FMUs;
//! * [`fmi`]: the generic FMI 2.0 CS layer that turns any model into the C ABI;
//! * [`import`]: the FMI 2.0 importer (rust-fmi's `fmi` crate) for tests, demo and bench;
//! * [`certify`]: the test methods of chapter 10 on any FMU with the coupling interface.

pub mod certify;
pub mod coupling;
pub mod fmi;
pub mod gas;
pub mod hash;
pub mod import;
pub mod models;
pub mod numeric;
pub mod thermal;

pub use fmi_sys;
