//! Physics models, one module per model family, each with its FMU metadata table.

pub mod friction_gear;
pub mod spring_damper;

use crate::fmi::meta::ModelMeta;

/// One packaged FMU: its metadata and the cargo package of its cdylib.
pub struct FmuEntry {
    pub meta: &'static ModelMeta,
    /// Cargo package that builds `lib<ModelIdentifier>.so`.
    pub package: &'static str,
}

/// Every FMU the packer builds, in build order.
pub fn catalogue() -> Vec<FmuEntry> {
    vec![
        FmuEntry { meta: &friction_gear::META, package: "fmu-friction-draft-gear" },
        FmuEntry { meta: &spring_damper::META, package: "fmu-spring-damper" },
    ]
}
