//! Random FMI 2.0 call sequences on railfmu::models::hydraulic::fmu::member::HydraulicMember.
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| railfmu_fuzz::drive::<
    railfmu::models::yoke::Yoke<railfmu::models::hydraulic::fmu::member::HydraulicMember>,
>(data));
