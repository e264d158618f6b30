//! Running-in of a spring-friction gear (chapter 1; 10.1.2): as delivered its friction
//! surfaces have not yet worn into each other and its characteristic is another, of
//! a smaller capacity (Sh-2-V: about 25 kJ as delivered, 60 kJ under 2 MN run in). The
//! surfaces run in through the friction work they do, so the characteristic moves from
//! the as-delivered law towards the run-in law as that work accumulates:
//!
//! `S(x) = (1 − α)·S_delivered(x) + α·S_run_in(x)`, `α = 1 − e^(−(W_f/E_r)ⁿ)`,
//!
//! with `W_f` the friction work of one gear, `E_r` its running-in energy and `n` the
//! exponent (loading and unloading lines alike). The monograph gives two figures of the
//! pace, both in 10.1.2: the capacity as delivered is measured by a series of a few
//! drops (about 0.1 MJ, line 2712), so it must not run the gear in; and 0.5 MJ of
//! impacts runs a gear in before the collision test (line 2785). n = 3 meets both
//! (see `tabulated::running_in_energy`); n = 1 is plain exponential wear-in. The law is renewed each time the gear is back at rest
//! (x = y = 0, no force): there its stored energy is zero under either law, so the
//! change moves no energy, and it happens at an event of the motion, not at a host's
//! communication point. Running-in takes hundreds of kilojoules, so one renewal per
//! loading cycle is the resolution that matters; a gear that never comes back to rest
//! keeps its law until it does.

use super::*;
use crate::models::friction_gear::curve::Curve;

/// A gear set's running-in: its two laws and the rate between them.
#[derive(Clone, Debug, PartialEq)]
pub struct RunningIn {
    /// Loading and unloading lines as delivered.
    pub delivered: (Curve, Curve),
    /// Loading and unloading lines run in.
    pub run_in: (Curve, Curve),
    /// Running-in energy E_r of one gear [J]: the friction work over which the
    /// characteristic covers 1 − 1/e of the way.
    pub energy: f64,
    /// The exponent n of the running-in curve.
    pub exponent: f64,
}

/// The smallest change of α for which the law is renewed (a cycle of a few joules of
/// friction does not rebuild it).
const MIN_CHANGE: f64 = 1e-6;

impl RunningIn {
    /// The share α = 1 − e^(−(W_f/E_r)ⁿ) of the way after friction work `w` of one gear.
    pub fn share(&self, w: f64) -> f64 {
        -(-(w / self.energy).powf(self.exponent)).exp_m1()
    }

    /// The law α of the way from as delivered to run in, with transition stiffness `k_b`.
    pub fn law(&self, alpha: f64, k_b: f64) -> Result<GearLaw, String> {
        if alpha == 0.0 {
            // The tables as delivered themselves, the law the gear was made with (a
            // blend would carry the run-in table's junctions too and differ in rounding).
            return GearLaw::new(self.delivered.0.clone(), self.delivered.1.clone(), k_b);
        }
        let loading = self.delivered.0.blend(&self.run_in.0, alpha)?;
        let unloading = self.delivered.1.blend(&self.run_in.1, alpha)?;
        GearLaw::new(loading, unloading, k_b)
    }
}

impl Coupling {
    /// Renews the law of every gear set at rest whose friction work has moved α on;
    /// `pending`: inside a step, whose friction (each gear's `slip`) is not booked yet.
    pub(super) fn run_in(&mut self, pending: bool) {
        let mut renewed = false;
        for (set, g) in self.p.gears.iter_mut().zip(self.sets.iter_mut()) {
            let Some(ri) = &set.running_in else { continue };
            if g.x != 0.0 || g.y != 0.0 {
                continue;
            }
            let alpha = ri.share(g.friction / set.count + if pending { g.slip } else { 0.0 });
            if alpha - g.run_in < MIN_CHANGE {
                continue;
            }
            // Both ends were checked when the set was made, and every law between
            // them is valid (its slopes and forces are weighted means of theirs).
            match ri.law(alpha, set.law.k_b) {
                Ok(law) => {
                    set.law = law;
                    g.run_in = alpha;
                    renewed = true;
                }
                Err(e) => debug_assert!(false, "a law between two valid ones failed: {e}"),
            }
        }
        if renewed {
            // The path of exact stepping was built on the old law.
            self.track = exact::Track::default();
        }
    }

    /// Puts every gear set's law at the share of running-in `alphas` (a restored state).
    pub(super) fn set_running_in(&mut self, alphas: &[f64]) -> Result<(), String> {
        for ((set, g), &alpha) in self.p.gears.iter_mut().zip(self.sets.iter_mut()).zip(alphas) {
            match &set.running_in {
                Some(ri) if (0.0..=1.0).contains(&alpha) => {
                    set.law = ri.law(alpha, set.law.k_b)?;
                    g.run_in = alpha;
                }
                None if alpha == 0.0 => {}
                _ => return Err(format!("state holds a running-in share {alpha} this gear cannot have")),
            }
        }
        Ok(())
    }
}
