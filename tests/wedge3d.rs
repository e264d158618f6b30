//! The spatial spring set with friction wedges (monograph 3.2, `WedgeSpringSet3D`): the
//! plane behaviour when only Δ moves, the chapter's point in numbers (one friction
//! vector against two independent mechanisms; both motions stop together), stick
//! without chatter at 1 ms, independence of the host step, the energy.

use railfmu::fmi::CouplingModel;
use railfmu::models::wedge::spatial::{Friction, Motion, Spatial, SpatialParams};
use railfmu::models::wedge::spatial_fmu::{self, WedgeSpringSet3D, META};

fn defaults() -> Vec<f64> {
    META.start_values()
}

fn params(friction: Friction) -> SpatialParams {
    SpatialParams { friction, ..spatial_fmu::params(&defaults()).unwrap() }
}

/// The FMU's default sub-step.
const H_MAX: f64 = 5e-4;

/// The static compression of the defaults (206 kN on c(1 + μ) and c_0 in series).
const STATIC: f64 = 0.0502;

/// Runs a set from its static position along (Δ(t), δ(t)) at step h for `t_end`,
/// chords through the points as a host would; calls `each` after every step.
fn run(p: SpatialParams, h: f64, t_end: f64, path: impl Fn(f64) -> (f64, f64), mut each: impl FnMut(f64, &Spatial)) -> Spatial {
    let (d0, y0) = path(0.0);
    let mut s = Spatial::new(p, d0, y0);
    let n = (t_end / h).round() as usize;
    for k in 1..=n {
        // As the FMI layer does: a look at the inputs in no time (here unchanged), then
        // the step, which the model cuts itself.
        let (a, b) = (path((k - 1) as f64 * h), path(k as f64 * h));
        s.move_to(a.0, a.1, 0.0);
        s.advance(b.0, b.1, h, H_MAX);
        each(k as f64 * h, &s);
    }
    s
}

/// Vertical ±8 mm at 2.3 Hz with a lateral ±6 mm at 1.1 Hz, about the static position.
fn combined(t: f64) -> (f64, f64) {
    let w = 2.0 * std::f64::consts::PI;
    (STATIC + 0.008 * (w * 2.3 * t).sin(), 0.006 * (w * 1.1 * t).sin())
}

#[test]
fn driven_vertically_alone_it_is_the_plane_set() {
    // c(1 ± μ) in series with c_0: the plane model's c_load, c_unload with c_kT.
    let p = SpatialParams { beta_z: 0.0, beta_y: 0.0, ..params(Friction::Coupled) };
    let series = |a: f64, b: f64| a * b / (a + b);
    let mut s = Spatial::new(p, 0.0, 0.0);
    s.move_to(0.04, 0.0, 1.0);
    assert!((s.force().x / (series(4.4e6, 6e7) * 0.04) - 1.0).abs() < 1e-9, "loading {}", s.force().x);
    assert_eq!(s.force().y, 0.0);
    // Back 0.3 mm (18 kN on c_0) into the dead zone of 2μc·Δ_s = 30 kN: stuck.
    s.move_to(0.0397, 0.0, 1.0);
    assert_eq!(s.motion(), Motion::Stuck);
    s.move_to(0.02, 0.0, 1.0);
    let z = s.force().x;
    s.move_to(0.01, 0.0, 1.0);
    let slope = (z - s.force().x) / 0.01;
    assert!((slope / series(3.6e6, 6e7) - 1.0).abs() < 1e-9, "unloading slope {slope}");
    s.move_to(-0.001, 0.0, 1.0);
    assert_eq!((s.force().x, s.motion()), (0.0, Motion::Lifted));
    // Solid beyond Δ_M: the structure alone.
    s.move_to(0.12, 0.0, 1.0);
    let z = s.force().x;
    s.move_to(0.125, 0.0, 1.0);
    assert!(((s.force().x - z) / 0.005 / 6e7 - 1.0).abs() < 1e-9);
    assert_eq!(s.set_deflection().x, 0.08);
}

