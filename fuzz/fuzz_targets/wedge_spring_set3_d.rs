//! Random FMI 2.0 call sequences on railfmu::models::wedge::spatial_fmu::WedgeSpringSet3D.
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| railfmu_fuzz::drive::<railfmu::models::wedge::spatial_fmu::WedgeSpringSet3D>(data));
