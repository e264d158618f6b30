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
pub mod switched;

pub use chamber::{GasSpec, GasState, Thermal};
pub use laws::{GasError, GasLaw, Law};

/// Watches chambers leaving the data of their gas law: a message at the first departure
/// of each chamber, once (the FMUs log it as a warning and go on with the law's
/// continuation beyond its data).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RangeWatch<const N: usize> {
    pub warned: [bool; N],
}

impl<const N: usize> Default for RangeWatch<N> {
    fn default() -> Self {
        RangeWatch { warned: [false; N] }
    }
}

impl<const N: usize> RangeWatch<N> {
    /// The message when chamber `chamber` (from 0) at (p, T) first leaves `law`'s data.
    pub fn check(&mut self, chamber: usize, law: &dyn GasLaw, p: f64, t: f64) -> Option<String> {
        if self.warned[chamber] || law.covers(p, t) {
            return None;
        }
        self.warned[chamber] = true;
        Some(format!(
            "gas chamber {}: p = {p:.4e} Pa, T = {t:.2} K leaves the data of the {}; it goes on with the law's continuation beyond \
them (warned once per chamber)",
            chamber + 1,
            law.name()
        ))
    }
}
