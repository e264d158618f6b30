//! The generic conformance suite: every FMU the catalogue lists, through its packaged
//! binary and the C ABI, with no per-model code. A model's own tests cover its physics.
//!
//! What every FMU must show here:
//! * reading outputs is side-effect free: any set/get sequence at one communication
//!   point, then the final inputs and `fmi2DoStep`, equals setting the final inputs and
//!   stepping, bit for bit;
//! * along a random path, `W = E_abs + E_stored` to 1e-9 of the energy scale and `E_abs`
//!   never decreases;
//! * 64 instances on 64 threads give the bit-identical results of a sequential run;
//! * a host whose `q` departs from `q + v·h` gets one warning.

mod common;

use std::sync::Arc;

use common::suite::*;
use railfmu::fmi::log::Status;
use railfmu::fmi::meta::{DeviceKind, ModelMeta, VarType};
use railfmu::import::{Library, Slave};
use railfmu::models::catalogue;

/// The FMUs of the catalogue with their loaded binaries (one load per binary).
fn fmus() -> Vec<(&'static ModelMeta, Arc<Library>)> {
    catalogue().into_iter().map(|e| (e.meta, common::load(e.meta))).collect()
}

#[test]
fn reading_outputs_never_changes_the_state() {
    let h = 1e-3;
    for (meta, lib) in fmus() {
        let path = random_path(meta, 7, 300, h);
        let plain = run(meta, &lib, &format!("pure-plain-{}", meta.model_identifier), &path, h, None);
        let probed = run(meta, &lib, &format!("pure-probed-{}", meta.model_identifier), &path, h, Some(99));
        for (k, (a, b)) in plain.iter().zip(&probed).enumerate() {
            assert_eq!(a, b, "{}: outputs after step {k} differ when the host reads outputs before stepping", meta.model_identifier);
        }
    }
}

#[test]
fn a_get_after_set_is_the_feedthrough_and_the_step_agrees() {
    // The force read right after setting q is the one the next step starts from.
    let h = 1e-3;
    for (meta, lib) in fmus() {
        let path = random_path(meta, 3, 50, h);
        let mut a = Slave::ready(&lib, &format!("ft-{}", meta.model_identifier), &[], &[]).unwrap();
        let mut b = Slave::ready(&lib, &format!("ft2-{}", meta.model_identifier), &[], &[]).unwrap();
        for (k, row) in path.iter().enumerate() {
            set_row(&mut a, row);
            set_row(&mut b, row);
            let first = read_all(&mut a, meta);
            assert_eq!(first, read_all(&mut a, meta), "{}: two reads differ", meta.model_identifier);
            assert_eq!(a.do_step(k as f64 * h, h).unwrap(), b.do_step(k as f64 * h, h).unwrap());
            assert_eq!(read_all(&mut a, meta), read_all(&mut b, meta), "{}", meta.model_identifier);
        }
    }
}

/// Value reference of an output by name.
fn vr(meta: &ModelMeta, name: &str) -> u32 {
    meta.vr(name).unwrap_or_else(|| panic!("{} has no {name}", meta.model_identifier))
}

