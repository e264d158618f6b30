//! The SpringDamper FMU: the generic FMI 2.0 layer around `railfmu::models::spring_damper::SpringDamper`.
#![allow(non_snake_case)]

railfmu::export_fmu!(railfmu::models::spring_damper::SpringDamper);
