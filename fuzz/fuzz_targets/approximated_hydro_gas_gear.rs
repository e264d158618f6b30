//! Random FMI 2.0 call sequences on railfmu::models::approx_hydro_gas::fmu::ApproximatedHydroGasGear.
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| railfmu_fuzz::drive::<
    railfmu::models::yoke::Yoke<railfmu::models::approx_hydro_gas::fmu::ApproximatedHydroGasGear>,
>(data));
