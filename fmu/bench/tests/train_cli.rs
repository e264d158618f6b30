//! `railfmu train` as a user runs it: the example trains, a quasi-static check of the
//! coupler forces, the energy balance, and bad input refused with a message, exit code
//! 1 and nothing written.

use std::path::{Path, PathBuf};
use std::process::Command;

fn railfmu(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_railfmu")).args(args).output().expect("the railfmu binary runs")
}

fn fmu(name: &str) -> String {
    let p = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../target/fmu").join(format!("{name}.fmu"));
    std::fs::canonicalize(&p).unwrap_or(p).display().to_string()
}

fn scratch(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("railfmu-train-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// Runs a train file written into a scratch folder; returns results.json and the folder.
fn run_train(name: &str, toml: &str) -> (serde_json::Value, PathBuf) {
    let dir = scratch(name);
    let file = dir.join(format!("{name}.toml"));
    std::fs::write(&file, toml).unwrap();
    let out = dir.join("out");
    let o = railfmu(&["train", file.to_str().unwrap(), "-o", out.to_str().unwrap(), "-q"]);
    assert!(o.status.success(), "{name}: {}", String::from_utf8_lossy(&o.stderr));
    let v: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(out.join("results.json")).unwrap()).unwrap();
    (v, out)
}

fn figure(v: &serde_json::Value, key: &str) -> f64 {
    v["figures"][key]["value"].as_f64().unwrap_or_else(|| panic!("no figure {key}"))
}

#[test]
fn a_steady_pull_splits_along_the_train_by_the_mass_behind() {
    // A locomotive pulling 300 kN on five cars through damped spring couplings: once the
    // oscillations have died out, coupling k carries F * (mass behind it) / (train mass).
    let toml = format!(
        r#"
step = 1e-3
duration = 40.0
record = 0.1
[gear]
fmu = "{}"
set = {{ k = 2e7, c = 1e6 }}
[[vehicles]]
name = "locomotive"
mass = 120e3
traction = 1.0
[[vehicles]]
name = "car"
count = 2
mass = 90e3
[[vehicles]]
name = "empty car"
count = 3
mass = 25e3
[traction]
points = [[0.0, 0.0], [5.0, 300e3]]
"#,
        fmu("SpringDamper")
    );
    let (v, out) = run_train("steady", &toml);
    let csv = std::fs::read_to_string(out.join("coupler_forces.csv")).unwrap();
    let last: Vec<f64> = csv.lines().last().unwrap().split(',').map(|x| x.parse().unwrap()).collect();
    let masses = [120e3, 90e3, 90e3, 25e3, 25e3, 25e3];
    let total: f64 = masses.iter().sum();
    for k in 0..5 {
        let behind: f64 = masses[k + 1..].iter().sum();
        let expected = 300e3 * behind / total;
        let got = last[k + 1];
        eprintln!("coupling {}: {:.3} kN, F*M_behind/M = {:.3} kN", k + 1, got * 1e-3, expected * 1e-3);
        assert!((got / expected - 1.0).abs() < 1e-3, "coupling {}: {got} vs {expected}", k + 1);
    }
    let balance = figure(&v, "energy_balance");
    eprintln!("energy balance {balance:e}");
    assert!(balance.abs() < 1e-6, "{balance}");
}

#[test]
fn the_shunting_example_keeps_its_energy_and_writes_every_file() {
    let example = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples/trains/shunting_impact.toml");
    let out = scratch("shunting").join("out");
    let o = railfmu(&["train", example.to_str().unwrap(), "-o", out.to_str().unwrap(), "-q"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(out.join("results.json")).unwrap()).unwrap();
    assert!((figure(&v, "kinetic_start") - 0.5 * 90e3 * 2.5 * 2.5).abs() < 1e-6);
    let (abs, balance) = (figure(&v, "coupling_energy"), figure(&v, "energy_balance"));
    eprintln!("couplings took {:.1} kJ of 281.25, balance {balance:e}", abs * 1e-3);
    assert!(balance.abs() < 1e-4, "{balance}");
    // The impact compresses the last coupling first and hardest.
    assert!(figure(&v, "max_compression") > 1e6);
    for f in ["report.md", "results.json", "coupler_forces.csv", "largest_forces.csv"] {
        assert!(out.join(f).exists(), "{f}");
    }
    if out.join("forces.png").exists() {
        assert!(out.join("force_map.png").exists() && out.join("largest_forces.png").exists());
    }
    assert!(std::fs::read_to_string(out.join("report.md")).unwrap().contains("energy balance"));
}

/// The 100-car Sh-2-V example at a 10 ms and a 1 ms master step (about 3 s of wall
/// time together): the energy balance within 1e-5 of the energy turned over at both
/// (it was 1.7e-5 at 10 ms with the end forces' trapezoid as the couplings' kick), the
/// balance less the scheme's own term at rounding (the kick uses the FMUs' own work),
/// the couplings' work against the trapezoid of their forces within 1e-5, and the peaks
/// of the two steps within 0.5 %.
#[test]
fn the_100_car_train_balances_its_energy_at_10_ms_and_1_ms() {
    let example = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples/trains/traction_100_sh2v.toml");
    let text = std::fs::read_to_string(&example).unwrap();
    let fmu_line = format!("fmu = \"{}\"", fmu("DraftGear_Sh2V_RunIn"));
    let text = text.lines().map(|l| if l.starts_with("fmu = ") { fmu_line.clone() } else { l.to_string() }).collect::<Vec<_>>().join("\n");
    let mut peaks = vec![];
    for step in ["1e-2", "1e-3"] {
        let toml = text.replace("step = 1e-3", &format!("step = {step}"));
        let (v, _) = run_train(&format!("train100-{step}"), &toml);
        let (balance, beyond) = (figure(&v, "energy_balance"), figure(&v, "energy_balance_beyond_scheme"));
        eprintln!("h = {step}: balance {balance:e}, less the scheme's term {beyond:e}");
        assert!(balance.abs() <= 1e-5, "h = {step}: {balance}");
        assert!(beyond.abs() <= 1e-11, "h = {step}: {beyond}");
        // The FMUs' own check, which the kick by their work cannot make: their work
        // against the trapezoid of their end forces (O(h²) for W = ∫S dq).
        let gap = figure(&v, "couplings_work_against_trapezoid");
        eprintln!("h = {step}: couplings' work against the trapezoid {gap:e}");
        assert!(gap.abs() <= 1e-5, "h = {step}: {gap}");
        peaks.push((figure(&v, "max_tension"), figure(&v, "max_compression")));
    }
    let (a, b) = (peaks[0], peaks[1]);
    for (x, y) in [(a.0, b.0), (a.1, b.1)] {
        assert!((x / y - 1.0).abs() < 5e-3, "peaks {x} at 10 ms against {y} at 1 ms");
    }
}

#[test]
fn own_gears_put_each_vehicles_gear_and_the_coupler_heads_in_series() {
    // Two vehicles, each with its own Sh-2-V gear (n_gears = 1 each): the coupling is the
    // two gears and the heads; a 2 m/s impact absorbs energy in both gears.
    let toml = format!(
        r#"
step = 1e-4
duration = 1.5
couplings = "own_gears"
[gear]
fmu = "{}"
[[vehicles]]
name = "standing"
mass = 85e3
[[vehicles]]
name = "running"
mass = 85e3
speed = 2.0
"#,
        fmu("DraftGear_Sh2V_RunIn")
    );
    let (v, _) = run_train("own", &toml);
    let balance = figure(&v, "energy_balance");
    let absorbed = figure(&v, "coupling_energy");
    eprintln!(
        "own gears: largest compression {:.1} kN, couplings {:.1} kJ, balance {balance:e}",
        figure(&v, "max_compression") * 1e-3,
        absorbed * 1e-3
    );
    assert!(balance.abs() < 1e-4, "{balance}");
    assert!(absorbed > 0.5 * 0.5 * 42.5e3 * 4.0, "the gears take most of the relative kinetic energy: {absorbed}");
    assert_eq!(v["config"]["links"][0]["head_mass"].as_f64(), Some(500.0));
}

#[test]
fn bad_input_is_refused_with_exit_code_1_and_nothing_written() {
    let sd = fmu("SpringDamper");
    let good = |extra_top: &str, gear: &str, vehicles: &str| {
        format!("step = 1e-3\nduration = 1.0\n{extra_top}\n[gear]\nfmu = \"{gear}\"\n{vehicles}")
    };
    let two = "[[vehicles]]\nname = \"a\"\nmass = 1e4\n[[vehicles]]\nname = \"b\"\nmass = 1e4\n";
    let cases: Vec<(String, &str)> = vec![
        (good("", "/nonexistent/x.fmu", two), "x.fmu"),
        (good("", &format!("{}/Cargo.toml", env!("CARGO_MANIFEST_DIR")), two), "not an FMU"),
        (good("", &sd, two).replace("[gear]\n", "[gear]\nset = { nonexistent = 1.0 }\n"), "nonexistent"),
        (good("", &sd, "[[vehicles]]\nname = \"a\"\nmass = -5\n[[vehicles]]\nname = \"b\"\nmass = 1e4\n"), "mass = -5"),
        (good("", &sd, two).replace("step = 1e-3", "step = 0"), "step = 0"),
        (good("", &sd, "[[vehicles]]\nname = \"a\"\nmass = 1e4\n"), "2 or more"),
        (good("durration = 3", &sd, two), "durration"),
        (good("[traction]\npoints = [[0.0, 1e5]]", &sd, two), "traction share"),
        (
            // An FMU that fails during the run: its own fmi2DoStep error, named.
            good("", &fmu("DraftGear_Sh2V_RunIn"), two)
                .replace("step = 1e-3", "step = 0.2")
                .replace("[gear]\n", "[gear]\nset = { h_max = 1e-7 }\n"),
            "coupling 1 (a - b) at t = 0 s",
        ),
    ];
    for (i, (toml, says)) in cases.iter().enumerate() {
        let dir = scratch(&format!("bad{i}"));
        let file = dir.join("t.toml");
        std::fs::write(&file, toml).unwrap();
        let out = dir.join("out");
        let o = railfmu(&["train", file.to_str().unwrap(), "-o", out.to_str().unwrap(), "-q"]);
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(1), "case {i}: {err}");
        assert!(err.contains(says), "case {i}: expected `{says}` in: {err}");
        assert!(!out.exists(), "case {i}: something was written");
    }
}

/// An example train file with its FMU path made absolute, shortened to `duration`.
fn example(file: &str, duration: Option<&str>) -> String {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples/trains").join(file);
    let text = std::fs::read_to_string(path).unwrap();
    text.lines()
        .map(|l| match (l.strip_prefix("fmu = \"../../target/fmu/"), duration) {
            (Some(rest), _) => format!("fmu = \"{}\"", fmu(rest.trim_end_matches(".fmu\""))),
            (None, Some(d)) if l.starts_with("duration = ") => format!("duration = {d}"),
            _ => l.to_string(),
        })
        .collect::<Vec<_>>()
        .join("\n")
}

/// Issue 30's traction start: a locomotive pulling 20 cars of 85 t with 400 kN through
/// gas gears in yokes (they carried no force in draft, and the train came apart at
/// 10.7 s). The chapter-9 gear's train runs its whole example (pull, shut-off, brake
/// wave); the full GA-500's through the traction start. Each coupling's travel stays
/// within its two gears' strokes and their liquid's compression, the couplings carry
/// the pull (coupling 1 about F*M_behind/M), and the energy balances as the other
/// trains' do: within 1e-5 (measured 3.0e-8 and −1.6e-6), the master's scheme term aside
/// to rounding. (Before the approximated gear's liquid took its pretension, its force
/// jumped by 2·S₀ at q = 0 and the couplings at rest chattered across it at ±S₀: the
/// balance was −1.5e-5.)
#[test]
fn gas_gear_trains_pull_and_brake_together() {
    let trains =
        [("traction_braking_approx_ga500.toml", None, 2.0 * 0.115), ("traction_braking_ga500.toml", Some("12.0"), 2.0 * (0.02 + 0.10))];
    for (file, duration, strokes) in trains {
        let (v, _) = run_train(file.trim_end_matches(".toml"), &example(file, duration));
        let (ext, clo) = (figure(&v, "max_extension"), figure(&v, "max_closing"));
        let (tension, comp) = (figure(&v, "max_tension"), figure(&v, "max_compression"));
        let (balance, beyond) = (figure(&v, "energy_balance"), figure(&v, "energy_balance_beyond_scheme"));
        eprintln!(
            "{file}: tension {:.1} kN, compression {:.1} kN, travel +{:.1} / -{:.1} mm, balance {balance:.1e} ({beyond:.1e} beyond the scheme)",
            tension * 1e-3,
            comp * 1e-3,
            ext * 1e3,
            clo * 1e3
        );
        // Coupling 1 carries the pull on 20 cars: 400 kN * 1700 t / 1838 t = 370 kN, and
        // more while the train's stretch overshoots.
        assert!(tension > 0.9 * 400e3 * 1700.0 / 1838.0, "{file}: largest tension {tension} N");
        let liquid = 2.0 * tension.max(comp) / 320e6;
        assert!(ext > 0.01 && ext <= strokes + liquid, "{file}: a coupling extended {ext} m (strokes {strokes} m)");
        assert!(clo <= strokes + liquid, "{file}: a coupling closed {clo} m");
        assert!(balance.abs() <= 1e-5, "{file}: energy balance {balance}");
        assert!(beyond.abs() <= 1e-11, "{file}: balance beyond the scheme {beyond}");
    }
}

/// Chapter 9's train start through `railfmu train` (a file with `[rod_start]`): the
/// example's 40 cars with (9.43)'s p₂ for a front 3 cars wide. Measured: the front 3.70
/// cars wide against (9.42)'s 3.0 (the continuum limit: a chain of cars adds about 0.7 of
/// a car at n_f = 3, tests/train_rod.rs), running at 5.656 cars/s against 5.640 by (9.33),
/// the largest force F₁ + 1.11·F₀. A gear without (9.9)'s parameters gets (9.42) as not
/// applicable, with the reason.
#[test]
fn the_rod_start_reports_the_front_width_and_speed() {
    let (v, out) = run_train("rod_start", &example("rod_start_ga500.toml", None));
    let (width, formula) = (figure(&v, "front_width"), figure(&v, "front_width_9_42"));
    let (speed, speed_933) = (figure(&v, "front_speed"), figure(&v, "front_speed_9_33"));
    eprintln!("front {width:.3} cars ((9.42) {formula:.3}), speed {speed:.3} cars/s ((9.33) {speed_933:.3})");
    assert!((formula / 3.0 - 1.0).abs() < 1e-3, "{formula}");
    assert!(width > formula && width < 1.3 * formula, "{width}");
    assert!((speed / speed_933 - 1.0).abs() < 0.01, "{speed} vs {speed_933}");
    assert!(figure(&v, "max_force_excess") < 1.12);
    assert!(out.join("largest_forces.csv").exists() && out.join("report.md").exists());
    let toml = format!(
        "step = 1e-3\nduration = 1.0\n[gear]\nfmu = \"{}\"\nset = {{ k = 2e7, c = 2e5 }}\n[rod_start]\ncars = 10\ncar_mass = 85e3\nf1 = 1e5\nf0 = 1e5\nrise = 0.2\n",
        fmu("SpringDamper")
    );
    let (v, _) = run_train("rod_spring", &toml);
    let f = &v["figures"]["front_width_9_42"];
    assert!(f["value"].is_null() && f["reason"].as_str().unwrap().contains("(9.9)"), "{f}");
    // R-2P gears driven to their closure (F1 + F0 = 1.3 MN at the stroke): the "front"
    // between the 5 % and 95 % levels is 0.005 cars, no width a chain resolves, so it is
    // not determined, with the reason.
    let toml = format!(
        "step = 2e-4\nduration = 5.0\nrecord = 0.005\n[gear]\nfmu = \"{}\"\n[rod_start]\ncars = 40\ncar_mass = 85e3\nf1 = 0.5e6\nf0 = 0.8e6\nrise = 1.0\n",
        fmu("DraftGear_R2P_Static")
    );
    let (v, _) = run_train("rod_r2p", &toml);
    let f = &v["figures"]["front_width"];
    assert!(f["value"].is_null() && f["reason"].as_str().unwrap().contains("narrower than one car"), "{f}");
}
