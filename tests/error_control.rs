//! The error-controlled sub-steps of the gas and hydraulic members (GA-500, the variable
//! gas mass gear, HydraulicMember): a collision stepped by the error control, one call per
//! 1 ms host step, against the fixed 10 µs grid of the old stepping (tolerance 0), and
//! the cost in sub-steps, which follows what happens rather than simulated time.

use railfmu::models::gas_mass_gear::{fmu as vgm, Gear};
use railfmu::models::hydraulic::chambers::Member;
use railfmu::models::hydraulic::fmu::member as hm;
use railfmu::models::hydro_gas;

/// One gear's model as the collision drives it: compression in, compressive force out.
trait Gearing {
    fn go(&mut self, u: f64, dt: f64);
    fn force(&self) -> f64;
    fn substeps(&self) -> u64;
}

impl Gearing for Member {
    fn go(&mut self, u: f64, dt: f64) {
        self.move_to(-u, dt);
        assert!(self.failure.is_none(), "{:?}", self.failure);
    }
    fn force(&self) -> f64 {
        -Member::force(self)
    }
    fn substeps(&self) -> u64 {
        self.substeps
    }
}

impl Gearing for Gear {
    fn go(&mut self, u: f64, dt: f64) {
        self.move_to(u, dt);
        assert!(self.failure.is_none(), "{:?}", self.failure);
    }
    fn force(&self) -> f64 {
        self.s
    }
    fn substeps(&self) -> u64 {
        self.substeps
    }
}

struct Collision {
    peak: f64,
    /// Relative speed of the cars when they part (or at the end).
    rebound: f64,
    substeps: u64,
}

/// Car 2 (85 t) at `v0` into the standing car 1 (85 t) through the coupling of two equal
/// gears in series (each takes half the compression), velocity Verlet at 1 ms for 0.6 s;
/// the gear moved in calls of `call` seconds along the host's straight line.
fn collide(g: &mut impl Gearing, v0: f64, call: f64) -> Collision {
    let (m, h) = (85e3, 1e-3);
    let (mut x, mut v, mut f, mut peak) = (0.0f64, v0, 0.0f64, 0.0f64);
    for _ in 0..600 {
        // x: compression of the coupling, v its rate; the force decelerates both cars.
        v -= 0.5 * h * f * 2.0 / m;
        let x0 = x;
        x += h * v;
        let n = (h / call).round() as usize;
        for j in 1..=n {
            g.go(0.5 * (x0 + (x - x0) * j as f64 / n as f64), h / n as f64);
        }
        f = g.force();
        v -= 0.5 * h * f * 2.0 / m;
        peak = peak.max(f);
    }
    Collision { peak, rebound: -v, substeps: g.substeps() }
}

fn ga500(tolerance: f64) -> Member {
    let mut values = hydro_gas::META.start_values();
    values[hydro_gas::META.vr("tolerance").unwrap() as usize] = tolerance;
    hydro_gas::member(&values).unwrap()
}

fn variable_gas_mass(tolerance: f64) -> Gear {
    let mut values = vgm::META.start_values();
    values[vgm::META.vr("tolerance").unwrap() as usize] = tolerance;
    Gear::new(vgm::params(&values).unwrap()).unwrap()
}

fn member(tolerance: f64) -> Member {
    let mut values = hm::META.start_values();
    values[hm::TOLERANCE] = tolerance;
    Member::new(hm::read(&values).unwrap(), 293.15)
}

/// Runs the controlled and the fixed-grid collision and checks the measured distances.
fn against_the_grid(name: &str, controlled: &mut impl Gearing, grid: &mut impl Gearing, v0: f64, peak_tol: f64, rebound_tol: f64) {
    let c = collide(controlled, v0, 1e-3);
    let g = collide(grid, v0, 1e-5);
    let (dp, dr) = (c.peak / g.peak - 1.0, c.rebound / g.rebound - 1.0);
    println!(
        "{name}: peak {:.2} / {:.2} kN ({:+.3} %), rebound {:.5} / {:.5} m/s ({:+.3} %), sub-steps {} / {}",
        c.peak * 1e-3,
        g.peak * 1e-3,
        100.0 * dp,
        c.rebound,
        g.rebound,
        100.0 * dr,
        c.substeps,
        g.substeps
    );
    assert!(dp.abs() < peak_tol, "{name}: peak {dp:.2e}");
    assert!(dr.abs() < rebound_tol, "{name}: rebound {dr:.2e}");
    // The grid takes 60 000 sub-steps; the error control a small share of them.
    assert!(c.substeps * 20 < g.substeps, "{name}: {} sub-steps against {}", c.substeps, g.substeps);
}

