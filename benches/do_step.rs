//! Cost of one `fmi2DoStep` through the C ABI of the packaged binaries, in a native
//! loop, for one FMU of every binary of the catalogue (every family), as ratios to the
//! trivial SpringDamper FMU, with two hosts: one whose v is the path's derivative at the
//! point (its q jumps at every step by ½·a·h²) and one whose v is the secant to the next
//! point (no jumps, as the coupling interface asks).
//! Run: `cargo bench --bench do_step` (after packaging); `cargo bench --bench do_step --
//! Friction Wedge` runs only the FMUs whose identifier contains one of the words;
//! `every-preset` among the words takes every FMU of the catalogue, not one per binary.

#[path = "../tests/common/mod.rs"]
mod common;

use std::time::Instant;

use railfmu::fmi::meta::ModelMeta;
use railfmu::import::Slave;
use railfmu::models::{catalogue, one_per_binary, spring_damper};

/// How the host feeds the inputs.
#[derive(Clone, Copy, PartialEq)]
enum Host {
    /// None: doStep alone.
    Bare,
    /// q on the path and v its derivative there: q is ½·a·h² off the last q + v·h, a
    /// jump at every step.
    Tangent,
    /// q on the path and v the secant to the next point: no jumps, as the interface asks.
    Secant,
}

/// Median over 5 runs of the time per step [ns] of `n` doSteps of length `h` while
/// q follows a cycle of ±0.15 m at 0.5 Hz (the gear slides, sticks and unloads); `n` is
/// cut so that a run takes about 0.3 s (the gas gears cost far more per step than the
/// trivial FMU; their runs still span a few load cycles at 1 ms).
fn per_step(meta: &ModelMeta, h: f64, n: usize, host: Host, reals: &[(u32, f64)]) -> f64 {
    let probe = run(meta, h, 200.min(n), host, 1, reals);
    let n = ((0.3e9 / probe) as usize).clamp(200.min(n), n);
    run(meta, h, n, host, 5, reals)
}

fn run(meta: &ModelMeta, h: f64, n: usize, host: Host, repeats: usize, reals: &[(u32, f64)]) -> f64 {
    let with_io = host != Host::Bare;
    let lib = common::load(meta);
    let pairs = common::suite::input_pairs(meta);
    // Towards compression on every input (negative q; a suspension's Δ positive).
    let signs: Vec<f64> = pairs.iter().map(|&(q, _)| common::suite::compression_sign(meta, q)).collect();
    let force = meta.vr("S").expect("every FMU has S");
    let mut runs = vec![];
    for r in 0..repeats {
        let mut s = Slave::ready(&lib, &format!("bench-{}-{r}", meta.model_identifier), reals, &[]).unwrap();
        let w = std::f64::consts::PI;
        let t0 = Instant::now();
        let mut t = 0.0;
        for _ in 0..n {
            if with_io {
                let path = |t: f64| 0.15 * (w * t).sin().abs();
                let q = path(t);
                let v = if host == Host::Secant { (path(t + h) - q) / h } else { 0.15 * w * (w * t).cos() * (w * t).sin().signum() };
                for (&(vq, vv), sign) in pairs.iter().zip(&signs) {
                    s.set_real(&[vq, vv], &[sign * q, sign * v]).unwrap();
                }
            }
            s.do_step(t, h).unwrap();
            if with_io {
                std::hint::black_box(s.get_real(&[force]).unwrap());
            }
            t += h;
        }
        runs.push(t0.elapsed().as_nanos() as f64 / n as f64);
    }
    runs.sort_by(|a, b| a.partial_cmp(b).unwrap());
    runs[runs.len() / 2]
}

fn main() {
    // cargo passes `--bench` to a harness-less bench; the other words filter the FMUs.
    let mut only: Vec<String> = std::env::args().skip(1).filter(|a| !a.starts_with("--")).collect();
    let every_preset = only.iter().any(|w| w == "every-preset");
    only.retain(|w| w != "every-preset");
    let wanted = |id: &str| only.is_empty() || only.iter().any(|w| id.contains(w.as_str()));
    println!(
        "{:<34} {:>8} {:>11} {:>18} {:>12} {:>18} {:>14}",
        "FMU", "h", "doStep ns", "set+doStep+get ns", "ratio (I/O)", "secant host ns", "ratio (secant)"
    );
    for h in [1e-5, 1e-3] {
        let n = if h < 1e-4 { 200_000 } else { 20_000 };
        let trivial = per_step(&spring_damper::META, h, n, Host::Tangent, &[]);
        let trivial_secant = per_step(&spring_damper::META, h, n, Host::Secant, &[]);
        let row = |name: &str, reals: &[(u32, f64)], meta: &ModelMeta| {
            let bare = per_step(meta, h, n, Host::Bare, reals);
            let io = per_step(meta, h, n, Host::Tangent, reals);
            let secant = per_step(meta, h, n, Host::Secant, reals);
            println!(
                "{:<34} {:>8} {:>11.1} {:>18.1} {:>12.1} {:>18.1} {:>14.1}",
                name,
                h,
                bare,
                io,
                io / trivial,
                secant,
                secant / trivial_secant
            );
        };
        let fmus = if every_preset { catalogue() } else { one_per_binary() };
        for meta in fmus.into_iter().map(|e| e.meta).filter(|m| wanted(m.model_identifier)) {
            row(meta.model_identifier, &[], meta);
            // The friction couplings step exactly by default (h_max = 0); their old grid
            // of 10 us sub-steps, for the comparison.
            let exact_by_default = meta.variables.iter().any(|v| v.name == "h_max" && v.start == 0.0);
            if let (true, Some(vr)) = (exact_by_default, meta.vr("h_max")) {
                row(&format!("{} (grid)", meta.model_identifier), &[(vr, 1e-5)], meta);
            }
        }
    }
}
