//! The ApproximatedHydroGasGear FMUs: the generic FMI 2.0 layer around `railfmu::models::approx_hydro_gas::fmu::ApproximatedHydroGasGear`.
#![allow(non_snake_case)]

railfmu::export_fmu!(railfmu::models::yoke::Yoke<railfmu::models::approx_hydro_gas::fmu::ApproximatedHydroGasGear>);
