//! Physics models, one module per model family, each with its FMU metadata table, and
//! the one registration of every family ([`families!`]).

pub mod approx_hydro_gas;
pub mod beta_table;
pub mod friction_gear;
pub mod gas_mass_gear;
pub mod hydraulic;
pub mod hydro_gas;
pub mod maxwell;
pub mod spool_absorber;
pub mod spring_damper;
pub mod units;
pub mod wedge;
pub mod yoke;

use crate::fmi::meta::ModelMeta;
use crate::fmi::CouplingModel;

/// Every model family, once: `(binary, type)`, the binary being the `[lib] name` of its
/// cdylib crate in `fmu/` (that crate's `src/lib.rs` is `railfmu::export_fmu!(type);`).
/// `families!(m)` applies the macro `m!(Binary, Type)` to each, so the catalogue, the
/// packer, the conformance suite, the fuzz smoke run, the memory check and the
/// benchmarks all follow from this list.
#[macro_export]
macro_rules! families {
    ($apply:ident) => {
        $apply!(FrictionDraftGear, $crate::models::friction_gear::FrictionDraftGear);
        $apply!(SpringDamper, $crate::models::spring_damper::SpringDamper);
        $apply!(MaxwellElement, $crate::models::maxwell::MaxwellElement);
        $apply!(HydraulicDamper, $crate::models::hydraulic::fmu::HydraulicDamper);
        $apply!(InclinedDamper, $crate::models::hydraulic::fmu::inclined::InclinedDamper);
        $apply!(HydraulicMember, $crate::models::yoke::Yoke<$crate::models::hydraulic::fmu::member::HydraulicMember>);
        $apply!(DraftGear, $crate::models::friction_gear::presets::DraftGear);
        $apply!(DraftGearPair, $crate::models::friction_gear::presets::DraftGearPair);
        $apply!(HydroGasGear, $crate::models::yoke::Yoke<$crate::models::hydro_gas::HydroGasGear>);
        $apply!(VariableGasMassGear, $crate::models::yoke::Yoke<$crate::models::gas_mass_gear::fmu::VariableGasMassGear>);
        $apply!(ApproximatedHydroGasGear, $crate::models::yoke::Yoke<$crate::models::approx_hydro_gas::fmu::ApproximatedHydroGasGear>);
        $apply!(SpoolAbsorber, $crate::models::yoke::Yoke<$crate::models::spool_absorber::fmu::SpoolAbsorber>);
        $apply!(WedgeSpringSet, $crate::models::wedge::WedgeSpringSet);
        $apply!(WedgeSpringSet3D, $crate::models::wedge::spatial_fmu::WedgeSpringSet3D);
    };
}

/// One packaged FMU: its metadata and the library's name (one binary may serve several
/// FMUs, e.g. the presets of a catalogue, told apart by GUID).
pub struct FmuEntry {
    pub meta: &'static ModelMeta,
    /// The cdylib `lib<binary>.so` that serves it.
    pub binary: &'static str,
}

fn entries<M: CouplingModel>(binary: &'static str) -> impl Iterator<Item = FmuEntry> {
    M::variants().iter().map(move |&meta| FmuEntry { meta, binary })
}

/// The first FMU of each binary (its presets share the code): one per family.
pub fn one_per_binary() -> Vec<FmuEntry> {
    let mut seen = std::collections::BTreeSet::new();
    catalogue().into_iter().filter(|e| seen.insert(e.binary)).collect()
}

/// Every FMU the packer builds, in the order of [`families!`].
pub fn catalogue() -> Vec<FmuEntry> {
    let mut all = Vec::new();
    macro_rules! add {
        ($binary:ident, $model:ty) => {
            all.extend(entries::<$model>(stringify!($binary)));
        };
    }
    families!(add);
    all
}
