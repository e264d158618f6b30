//! Physics models, one module per model family, each with its FMU metadata table.

pub mod friction_gear;
pub mod hydraulic;
pub mod spring_damper;

use crate::fmi::meta::ModelMeta;

/// One packaged FMU: its metadata, the cargo package of its cdylib and the library's
/// name (one binary may serve several FMUs, e.g. the presets of a catalogue).
pub struct FmuEntry {
    pub meta: &'static ModelMeta,
    /// Cargo package that builds `lib<binary>.so`.
    pub package: &'static str,
    pub binary: &'static str,
}

/// Every FMU the packer builds, in build order.
pub fn catalogue() -> Vec<FmuEntry> {
    let mut all = vec![
        FmuEntry { meta: &friction_gear::META, package: "fmu-friction-draft-gear", binary: "FrictionDraftGear" },
        FmuEntry { meta: &spring_damper::META, package: "fmu-spring-damper", binary: "SpringDamper" },
        FmuEntry { meta: &hydraulic::fmu::DAMPER_META, package: "fmu-hydraulic-damper", binary: "HydraulicDamper" },
        FmuEntry { meta: &hydraulic::fmu::inclined::META, package: "fmu-inclined-damper", binary: "InclinedDamper" },
        FmuEntry { meta: &hydraulic::fmu::member::META, package: "fmu-hydraulic-member", binary: "HydraulicMember" },
    ];
    // One binary, one FMU per catalogue preset.
    for &meta in friction_gear::catalogue::VARIANTS.iter() {
        all.push(FmuEntry { meta, package: "fmu-draft-gear", binary: "DraftGear" });
    }
    for &meta in friction_gear::catalogue::PAIR_VARIANTS.iter() {
        all.push(FmuEntry { meta, package: "fmu-draft-gear-pair", binary: "DraftGearPair" });
    }
    all
}