#[test]
fn one_friction_vector_is_not_two_independent_mechanisms() {
    // Under combined motion the coupled wedge shares one limit between the directions:
    // it dissipates less in each than two independent mechanisms of the same limit, and
    // its two motions stop and start together; the independent ones do not.
    let mut heat = vec![];
    for friction in [Friction::Coupled, Friction::Independent] {
        let mut last: Option<(f64, f64)> = None;
        let (mut together, mut apart, mut stuck_steps) = (0, 0, 0);
        let s = run(params(friction), 1e-3, 4.0, combined, |_, s| {
            let now = (s.set_deflection().x, s.set_deflection().y);
            if let Some((x, y)) = last {
                let (mx, my) = (now.0 != x, now.1 != y);
                if mx == my {
                    together += 1;
                } else {
                    apart += 1;
                }
                if !mx && !my {
                    stuck_steps += 1;
                }
            }
            last = Some(now);
        });
        println!(
            "{friction:?}: friction heat {:.1} J, absorbed {:.1} J; steps with both directions moving or both held {together}, one alone {apart}, both held {stuck_steps}",
            s.friction_heat(),
            s.dissipated()
        );
        if friction == Friction::Coupled {
            assert_eq!(apart, 0, "the coupled wedge moved in one direction alone");
            assert!(stuck_steps > 100, "the wedge never stuck");
        } else {
            assert!(apart > 100, "independent mechanisms stop apart");
        }
        heat.push(s.friction_heat());
    }
    assert!(heat[0] < 0.9 * heat[1], "coupled {} J against independent {} J", heat[0], heat[1]);
}

#[test]
fn stuck_at_a_1_ms_step_is_stuck() {
    // Inside the friction circle: a small combined oscillation about a point backed off
    // from the loading branch. Not one slip, step after step.
    let p = params(Friction::Coupled);
    let mut s = Spatial::new(p, STATIC, 0.0);
    s.move_to(STATIC - 0.0003, 0.0, 1.0);
    let held = s.set_deflection();
    let w = 2.0 * std::f64::consts::PI;
    for k in 1..=3000 {
        let t = k as f64 * 1e-3;
        s.move_to(STATIC - 0.0003 + 1e-4 * (w * 2.0 * t).sin(), 2e-4 * (w * 0.7 * t).sin(), 1e-3);
        assert_eq!(s.motion(), Motion::Stuck, "slipped at t = {t}");
        assert_eq!(s.set_deflection(), held);
    }
}

#[test]
fn the_host_step_does_not_change_the_result() {
    let measure = |h: f64| {
        let (mut z, mut y) = (0.0f64, 0.0f64);
        let s = run(params(Friction::Coupled), h, 2.0, combined, |_, s| {
            z = z.max(s.force().x);
            y = y.max(s.force().y.abs());
        });
        [z, y, s.dissipated()]
    };
    let (coarse, fine) = (measure(1e-3), measure(1e-5));
    for (i, (a, b)) in coarse.iter().zip(&fine).enumerate() {
        println!("quantity {i}: 1 ms {a:.6e}, 10 us {b:.6e} ({:+.1e})", a / b - 1.0);
        assert!((a / b - 1.0).abs() < 5e-3, "quantity {i}: {a} against {b}");
    }
}

