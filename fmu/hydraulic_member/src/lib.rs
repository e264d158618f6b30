//! The HydraulicMember FMU: the generic FMI 2.0 layer around
//! `railfmu::models::hydraulic::fmu::member::HydraulicMember`.
#![allow(non_snake_case)]

railfmu::export_fmu!(railfmu::models::yoke::Yoke<railfmu::models::hydraulic::fmu::member::HydraulicMember>);