#[test]
fn energy_balance_holds_and_absorbed_energy_never_decreases_on_random_paths() {
    let h = 1e-3;
    for (meta, lib) in fmus() {
        let [w, e_abs, e_st] = ["W", "E_abs", "E_stored"].map(|n| vr(meta, n));
        // Two paths, one starting each way: whichever sign compresses the device, one of
        // them loads it.
        let mut total = 0.0f64;
        for (seed, start) in [(1, -1.0), (2, 1.0)] {
            let path = random_path_from(meta, seed, 2000, h, start);
            let mut s = Slave::ready(&lib, &format!("energy-{}-{seed}", meta.model_identifier), &[], &[]).unwrap();
            let (mut last_abs, mut scale, mut worst, mut worst_drop) = (0.0f64, 0.0f64, 0.0f64, 0.0f64);
            for (k, row) in path.iter().enumerate() {
                set_row(&mut s, row);
                assert!(s.do_step(k as f64 * h, h).unwrap() <= Status::Warning, "{:?}", s.messages());
                let (_, e) = s.get_real(&[w, e_abs, e_st]).unwrap();
                scale = scale.max(e[0].abs()).max(e[1].abs()).max(e[2].abs());
                worst = worst.max((e[0] - e[1] - e[2]).abs());
                worst_drop = worst_drop.max(last_abs - e[1]);
                last_abs = e[1];
            }
            eprintln!(
                "{} seed {seed}: balance {:.1e} of {scale:.3e} J, largest E_abs drop {worst_drop:.1e} J",
                meta.model_identifier,
                worst / scale
            );
            total = total.max(scale);
            let scale = scale.max(1.0);
            assert!(worst <= 1e-9 * scale, "{} seed {seed}: |W - E_abs - E_stored| = {worst:e} J of {scale:e} J", meta.model_identifier);
            // E_abs declared without min = 0 is net (coupling::NET_ABSORBED): heat of a
            // warmer wall turned back into work lets it fall, by little in one step.
            let net = meta.variables[e_abs as usize].min.is_none();
            let allowed = if net { 1e-3 * scale } else { 0.0 };
            assert!(worst_drop <= allowed, "{} seed {seed}: E_abs decreased by {worst_drop:e} J in one step", meta.model_identifier);
        }
        assert!(total > 1.0, "{}: neither path did work ({total} J)", meta.model_identifier);
    }
}

/// The coupling force, work and energies after every step of `path`.
fn forces(meta: &ModelMeta, lib: &Arc<Library>, name: &str, path: &[Vec<(u32, f64)>], h: f64) -> Vec<[f64; 4]> {
    let vrs = ["S", "W", "E_abs", "E_stored"].map(|n| vr(meta, n));
    let mut s = Slave::ready(lib, name, &[], &[]).unwrap();
    let mut out = Vec::with_capacity(path.len());
    for (k, row) in path.iter().enumerate() {
        set_row(&mut s, row);
        assert!(s.do_step(k as f64 * h, h).unwrap() <= Status::Warning, "{name}: {:?}", s.messages());
        let (_, e) = s.get_real(&vrs).unwrap();
        out.push([e[0], e[1], e[2], e[3]]);
    }
    out
}

#[test]
fn draft_gears_act_alike_in_draft_and_buff_on_mirrored_random_paths() {
    // S(-q) = -S(q): a path and its mirror image (every input negated), each on its own
    // instance, give opposite forces and the same energies; and the gear carries force
    // in draft (q > 0) as in buff.
    let h = 1e-3;
    for (meta, lib) in fmus().into_iter().filter(|(m, _)| m.kind == DeviceKind::DraftGear) {
        for seed in [31, 32] {
            let path = random_path_from(meta, seed, 1500, h, if seed % 2 == 0 { 1.0 } else { -1.0 });
            let mirror: Vec<Vec<(u32, f64)>> = path.iter().map(|row| row.iter().map(|&(v, x)| (v, -x)).collect()).collect();
            let id = meta.model_identifier;
            let a = forces(meta, &lib, &format!("mirror-a-{id}-{seed}"), &path, h);
            let b = forces(meta, &lib, &format!("mirror-b-{id}-{seed}"), &mirror, h);
            let peak = a.iter().fold(0.0f64, |m, r| m.max(r[0].abs()));
            let energy = a.iter().fold(1.0f64, |m, r| m.max(r[1].abs()));
            let (mut worst_s, mut worst_e) = (0.0f64, 0.0f64);
            for (ra, rb) in a.iter().zip(&b) {
                worst_s = worst_s.max((ra[0] + rb[0]).abs());
                worst_e = worst_e.max((1..4).fold(0.0f64, |m, i| m.max((ra[i] - rb[i]).abs())));
            }
            // With S(-q) = -S(q), whichever sign of q one path loads, its mirror loads the other.
            eprintln!("{id} seed {seed}: |S + S_mirror| {:.1e} of the peak {peak:.3e} N", worst_s / peak);
            assert!(peak > 1e3, "{id} seed {seed}: the path carried no force ({peak} N)");
            assert!(worst_s <= 1e-9 * peak, "{id} seed {seed}: S(-q) differs from -S(q) by {worst_s:e} N of {peak:e} N");
            assert!(worst_e <= 1e-9 * energy, "{id} seed {seed}: the mirrored path's energies differ by {worst_e:e} J");
        }
    }
}

