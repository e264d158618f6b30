//! `railfmu compare` (issue 15): the same procedure on two FMUs side by side, and an FMU
//! replayed on Cross-Check result files, with their verdicts.

mod common;

use railfmu::certify::{self, compare, Table};

use common::device;

fn static_report(id: &str) -> certify::Report {
    let p = certify::static_test::StaticTest { hold_time: 10.0, cycles: 1, ..Default::default() };
    certify::static_test::run(&mut device(id), &p, &()).unwrap()
}

#[test]
fn the_same_gear_twice_agrees_and_two_gears_differ_where_they_do() {
    let a = static_report("DraftGear_Sh2V_RunIn");
    let same = compare::reports(&a, &static_report("DraftGear_Sh2V_RunIn"), 0.02).unwrap();
    assert!(same.passed() && same.worst() == 0.0, "a run against itself: {}", same.worst());
    assert!(!same.figures.is_empty() && !same.series.is_empty() && !same.plots.is_empty());
    // Sh-2-V against PMK-110A, both run in: W_st 79.1 against 77.5+ kJ is near, the closing
    // forces and strokes are not; the verdict fails and names them.
    let other = compare::reports(&a, &static_report("DraftGear_PMK110A_RunIn"), 0.02).unwrap();
    assert!(!other.passed());
    let row = |k: &str| other.figures.iter().find(|f| f.key == k).unwrap_or_else(|| panic!("no {k}"));
    let w = row("W_st");
    assert!((w.a - 79.05).abs() < 0.01 && (w.difference() - (w.b - w.a)).abs() < 1e-12);
    assert_eq!(w.within, w.relative() <= 0.02);
    let md = other.markdown();
    assert!(md.contains("## Verdict: FAIL") && md.contains("**no**") && md.contains("static energy capacity"), "{md}");
    // Different procedures are not compared.
    let drop = certify::drop_hammer::run(&mut device("DraftGear_Sh2V_AsDelivered"), &Default::default(), &()).unwrap();
    assert!(compare::reports(&a, &drop, 0.02).unwrap_err().contains("different procedures"));
    assert!(compare::reports(&a, &a, 0.0).unwrap_err().contains("--tolerance = 0"));
}

#[test]
fn an_fmu_against_cross_check_results() {
    // The bench's own Cross-Check files of a static test, replayed with its settings:
    // equal but at the two reversal steps (2.4e-4 of the peak force, what the fmpy replay
    // of the same files also shows).
    // The device the test ran on carries the fixture's settings (n_gears, k_k, h_max).
    let mut d = device("DraftGear_Sh2V_RunIn");
    let p = certify::static_test::StaticTest { hold_time: 10.0, cycles: 1, ..Default::default() };
    let r = certify::static_test::run(&mut d, &p, &()).unwrap();
    let x = r.crosscheck.clone().unwrap();
    let c = compare::crosscheck(&d, &x.inputs, &x.reference, 0.02, "bench").unwrap();
    println!("replay of the bench's files: worst {:.2e}", c.worst());
    assert!(c.passed() && c.worst() < 1e-3 && c.series.len() == 3, "{}", c.markdown());
    // Another tool's result off in S by 5 % of the peak force from t = 10 s on: S fails
    // there (a series is judged against its largest value), the energies pass.
    let mut off = x.reference.clone();
    let s = off.columns.iter().position(|c| c == "S").unwrap();
    let peak = off.rows.iter().map(|r| r[s].abs()).fold(0.0, f64::max);
    for row in off.rows.iter_mut().filter(|r| r[0] >= 10.0) {
        row[s] += 0.05 * peak;
    }
    let c = compare::crosscheck(&d, &x.inputs, &off, 0.02, "off").unwrap();
    let row = c.series.iter().find(|r| r.column == "S").unwrap();
    assert!(!c.passed() && !row.within && row.at >= 10.0 && (row.relative() - 0.05).abs() < 0.01, "{row:?}");
    assert!(c.series.iter().filter(|r| r.column != "S").all(|r| r.within));
    // Files that do not fit the FMU are refused with the column named.
    let mut bad = x.inputs.clone();
    bad.columns[1] = "S".into();
    assert!(compare::crosscheck(&d, &bad, &x.reference, 0.02, "bad").unwrap_err().contains("input column `S`"));
    let mut no_time = x.reference.clone();
    no_time.columns[0] = "t".into();
    assert!(compare::crosscheck(&d, &x.inputs, &no_time, 0.02, "bad").unwrap_err().contains("first column must be `time`"));
    let short = Table { rows: x.inputs.rows[..1].to_vec(), ..x.inputs.clone() };
    assert!(compare::crosscheck(&d, &short, &x.reference, 0.02, "bad").unwrap_err().contains("at least two time points"));
}