#[test]
fn work_is_stored_plus_absorbed_and_close_to_the_integral_of_the_forces() {
    let mut integral = 0.0;
    let s0 = Spatial::new(params(Friction::Coupled), STATIC, 0.0);
    let mut last = Some((combined(0.0), (s0.force().x, s0.force().y)));
    let s = run(params(Friction::Coupled), 1e-3, 3.0, combined, |t, s| {
        let (u, f) = (combined(t), (s.force().x, s.force().y));
        if let Some((u0, f0)) = last {
            integral += 0.5 * (f0.0 + f.0) * (u.0 - u0.0) + 0.5 * (f0.1 + f.1) * (u.1 - u0.1);
        }
        last = Some((u, f));
    });
    let w = s.work() - s0.work();
    assert!((s.work() - s.dissipated() - s.stored()).abs() < 1e-9 * s.work());
    println!("W {w:.3} J against the trapezoid of Z dDelta + Y ddelta {integral:.3} J");
    assert!((w / integral - 1.0).abs() < 1e-3, "{w} against {integral}");
}

#[test]
fn at_the_limits_and_through_lift_off_the_work_is_the_integral_of_the_forces() {
    // Vertically past Δ_M (springs solid) and down to lift-off, laterally past δ_M: the
    // stops' reactions do no work and book no heat, what a lift-off releases is absorbed.
    let w = 2.0 * std::f64::consts::PI;
    let path = |t: f64| (0.045 + 0.06 * (w * 1.3 * t).sin(), 0.04 * (w * 0.7 * t).sin());
    for friction in [Friction::Coupled, Friction::Independent, Friction::Vertical] {
        let p = params(friction);
        let s0 = Spatial::new(p, path(0.0).0, path(0.0).1);
        let mut integral = 0.0;
        let mut last = (path(0.0), (s0.force().x, s0.force().y));
        let (mut solid, mut stopped, mut lifted) = (0, 0, 0);
        let s = run(p, 1e-3, 3.0, path, |t, s| {
            let (u, f) = (path(t), (s.force().x, s.force().y));
            integral += 0.5 * (last.1 .0 + f.0) * (u.0 - last.0 .0) + 0.5 * (last.1 .1 + f.1) * (u.1 - last.0 .1);
            last = (u, f);
            solid += (s.set_deflection().x == 0.08) as usize;
            stopped += (s.set_deflection().y.abs() == 0.03) as usize;
            lifted += (s.motion() == Motion::Lifted) as usize;
        });
        let work = s.work() - s0.work();
        println!(
            "{friction:?}: W {work:.1} J, trapezoid {integral:.1} J, heat {:.1} J; steps solid {solid}, at the lateral stop {stopped}, lifted {lifted}",
            s.friction_heat()
        );
        assert!(solid > 50 && lifted > 50, "the path reaches the limits");
        if friction != Friction::Vertical {
            assert!(stopped > 50, "the lateral stop is reached");
        }
        assert!((work / integral - 1.0).abs() < 2e-3, "{friction:?}: W {work} against {integral}");
        assert!((s.work() - s.dissipated() - s.stored()).abs() < 1e-9 * s.work());
    }
}

#[test]
fn fmu_state_round_trips_bit_for_bit() {
    let v = defaults();
    let mut a = WedgeSpringSet3D::new(&v).unwrap();
    let mut out_a = v.clone();
    let step = |m: &mut WedgeSpringSet3D, k: usize, out: &mut Vec<f64>| {
        let (d, y) = combined(k as f64 * 1e-3);
        for j in 1..=10 {
            let f = j as f64 / 10.0;
            let (d0, y0) = combined((k - 1) as f64 * 1e-3);
            m.substep(&[d0 + (d - d0) * f, 0.0, y0 + (y - y0) * f, 0.0], 1e-4);
        }
        m.write_outputs(out);
    };
    for k in 1..=500 {
        step(&mut a, k, &mut out_a);
    }
    let state = a.save_state();
    let mut b = WedgeSpringSet3D::new(&v).unwrap();
    b.load_state(&state).unwrap();
    let mut out_b = v.clone();
    for k in 501..=1000 {
        step(&mut a, k, &mut out_a);
        step(&mut b, k, &mut out_b);
        assert_eq!(out_a.iter().map(|x| x.to_bits()).collect::<Vec<_>>(), out_b.iter().map(|x| x.to_bits()).collect::<Vec<_>>());
    }
    assert!(b.load_state(&state[..5]).is_err());
}

