//! `railfmu estimate collision` as a user runs it: the preset mode, JSON in SI units,
//! and bad input refused with a message and exit code 1.

use std::process::Command;

fn railfmu(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_railfmu")).args(args).output().expect("the railfmu binary runs")
}

#[test]
fn preset_estimate_in_json() {
    let out = railfmu(&["estimate", "collision", "--preset", "GA-500", "--mass", "85e3", "--speed", "4.5", "--json"]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    // Table 9.3's last row (16.2 km/h): 2.47 MN estimated; (9.12) with e^-gamma gives 2.433.
    let s_m = v["S_m"].as_f64().unwrap();
    assert!((s_m / 2.4327e6 - 1.0).abs() < 1e-3, "{s_m}");
    assert_eq!(v["branch"], "(9.12)");
    assert!((v["p_2_optimal"].as_f64().unwrap() - 3.4).abs() < 1e-9);
    for key in ["q_m", "q_s", "q_star", "m", "v10"] {
        assert!(v[key].is_number(), "{key}");
    }
}

#[test]
fn bad_input_is_refused_with_exit_code_1() {
    for (args, says) in [
        (vec!["--preset", "GA-9", "--mass", "85e3", "--speed", "2"], "unknown preset"),
        (vec!["--preset", "GA-500", "--mass", "-1", "--speed", "2"], "--mass"),
        (vec!["--preset", "GA-500", "--mass", "85e3", "--speed", "0"], "--speed"),
        (vec!["--preset", "GA-500", "--speed", "2"], "--mass"),
        (vec!["Cargo.toml", "--mass", "85e3", "--speed", "2"], "Cargo.toml"),
        (vec!["--preset", "GA-500", "--mass", "85e3", "--speed", "2", "--phi", "1,x"], "--phi"),
        (vec!["--preset", "GA-500", "--mass", "85e3", "--speed", "2", "--phi", "-1"], "--phi"),
        (vec!["--preset", "GA-500", "--mass", "85e3", "--speed", "2", "--phi", "0,0"], "--phi"),
    ] {
        let mut all = vec!["estimate", "collision"];
        all.extend(args.iter());
        let out = railfmu(&all);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(1), "{all:?}: {err}");
        assert!(err.contains(says), "{all:?}: {err}");
    }
}

/// (9.5)'s rebound in the closed-form mode, and `--phi` with (9.9)'s own φ = p₂v²
/// giving the closed forms' numbers through (9.3)-(9.7).
#[test]
fn rebound_and_the_general_dissipation() {
    let json = |extra: &[&str]| -> serde_json::Value {
        let mut args = vec!["estimate", "collision", "--preset", "GA-500", "--mass", "85e3", "--speed", "2", "--json"];
        args.extend(extra);
        let out = railfmu(&args);
        assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
        serde_json::from_slice(&out.stdout).unwrap()
    };
    let closed = json(&[]);
    let general = json(&["--phi", "0,3.7"]);
    for key in ["q_m", "S_m", "v1", "eta", "rebound_speed"] {
        let (a, b) = (closed[key].as_f64().unwrap(), general[key].as_f64().unwrap());
        assert!((a / b - 1.0).abs() < 1e-6, "{key}: {a} vs {b}");
    }
    let (v1, eta) = (closed["rebound_speed"].as_f64().unwrap(), closed["eta"].as_f64().unwrap());
    assert!((eta - (1.0 - (v1 / 2.0).powi(2))).abs() < 1e-12 && v1 > 0.0 && v1 < 2.0);
}

/// `estimate train`: (9.43)'s p₂ for trains against the shunting optimum (9.17): their
/// ratio 4·n_f²/π², 1 at n_f = π/2 ("n_f ≈ 1.6", line 2488), 3.65 at 3 cars; the GA-500's
/// own p₂ = 3.7 makes a front 1.64 cars wide.
#[test]
fn train_p2_against_the_shunting_optimum() {
    let out = railfmu(&["estimate", "train", "--preset", "GA-500", "--mass", "85e3", "--json"]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let f = |k: &str| v[k].as_f64().unwrap();
    assert!((f("p_2_shunting") - 3.4).abs() < 1e-9);
    assert!((f("ratio") - 36.0 / std::f64::consts::PI.powi(2)).abs() < 1e-9, "{}", f("ratio"));
    assert!((f("shunting_front_cars") - std::f64::consts::FRAC_PI_2).abs() < 1e-9);
    assert!((f("front_cars") - std::f64::consts::PI * (0.1e6f64 * 3.7 / (2.0 * 85e3 * 8.0)).sqrt()).abs() < 1e-12);
    let bad = railfmu(&["estimate", "train", "--preset", "GA-500", "--mass", "85e3", "--front-cars", "0"]);
    assert_eq!(bad.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&bad.stderr).contains("--front-cars"));
}
