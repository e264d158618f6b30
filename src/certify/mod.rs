//! Certification bench: the test methods of monograph 10.1 run on any FMU with the
//! coupling interface (inputs q, v; output S), loaded through its C ABI exactly as an
//! external host would. Each procedure returns a [`Report`]: the figures a
//! certification report needs, tables, time series, plot data and the FMI Cross-Check
//! files; the `railfmu bench` command writes them out.
//!
//! Signs: the coupling's q and S are negative in compression; the bench reports the
//! certification quantities positive: force P = −S, stroke St = −q (or the FMU's own
//! gear stroke output `x_gear`, where it has one).

pub mod collision;
pub mod compare;
pub mod consist;
pub mod damper;
pub mod damper_endurance;
pub mod damper_rig;
mod device;
pub mod drop_hammer;
pub mod endurance;
pub mod frf;
mod report;
mod rig;
pub mod static_test;
pub mod train;
pub mod wedge_drop;

pub use device::{Device, Mount, States, VarInfo};
pub use report::{Criterion, CrossCheck, Figure, Plot, Report, Series, Table, Verdict};

/// The criteria the monograph states for a procedure's figures (10.1.2): the drop test's
/// energy capacity as delivered of at least the rated 30 kJ (line 2712), the endurance
/// test's closing force change of at most 20 % after 250 MJ (line 2759). The other
/// figures have none there; a standard's come with `--limits FILE`.
pub fn monograph_criteria(procedure: &str) -> Vec<Criterion> {
    let c = |key: &str, min: Option<f64>, max: Option<f64>, source: &str| Criterion { key: key.into(), min, max, source: source.into() };
    match procedure {
        "drop-hammer" => vec![c("E0", Some(30e3), None, "10.1.2, line 2712: rated 30 kJ")],
        "endurance" => vec![c("P_change", Some(-0.2), Some(0.2), "10.1.2, line 2759: at most 20 %")],
        _ => vec![],
    }
}
pub use rig::{Carried, Rig, Sample, SavedState};

/// Reports progress of long campaigns: `done` of `total` units, with a message.
pub trait Progress {
    fn update(&self, done: u64, total: u64, message: &str);
}

/// No progress display.
impl Progress for () {
    fn update(&self, _: u64, _: u64, _: &str) {}
}

/// Stiffness put in place of the car structure (the FMU's element k, parameter `k_k`,
/// where it has one) on the press, the anvil and the pulsator [N/m].
pub const FIXTURE_STIFFNESS: f64 = 1e10;

/// Puts the gear on a press, an anvil or a pulsator: one gear (`n_gears` = 1) and a
/// rigid fixture in place of the car structure (`k_k`), where the FMU has these
/// parameters and the user has not set them. Notes what was set.
pub fn fixture(device: &mut Device, report: &mut Report, what: &str) {
    if device.set_default("n_gears", 1.0) {
        report.notes.push(format!("n_gears = 1: one gear on the {what}."));
    }
    if device.set_default("k_k", FIXTURE_STIFFNESS) {
        report.notes.push(format!("k_k = {FIXTURE_STIFFNESS:e} N/m: the {what} replaces the car structure of element k."));
    }
}

/// Linear interpolation of y at x over points sorted by x; None outside.
pub fn interpolate(points: &[(f64, f64)], x: f64) -> Option<f64> {
    points.windows(2).find(|w| (w[0].0 <= x && x <= w[1].0) || (w[1].0 <= x && x <= w[0].0)).map(|w| {
        if w[1].0 == w[0].0 {
            w[0].1
        } else {
            w[0].1 + (w[1].1 - w[0].1) * (x - w[0].0) / (w[1].0 - w[0].0)
        }
    })
}
