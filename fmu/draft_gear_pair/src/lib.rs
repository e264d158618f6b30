//! The DraftGearPair binary: two different gears in one coupling (one FMU per
//! catalogue gear under test, told apart by GUID).
#![allow(non_snake_case)]

railfmu::export_fmu!(railfmu::models::friction_gear::presets::DraftGearPair);
