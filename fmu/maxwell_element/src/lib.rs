//! The MaxwellElement FMU: the generic FMI 2.0 layer around `railfmu::models::maxwell::MaxwellElement`.
#![allow(non_snake_case)]

railfmu::export_fmu!(railfmu::models::maxwell::MaxwellElement);