#[test]
fn a_set_without_friction_is_refused() {
    let mut v = defaults();
    let i = META.vr("mu").unwrap() as usize;
    v[i] = 0.0;
    let e = WedgeSpringSet3D::new(&v).err().unwrap();
    assert!(e.starts_with("mu = 0"), "{e}");
}

#[test]
fn inside_the_dead_zone_a_step_of_any_length_is_one_exact_step() {
    // Straight pieces on a 10 ms grid inside the friction circle: a host at 10 ms, 1 ms
    // or 0.1 ms sees the same exact response at the common instants, and the stuck set
    // never moves. With slides in between, the slides' backward-Euler sub-steps (0.5 ms,
    // or the host's step where that is shorter) leave differences of their order: 5e-3
    // of the peak at an instant.
    let p = params(Friction::Coupled);
    let w = 2.0 * std::f64::consts::PI;
    // Linear between knots on a 10 ms grid.
    let pieces = |knot: &dyn Fn(f64) -> (f64, f64), t: f64| {
        let k0 = (t / 0.01 + 1e-9).floor() * 0.01;
        let f = ((t - k0) / 0.01).clamp(0.0, 1.0);
        let (a, b) = (knot(k0), knot(k0 + 0.01));
        (a.0 + (b.0 - a.0) * f, a.1 + (b.1 - a.1) * f)
    };
    let small = |t: f64| pieces(&|t| (STATIC - 0.0003 + 1e-4 * (w * 2.0 * t).sin(), 2e-4 * (w * 0.7 * t).sin()), t);
    let large = |t: f64| pieces(&|t| (STATIC + 0.006 * (w * 1.7 * t).sin(), 0.004 * (w * 0.9 * t).sin()), t);
    let forces = |h: f64, path: &dyn Fn(f64) -> (f64, f64)| {
        let mut s = Spatial::new(p, STATIC, 0.0);
        s.move_to(STATIC - 0.0003, 0.0, 1.0);
        let n = (2.0 / h).round() as usize;
        let every = (0.01 / h).round() as usize;
        let mut out = vec![];
        for k in 1..=n {
            let u = path(k as f64 * h);
            s.advance(u.0, u.1, h, H_MAX);
            if k % every == 0 {
                out.push((s.force().x, s.force().y, s.motion()));
            }
        }
        out
    };
    let runs: Vec<_> = [1e-2, 1e-3, 1e-4].iter().map(|&h| forces(h, &small)).collect();
    assert!(runs[2].iter().all(|r| r.2 == Motion::Stuck), "inside the circle");
    for r in &runs[..2] {
        let worst = r.iter().zip(&runs[2]).map(|(a, b)| (a.0 - b.0).abs().max((a.1 - b.1).abs())).fold(0.0, f64::max);
        assert!(worst < 1e-8 * 2e5, "stuck: {worst} N between host steps");
    }
    let runs: Vec<_> = [1e-2, 1e-3, 1e-4].iter().map(|&h| forces(h, &large)).collect();
    let slid = runs[2].iter().filter(|r| r.2 == Motion::Sliding).count();
    for r in &runs[..2] {
        let worst = r.iter().zip(&runs[2]).map(|(a, b)| (a.0 - b.0).abs().max((a.1 - b.1).abs())).fold(0.0, f64::max);
        println!("with {slid} sliding instants: worst force difference to 0.1 ms {worst:.1} N");
        assert!(worst < 1e-2 * 2.3e5, "{worst} N");
    }
}

