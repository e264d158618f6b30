//! The SpoolAbsorber FMU: the generic FMI 2.0 layer around `railfmu::models::spool_absorber::fmu::SpoolAbsorber`.
#![allow(non_snake_case)]

railfmu::export_fmu!(railfmu::models::yoke::Yoke<railfmu::models::spool_absorber::fmu::SpoolAbsorber>);
