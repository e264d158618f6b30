//! The FrictionDraftGear FMU: the generic FMI 2.0 layer around `railfmu::models::friction_gear::FrictionDraftGear`.
#![allow(non_snake_case)]

railfmu::export_fmu!(railfmu::models::friction_gear::FrictionDraftGear);