#[test]
fn the_axle_box_and_disc_damper_variants() {
    // Axle-box dampers (coupled = 0): vertical friction only, the lateral direction
    // elastic: a lateral cycle alone takes no friction heat and returns its force.
    let p = params(Friction::Vertical);
    let mut s = Spatial::new(p, STATIC, 0.0);
    let heat0 = s.friction_heat();
    for k in 1..=1000 {
        let t = k as f64 * 1e-3;
        s.advance(STATIC, 0.005 * (2.0 * std::f64::consts::PI * t).sin(), 1e-3, H_MAX);
    }
    assert!((s.friction_heat() - heat0).abs() < 1e-9, "lateral friction in the axle-box variant");
    // Back at δ = 0 only the elements' viscous lag remains (1 % of the amplitude's force).
    let amplitude_force = 2e6 * 3e7 / (2e6 + 3e7) * 0.005;
    assert!(s.force().y.abs() < 0.01 * amplitude_force, "the lateral force returns with the motion: {}", s.force().y);
    // Disc damper (μ = 0, F₀ > 0): a constant friction force, so the loop's width in
    // force is 2·F₀ whatever the compression.
    let f_0 = 5e3;
    let p = SpatialParams { mu: 0.0, f_0, beta_z: 0.0, beta_y: 0.0, ..params(Friction::Coupled) };
    for depth in [0.02, 0.05] {
        let mut s = Spatial::new(p, depth, 0.0);
        let up = s.force().x;
        s.move_to(depth - 0.01, 0.0, 1.0);
        s.move_to(depth, 0.0, 1.0);
        let up_again = s.force().x;
        s.move_to(depth - 0.001, 0.0, 1.0);
        s.move_to(depth - 0.01, 0.0, 1.0);
        s.move_to(depth, 0.0, 1.0);
        s.move_to(depth - 0.01, 0.0, 1.0);
        let down = s.force().x;
        // Loading c·Δ_s + F₀ and unloading c·Δ_s − F₀ in series with c₀.
        let series = 4e6 * 6e7 / (4e6 + 6e7);
        let expected_down = series * (depth - 0.01) - f_0 * 6e7 / (4e6 + 6e7);
        println!("disc damper at {depth} m: loading {up:.1} N (again {up_again:.1}), unloading at 10 mm less {down:.1} N, expected {expected_down:.1}");
        assert!((up - up_again).abs() < 1e-6 * up);
        assert!((up - (series * depth + f_0 * 6e7 / (4e6 + 6e7))).abs() < 1e-6 * up, "loading {up}");
        assert!((down - expected_down).abs() < 1e-6 * up, "{down} against {expected_down}");
    }
}

#[test]
fn a_sliding_wedge_ends_each_sub_step_on_the_friction_circle_of_its_end() {
    // The implicit return mapping: after a slide the friction vector f = (Z − c·Δ_s,
    // Y − c₁·δ_s) lies on the circle of radius F = μ·c·Δ_s + F₀ taken at the slide's end
    // (F rises with the slide's vertical part), to the solver's tolerance. A sub-step of
    // the host's length (h = h_max) so that each step is one slide.
    let p = params(Friction::Coupled);
    let mut slides = 0;
    let mut worst: f64 = 0.0;
    run(p, 5e-4, 2.0, combined, |_, s| {
        if s.motion() == Motion::Sliding {
            let (f, x) = (s.force(), s.set_deflection());
            let friction = ((f.x - p.c * x.x).powi(2) + (f.y - p.c_1 * x.y).powi(2)).sqrt();
            worst = worst.max((friction / p.friction_limit(x.x) - 1.0).abs());
            slides += 1;
        }
    });
    println!("{slides} slides: |f|/F - 1 at most {worst:.1e}");
    assert!(slides > 500, "the path slides");
    assert!(worst < 1e-9, "{worst:e}");
}

