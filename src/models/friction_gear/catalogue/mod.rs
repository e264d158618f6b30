//! The catalogue of real draft gears (monograph chapter 1) as presets of `DraftGear`.
//!
//! Each preset is a [`Spec`]: what the monograph states about the gear (with its line),
//! and what we choose where it is silent. [`fit`] turns a spec into parameters without
//! hand tuning: the loading table from the stated energy capacities (closed form), the
//! structure stiffness k_k from a stated collision (bisection on simulated collisions).
//! `cargo run -p railfmu-calibrate` writes the fitted numbers into
//! `catalogue/fitted.rs` and the calibration table into `fmu/CALIBRATION.md`; a test
//! re-runs the fit and checks both are current.

use super::curve::Curve;
use super::physics::{collision, Coupling, CouplingParams, Impact};
use super::tabulated::{docs, pair, variables, GearData, MAX_POINTS, N_VARS};
use crate::coupling::INTERFACE;
use crate::fmi::meta::{ModelMeta, Variable};

/// How the loading branch is built from the monograph's figures.
#[derive(Clone, Copy, Debug)]
pub enum Shape {
    /// Friction gear: S_l through (0, s0) and the points where the area under it
    /// reaches each stated (force, energy capacity); the last segment extended to the
    /// stroke.
    Capacities { s0: f64, at: &'static [(f64, f64)] },
    /// Straight line from s0 whose area to the stroke (closure) is `energy`
    /// (energy capacity as delivered, drop-hammer test 10.1: E0 at closure).
    ClosureEnergy { s0: f64, energy: f64 },
    /// Rubber-metal gear: S = s0 + (S_max − s0)(x/Δ)^n in 12 points, S_max from the
    /// completeness factor φ = E/(S_max·Δ), n so that the table's area is E.
    PowerLaw { s0: f64, energy: f64, fullness: f64 },
    /// A spring part in series with a spring-friction part (TsNII-N6): the spring
    /// part's table as given (elastic, solid beyond its last point); the friction part
    /// straight from `s0` to `final_force`, its stroke solved for the gear's `energy` at
    /// closure.
    TwoPart { spring: &'static [(f64, f64)], s0: f64, final_force: f64, energy: f64 },
    /// Run-in friction gear whose closure is stated: a stiffening line
    /// S = s0 + (F₁ − s0)(x/x₁)ⁿ (n ≥ 1, tabulated) to the first stated (force,
    /// capacity), straight segments through the further ones, and the rest of the
    /// stroke as `closure` says.
    Stiffening { s0: f64, at: &'static [(f64, f64)], closure: Closure },
}

/// How a stiffening line ends.
#[derive(Clone, Copy, Debug)]
pub enum Closure {
    /// Two cars of `mass` close the gears at `speed`: the last stated point's x is
    /// solved for it, the line going on to the stroke with the slope it arrives with.
    Speed { mass: f64, speed: f64 },
    /// The last stated point is the full stroke (a capacity at closure, E_km of 10.1).
    AtLastPoint,
}

/// The car a gear is fitted in, for its side of element k (the structure, fixture and
/// cargo of one car, [`crate::models::friction_gear::physics::CouplingParams::element_k_of_sides`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Car {
    /// Eight-wheel freight cars (gondolas of 84...100 t): k_side fitted once to every
    /// collision statement of the class.
    EightWheel,
    /// Sixteen-wheel freight cars and locomotives: fitted to their statements.
    SixteenWheel,
    /// Passenger cars: the monograph states no collision for them.
    Passenger,
}

impl Car {
    pub const ALL: [Car; 3] = [Car::EightWheel, Car::SixteenWheel, Car::Passenger];

    pub fn name(self) -> &'static str {
        match self {
            Car::EightWheel => "eight-wheel freight car",
            Car::SixteenWheel => "sixteen-wheel car",
            Car::Passenger => "passenger car",
        }
    }
}

/// A hydraulic booster in each gear, in parallel with its friction unit (chapter 1's
/// hydro-friction gears, lines 489-545): its valve as chosen, its β_h fitted.
#[derive(Clone, Copy, Debug)]
pub struct BoosterSpec {
    /// The differential valve's force S_v [N]; 0: none.
    pub valve: f64,
    /// Which coefficient the fit sets.
    pub law: BoosterLaw,
    pub fit: BoosterFit,
}

/// The booster's law: its coefficient is fitted, the other is 0.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum BoosterLaw {
    /// β_h·ẋ² (a hydro-friction gear's booster).
    Quadratic,
    /// p₂·S_f·ẋ², (9.9)'s law on the gear's loading line (a throttled elastomer).
    Proportional,
}

