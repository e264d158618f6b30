//! The DraftGear binary: every catalogue preset of `railfmu::models::friction_gear::tabulated`
//! (one FMU per preset, told apart by GUID).
#![allow(non_snake_case)]

railfmu::export_fmu!(railfmu::models::friction_gear::presets::DraftGear);
