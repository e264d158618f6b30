//! Gas in the chambers of return mechanisms and hydro-gas gears (chapters 5, 7, 8):
//! equations of state behind one trait ([`laws`]), the nitrogen data ([`nitrogen`]),
//! the chamber force against the stroke of chapter 5 ([`polytropic`]) and the chamber
//! with its temperature as a state of chapter 7 ([`chamber`]) and the gas flow between
//! chambers of chapter 8 ([`flow`]). Plain Rust, SI units.

pub mod chamber;
pub mod flow;
pub mod laws;
pub mod nitrogen;
pub mod polytropic;

pub use chamber::{GasSpec, GasState, Thermal};
pub use laws::{GasError, GasLaw, Law};
