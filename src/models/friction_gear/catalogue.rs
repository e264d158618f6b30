//! The catalogue of real draft gears (monograph chapter 1) as presets of `DraftGear`.
//!
//! Each preset is a [`Spec`]: what the monograph states about the gear (with its line),
//! and what we choose where it is silent. [`fit`] turns a spec into parameters without
//! hand tuning: the loading table from the stated energy capacities (closed form), the
//! structure stiffness k_k from a stated collision (bisection on simulated collisions).
//! `cargo run -p railfmu-calibrate` writes the fitted numbers into
//! `catalogue_fitted.rs` and the calibration table into `fmu/CALIBRATION.md`; a test
//! re-runs the fit and checks both are current.

use super::curve::Curve;
use super::physics::{two_car_collision, Coupling, CouplingParams};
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
    /// Given junctions; the last one's x (the stroke) solved for the energy to closure.
    Stages { pts: &'static [(f64, f64)], energy: f64 },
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
    /// Two cars of `mass` at `speed`: the gears do not close yet.
    ClosesAbove { mass: f64, speed: f64 },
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
    /// Fit k_k to this claim (a Collision); otherwise use `k_k`.
    pub fit_k_k: Option<Claim>,
    pub k_k: f64,
    pub c_housing: f64,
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
const K_K_DEFAULT: f64 = 1.0e8;
const C_HOUSING: f64 = 6.0e4;
const COMMON_CHOICES: &str = "Initial force 100 kN where not stated; eta = 0.8 for hexagon friction gears (75-90 % of the energy becomes heat, line 345); k_b = 5 GN/m (friction) or k_bc = 1 GN/m (rubber); the last loading segment is extended linearly to the stroke; heat capacity 60 kJ/K per gear. k_k stands for the structure of the test cars (and cargo); where a collision is stated it is fitted to it, otherwise 100 MN/m.";

pub const SPECS: [Spec; 20] = [
    Spec {
        id: "DraftGear_Sh1TM_RunIn",
        name: "Sh-1-TM, run in",
        summary: "Sh-1-TM hexagon spring-friction draft gear with run-in surfaces (70 mm stroke).",
        choices: "50 kJ taken at 2.75 MN (the middle of 2.5...3 MN); the 84 t collision at 2.22 m/s read as reaching that force.",
        stroke: 0.070,
        shape: Shape::Capacities { s0: S0_FRICTION, at: &[(2.75e6, 50e3)] },
        eta: ETA_FRICTION,
        k_b: K_B_FRICTION,
        fit_k_k: Some(Claim::Collision { mass: 84e3, speed: 2.22, force: 2.75e6 }),
        k_k: K_K_DEFAULT,
        c_housing: C_HOUSING,
        statements: &[
            st(Claim::Capacity { force: 2.75e6, energy: 50e3 }, 349, "run in: 50 kJ under 2.5...3 MN"),
            st(Claim::Collision { mass: 84e3, speed: 2.22, force: 2.75e6 }, 349, "enough for 84 t cars at 2.22 m/s"),
            st(Claim::ClosesAbove { mass: 84e3, speed: 2.5 }, 349, "closes at collision rates over 2.5 m/s"),
        ],
    },
    Spec {
        id: "DraftGear_Sh1TM_AsDelivered",
        name: "Sh-1-TM, as delivered",
        summary: "Sh-1-TM hexagon spring-friction draft gear as delivered (unrun surfaces).",
        choices: "As delivered: a straight loading line whose area to closure is the stated capacity; eta and k_k as the run-in preset.",
        stroke: 0.070,
        shape: Shape::ClosureEnergy { s0: S0_FRICTION, energy: 25e3 },
        eta: ETA_FRICTION,
        k_b: K_B_FRICTION,
        fit_k_k: Some(Claim::Collision { mass: 84e3, speed: 2.22, force: 2.75e6 }),
        k_k: K_K_DEFAULT,
        c_housing: C_HOUSING,
        statements: &[st(Claim::ClosureEnergy { energy: 25e3 }, 347, "as delivered about 25 kJ")],
    },
    Spec {
        id: "DraftGear_Sh2V_RunIn",
        name: "Sh-2-V, run in",
        summary: "Sh-2-V hexagon spring-friction draft gear with run-in surfaces (90 mm stroke), the standard freight-car gear since 1979.",
        choices: "",
        stroke: 0.090,
        shape: Shape::Capacities { s0: S0_FRICTION, at: &[(2.0e6, 60e3)] },
        eta: ETA_FRICTION,
        k_b: K_B_FRICTION,
        fit_k_k: Some(Claim::Collision { mass: 85e3, speed: 2.78, force: 2.0e6 }),
        k_k: K_K_DEFAULT,
        c_housing: C_HOUSING,
        statements: &[
            st(Claim::Capacity { force: 2.0e6, energy: 60e3 }, 351, "run in: 60 kJ under 2 MN"),
            st(Claim::Collision { mass: 85e3, speed: 2.78, force: 2.0e6 }, 351, "85 t cars: 2 MN at 2.78 m/s"),
            st(Claim::ClosesAbove { mass: 85e3, speed: 3.06 }, 351, "closes at car rates over 3.06 m/s"),
        ],
    },
    Spec {
        id: "DraftGear_Sh2V_AsDelivered",
        name: "Sh-2-V, as delivered",
        summary: "Sh-2-V hexagon spring-friction draft gear as delivered (unrun surfaces).",
        choices: "As delivered: a straight loading line whose area to closure is the stated capacity; eta and k_k as the run-in preset.",
        stroke: 0.090,
        shape: Shape::ClosureEnergy { s0: S0_FRICTION, energy: 25e3 },
        eta: ETA_FRICTION,
        k_b: K_B_FRICTION,
        fit_k_k: Some(Claim::Collision { mass: 85e3, speed: 2.78, force: 2.0e6 }),
        k_k: K_K_DEFAULT,
        c_housing: C_HOUSING,
        statements: &[st(Claim::ClosureEnergy { energy: 25e3 }, 351, "as delivered about 25 kJ")],
    },
    Spec {
        id: "DraftGear_Sh2T_RunIn",
        name: "Sh-2-T, run in",
        summary: "Sh-2-T hexagon spring-friction draft gear for sixteen-wheel cars and locomotives, run in.",
        choices: "Stroke 120 mm: the monograph only says Sh-2-T differs in size from Sh-2-V.",
        stroke: 0.120,
        shape: Shape::Capacities { s0: S0_FRICTION, at: &[(2.5e6, 65e3)] },
        eta: ETA_FRICTION,
        k_b: K_B_FRICTION,
        fit_k_k: Some(Claim::Collision { mass: 172e3, speed: 1.83, force: 2.5e6 }),
        k_k: K_K_DEFAULT,
        c_housing: C_HOUSING,
        statements: &[
            st(Claim::Capacity { force: 2.5e6, energy: 65e3 }, 358, "run in: 65 kJ (under 2.5 MN)"),
            st(Claim::Collision { mass: 172e3, speed: 1.83, force: 2.5e6 }, 358, "172 t cars up to 1.83 m/s under 2.5 MN"),
        ],
    },
    Spec {
        id: "DraftGear_Sh2T_AsDelivered",
        name: "Sh-2-T, as delivered",
        summary: "Sh-2-T hexagon spring-friction draft gear as delivered.",
        choices: "Stroke 120 mm (chosen); straight loading line with the stated capacity at closure; k_k as the run-in preset.",
        stroke: 0.120,
        shape: Shape::ClosureEnergy { s0: S0_FRICTION, energy: 30e3 },
        eta: ETA_FRICTION,
        k_b: K_B_FRICTION,
        fit_k_k: Some(Claim::Collision { mass: 172e3, speed: 1.83, force: 2.5e6 }),
        k_k: K_K_DEFAULT,
        c_housing: C_HOUSING,
        statements: &[st(Claim::ClosureEnergy { energy: 30e3 }, 358, "unrun: about 30 kJ")],
    },
    Spec {
        id: "DraftGear_TsNIIN6",
        name: "TsNII-N6",
        summary: "TsNII-N6 passenger-car draft gear: a spring part in series with a spring-friction part.",
        choices: "Spring part from 20 kN to 120 kN over the 37 mm clearance, both parts together from 120 to 280 kN over 5 mm (chosen), then the friction part to the 1.5 MN final force; the stroke solved for 19.5 kJ (middle of 15...24 kJ); eta = 0.725.",
        stroke: 0.0,
        shape: Shape::Stages { pts: &[(0.0, 20e3), (0.037, 120e3), (0.042, 280e3), (f64::NAN, 1.5e6)], energy: 19.5e3 },
        eta: 0.725,
        k_b: K_B_FRICTION,
        fit_k_k: None,
        k_k: K_K_DEFAULT,
        c_housing: 169.0 * 460.0,
        statements: &[
            st(Claim::ClosureEnergy { energy: 19.5e3 }, 390, "energy capacity 15...24 kJ"),
            st(Claim::FinalForce { force: 1.5e6 }, 377, "nominal final resistance force of the run-in unit 1.5 MN"),
            st(Claim::Eta { value: 0.725 }, 392, "eta 70...75 %"),
        ],
    },
    Spec {
        id: "DraftGear_PMK110A_RunIn",
        name: "PMK-110A, run in",
        summary: "PMK-110A spring-friction draft gear with metal-ceramic friction plates, run in (110 mm stroke).",
        choices: "77.5 kJ at 2 MN (middle of 70...85 kJ); no collision stated: k_k = 100 MN/m.",
        stroke: 0.110,
        shape: Shape::Capacities { s0: S0_FRICTION, at: &[(2.0e6, 77.5e3)] },
        eta: ETA_FRICTION,
        k_b: K_B_FRICTION,
        fit_k_k: None,
        k_k: K_K_DEFAULT,
        c_housing: C_HOUSING,
        statements: &[st(Claim::Capacity { force: 2.0e6, energy: 77.5e3 }, 404, "run in: 70...85 kJ under 2 MN")],
    },
    Spec {
        id: "DraftGear_PMK110A_AsDelivered",
        name: "PMK-110A, as delivered",
        summary: "PMK-110A draft gear as delivered.",
        choices: "Straight loading line with the stated capacity at closure.",
        stroke: 0.110,
        shape: Shape::ClosureEnergy { s0: S0_FRICTION, energy: 35e3 },
        eta: ETA_FRICTION,
        k_b: K_B_FRICTION,
        fit_k_k: None,
        k_k: K_K_DEFAULT,
        c_housing: C_HOUSING,
        statements: &[st(Claim::ClosureEnergy { energy: 35e3 }, 404, "as delivered about 35 kJ")],
    },
    Spec {
        id: "DraftGear_PMKP110",
        name: "PMKP-110",
        summary: "PMKP-110 friction draft gear with a polymer support block (110 mm stroke).",
        choices: "90 kJ taken at 2.7 MN (middle of 2.6...2.8 MN); two segments through both capacities.",
        stroke: 0.110,
        shape: Shape::Capacities { s0: S0_FRICTION, at: &[(1.95e6, 70e3), (2.7e6, 90e3)] },
        eta: ETA_FRICTION,
        k_b: K_B_FRICTION,
        fit_k_k: None,
        k_k: K_K_DEFAULT,
        c_housing: C_HOUSING,
        statements: &[
            st(Claim::Capacity { force: 1.95e6, energy: 70e3 }, 431, "standard capacity 70 kJ under 1.95 MN"),
            st(Claim::Capacity { force: 2.7e6, energy: 90e3 }, 431, "maximum 90 kJ under 2.6...2.8 MN"),
        ],
    },
    Spec {
        id: "DraftGear_Sh6TO4_RunIn",
        name: "Sh-6-TO-4, run in",
        summary: "Sh-6-TO-4 hexagon spring-friction draft gear with increased pre-tension, run in (120 mm stroke).",
        choices: "Initial force 500 kN (middle of 400...600 kN); 87.5 kJ at 2 MN (middle of 85...90 kJ).",
        stroke: 0.120,
        shape: Shape::Capacities { s0: 500e3, at: &[(2.0e6, 87.5e3)] },
        eta: ETA_FRICTION,
        k_b: K_B_FRICTION,
        fit_k_k: Some(Claim::Collision { mass: 88e3, speed: 2.92, force: 2.0e6 }),
        k_k: K_K_DEFAULT,
        c_housing: C_HOUSING,
        statements: &[
            st(Claim::Capacity { force: 2.0e6, energy: 87.5e3 }, 440, "run in: 85...90 kJ under 2 MN"),
            st(Claim::Collision { mass: 88e3, speed: 2.92, force: 2.0e6 }, 442, "88 t cars: 2 MN at 2.92 m/s"),
            st(Claim::InitialForce { force: 500e3 }, 444, "pre-tension 400...600 kN run in"),
        ],
    },
    Spec {
        id: "DraftGear_Sh6TO4_AsDelivered",
        name: "Sh-6-TO-4, as delivered",
        summary: "Sh-6-TO-4 draft gear as delivered.",
        choices: "Initial force 100 kN: the 400...600 kN pre-tension is stated for the run-in gear, and 40 kJ over 120 mm cannot start from 400 kN (that alone would hold 48 kJ); straight line with the stated capacity at closure; k_k as the run-in preset.",
        stroke: 0.120,
        shape: Shape::ClosureEnergy { s0: S0_FRICTION, energy: 40e3 },
        eta: ETA_FRICTION,
        k_b: K_B_FRICTION,
        fit_k_k: Some(Claim::Collision { mass: 88e3, speed: 2.92, force: 2.0e6 }),
        k_k: K_K_DEFAULT,
        c_housing: C_HOUSING,
        statements: &[st(Claim::ClosureEnergy { energy: 40e3 }, 440, "as delivered about 40 kJ")],
    },
    Spec {
        id: "DraftGear_PF4_RunIn",
        name: "PF-4, run in",
        summary: "PF-4 friction draft gear with a replaceable friction unit, run in (120 mm stroke).",
        choices: "95 kJ at 2 MN (middle of 90...100 kJ); 94.5 t cars (94...95 t).",
        stroke: 0.120,
        shape: Shape::Capacities { s0: S0_FRICTION, at: &[(2.0e6, 95e3)] },
        eta: ETA_FRICTION,
        k_b: K_B_FRICTION,
        fit_k_k: Some(Claim::Collision { mass: 94.5e3, speed: 3.07, force: 2.0e6 }),
        k_k: K_K_DEFAULT,
        c_housing: C_HOUSING,
        statements: &[
            st(Claim::Capacity { force: 2.0e6, energy: 95e3 }, 476, "run in: 90...100 kJ under 2 MN"),
            st(Claim::Collision { mass: 94.5e3, speed: 3.07, force: 2.0e6 }, 480, "94...95 t cars: 2 MN at 3.07 m/s"),
        ],
    },
    Spec {
        id: "DraftGear_PF4_AsDelivered",
        name: "PF-4, as delivered",
        summary: "PF-4 draft gear as delivered.",
        choices: "65 kJ (middle of 60...70 kJ) at closure; k_k as the run-in preset.",
        stroke: 0.120,
        shape: Shape::ClosureEnergy { s0: S0_FRICTION, energy: 65e3 },
        eta: ETA_FRICTION,
        k_b: K_B_FRICTION,
        fit_k_k: Some(Claim::Collision { mass: 94.5e3, speed: 3.07, force: 2.0e6 }),
        k_k: K_K_DEFAULT,
        c_housing: C_HOUSING,
        statements: &[st(Claim::ClosureEnergy { energy: 65e3 }, 476, "as delivered 60...70 kJ")],
    },
    Spec {
        id: "DraftGear_R2P_Static",
        name: "R-2P, static characteristic",
        summary: "R-2P rubber-metal draft gear, static (press) characteristic: nine rubber-metal members, 70 mm stroke.",
        choices: "22.5 kJ (middle of 20...25 kJ) with completeness 0.32 fixes S_max = 1.0 MN; power-law curve.",
        stroke: 0.070,
        shape: Shape::PowerLaw { s0: 115e3, energy: 22.5e3, fullness: 0.32 },
        eta: 0.32,
        k_b: K_B_RUBBER,
        fit_k_k: None,
        k_k: K_K_DEFAULT,
        c_housing: 116.0 * 460.0,
        statements: &[
            st(Claim::InitialForce { force: 115e3 }, 552, "initial tension about 115 kN"),
            st(Claim::MaxStaticForce { force: 1.3e6 }, 552, "at most 1.3 MN at full quasi-static stroke"),
            st(Claim::Fullness { value: 0.32 }, 573, "completeness factor 0.32 static"),
            st(Claim::ClosureEnergy { energy: 22.5e3 }, 575, "20...25 kJ under static loads"),
            st(Claim::Eta { value: 0.32 }, 573, "eta 0.32 static"),
        ],
    },
    Spec {
        id: "DraftGear_R2P_Dynamic",
        name: "R-2P, dynamic characteristic",
        summary: "R-2P rubber-metal draft gear, dynamic (collision) characteristic.",
        choices: "27 kJ (middle of 25...29 kJ) with completeness 0.4; power-law curve.",
        stroke: 0.070,
        shape: Shape::PowerLaw { s0: 115e3, energy: 27e3, fullness: 0.40 },
        eta: 0.38,
        k_b: K_B_RUBBER,
        fit_k_k: None,
        k_k: K_K_DEFAULT,
        c_housing: 116.0 * 460.0,
        statements: &[
            st(Claim::Fullness { value: 0.40 }, 573, "completeness factor 0.4 dynamic"),
            st(Claim::ClosureEnergy { energy: 27e3 }, 575, "25...29 kJ under dynamic loads"),
            st(Claim::Eta { value: 0.38 }, 573, "eta 0.38 dynamic"),
        ],
    },
    Spec {
        id: "DraftGear_R5P_Static",
        name: "R-5P, static characteristic",
        summary: "R-5P rubber-metal draft gear, static characteristic: sixteen members, 80 mm stroke.",
        choices: "Power-law curve through 40 kJ with completeness 0.35.",
        stroke: 0.080,
        shape: Shape::PowerLaw { s0: 115e3, energy: 40e3, fullness: 0.35 },
        eta: 0.31,
        k_b: K_B_RUBBER,
        fit_k_k: None,
        k_k: K_K_DEFAULT,
        c_housing: 253.0 * 460.0,
        statements: &[
            st(Claim::InitialForce { force: 115e3 }, 581, "initial tension corresponds to 115 kN"),
            st(Claim::Fullness { value: 0.35 }, 599, "completeness factor 0.35 static"),
            st(Claim::ClosureEnergy { energy: 40e3 }, 605, "about 40 kJ under static load"),
            st(Claim::Eta { value: 0.31 }, 599, "eta 0.31 static"),
        ],
    },
    Spec {
        id: "DraftGear_R5P_Dynamic",
        name: "R-5P, dynamic characteristic",
        summary: "R-5P rubber-metal draft gear, dynamic characteristic.",
        choices: "Power-law curve through 50 kJ with completeness 0.42.",
        stroke: 0.080,
        shape: Shape::PowerLaw { s0: 115e3, energy: 50e3, fullness: 0.42 },
        eta: 0.36,
        k_b: K_B_RUBBER,
        fit_k_k: None,
        k_k: K_K_DEFAULT,
        c_housing: 253.0 * 460.0,
        statements: &[
            st(Claim::Fullness { value: 0.42 }, 599, "completeness factor 0.42 dynamic"),
            st(Claim::ClosureEnergy { energy: 50e3 }, 605, "50 kJ under dynamic load"),
            st(Claim::Eta { value: 0.36 }, 599, "eta 0.36 dynamic"),
        ],
    },
    Spec {
        id: "DraftGear_RF431CF_Static",
        name: "RF-4-31-CF, static characteristic",
        summary: "RF-4-31-CF friction-rubber draft gear (Miner), static characteristic.",
        choices: "The monograph gives no stroke, force or eta: stroke 83 mm as the Miner gears for the 625 mm pocket (SR-24 82 mm, H-60 82.5 mm, lines 544, 691), initial force 100 kN, a straight loading line, eta = 0.6 (between rubber 0.38 and friction 0.8).",
        stroke: 0.083,
        shape: Shape::ClosureEnergy { s0: S0_FRICTION, energy: 73.5e3 },
        eta: 0.6,
        k_b: K_B_FRICTION,
        fit_k_k: None,
        k_k: K_K_DEFAULT,
        c_housing: C_HOUSING,
        statements: &[st(Claim::ClosureEnergy { energy: 73.5e3 }, 618, "static energy capacity 73.5 kJ")],
    },
    Spec {
        id: "DraftGear_RF431CF_Dynamic",
        name: "RF-4-31-CF, dynamic characteristic",
        summary: "RF-4-31-CF friction-rubber draft gear (Miner), dynamic characteristic.",
        choices: "As the static preset, through the dynamic capacity.",
        stroke: 0.083,
        shape: Shape::ClosureEnergy { s0: S0_FRICTION, energy: 78.4e3 },
        eta: 0.6,
        k_b: K_B_FRICTION,
        fit_k_k: None,
        k_k: K_K_DEFAULT,
        c_housing: C_HOUSING,
        statements: &[st(Claim::ClosureEnergy { energy: 78.4e3 }, 618, "dynamic energy capacity 78.4 kJ")],
    },
];

/// Position of a preset in [`SPECS`] by id (usable in constants).
pub const fn index(id: &str) -> usize {
    let mut i = 0;
    while i < SPECS.len() {
        let (a, b) = (SPECS[i].id.as_bytes(), id.as_bytes());
        if a.len() == b.len() {
            let mut k = 0;
            while k < a.len() && a[k] == b[k] {
                k += 1;
            }
            if k == a.len() {
                return i;
            }
        }
        i += 1;
    }
    panic!("no such preset")
}

/// Compression at which the loading curve first reaches `force`, or None beyond the table.
fn x_at_force(c: &Curve, force: f64) -> Option<f64> {
    for w in c.points().windows(2) {
        if w[1].1 >= force && w[0].1 < force {
            return Some(w[0].0 + (force - w[0].1) / (w[1].1 - w[0].1) * (w[1].0 - w[0].0));
        }
        if w[0].1 >= force {
            return Some(w[0].0);
        }
    }
    None
}

/// Quasi-static energy capacity up to `force`: area under the loading line to where it
/// reaches the force, or to the stroke if it closes first (10.1, line 2688).
pub fn capacity(c: &Curve, force: f64) -> f64 {
    c.area(x_at_force(c, force).unwrap_or(c.stroke()))
}

/// Loading table of a spec.
fn loading_curve(s: &Spec) -> Result<Curve, String> {
    match s.shape {
        Shape::Capacities { s0, at } => {
            let mut pts = vec![(0.0, s0)];
            let mut e_prev = 0.0;
            for &(f, e) in at {
                let (x0, f0) = *pts.last().unwrap();
                pts.push((x0 + 2.0 * (e - e_prev) / (f + f0), f));
                e_prev = e;
            }
            let (xl, fl) = *pts.last().unwrap();
            if xl > s.stroke {
                return Err(format!("{}: the stated capacity needs {xl} m, more than the stroke", s.id));
            }
            let (xp, fp) = pts[pts.len() - 2];
            let slope = (fl - fp) / (xl - xp);
            if xl < s.stroke {
                pts.push((s.stroke, fl + slope * (s.stroke - xl)));
            }
            Curve::new(pts)
        }
        Shape::ClosureEnergy { s0, energy } => {
            let end = 2.0 * energy / s.stroke - s0;
            if end < s0 {
                return Err(format!("{}: {energy} J over {} m cannot start from {s0} N", s.id, s.stroke));
            }
            Curve::new(vec![(0.0, s0), (s.stroke, end)])
        }
        Shape::PowerLaw { s0, energy, fullness } => {
            let smax = energy / (fullness * s.stroke);
            let table = |n: f64| {
                let pts = (0..MAX_POINTS)
                    .map(|j| {
                        let r = j as f64 / (MAX_POINTS - 1) as f64;
                        (s.stroke * r, s0 + (smax - s0) * r.powf(n))
                    })
                    .collect();
                Curve::new(pts)
            };
            // Area decreases with the exponent: bisection for the stated energy.
            let (mut lo, mut hi) = (0.0, 50.0);
            for _ in 0..100 {
                let mid = 0.5 * (lo + hi);
                if table(mid)?.area(s.stroke) > energy {
                    lo = mid;
                } else {
                    hi = mid;
                }
            }
            table(0.5 * (lo + hi))
        }
        Shape::Stages { pts, energy } => {
            let fixed: Vec<(f64, f64)> = pts[..pts.len() - 1].to_vec();
            let known = Curve::new(fixed.clone())?;
            let (xl, fl) = *fixed.last().unwrap();
            let f_end = pts[pts.len() - 1].1;
            let rest = energy - known.area(xl);
            let mut all = fixed;
            all.push((xl + 2.0 * rest / (fl + f_end), f_end));
            Curve::new(all)
        }
    }
}

fn data_from(loading: &Curve, s: &Spec, k_k: f64) -> GearData {
    let mut table = [(0.0, 0.0); MAX_POINTS];
    for (t, p) in table.iter_mut().zip(loading.points()) {
        *t = *p;
    }
    // Unused rows repeat the stroke so every start value stays in range.
    let n = loading.points().len();
    let last = loading.points()[n - 1];
    for t in table.iter_mut().skip(n) {
        *t = last;
    }
    GearData {
        loading: table,
        n,
        eta: s.eta,
        unloading: table,
        n_u: 0,
        k_b: s.k_b,
        k_k,
        beta_k: 5.0e4,
        gap: 0.0,
        n_gears: 2,
        c_housing: s.c_housing,
        g_housing: 8.0,
    }
}

/// Coupling parameters of fitted data.
pub fn params_of(d: &GearData) -> CouplingParams {
    let mut values: Vec<f64> = variables(d).iter().map(|v| v.start).collect();
    values[crate::coupling::Q] = 0.0;
    super::tabulated::params(&values).expect("fitted presets are valid")
}

/// Peak force and whether the gears closed when two cars of `mass` collide at `speed`
/// (the physics directly, velocity Verlet with 0.1 ms steps and 10 µs sub-steps).
pub fn collide(p: &CouplingParams, mass: f64, speed: f64) -> (f64, bool) {
    let i = two_car_collision(&mut Coupling::new(p.clone(), 0.0, 293.15), mass, speed, 1e-4, 10);
    (i.peak_force, i.closed)
}

/// Speed at which two cars of `mass` reach `force` (bisection on simulated collisions).
pub fn speed_for_force(p: &CouplingParams, mass: f64, force: f64) -> f64 {
    let (mut lo, mut hi) = (0.01, 20.0);
    for _ in 0..40 {
        let mid = 0.5 * (lo + hi);
        if collide(p, mass, mid).0 < force {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    0.5 * (lo + hi)
}

/// Lowest speed at which two cars of `mass` close the gears.
pub fn closing_speed(p: &CouplingParams, mass: f64) -> f64 {
    let (mut lo, mut hi) = (0.01, 20.0);
    for _ in 0..40 {
        let mid = 0.5 * (lo + hi);
        if collide(p, mass, mid).1 {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    0.5 * (lo + hi)
}

/// Fits a spec: loading table in closed form, then k_k by bisection on the collision.
pub fn fit(s: &Spec) -> Result<GearData, String> {
    let loading = loading_curve(s)?;
    let k_k = match s.fit_k_k {
        Some(Claim::Collision { mass, speed, force }) => {
            // A stiffer structure stores less: the force at the stated speed rises
            // with k_k. Bisection in log k_k; the fit uses the run-in loading line.
            let fit_loading = match s.shape {
                Shape::ClosureEnergy { .. } => {
                    let run_in = SPECS.iter().find(|o| o.id == s.id.replace("AsDelivered", "RunIn")).ok_or("no run-in twin")?;
                    loading_curve(run_in)?
                }
                _ => loading.clone(),
            };
            let (mut lo, mut hi) = (1e6f64.ln(), 1e11f64.ln());
            for _ in 0..50 {
                let mid = 0.5 * (lo + hi);
                let d = data_from(&fit_loading, s, mid.exp());
                if collide(&params_of(&d), mass, speed).0 < force {
                    lo = mid;
                } else {
                    hi = mid;
                }
            }
            (0.5 * (lo + hi)).exp()
        }
        _ => s.k_k,
    };
    Ok(data_from(&loading, s, k_k))
}

/// One row of the calibration table.
#[derive(Clone, Debug)]
pub struct Row {
    pub statement: &'static str,
    pub line: u32,
    pub stated: String,
    pub preset: String,
    /// Relative error, or None for a bound that holds.
    pub error: Option<f64>,
}

/// Evaluates every statement of a spec against fitted data.
pub fn evaluate(s: &Spec, d: &GearData) -> Vec<Row> {
    let p = params_of(d);
    let c = &p.gear().loading;
    let stroke = c.stroke();
    s.statements
        .iter()
        .map(|st| {
            let (stated, preset, error) = match st.claim {
                Claim::Capacity { force, energy } => {
                    let e = capacity(c, force);
                    (format!("{:.1} kJ at {:.2} MN", energy * 1e-3, force * 1e-6), format!("{:.1} kJ", e * 1e-3), Some(e / energy - 1.0))
                }
                Claim::ClosureEnergy { energy } => {
                    let e = c.area(stroke);
                    (format!("{:.1} kJ at closure", energy * 1e-3), format!("{:.1} kJ", e * 1e-3), Some(e / energy - 1.0))
                }
                Claim::Collision { mass, speed, force } => {
                    let v = speed_for_force(&p, mass, force);
                    (
                        format!("{:.2} MN at {:.2} m/s ({:.0} t)", force * 1e-6, speed, mass * 1e-3),
                        format!("{:.2} MN at {:.3} m/s", force * 1e-6, v),
                        Some(v / speed - 1.0),
                    )
                }
                Claim::ClosesAbove { mass, speed } => {
                    let v = closing_speed(&p, mass);
                    let holds = v >= speed;
                    (
                        format!("closes above {speed:.2} m/s"),
                        format!("closes at {v:.3} m/s"),
                        if holds { None } else { Some(v / speed - 1.0) },
                    )
                }
                Claim::InitialForce { force } => {
                    let f = c.eval(0.0);
                    (format!("{:.0} kN", force * 1e-3), format!("{:.0} kN", f * 1e-3), Some(f / force - 1.0))
                }
                Claim::MaxStaticForce { force } => {
                    let f = c.eval(stroke);
                    (
                        format!("at most {:.2} MN", force * 1e-6),
                        format!("{:.3} MN", f * 1e-6),
                        if f <= force { None } else { Some(f / force - 1.0) },
                    )
                }
                Claim::FinalForce { force } => {
                    let f = c.eval(stroke);
                    (format!("{:.2} MN", force * 1e-6), format!("{:.3} MN", f * 1e-6), Some(f / force - 1.0))
                }
                Claim::Fullness { value } => {
                    let f = c.area(stroke) / (c.eval(stroke) * stroke);
                    (format!("{value:.2}"), format!("{f:.3}"), Some(f / value - 1.0))
                }
                Claim::Eta { value } => (format!("{value:.2}"), format!("{:.3}", d.eta), Some(d.eta / value - 1.0)),
            };
            Row { statement: st.text, line: st.line, stated, preset, error }
        })
        .collect()
}

/// The calibration table of one preset as HTML rows (for its documentation page).
/// A preset's documentation: the common text, and its calibration table computed at
/// packaging.
const fn preset_docs(summary: &'static str, defaults: &'static str) -> crate::fmi::meta::ModelDocs {
    crate::fmi::meta::ModelDocs { computed: Some(calibration_html), ..docs(summary, defaults) }
}

/// The calibration table of a preset (empty for the two-gear FMUs).
fn calibration_html(meta: &ModelMeta) -> String {
    SPECS.iter().zip(&FITTED).find(|(s, _)| s.id == meta.model_identifier).map_or(String::new(), |(s, d)| table_html(s, &evaluate(s, d)))
}

pub fn table_html(s: &Spec, rows: &[Row]) -> String {
    let mut h = format!("<h3>Calibration of {}</h3><table><tr><th>monograph statement</th><th>line</th><th>stated</th><th>preset gives</th><th>error</th></tr>", s.name);
    for r in rows {
        let e = r.error.map_or("bound holds".to_string(), |e| format!("{:+.2} %", 100.0 * e));
        h.push_str(&format!("<tr><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{e}</td></tr>", r.statement, r.line, r.stated, r.preset));
    }
    h.push_str(&format!("</table><p>Choices: {} {}</p>", s.choices, COMMON_CHOICES));
    h
}

include!("catalogue_fitted.rs");

const N_PRESETS: usize = SPECS.len();

const PLACEHOLDER: ModelMeta = ModelMeta {
    model_identifier: "",
    model_name: "",
    description: "",
    variables: &[],
    units: crate::units::RAILWAY,
    default_stop_time: 1.0,
    default_step_size: 1e-3,
    docs: preset_docs("", ""),
};

static VARS: [[Variable; N_VARS]; N_PRESETS] = {
    let mut a = [[INTERFACE[0]; N_VARS]; N_PRESETS];
    let mut i = 0;
    while i < N_PRESETS {
        a[i] = variables(&FITTED[i]);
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
            units: crate::units::RAILWAY,
            default_stop_time: 1.0,
            default_step_size: 1e-3,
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
];

const PAIR_SUMMARY: &str = "Car-collision test coupling (10.1): gear 1 is the catalogue gear under test on the test car, \
gear 2 a run-in Sh-2-V on the hammer car, with the coupler slack and the structure element k in series. Both gears \
carry one force, each on its own hysteresis branch; every parameter of both gears can be set.";
const PAIR_CHOICES: &str =
    "Gear 1: the preset of the same name (see its calibration); gear 2: the run-in Sh-2-V preset; k_k and beta_k of gear 1's preset.";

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
            units: crate::units::RAILWAY,
            default_stop_time: 1.0,
            default_step_size: 1e-3,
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

/// Rust source of `catalogue_fitted.rs` for fitted data (written by the calibration tool).
pub fn fitted_source(fitted: &[GearData]) -> String {
    let table = |t: &[(f64, f64); MAX_POINTS]| {
        let cells: Vec<String> = t.iter().map(|(x, s)| format!("({x:?}, {s:?})")).collect();
        format!("[{}]", cells.join(", "))
    };
    let mut out = String::from(
        "// Written by `cargo run --release -p railfmu-calibrate` from `SPECS`: do not edit.\n\
// The test `catalogue_is_current` re-runs the fit and fails when this file is stale.\n\n\
/// Fitted presets, in `SPECS` order.\npub const FITTED: [GearData; ",
    );
    out.push_str(&format!("{}] = [\n", fitted.len()));
    for (d, s) in fitted.iter().zip(SPECS.iter()) {
        out.push_str(&format!(
            "    // {}\n    GearData {{\n        loading: {},\n        n: {},\n        eta: {:?},\n        unloading: {},\n        n_u: {},\n        k_b: {:?},\n        k_k: {:?},\n        beta_k: {:?},\n        gap: {:?},\n        n_gears: {},\n        c_housing: {:?},\n        g_housing: {:?},\n    }},\n",
            s.name,
            table(&d.loading),
            d.n,
            d.eta,
            table(&d.unloading),
            d.n_u,
            d.k_b,
            d.k_k,
            d.beta_k,
            d.gap,
            d.n_gears,
            d.c_housing,
            d.g_housing
        ));
    }
    out.push_str("];\n");
    out
}

/// The calibration table of every preset as Markdown (`fmu/CALIBRATION.md`).
pub fn calibration_markdown(fitted: &[GearData]) -> String {
    let mut md = String::from(
        "# Draft-gear catalogue: calibration against the monograph\n\n\
Written by `cargo run --release -p railfmu-calibrate`; the test `catalogue_is_current` checks it is current.\n\
Each preset is fitted without hand tuning (`src/models/friction_gear/catalogue.rs`): the loading line through the\n\
stated energy capacities in closed form, and the structure stiffness k_k by bisection on simulated collisions of\n\
two cars of the stated mass. Energy capacity is the area under the quasi-static loading line up to the force\n\
(10.1, line 2688); collision speeds come from collisions of two equal cars, one at rest, both with the preset's gear.\n\n",
    );
    md.push_str(&format!("Common choices: {COMMON_CHOICES}\n\n"));
    md.push_str("| preset | statement | line | stated | preset gives | error |\n|---|---|---|---|---|---|\n");
    for (d, s) in fitted.iter().zip(SPECS.iter()) {
        for r in evaluate(s, d) {
            let e = r.error.map_or("bound holds".to_string(), |e| format!("{:+.2} %", 100.0 * e));
            md.push_str(&format!("| {} | {} | {} | {} | {} | {} |\n", s.id, r.statement, r.line, r.stated, r.preset, e));
        }
    }
    md.push_str("\n| preset | stroke mm | S_l(0) kN | S_l(stroke) kN | eta | k_k MN/m | choices |\n|---|---|---|---|---|---|---|\n");
    for (d, s) in fitted.iter().zip(SPECS.iter()) {
        let p = params_of(d);
        let c = &p.gear().loading;
        md.push_str(&format!(
            "| {} | {:.1} | {:.0} | {:.0} | {:.3} | {:.1} | {} |\n",
            s.id,
            c.stroke() * 1e3,
            c.eval(0.0) * 1e-3,
            c.eval(c.stroke()) * 1e-3,
            d.eta,
            d.k_k * 1e-6,
            s.choices
        ));
    }
    md
}

/// The statements to check through the packaged FMUs, as JSON (`fmu/catalogue_claims.json`,
/// read by the fmpy suite): preset id → list of claims with SI numbers.
pub fn claims_json() -> String {
    let mut out = String::from("{\n");
    for (i, s) in SPECS.iter().enumerate() {
        let claims: Vec<String> = s
            .statements
            .iter()
            .filter_map(|st| match st.claim {
                Claim::Capacity { force, energy } => {
                    Some(format!("{{\"kind\": \"capacity\", \"force\": {force:?}, \"energy\": {energy:?}, \"line\": {}}}", st.line))
                }
                Claim::ClosureEnergy { energy } => {
                    Some(format!("{{\"kind\": \"closure_energy\", \"energy\": {energy:?}, \"line\": {}}}", st.line))
                }
                Claim::Collision { mass, speed, force } => Some(format!(
                    "{{\"kind\": \"collision\", \"mass\": {mass:?}, \"speed\": {speed:?}, \"force\": {force:?}, \"line\": {}}}",
                    st.line
                )),
                _ => None,
            })
            .collect();
        out.push_str(&format!("  \"{}\": [{}]{}\n", s.id, claims.join(", "), if i + 1 < SPECS.len() { "," } else { "" }));
    }
    out.push_str("}\n");
    out
}