#[test]
fn a_collision_by_the_error_control_matches_the_fine_grid() {
    // Measured: GA-500 +0.038 % peak, −0.003 % rebound (BDF2); HydraulicMember +0.011 %,
    // +0.004 %; VGM (backward Euler) −0.14 %, −0.04 %.
    against_the_grid("GA-500", &mut ga500(1e-6), &mut ga500(0.0), 2.0, 6e-4, 1e-4);
    against_the_grid("VGM", &mut variable_gas_mass(3e-7), &mut variable_gas_mass(0.0), 2.0, 2.5e-3, 1e-3);
    against_the_grid("HydraulicMember", &mut member(1e-7), &mut member(0.0), 1.0, 2.5e-4, 1e-4);
}

#[test]
fn at_rest_one_sub_step_spans_each_call() {
    // A second of 1 ms calls at rest: one sub-step each, however long the call.
    let mut g = ga500(1e-6);
    let mut v = variable_gas_mass(3e-7);
    let mut m = member(1e-7);
    for _ in 0..1000 {
        g.go(0.0, 1e-3);
        v.go(0.0, 1e-3);
        m.go(0.0, 1e-3);
    }
    assert_eq!((g.substeps, v.substeps, m.substeps), (1000, 1000, 1000));
    // One call of a whole minute: the sub-step grows from the last call's 1 ms, 2-fold
    // per sub-step for the member (BDF2's zero-stability), 1 + log2(60 s / 1 ms) = 16.9
    // sub-steps, 4-fold for the variable gas mass gear, 8.9 (the FMUs' h_max splits such
    // a call before the model sees it).
    g.go(0.0, 60.0);
    v.go(0.0, 60.0);
    assert!(g.substeps - 1000 <= 17, "{} sub-steps", g.substeps - 1000);
    assert!(v.substeps - 1000 <= 9, "{} sub-steps", v.substeps - 1000);
}

#[test]
fn the_result_does_not_depend_on_how_the_calls_split_the_step() {
    // The same collision in calls of 1 ms and of 0.1 ms: the error control lands on each
    // call's end, so the results differ by its tolerance only.
    for (name, a, b) in [
        ("GA-500", collide(&mut ga500(1e-6), 2.0, 1e-3), collide(&mut ga500(1e-6), 2.0, 1e-4)),
        ("HydraulicMember", collide(&mut member(1e-7), 1.0, 1e-3), collide(&mut member(1e-7), 1.0, 1e-4)),
    ] {
        let (dp, dr) = (a.peak / b.peak - 1.0, a.rebound / b.rebound - 1.0);
        println!("{name}: calls of 1 ms against 0.1 ms: peak {:+.4} %, rebound {:+.4} %", 100.0 * dp, 100.0 * dr);
        assert!(dp.abs() < 1e-3 && dr.abs() < 1e-3, "{name}: {dp:.2e} {dr:.2e}");
    }
    let (a, b) = (collide(&mut variable_gas_mass(3e-7), 2.0, 1e-3), collide(&mut variable_gas_mass(3e-7), 2.0, 1e-4));
    let (dp, dr) = (a.peak / b.peak - 1.0, a.rebound / b.rebound - 1.0);
    println!("VGM: calls of 1 ms against 0.1 ms: peak {:+.4} %, rebound {:+.4} %", 100.0 * dp, 100.0 * dr);
    assert!(dp.abs() < 2e-3 && dr.abs() < 1e-3, "VGM: {dp:.2e} {dr:.2e}");
}

/// The damper FMUs' model through the FMU interface, along the straight lines between
/// the path's points every millisecond (the host's steps), each step in `sub` equal calls;
/// (largest |S| at the steps' ends, E_abs at the end).
fn drive_damper<M: railfmu::fmi::model::CouplingModel>(
    meta: &railfmu::fmi::meta::ModelMeta,
    tolerance: f64,
    sub: usize,
    t_end: f64,
    inputs: impl Fn(f64) -> Vec<f64>,
) -> (f64, f64) {
    let h = 1e-3;
    let mut values = meta.start_values();
    values[meta.vr("tolerance").unwrap() as usize] = tolerance;
    values[meta.vr("h_max").unwrap() as usize] = h / sub as f64;
    let mut m = M::new(&values).unwrap();
    let (s, e_abs) = (meta.vr("S").unwrap() as usize, meta.vr("E_abs").unwrap() as usize);
    let mut peak: f64 = 0.0;
    let mut last = inputs(0.0);
    for k in 1..=(t_end / h).round() as usize {
        let next = inputs(k as f64 * h);
        for j in 1..=sub {
            let f = j as f64 / sub as f64;
            let u: Vec<f64> = last.iter().zip(&next).map(|(a, b)| if j == sub { *b } else { a + (b - a) * f }).collect();
            m.substep(&u, h / sub as f64);
        }
        last = next;
        m.write_outputs(&mut values);
        peak = peak.max(values[s].abs());
    }
    (peak, values[e_abs])
}

