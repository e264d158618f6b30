//! Issue 30: no collision of a shipped gas-gear preset, up to the speed at which its gear
//! closes, leaves the data of its default gas law (Table 5.1, once the GA-500's default,
//! stops at +50 °C, which its gas passed 15-70 ms into every collision from 4 km/h on).
//! Two 85 t cars through the coupling of two gears, the project's collision host at
//! 0.1 ms, the FMU's warnings read from its log.

mod common;

use railfmu::fmi::meta::ModelMeta;
use railfmu::import::{collision_observed, Slave};

/// Runs collisions at rising speeds until one closes the gear (its stroke output reaches
/// `closed` [m]); returns the speeds, each with the hottest gas [K] and the warnings.
fn collisions_to_closure(meta: &ModelMeta, stroke: &str, temperatures: &[&str], closed: f64) -> Vec<(f64, f64, Vec<String>)> {
    let lib = common::load(meta);
    let vr = |n: &str| meta.vr(n).unwrap_or_else(|| panic!("{} has no {n}", meta.model_identifier));
    let mut out = vec![];
    for k in 1..=16 {
        let speed = 0.5 * k as f64;
        let mut s = Slave::instantiate(&lib, &format!("coverage-{}-{speed}", meta.model_identifier), true).unwrap();
        s.set_debug_logging(true, &["logStatusWarning"]).unwrap();
        s.setup(0.0, None).unwrap();
        s.enter_initialization().unwrap();
        s.exit_initialization().unwrap();
        let (mut hottest, mut x_max) = (0.0f64, 0.0f64);
        let temps: Vec<u32> = temperatures.iter().map(|n| vr(n)).collect();
        collision_observed(&mut s, 85e3, 85e3, speed, 1e-4, 0.4, true, |s, _, _| {
            x_max = x_max.max(s.get_real(&[vr(stroke)])?.1[0]);
            hottest = s.get_real(&temps)?.1.iter().fold(hottest, |m, &t| m.max(t));
            Ok(())
        })
        .unwrap();
        let warnings: Vec<String> = s.messages().into_iter().filter(|m| m.contains("leaves the data")).collect();
        println!(
            "{} at {speed} m/s: stroke {:.1} mm, hottest gas {:.1} degC, {} warning(s)",
            meta.model_identifier,
            x_max * 1e3,
            hottest - 273.15,
            warnings.len()
        );
        out.push((speed, hottest, warnings));
        if x_max >= closed {
            return out;
        }
    }
    panic!("{}: no collision up to 8 m/s closed the gear", meta.model_identifier);
}

#[test]
fn the_ga500_default_law_covers_every_collision_to_closure() {
    let runs = collisions_to_closure(&railfmu::models::hydro_gas::META, "x_gear", &["T_gas_1", "T_gas_2"], 0.119);
    // The gas passes +50 degC, where Table 5.1 stops, from about 1.1 m/s (4 km/h) on.
    assert!(runs.iter().any(|r| r.1 > 323.15 + 100.0), "the collisions heat the gas beyond Table 5.1");
    for (speed, _, warnings) in runs {
        assert!(warnings.is_empty(), "{speed} m/s: {warnings:?}");
    }
}

#[test]
fn the_variable_gas_mass_gear_default_law_covers_every_collision_to_closure() {
    let meta = &railfmu::models::gas_mass_gear::fmu::META;
    let stroke = meta.variables[meta.vr("stroke").unwrap() as usize].start;
    for (speed, _, warnings) in collisions_to_closure(meta, "x_gear", &["T_gas_1", "T_gas_2"], 0.99 * stroke) {
        assert!(warnings.is_empty(), "{speed} m/s: {warnings:?}");
    }
}

/// Table 5.1 as the law: the same collisions leave its data (the check above would see it).
#[test]
fn table_5_1_is_left_by_a_4_km_h_collision() {
    let meta = &railfmu::models::hydro_gas::META;
    let lib = common::load(meta);
    let law = meta.vr("gas_law").unwrap();
    let mut s = Slave::instantiate(&lib, "table", true).unwrap();
    s.set_debug_logging(true, &["logStatusWarning"]).unwrap();
    s.setup(0.0, None).unwrap();
    s.enter_initialization().unwrap();
    s.set_integer(&[law], &[1]).unwrap();
    s.exit_initialization().unwrap();
    collision_observed(&mut s, 85e3, 85e3, 1.2, 1e-4, 0.4, true, |_, _, _| Ok(())).unwrap();
    let warnings: Vec<String> = s.messages().into_iter().filter(|m| m.contains("leaves the data")).collect();
    println!("{warnings:?}");
    assert!(warnings.iter().any(|w| w.contains("table 5.1")), "{:?}", s.messages());
}