#[test]
fn sixty_four_threads_give_the_sequential_results() {
    let h = 1e-3;
    let all = fmus();
    let jobs: Vec<(usize, u64)> = (0..64).map(|i| (i % all.len(), 100 + i as u64)).collect();
    let sequential: Vec<Vec<Vec<u64>>> = jobs
        .iter()
        .map(|&(f, seed)| {
            let (meta, lib) = &all[f];
            run(meta, lib, &format!("seq-{seed}"), &random_path(meta, seed, 200, h), h, None)
        })
        .collect();
    let parallel: Vec<Vec<Vec<u64>>> = std::thread::scope(|scope| {
        let handles: Vec<_> = jobs
            .iter()
            .map(|&(f, seed)| {
                let (meta, lib) = (all[f].0, all[f].1.clone());
                scope.spawn(move || run(meta, &lib, &format!("par-{seed}"), &random_path(meta, seed, 200, h), h, None))
            })
            .collect();
        handles.into_iter().map(|t| t.join().expect("thread")).collect()
    });
    for (i, (a, b)) in sequential.iter().zip(&parallel).enumerate() {
        assert_eq!(a, b, "thread {i} ({}) differs from the sequential run", all[jobs[i].0].0.model_identifier);
    }
}

#[test]
fn a_host_that_leaves_the_rate_unset_is_warned_once() {
    let h = 1e-3;
    for (meta, lib) in fmus() {
        let name = format!("rate-{}", meta.model_identifier);
        let mut s = Slave::ready(&lib, &name, &[], &[]).unwrap();
        let (q, _) = input_pairs(meta)[0];
        let mut statuses = vec![];
        for k in 0..20 {
            // q moves at 0.1 m/s but v stays 0
            assert_eq!(s.set_real(&[q], &[-1e-4 * k as f64]).unwrap(), Status::Ok);
            statuses.push(s.do_step(k as f64 * h, h).unwrap());
        }
        assert!(statuses.iter().all(|&st| st <= Status::Warning));
        let warned: Vec<String> = s.messages().into_iter().filter(|m| m.contains("warned once")).collect();
        assert_eq!(warned.len(), 1, "{name}: {:?}", s.messages());
        let q_name = meta.variables[q as usize].name;
        assert!(warned[0].contains(q_name), "{}", warned[0]);
    }
    // A consistent host is never warned.
    for (meta, lib) in fmus().into_iter().take(3) {
        let path = random_path(meta, 5, 300, h);
        let name = format!("consistent-{}", meta.model_identifier);
        let (_, log) = run_logged(meta, &lib, &name, &path, h, None);
        assert!(!log.iter().any(|m| m.contains("warned once")), "{name}: {log:?}");
    }
}

#[test]
fn outputs_declared_independent_of_an_input_do_not_follow_it() {
    // <ModelStructure> lists for each output the inputs it follows at the same instant;
    // an input left out must not move that output when set between steps.
    let h = 1e-3;
    for (meta, lib) in fmus() {
        let path = random_path(meta, 11, 120, h);
        let mut s = Slave::ready(&lib, &format!("deps-{}", meta.model_identifier), &[], &[]).unwrap();
        let reals = outputs(meta, VarType::Real);
        let inputs: Vec<u32> = meta.inputs().map(|i| i as u32).collect();
        for (k, row) in path.iter().enumerate() {
            set_row(&mut s, row);
            if k % 20 == 19 {
                let (_, base) = s.get_real(&reals).unwrap();
                for &x in &inputs {
                    let value = row.iter().find(|(vr, _)| *vr == x).map(|r| r.1).unwrap();
                    assert_eq!(s.set_real(&[x], &[value + 2e-3]).unwrap(), Status::Ok);
                    let (_, moved) = s.get_real(&reals).unwrap();
                    let x_var = &meta.variables[x as usize];
                    let x_name = x_var.name;
                    for ((o, a), b) in reals.iter().zip(&base).zip(&moved) {
                        let out = &meta.variables[*o as usize];
                        if !out.depends_on_input(x_var) {
                            assert_eq!(
                                a.to_bits(),
                                b.to_bits(),
                                "{}: {} is declared independent of {x_name} but moved",
                                meta.model_identifier,
                                out.name
                            );
                        }
                    }
                    set_row(&mut s, row);
                }
            }
            assert!(s.do_step(k as f64 * h, h).unwrap() <= Status::Warning);
        }
    }
}