impl BoosterLaw {
    /// `d` with this law's coefficient set to `c`.
    pub fn with(self, d: &GearData, c: f64) -> GearData {
        match self {
            BoosterLaw::Quadratic => GearData { booster_beta: c, ..*d },
            BoosterLaw::Proportional => GearData { booster_p2: c, ..*d },
        }
    }
}

/// The statement that fixes a booster's β_h (bisection on simulated collisions).
#[derive(Clone, Copy, Debug)]
pub enum BoosterFit {
    /// Two cars of `mass`, one at `speed` against the other at rest, reach `force`.
    Collision { mass: f64, speed: f64, force: f64 },
    /// In the collisions of two cars of `mass` that peak at each (force, energy) of `at`,
    /// the gear takes the energy (10.1's W_e; `in_pair`: against the run-in Sh-2-V, as
    /// in 10.1's car-collision test), the largest error as small as it can be.
    Works { mass: f64, at: &'static [(f64, f64)], in_pair: bool },
    /// Two cars of `mass`, one at `speed`: the gear takes `energy` (10.1's W_e;
    /// `in_pair` as for `Works`).
    WorkAtSpeed { mass: f64, speed: f64, energy: f64, in_pair: bool },
}

/// Something the monograph says about a gear, to check the preset against.
#[derive(Clone, Copy, Debug)]
pub enum Claim {
    /// Quasi-static energy capacity (area under the loading line) up to a force [N, J].
    Capacity { force: f64, energy: f64 },
    /// Energy capacity at closure [J] (as delivered: drop-hammer E0).
    ClosureEnergy { energy: f64 },
    /// Two cars of `mass` [kg] each, one at `speed` [m/s] against the other at rest,
    /// reach `force` [N].
    Collision { mass: f64, speed: f64, force: f64 },
    /// Two cars of `mass` close the gears at `speed` (the lowest speed that closes).
    ClosesAt { mass: f64, speed: f64 },
    /// The capacity `energy` is enough for two cars of `mass` at `speed`: each gear
    /// takes no more than it (a bound by its wording; the table gives the force).
    EnoughFor { mass: f64, speed: f64, energy: f64 },
    /// Initial force of the loading branch [N].
    InitialForce { force: f64 },
    /// Force at full quasi-static stroke does not exceed this [N].
    MaxStaticForce { force: f64 },
    /// Force at full stroke (final force) [N].
    FinalForce { force: f64 },
    /// Completeness factor E(Δ)/(S_l(Δ)·Δ).
    Fullness { value: f64 },
    /// Irreversible absorption coefficient η.
    Eta { value: f64 },
    /// The support set (springs, polymer blocks) stores `energy` [J] at most: the gear
    /// returns no more than it on release from closure (the area under the unloading
    /// line, (1 − η) of the capacity at closure, and the contact stiffness's S²/2k_b) —
    /// the springs are what pushes it back.
    ReturnedAtMost { energy: f64 },
    /// Energy capacity under a force as a collision test reads it (rate-dependent gears):
    /// two cars of `mass`, at the speed at which they reach `force`; the gear's work up to
    /// its largest compression (10.1's W_e at P_max) lies in [`lo`, `hi`] [J]. Both cars
    /// have the gear, or (`in_pair`) the hammer car a run-in Sh-2-V, as 10.1's
    /// car-collision test has it (the `DraftGearPair` coupling).
    CollisionWork { mass: f64, force: f64, lo: f64, hi: f64, in_pair: bool },
    /// As `CollisionWork`, at a stated collision `speed` [m/s] instead of a force.
    SpeedWork { mass: f64, speed: f64, lo: f64, hi: f64, in_pair: bool },
    /// A vehicle of `mass` of class `car` at `speed` against a cut of cars at rest (the
    /// spec's class), whose mass is solved for the peak `force`: each gear's work up to
    /// the peak is `energy` [J].
    AgainstCut { mass: f64, car: Car, speed: f64, force: f64, energy: f64 },
}

/// One statement with where it stands.
#[derive(Clone, Copy, Debug)]
pub struct Statement {
    pub claim: Claim,
    pub line: u32,
    pub text: &'static str,
}

/// Everything that defines a preset before fitting.
#[derive(Clone, Copy, Debug)]
pub struct Spec {
    pub id: &'static str,
    pub name: &'static str,
    pub summary: &'static str,
    /// What we chose where the monograph is silent, and why (HTML).
    pub choices: &'static str,
    pub stroke: f64,
    pub shape: Shape,
    pub eta: f64,
    pub k_b: f64,
    /// The car it is fitted in: its side of element k.
    pub car: Car,
    pub c_housing: f64,
    /// A hydraulic booster in each gear, if it has one.
    pub booster: Option<BoosterSpec>,
    pub statements: &'static [Statement],
}

const fn st(claim: Claim, line: u32, text: &'static str) -> Statement {
    Statement { claim, line, text }
}

/// Defaults where the monograph gives nothing (see each spec's `choices`).
const S0_FRICTION: f64 = 100e3;
const ETA_FRICTION: f64 = 0.8;
const K_B_FRICTION: f64 = 5.0e9;
const K_B_RUBBER: f64 = 1.0e9;
const C_HOUSING: f64 = 6.0e4;
const COMMON_CHOICES: &str = "Initial force 100 kN where not stated; eta = 0.8 for hexagon friction gears (75-90 % of the energy becomes heat, line 345); k_b = 5 GN/m (friction) or k_bc = 1 GN/m (rubber); where no closure is stated the last loading segment is extended linearly to the stroke; heat capacity 60 kJ/K per gear. k_k is one car side of element k (the car's structure, fixtures and cargo), one value per car class shared by every preset of the class; the coupling of n_gears cars has k_k/n_gears.";

/// A preset's documentation: the common text, and its calibration table computed at
/// packaging.
const fn preset_docs(summary: &'static str, defaults: &'static str) -> crate::fmi::meta::ModelDocs {
    crate::fmi::meta::ModelDocs { computed: Some(calibration_html), ..docs(summary, defaults) }
}

/// The calibration table of a preset (empty for the two-gear FMUs).
fn calibration_html(meta: &ModelMeta) -> String {
    SPECS.iter().zip(&FITTED).find(|(s, _)| s.id == meta.model_identifier).map_or(String::new(), |(s, d)| table_html(s, &evaluate(s, d)))
}

include!("fitted.rs");

/// The gears the monograph gives as delivered and run in (chapter 1): each as-delivered
/// preset runs in towards its run-in partner's tables.
pub const RUNNING_IN: [(&str, &str); 6] = [
    ("DraftGear_Sh1TM_AsDelivered", "DraftGear_Sh1TM_RunIn"),
    ("DraftGear_Sh2V_AsDelivered", "DraftGear_Sh2V_RunIn"),
    ("DraftGear_Sh2T_AsDelivered", "DraftGear_Sh2T_RunIn"),
    ("DraftGear_PMK110A_AsDelivered", "DraftGear_PMK110A_RunIn"),
    ("DraftGear_Sh6TO4_AsDelivered", "DraftGear_Sh6TO4_RunIn"),
    ("DraftGear_PF4_AsDelivered", "DraftGear_PF4_RunIn"),
];

/// The preset whose tables preset `i` runs in to (`i` itself: it does not run in).
pub const fn running_in_target(i: usize) -> usize {
    let mut j = 0;
    while j < RUNNING_IN.len() {
        if crate::fmi::meta::str_eq(SPECS[i].id, RUNNING_IN[j].0) {
            return index(RUNNING_IN[j].1);
        }
        j += 1;
    }
    i
}

const N_PRESETS: usize = SPECS.len();

const PLACEHOLDER: ModelMeta = ModelMeta {
    model_identifier: "",
    model_name: "",
    description: "",
    variables: &[],
    units: crate::models::units::RAILWAY,
    default_stop_time: 1.0,
    default_step_size: 1e-3,
    kind: crate::fmi::meta::DeviceKind::DraftGear,
    docs: preset_docs("", ""),
};

static VARS: [[Variable; N_VARS]; N_PRESETS] = {
    let mut a = [[INTERFACE[0]; N_VARS]; N_PRESETS];
    let mut i = 0;
    while i < N_PRESETS {
        let r = running_in_target(i);
        a[i] = variables(&FITTED[i], &FITTED[r], r != i);
        i += 1;
    }
    a
};

static METAS: [ModelMeta; N_PRESETS] = {
    let mut a = [PLACEHOLDER; N_PRESETS];
    let mut i = 0;
    while i < N_PRESETS {
        a[i] = ModelMeta {
            model_identifier: SPECS[i].id,
            model_name: SPECS[i].name,
            description: SPECS[i].summary,
            variables: &VARS[i],
            units: crate::models::units::RAILWAY,
            default_stop_time: 1.0,
            default_step_size: 1e-3,
            kind: crate::fmi::meta::DeviceKind::DraftGear,
            docs: preset_docs(SPECS[i].summary, SPECS[i].choices),
        };
        i += 1;
    }
    a
};

/// Two-gear couplings for the car-collision test (10.1): the preset's gear on the test
/// car (gear 1) against a run-in Sh-2-V on the hammer car (gear 2), in [`SPECS`] order.
pub const PAIR_IDS: [&str; N_PRESETS] = [
    "DraftGearPair_Sh1TM_RunIn",
    "DraftGearPair_Sh1TM_AsDelivered",
    "DraftGearPair_Sh2V_RunIn",
    "DraftGearPair_Sh2V_AsDelivered",
    "DraftGearPair_Sh2T_RunIn",
    "DraftGearPair_Sh2T_AsDelivered",
    "DraftGearPair_TsNIIN6",
    "DraftGearPair_PMK110A_RunIn",
    "DraftGearPair_PMK110A_AsDelivered",
    "DraftGearPair_PMKP110",
    "DraftGearPair_Sh6TO4_RunIn",
    "DraftGearPair_Sh6TO4_AsDelivered",
    "DraftGearPair_PF4_RunIn",
    "DraftGearPair_PF4_AsDelivered",
    "DraftGearPair_R2P_Static",
    "DraftGearPair_R2P_Dynamic",
    "DraftGearPair_R5P_Static",
    "DraftGearPair_R5P_Dynamic",
    "DraftGearPair_RF431CF_Static",
    "DraftGearPair_RF431CF_Dynamic",
    "DraftGearPair_PGF4",
    "DraftGearPair_EPA120",
    "DraftGearPair_73ZW",
];

const PAIR_SUMMARY: &str = "Car-collision test coupling (10.1): gear 1 is the catalogue gear under test on the test car, \
gear 2 a run-in Sh-2-V on the hammer car, with the coupler slack and the structure element k in series. Both gears \
carry one force, each on its own hysteresis branch; every parameter of both gears can be set.";
const PAIR_CHOICES: &str =
    "Gear 1: the preset of the same name (see its calibration); gear 2: the run-in Sh-2-V preset; k_k and beta_k are one car side of gear 1's car class, and the coupling of the two cars has half of each.";

static PAIR_VARS: [[Variable; pair::N_VARS]; N_PRESETS] = {
    let mut a = [[INTERFACE[0]; pair::N_VARS]; N_PRESETS];
    let mut i = 0;
    while i < N_PRESETS {
        a[i] = pair::variables(&FITTED[i], &FITTED[index("DraftGear_Sh2V_RunIn")]);
        i += 1;
    }
    a
};

static PAIR_METAS: [ModelMeta; N_PRESETS] = {
    let mut a = [PLACEHOLDER; N_PRESETS];
    let mut i = 0;
    while i < N_PRESETS {
        a[i] = ModelMeta {
            model_identifier: PAIR_IDS[i],
            model_name: PAIR_IDS[i],
            description: PAIR_SUMMARY,
            variables: &PAIR_VARS[i],
            units: crate::models::units::RAILWAY,
            default_stop_time: 1.0,
            default_step_size: 1e-3,
            kind: crate::fmi::meta::DeviceKind::DraftGear,
            docs: preset_docs(PAIR_SUMMARY, PAIR_CHOICES),
        };
        i += 1;
    }
    a
};

/// The metadata of every two-gear coupling, in [`SPECS`] order.
pub static PAIR_VARIANTS: [&ModelMeta; N_PRESETS] = {
    let mut a = [&PAIR_METAS[0]; N_PRESETS];
    let mut i = 0;
    while i < N_PRESETS {
        a[i] = &PAIR_METAS[i];
        i += 1;
    }
    a
};

/// The metadata of every preset, in [`SPECS`] order.
pub static VARIANTS: [&ModelMeta; N_PRESETS] = {
    let mut a = [&METAS[0]; N_PRESETS];
    let mut i = 0;
    while i < N_PRESETS {
        a[i] = &METAS[i];
        i += 1;
    }
    a
};

mod fit;
mod specs;

pub use fit::*;
pub use specs::{index, SPECS};
