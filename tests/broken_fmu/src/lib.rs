//! The BrokenState binary: never packaged, built for `tests/broken_model.rs` only.
#![allow(non_snake_case)]

mod model;

railfmu::export_fmu!(model::Forgetful);
