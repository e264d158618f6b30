//! Hydraulic oscillation dampers (monograph chapter 4): the quadratic damper (4.35)
//! with its oil temperature (4.38)-(4.41), the inclined damper (4.36)-(4.37).

pub mod chambers;
pub mod compressibility;
pub mod damper;
pub mod fmu;
pub mod oil;
pub mod orifice;
pub mod rear;
