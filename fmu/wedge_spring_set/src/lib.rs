//! The WedgeSpringSet FMU: the generic FMI 2.0 layer around `railfmu::models::wedge::WedgeSpringSet`.
#![allow(non_snake_case)]

railfmu::export_fmu!(railfmu::models::wedge::WedgeSpringSet);
