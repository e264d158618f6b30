//! Random FMI 2.0 call sequences on railfmu::models::spool_absorber::fmu::SpoolAbsorber.
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| railfmu_fuzz::drive::<
    railfmu::models::yoke::Yoke<railfmu::models::spool_absorber::fmu::SpoolAbsorber>,
>(data));