/// One FMU per binary (the catalogue presets of one binary share their code).
fn one_per_binary() -> Vec<(&'static ModelMeta, Arc<Library>)> {
    railfmu::models::one_per_binary().into_iter().map(|e| (e.meta, common::load(e.meta))).collect()
}

#[test]
fn every_binary_exports_the_34_functions() {
    for (meta, lib) in one_per_binary() {
        exports_all_functions(&lib).unwrap_or_else(|e| panic!("{}: {e}", meta.model_identifier));
    }
}

#[test]
fn states_round_trip_bit_for_bit() {
    for (meta, lib) in fmus() {
        state_round_trip(meta, &lib).unwrap_or_else(|e| panic!("{e}"));
    }
}

#[test]
fn garbage_and_foreign_states_are_refused() {
    // A foreign state: one of SpringDamper (or, for SpringDamper, of the friction gear).
    let foreign_of = |meta: &ModelMeta| {
        let other = if meta.model_identifier == "SpringDamper" {
            &railfmu::models::friction_gear::META
        } else {
            &railfmu::models::spring_damper::META
        };
        let mut s = Slave::ready(&common::load(other), "foreign-source", &[], &[]).unwrap();
        let (_, st) = s.get_state(None).unwrap();
        s.serialize(&st).unwrap().1
    };
    for (meta, lib) in fmus() {
        refuses_bad_states(meta, &lib, &foreign_of(meta)).unwrap_or_else(|e| panic!("{e}"));
    }
}

#[test]
fn every_class_of_bad_input_is_named() {
    for (meta, lib) in fmus() {
        names_bad_inputs(meta, &lib).unwrap_or_else(|e| panic!("{e}"));
    }
}

#[test]
fn reset_gives_a_fresh_instance() {
    for (meta, lib) in fmus() {
        reset_is_fresh(meta, &lib).unwrap_or_else(|e| panic!("{e}"));
    }
}

#[test]
fn results_do_not_depend_on_the_host_step() {
    for (meta, lib) in one_per_binary() {
        let (df, de) = step_independent(meta, &lib, 1e-3).unwrap_or_else(|e| panic!("{e}"));
        eprintln!("{}: 1 ms against 10 us: peak force {df:.1e}, absorbed energy {de:.1e}", meta.model_identifier);
    }
}

#[test]
fn debug_logging_logs_only_the_listed_categories() {
    // FMI 2.0: fmi2SetDebugLogging(on, n > 0, categories) logs only those categories.
    let calls = |msgs: &[String]| msgs.iter().filter(|m| m.contains("(state ")).count();
    for (meta, lib) in one_per_binary() {
        let name = format!("logging-{}", meta.model_identifier);
        let mut s = Slave::instantiate(&lib, &name, true).unwrap(); // loggingOn: every category
        s.setup(0.0, None).unwrap();
        let before = calls(&s.messages());
        assert!(before > 0, "{name}: logCalls is on with loggingOn = true");
        assert_eq!(s.set_debug_logging(true, &["logStatusError"]).unwrap(), Status::Ok);
        let after_set = calls(&s.messages());
        s.enter_initialization().unwrap();
        s.exit_initialization().unwrap();
        s.do_step(0.0, 1e-3).unwrap();
        assert_eq!(calls(&s.messages()), after_set, "{name}: logCalls messages after listing only logStatusError");
        // Errors are still reported.
        let st = s.do_step(0.0, -1.0).unwrap();
        assert_eq!(st, Status::Error);
        assert!(s.messages().last().unwrap().contains("communicationStepSize"));
        // Listing logCalls brings them back; an unknown category is refused by name.
        assert_eq!(s.set_debug_logging(true, &["logCalls"]).unwrap(), Status::Ok);
        s.do_step(1e-3, 1e-3).unwrap();
        assert!(calls(&s.messages()) > after_set, "{name}: logCalls listed");
        assert_eq!(s.set_debug_logging(true, &["logNothing"]).unwrap(), Status::Error);
        assert!(s.messages().last().unwrap().contains("logNothing"));
    }
}
