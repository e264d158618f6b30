//! `railfmu identify` and `railfmu bench frf` as a user runs them: a series written by
//! the drop test identified again from its CSV, the JSON output, and bad series refused
//! with exit code 1 and a message.

use std::path::{Path, PathBuf};
use std::process::Command;

fn railfmu(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_railfmu")).args(args).output().expect("the railfmu binary runs")
}

fn fmu(name: &str) -> String {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../target/fmu").join(format!("{name}.fmu")).display().to_string()
}

fn scratch(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("railfmu-identify-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn json(o: &std::process::Output) -> serde_json::Value {
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    serde_json::from_str(String::from_utf8_lossy(&o.stdout).trim()).expect("one JSON object on stdout")
}

#[test]
fn identify_reads_back_what_the_drop_test_found() {
    let dir = scratch("roundtrip");
    let bench = dir.join("bench");
    let (m, k, c) = (21e3_f64, 3.3e6_f64, 2e4_f64);
    let o = railfmu(&[
        "bench",
        "frf",
        &fmu("SpringDamper"),
        "--set",
        &format!("k={k}"),
        "--set",
        &format!("c={c}"),
        "--signal",
        "displacement",
        "-q",
        "-o",
        bench.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let results: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(bench.join("results.json")).unwrap()).unwrap();
    for f in ["afc.png", "ifc.png", "frequency_characteristics.csv", "resonances.csv", "drop_record.csv"] {
        assert!(bench.join(f).exists(), "{f} written");
    }
    let series = bench.join("drop_record.csv");
    let id = json(&railfmu(&["identify", series.to_str().unwrap(), "--column", "x", "--json", "-o", dir.join("id").to_str().unwrap()]));
    let r = &id["resonances"][0];
    // The same numbers as the bench, and the mass-spring's own within the master's bias.
    let f0 = (k / m).sqrt() / (2.0 * std::f64::consts::PI);
    let h = c / (2.0 * m);
    for (key, exact) in [("f_a", f0), ("f_im", f0), ("k_a", h), ("k_im", h)] {
        let got = r[key].as_f64().unwrap();
        assert_eq!(got, results["figures"][key]["value"].as_f64().unwrap(), "{key}");
        assert!((got / exact - 1.0).abs() < 1e-3, "{key}: {got} against {exact}");
    }
    for key in ["f_r", "h", "A"] {
        assert!(r[key].as_f64().unwrap() > 0.0, "{key}");
    }
    // With --dt instead of the time column: the same.
    let id2 = json(&railfmu(&[
        "identify",
        series.to_str().unwrap(),
        "--column",
        "x",
        "--dt",
        "0.005",
        "--json",
        "-o",
        dir.join("id2").to_str().unwrap(),
    ]));
    assert_eq!(id2["resonances"][0]["k_a"], r["k_a"]);
}

#[test]
fn identify_refuses_bad_series() {
    let dir = scratch("bad");
    let write = |name: &str, rows: &[(f64, f64)]| {
        let p = dir.join(name);
        let mut s = "time,x\n".to_string();
        for (t, x) in rows {
            s.push_str(&format!("{t},{x}\n"));
        }
        std::fs::write(&p, s).unwrap();
        p.display().to_string()
    };
    let wave = |t: f64| (-0.5 * t).exp() * (2.0 * std::f64::consts::PI * t).sin();
    let uniform: Vec<(f64, f64)> = (0..2000).map(|k| (k as f64 * 0.005, wave(k as f64 * 0.005))).collect();
    let good = write("good.csv", &uniform);
    let mut skewed = uniform.clone();
    skewed[500].0 += 0.001;
    let skewed = write("skewed.csv", &skewed);
    // A 1 Hz oscillation that dies out within 1.5 s: not two periods of it.
    let quick: Vec<(f64, f64)> = (0..300)
        .map(|k| (k as f64 * 0.005, (-3.0 * k as f64 * 0.005).exp() * (2.0 * std::f64::consts::PI * k as f64 * 0.005).sin()))
        .collect();
    let short = write("short.csv", &quick);
    // 0.6 s of the slow one: still swinging at its end.
    let cut_off = write("cut_off.csv", &uniform[..120]);
    for (args, expected) in [
        (vec![good.as_str(), "--column", "y"], "no column `y`"),
        (vec![skewed.as_str(), "--column", "x"], "not uniform"),
        (vec![short.as_str(), "--column", "x"], "too short for its resonance"),
        (vec![cut_off.as_str(), "--column", "x"], "has not died out"),
        (vec![good.as_str(), "--column", "x", "--dt=-1"], "--dt -1"),
        (vec![good.as_str(), "--column", "x", "--cut", "2"], "cut = 2"),
        (vec!["/nonexistent.csv", "--column", "x"], "/nonexistent.csv"),
    ] {
        let out = dir.join("out");
        let mut a = vec!["identify"];
        a.extend(args);
        a.extend(["-o", out.to_str().unwrap()]);
        let o = railfmu(&a);
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(1), "{a:?}: {err}");
        assert!(err.contains(expected), "{a:?}: {err}");
        assert!(!out.exists(), "{a:?}: nothing written");
    }
    // The good one passes and finds the 1 Hz resonance.
    let o = railfmu(&["identify", &good, "--column", "x", "--json", "-o", dir.join("ok").to_str().unwrap()]);
    let f = json(&o)["resonances"][0]["f_a"].as_f64().unwrap();
    assert!((f - 1.0).abs() < 0.01, "{f}");
}

#[test]
fn results_folders_are_written_whole_and_never_over_foreign_files() {
    let dir = scratch("folders");
    let series = dir.join("s.csv");
    let mut s = "time,x\n".to_string();
    for k in 0..2000 {
        let t = k as f64 * 0.005;
        s.push_str(&format!("{t},{}\n", (-0.5 * t).exp() * (2.0 * std::f64::consts::PI * t).sin()));
    }
    std::fs::write(&series, s).unwrap();
    let run = |out: &Path| railfmu(&["identify", series.to_str().unwrap(), "--column", "x", "-o", out.to_str().unwrap()]);
    // A reused results folder: the old run's stray files go.
    let out = dir.join("out");
    assert!(run(&out).status.success());
    std::fs::write(out.join("stale.csv"), "old").unwrap();
    assert!(run(&out).status.success());
    assert!(!out.join("stale.csv").exists() && out.join("results.json").exists());
    assert!(!dir.join("out.partial").exists());
    // A file, or a folder of other things, is refused before anything runs.
    let file = dir.join("a_file");
    std::fs::write(&file, "keep").unwrap();
    let foreign = dir.join("mine");
    std::fs::create_dir_all(&foreign).unwrap();
    std::fs::write(foreign.join("notes.txt"), "keep").unwrap();
    for (target, expected) in [(&file, "is a file"), (&foreign, "holds other files")] {
        let o = run(target);
        assert_eq!(o.status.code(), Some(1));
        assert!(String::from_utf8_lossy(&o.stderr).contains(expected), "{}", String::from_utf8_lossy(&o.stderr));
    }
    assert_eq!(std::fs::read_to_string(&file).unwrap(), "keep");
    assert_eq!(std::fs::read_to_string(foreign.join("notes.txt")).unwrap(), "keep");
}
