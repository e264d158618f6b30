//! The VariableGasMassGear FMU: the generic FMI 2.0 layer around `railfmu::models::gas_mass_gear::fmu::VariableGasMassGear`.
#![allow(non_snake_case)]

railfmu::export_fmu!(railfmu::models::yoke::Yoke<railfmu::models::gas_mass_gear::fmu::VariableGasMassGear>);