#[test]
fn the_dampers_error_control_matches_a_fine_grid() {
    // Measured against 1 us sub-steps along the same host path, peak and E_abs (BDF2,
    // tolerance 1e-8 m): the bench drive +5.6e-5, +5.5e-5 (the old 0.1 ms grid -7.3e-5,
    // -1.5e-4); the jerky path +6.0e-5, +8.4e-5 (-1.1e-3, -2.0e-3); the inclined
    // damper's swing +6.4e-5, +4.5e-5.
    use railfmu::models::hydraulic::fmu::HydraulicDamper;
    use railfmu::models::hydraulic::fmu::{inclined, DAMPER_META, DAMPER_TOLERANCE};
    // The damper bench's drive (25 mm at 1.5 Hz) and a jerky path with reversals.
    let w = 2.0 * std::f64::consts::PI * 1.5;
    let bench = |t: f64| vec![0.025 * (w * t).sin(), 0.0];
    let jerky = |t: f64| vec![0.02 * (7.0 * t).sin() + 0.01 * (31.0 * t).sin().powi(3), 0.0];
    for (name, path) in [("bench drive", &bench as &dyn Fn(f64) -> Vec<f64>), ("jerky path", &jerky)] {
        let (p_c, e_c) = drive_damper::<HydraulicDamper>(&DAMPER_META, DAMPER_TOLERANCE, 1, 2.0, path);
        let (p_g, e_g) = drive_damper::<HydraulicDamper>(&DAMPER_META, 0.0, 1000, 2.0, path);
        let (p_o, e_o) = drive_damper::<HydraulicDamper>(&DAMPER_META, 0.0, 10, 2.0, path);
        println!(
            "HydraulicDamper, {name}: peak {:+.2e}, E_abs {:+.2e} against 1 us sub-steps (the old 0.1 ms grid: {:+.2e}, {:+.2e})",
            p_c / p_g - 1.0,
            e_c / e_g - 1.0,
            p_o / p_g - 1.0,
            e_o / e_g - 1.0
        );
        // Within 1.5e-4, and never further off than the old default grid.
        for (c, o) in [(p_c / p_g - 1.0, p_o / p_g - 1.0), (e_c / e_g - 1.0, e_o / e_g - 1.0)] {
            assert!(c.abs() < 1.5e-4 && c.abs() <= o.abs(), "{name}: {c:.2e} (the old grid {o:.2e})");
        }
    }
    // The inclined damper along a lateral and vertical swing: its axial path is curved
    // within each host step.
    let swing = |t: f64| vec![0.03 * (9.0 * t).sin(), 0.0, 0.05 * (5.0 * t).sin(), 0.0];
    let (p_c, e_c) = drive_damper::<inclined::InclinedDamper>(&inclined::META, DAMPER_TOLERANCE, 1, 2.0, swing);
    let (p_g, e_g) = drive_damper::<inclined::InclinedDamper>(&inclined::META, 0.0, 1000, 2.0, swing);
    println!("InclinedDamper: peak {:+.2e}, E_abs {:+.2e} against 1 us sub-steps", p_c / p_g - 1.0, e_c / e_g - 1.0);
    assert!((p_c / p_g - 1.0).abs() < 1.5e-4 && (e_c / e_g - 1.0).abs() < 1.5e-4);
}

#[test]
fn the_damper_takes_about_one_and_a_half_sub_steps_per_millisecond() {
    // The do_step bench's drive (0.15 m at 0.5 Hz, |sin|: a reversal every second), hosts
    // whose q jumps at every step (v the path's derivative) or not (v its secant);
    // measured 3014 and 4067 sub-steps in 2000 steps, and one per call at rest.
    use railfmu::fmi::model::CouplingModel;
    use railfmu::models::hydraulic::fmu::{HydraulicDamper, DAMPER_META};
    let values = DAMPER_META.start_values();
    for (tangent, most) in [(false, 3200), (true, 4300)] {
        let mut m = HydraulicDamper::new(&values).unwrap();
        let (w, h) = (std::f64::consts::PI, 1e-3);
        let path = |t: f64| 0.15 * (w * t).sin().abs();
        for k in 0..2000 {
            let t = k as f64 * h;
            let q = path(t);
            let v = if tangent { 0.15 * w * (w * t).cos() * (w * t).sin().signum() } else { (path(t + h) - q) / h };
            m.substep(&[q, v], 0.0);
            m.substep(&[q + v * h, v], h);
        }
        let n = m.damper().substeps;
        println!("tangent host {tangent}: {n} sub-steps in 2000 steps of 1 ms");
        assert!(n <= most, "{n} sub-steps");
        let before = m.damper().substeps;
        let q = m.damper().input();
        for _ in 0..1000 {
            m.substep(&[q, 0.0], h);
        }
        assert!(m.damper().substeps - before <= 1100, "at rest: {}", m.damper().substeps - before);
    }
}
