//! The WedgeSpringSet3D FMU: the generic FMI 2.0 layer around `railfmu::models::wedge::spatial_fmu::WedgeSpringSet3D`.
#![allow(non_snake_case)]

railfmu::export_fmu!(railfmu::models::wedge::spatial_fmu::WedgeSpringSet3D);
