//! Issue 30's new options on random paths through the packaged FMUs, as the conformance
//! suite checks the defaults: the switched gas law (gas_law 5), the channels by orifice
//! area (channel_form 1), β_opt in series with element k (beta_mode 2), the ports
//! narrowing with the plunger (port_taper), compression only (arrangement 1). On each,
//! W = E_abs + E_stored to 1e-9 of the energy scale, E_abs never falls where it is
//! declared min = 0, and W against the trapezoid of S along the path (∫S dq to O(h²)).

mod common;

use common::suite::*;
use railfmu::fmi::log::Status;
use railfmu::fmi::meta::ModelMeta;
use railfmu::import::Slave;
use railfmu::models::catalogue;

fn meta(id: &str) -> &'static ModelMeta {
    catalogue().into_iter().find(|e| e.meta.model_identifier == id).unwrap_or_else(|| panic!("no FMU {id}")).meta
}

/// Runs 2 s of a random path from each side with the settings at the host step `h`;
/// returns the worst identity error and the worst gap against the trapezoid, each over
/// its scale.
fn random_paths(id: &str, reals: &[(&str, f64)], ints: &[(&str, i32)], h: f64) -> (f64, f64) {
    let m = meta(id);
    let lib = common::load(m);
    let vr = |n: &str| m.vr(n).unwrap_or_else(|| panic!("{id} has no {n}"));
    let reals: Vec<(u32, f64)> = reals.iter().map(|(n, x)| (vr(n), *x)).collect();
    let ints: Vec<(u32, i32)> = ints.iter().map(|(n, x)| (vr(n), *x)).collect();
    let [q, s_vr, w, e_abs, e_st] = ["q", "S", "W", "E_abs", "E_stored"].map(vr);
    let (mut identity, mut trapezoid) = (0.0f64, 0.0f64);
    for (seed, start) in [(41, -1.0), (42, 1.0)] {
        let path = random_path_from(m, seed, (2.0 / h).round() as usize, h, start);
        let mut s = Slave::ready(&lib, &format!("option-{id}-{seed}"), &reals, &ints).unwrap();
        let (mut last_q, mut last_s, mut sum) = (0.0f64, s.get_real(&[s_vr]).unwrap().1[0], 0.0f64);
        let (mut scale, mut worst, mut drop, mut last_abs) = (1.0f64, 0.0f64, 0.0f64, 0.0f64);
        for (k, row) in path.iter().enumerate() {
            set_row(&mut s, row);
            // The jump to the row's q (none on a consistent path but the first) counts at
            // the force read after setting it.
            let (_, pre) = s.get_real(&[q, s_vr]).unwrap();
            sum += 0.5 * (last_s + pre[1]) * (pre[0] - last_q);
            assert!(s.do_step(k as f64 * h, h).unwrap() <= Status::Warning, "{id}: {:?}", s.messages());
            let next_q = path.get(k + 1).map_or(pre[0], |r| r.iter().find(|(v, _)| *v == q).unwrap().1);
            let (_, e) = s.get_real(&[s_vr, w, e_abs, e_st]).unwrap();
            sum += 0.5 * (pre[1] + e[0]) * (next_q - pre[0]);
            (last_q, last_s) = (next_q, e[0]);
            scale = scale.max(e[1].abs()).max(e[2].abs()).max(e[3].abs());
            worst = worst.max((e[1] - e[2] - e[3]).abs());
            drop = drop.max(last_abs - e[2]);
            last_abs = e[2];
        }
        let (_, e) = s.get_real(&[w]).unwrap();
        identity = identity.max(worst / scale);
        trapezoid = trapezoid.max((e[0] - sum).abs() / scale);
        let net = m.variables[e_abs as usize].min.is_none();
        assert!(net || drop <= 0.0, "{id} seed {seed}: E_abs fell by {drop:e} J");
    }
    println!(
        "{id} {reals:?} {ints:?}, h = {h:e}: identity {identity:.1e}, W against the trapezoid of S dq {trapezoid:.1e} of the energy scale"
    );
    (identity, trapezoid)
}

/// An FMU, its Real and Integer settings.
type Case = (&'static str, Vec<(&'static str, f64)>, Vec<(&'static str, i32)>);

#[test]
fn the_new_options_keep_the_energy_balance_on_random_paths() {
    let cases: [Case; 6] = [
        ("HydroGasGear_GA500", vec![], vec![("gas_law", 5)]),
        ("HydroGasGear_GA500", vec![], vec![("channel_form", 1)]),
        ("HydroGasGear_GA500", vec![], vec![("arrangement", 1)]),
        ("ApproximatedHydroGasGear_GA500", vec![("opt_mass", 85e3), ("opt_force", 1e6), ("opt_stroke", 0.08)], vec![("beta_mode", 2)]),
        ("SpoolAbsorber", vec![("port_taper", 0.5)], vec![]),
        ("VariableGasMassGear", vec![], vec![("gas_law", 5)]),
    ];
    for (id, reals, ints) in cases {
        let (identity, coarse) = random_paths(id, &reals, &ints, 1e-3);
        let (identity_fine, fine) = random_paths(id, &reals, &ints, 1e-4);
        assert!(identity.max(identity_fine) <= 1e-9, "{id} {ints:?}: W - E_abs - E_stored {identity:e} of the scale");
        // The trapezoid's own error (jumps of S inside a step: closures, the pretension
        // where q crosses 0) shrinks with the step; W is ∫S dq along the FMU's path.
        assert!(fine < 0.3 * coarse && fine < 2e-3, "{id} {ints:?}: W against the trapezoid {coarse:e} at 1 ms, {fine:e} at 0.1 ms");
    }
}
