//! Random FMI 2.0 call sequences on railfmu::models::gas_mass_gear::fmu::VariableGasMassGear.
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| railfmu_fuzz::drive::<
    railfmu::models::yoke::Yoke<railfmu::models::gas_mass_gear::fmu::VariableGasMassGear>,
>(data));
