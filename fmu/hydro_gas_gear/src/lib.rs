//! The HydroGasGear FMUs: the generic FMI 2.0 layer around `railfmu::models::hydro_gas::HydroGasGear`.
#![allow(non_snake_case)]

railfmu::export_fmu!(railfmu::models::yoke::Yoke<railfmu::models::hydro_gas::HydroGasGear>);