#[test]
fn pressed_against_its_stops_a_step_of_any_length_is_one_exact_step() {
    // The set driven into both structural stops (Δ past Δ_M = 80 mm, δ past δ_M = 30 mm)
    // and kept there on straight pieces of a 10 ms grid: it holds its place, each host
    // step is one exact evaluation (10 ms: not 20 sub-steps of h_max), and a host at
    // 10 ms, 1 ms or 0.1 ms sees the same response at the common instants (the elements
    // alone deform, linearly in the inputs).
    let p = params(Friction::Coupled);
    let w = 2.0 * std::f64::consts::PI;
    let knot = |t: f64| (0.11 + 0.004 * (w * 1.3 * t).sin(), -0.05 + 0.003 * (w * 0.8 * t).sin());
    let path = |t: f64| {
        let k0 = (t / 0.01 + 1e-9).floor() * 0.01;
        let f = ((t - k0) / 0.01).clamp(0.0, 1.0);
        let (a, b) = (knot(k0), knot(k0 + 0.01));
        (a.0 + (b.0 - a.0) * f, a.1 + (b.1 - a.1) * f)
    };
    let forces = |h: f64| {
        let mut s = Spatial::new(p, STATIC, 0.0);
        // Into the stops slowly, then the pieces.
        for k in 1..=1000 {
            let f = k as f64 / 1000.0;
            s.advance(STATIC + (knot(0.0).0 - STATIC) * f, knot(0.0).1 * f, 1e-3, H_MAX);
        }
        let (n, every) = ((1.0 / h).round() as usize, (0.01 / h).round() as usize);
        let mut out = vec![];
        let before = s.substeps;
        for k in 1..=n {
            let u = path(k as f64 * h);
            s.advance(u.0, u.1, h, H_MAX);
            if k % every == 0 {
                out.push((s.force(), s.set_deflection(), s.motion()));
            }
        }
        // One exact step per host step, however long (a grid would take h/h_max).
        assert_eq!(s.substeps - before, n as u64, "h = {h}: held at the stops, each step is one evaluation");
        out
    };
    let runs: Vec<_> = [1e-2, 1e-3, 1e-4].iter().map(|&h| forces(h)).collect();
    assert!(runs[2].iter().all(|r| r.1.x == p.delta_m && r.1.y == -p.lateral_m && r.2 == Motion::Stuck), "held at both stops");
    for r in &runs[..2] {
        let worst = r.iter().zip(&runs[2]).map(|(a, b)| (a.0 - b.0).amax()).fold(0.0, f64::max);
        let scale = runs[2][0].0.amax();
        println!("at the stops: worst force difference to 0.1 ms {worst:.2e} N of {scale:.3e} N");
        assert!(worst < 1e-9 * scale, "{worst} N between host steps");
    }
}

#[test]
fn at_a_stop_the_other_direction_slides_with_the_whole_friction_limit() {
    // Δ past Δ_M (the springs solid), δ driven to and fro within ±δ_M: the lateral slide
    // meets the whole friction limit F = μ·c·Δ_M + F₀, |Y − c₁·δ_s| = F while it slides.
    let p = params(Friction::Coupled);
    let limit = p.friction_limit(p.delta_m);
    let mut s = Spatial::new(p, STATIC, 0.0);
    for k in 1..=1000 {
        s.advance(STATIC + (0.1 - STATIC) * k as f64 / 1000.0, 0.0, 1e-3, H_MAX);
    }
    let (mut slides, mut worst) = (0, 0.0f64);
    let w = 2.0 * std::f64::consts::PI;
    for k in 1..=2000 {
        let t = k as f64 * 1e-3;
        s.advance(0.1, 0.02 * (w * t).sin(), 1e-3, H_MAX);
        assert_eq!(s.set_deflection().x, p.delta_m, "the springs stay solid");
        if s.motion() == Motion::Sliding {
            let friction = s.force().y - p.c_1 * s.set_deflection().y;
            worst = worst.max((friction.abs() / limit - 1.0).abs());
            slides += 1;
        }
    }
    println!("{slides} lateral slides at the vertical stop: |Y - c1*delta_s|/F - 1 at most {worst:.1e}");
    assert!(slides > 500 && worst < 1e-12, "{slides} {worst:e}");
}
