//! The fit of a spec to parameters (closed-form tables, bisection on simulated
//! collisions), its evaluation against the statements, and the calibration outputs.

use super::*;

/// Compression at which the loading curve first reaches `force`, or None beyond the table.
fn x_at_force(c: &Curve, force: f64) -> Option<f64> {
    for w in c.points().windows(2) {
        if w[1].1 >= force && w[0].1 < force {
            return Some(w[0].0 + (force - w[0].1) / (w[1].1 - w[0].1) * (w[1].0 - w[0].0));
        }
        if w[0].1 >= force {
            return Some(w[0].0);
        }
    }
    None
}

/// The quasi-static loading line of one whole gear: its friction part alone, or in
/// series with its spring part (the same force through both: the compressions add at
/// every force; the spring part solid beyond its last point), up to the friction part's
/// closure.
pub fn whole_loading(d: &GearData) -> Curve {
    let friction = Curve::new(d.loading[..d.n].to_vec()).expect("fitted tables are valid");
    if d.n_s == 0 {
        return friction;
    }
    let spring = Curve::new(d.spring[..d.n_s].to_vec()).expect("fitted tables are valid");
    let x_of = |c: &Curve, f: f64| if f <= c.eval(0.0) { 0.0 } else { x_at_force(c, f).unwrap_or(c.stroke()) };
    // Forces above the friction part's final force are the spring part's alone (the
    // friction part is closed there): x_of saturates at its stroke.
    let mut forces: Vec<f64> = friction.points().iter().chain(spring.points()).map(|p| p.1).collect();
    forces.sort_by(f64::total_cmp);
    forces.dedup();
    let mut pts: Vec<(f64, f64)> = forces.iter().map(|&f| (x_of(&friction, f) + x_of(&spring, f), f)).collect();
    pts.dedup_by(|b, a| b.0 <= a.0);
    pts[0].0 = 0.0;
    Curve::new(pts).expect("a series of rising lines rises")
}

/// η of one whole gear: its spring part gives back all it holds.
pub fn whole_eta(d: &GearData) -> f64 {
    if d.n_s == 0 {
        return d.eta;
    }
    let a_f = Curve::new(d.loading[..d.n].to_vec()).map_or(0.0, |c| c.area(c.stroke()));
    let whole = whole_loading(d);
    d.eta * a_f / whole.area(whole.stroke())
}

/// Quasi-static energy capacity up to `force`: area under the loading line to where it
/// reaches the force, or to the stroke if it closes first (10.1, line 2688).
pub fn capacity(c: &Curve, force: f64) -> f64 {
    c.area(x_at_force(c, force).unwrap_or(c.stroke()))
}

/// Junctions of the stiffening line S = s0 + (f1 − s0)(x/x1)ⁿ on [0, x1] whose table
/// holds `energy` (n ≥ 1 by bisection: the area falls as n grows).
fn stiffening_part(s0: f64, x1: f64, f1: f64, energy: f64) -> Result<Vec<(f64, f64)>, String> {
    const N: usize = 7;
    let table = |n: f64| -> Vec<(f64, f64)> {
        (0..N)
            .map(|j| {
                let r = j as f64 / (N - 1) as f64;
                (x1 * r, s0 + (f1 - s0) * r.powf(n))
            })
            .collect()
    };
    let area = |pts: &[(f64, f64)]| -> f64 { pts.windows(2).map(|w| 0.5 * (w[0].1 + w[1].1) * (w[1].0 - w[0].0)).sum() };
    let (mut lo, mut hi) = (1.0, 60.0);
    if area(&table(lo)) < energy * (1.0 - 1e-12) || area(&table(hi)) > energy {
        return Err(format!("{energy} J up to {f1} N over {x1} m: not a stiffening line from {s0} N"));
    }
    for _ in 0..100 {
        let mid = 0.5 * (lo + hi);
        if area(&table(mid)) > energy {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    Ok(table(0.5 * (lo + hi)))
}

/// The stiffening line of `Shape::Stiffening` reaching its first point at `x1`: straight
/// segments through the further points, then on to the stroke with the slope it
/// arrives with.
fn stiffening_curve(s: &Spec, s0: f64, at: &[(f64, f64)], x1: f64) -> Result<Curve, String> {
    let (f1, e1) = at[0];
    let mut pts = stiffening_part(s0, x1, f1, e1)?;
    let mut e_prev = e1;
    for &(f, e) in &at[1..] {
        let (x0, f0) = *pts.last().unwrap();
        pts.push((x0 + 2.0 * (e - e_prev) / (f + f0), f));
        e_prev = e;
    }
    let (xl, fl) = *pts.last().unwrap();
    if xl > s.stroke * (1.0 + 1e-12) {
        return Err(format!("{}: the stated capacities need {xl} m, more than the stroke", s.id));
    }
    if xl < s.stroke * (1.0 - 1e-9) {
        let (xp, fp) = pts[pts.len() - 2];
        pts.push((s.stroke, fl + (fl - fp) / (xl - xp) * (s.stroke - xl)));
    } else {
        pts.last_mut().unwrap().0 = s.stroke;
    }
    Curve::new(pts)
}

/// Where the first stated point of a stiffening line lies: at the start of the rest of
/// the stroke that its closure needs (for `Closure::Speed`, by bisection on simulated
/// collisions with the class's element k; within [straight line, stroke]).
fn stiffening_x1(s: &Spec, s0: f64, at: &[(f64, f64)], closure: Closure, k_side: f64) -> Result<f64, String> {
    let (f1, e1) = at[0];
    let rest: f64 = at.windows(2).map(|w| 2.0 * (w[1].1 - w[0].1) / (w[0].0 + w[1].0)).sum();
    let x_max = s.stroke - rest;
    match closure {
        Closure::AtLastPoint => Ok(x_max),
        Closure::Speed { mass, speed } => {
            let x_min = 2.0 * e1 / (s0 + f1);
            let v_close = |x1: f64| -> Result<f64, String> {
                let c = stiffening_curve(s, s0, at, x1)?;
                Ok(closing_speed(&params_of(&data_from(&c, s, k_side)), mass))
            };
            // The closing speed falls as x1 nears the stroke (less stroke and force left).
            if v_close(x_max)? >= speed {
                return Ok(x_max);
            }
            if v_close(x_min)? <= speed {
                return Ok(x_min);
            }
            let (mut lo, mut hi) = (x_min, x_max);
            for _ in 0..30 {
                let mid = 0.5 * (lo + hi);
                if v_close(mid)? > speed {
                    lo = mid;
                } else {
                    hi = mid;
                }
            }
            Ok(0.5 * (lo + hi))
        }
    }
}

/// Loading table of a spec, for the class stiffness `k_side` of its car.
fn loading_curve(s: &Spec, k_side: f64) -> Result<Curve, String> {
    match s.shape {
        Shape::Stiffening { s0, at, closure } => stiffening_curve(s, s0, at, stiffening_x1(s, s0, at, closure, k_side)?),
        Shape::TwoPart { spring, s0, final_force, energy } => {
            let held = Curve::new(spring.to_vec())?.area(spring[spring.len() - 1].0);
            let rest = energy - held;
            if rest <= 0.0 {
                return Err(format!("{}: the spring part alone holds {held} J of the {energy} J", s.id));
            }
            Curve::new(vec![(0.0, s0), (2.0 * rest / (s0 + final_force), final_force)])
        }
        Shape::Capacities { s0, at } => {
            let mut pts = vec![(0.0, s0)];
            let mut e_prev = 0.0;
            for &(f, e) in at {
                let (x0, f0) = *pts.last().unwrap();
                pts.push((x0 + 2.0 * (e - e_prev) / (f + f0), f));
                e_prev = e;
            }
            let (xl, fl) = *pts.last().unwrap();
            if xl > s.stroke {
                return Err(format!("{}: the stated capacity needs {xl} m, more than the stroke", s.id));
            }
            let (xp, fp) = pts[pts.len() - 2];
            let slope = (fl - fp) / (xl - xp);
            if xl < s.stroke {
                pts.push((s.stroke, fl + slope * (s.stroke - xl)));
            }
            Curve::new(pts)
        }
        Shape::ClosureEnergy { s0, energy } => {
            let end = 2.0 * energy / s.stroke - s0;
            if end < s0 {
                return Err(format!("{}: {energy} J over {} m cannot start from {s0} N", s.id, s.stroke));
            }
            Curve::new(vec![(0.0, s0), (s.stroke, end)])
        }
        Shape::PowerLaw { s0, energy, fullness } => {
            let smax = energy / (fullness * s.stroke);
            let table = |n: f64| {
                let pts = (0..MAX_POINTS)
                    .map(|j| {
                        let r = j as f64 / (MAX_POINTS - 1) as f64;
                        (s.stroke * r, s0 + (smax - s0) * r.powf(n))
                    })
                    .collect();
                Curve::new(pts)
            };
            // Area decreases with the exponent: bisection for the stated energy.
            let (mut lo, mut hi) = (0.0, 50.0);
            for _ in 0..100 {
                let mid = 0.5 * (lo + hi);
                if table(mid)?.area(s.stroke) > energy {
                    lo = mid;
                } else {
                    hi = mid;
                }
            }
            table(0.5 * (lo + hi))
        }
    }
}

fn data_from(loading: &Curve, s: &Spec, k_k: f64) -> GearData {
    let mut spring = [(0.0, 0.0); MAX_POINTS];
    let mut n_s = 0;
    let mut eta = s.eta;
    if let Shape::TwoPart { spring: pts, .. } = s.shape {
        for (t, p) in spring.iter_mut().zip(pts) {
            *t = *p;
        }
        for t in spring.iter_mut().skip(pts.len()) {
            *t = pts[pts.len() - 1];
        }
        n_s = pts.len();
        // η is the whole gear's (line 392): the spring part gives back all it holds, so
        // the friction part's own coefficient is η·A/A_f.
        let held = Curve::new(pts.to_vec()).map_or(0.0, |c| c.area(c.stroke()));
        let a_f = loading.area(loading.stroke());
        eta = s.eta * (a_f + held) / a_f;
    }
    let mut table = [(0.0, 0.0); MAX_POINTS];
    for (t, p) in table.iter_mut().zip(loading.points()) {
        *t = *p;
    }
    // Unused rows repeat the stroke so every start value stays in range.
    let n = loading.points().len();
    let last = loading.points()[n - 1];
    for t in table.iter_mut().skip(n) {
        *t = last;
    }
    GearData {
        loading: table,
        n,
        eta,
        unloading: table,
        n_u: 0,
        k_b: s.k_b,
        k_k,
        beta_k: BETA_SIDE,
        gap: 0.0,
        n_gears: 2,
        c_housing: s.c_housing,
        g_housing: 8.0,
        spring,
        n_s,
        booster_beta: 0.0,
        booster_valve: s.booster.map_or(0.0, |b| b.valve),
        booster_p2: 0.0,
    }
}

/// Coupling parameters of fitted data.
pub fn params_of(d: &GearData) -> CouplingParams {
    let mut values: Vec<f64> = variables(d, d, false).iter().map(|v| v.start).collect();
    values[crate::coupling::Q] = 0.0;
    super::super::tabulated::params(&values).expect("fitted presets are valid")
}

/// The coupling of 10.1's car-collision test: the gear `d` on the test car against a
/// run-in Sh-2-V on the hammer car (the `DraftGearPair` layout's defaults), or two of
/// the gear.
pub fn test_coupling(d: &GearData, in_pair: bool) -> CouplingParams {
    if !in_pair {
        return params_of(d);
    }
    let mut values: Vec<f64> = pair::variables(d, &FITTED[index("DraftGear_Sh2V_RunIn")]).iter().map(|v| v.start).collect();
    values[crate::coupling::Q] = 0.0;
    pair::params(&values).expect("fitted presets are valid")
}

/// A car of `at_rest` struck at `speed` by one of `moving` through `p` (the physics
/// directly, velocity Verlet with 0.1 ms steps and 10 µs sub-steps).
pub fn impact(p: &CouplingParams, at_rest: f64, moving: f64, speed: f64) -> Impact {
    collision(&mut Coupling::new(p.clone(), 0.0, 293.15), at_rest, moving, speed, 1e-4, 10)
}

/// Peak force and whether the gears closed when two cars of `mass` collide at `speed`.
pub fn collide(p: &CouplingParams, mass: f64, speed: f64) -> (f64, bool) {
    let i = impact(p, mass, mass, speed);
    (i.peak_force, i.closed)
}

/// Speed at which two cars of `mass` reach `force` (bisection on simulated collisions).
/// The peak rises with the speed, continuously (with kinks where a gear closes): the
/// Illinois iteration over 0.01...20 m/s, to 1e-10 of the force or of a m/s.
pub fn speed_for_force(p: &CouplingParams, mass: f64, force: f64) -> f64 {
    let excess = |v: f64| collide(p, mass, v).0 / force - 1.0;
    let (lo, hi) = (0.01, 20.0);
    crate::numeric::illinois((lo, excess(lo)), (hi, excess(hi)), None, excess, |a, b, e| e.abs() < 1e-10 || (b - a).abs() < 1e-10)
}

/// Lowest speed at which two cars of `mass` close the gears.
pub fn closing_speed(p: &CouplingParams, mass: f64) -> f64 {
    let (mut lo, mut hi) = (0.01, 20.0);
    for _ in 0..40 {
        let mid = 0.5 * (lo + hi);
        if collide(p, mass, mid).1 {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    0.5 * (lo + hi)
}

/// Viscous coefficient of one car side of element k, every class: with two sides in
/// series 50 kN s/m, about 1 % of critical damping of 50 t on 100 MN/m (not given).
pub const BETA_SIDE: f64 = 1.0e5;

/// One car side of a passenger car: the monograph states no collision for one; 200 MN/m
/// per side keeps the 100 MN/m coupling of two cars that the catalogue used before.
pub const K_SIDE_PASSENGER: f64 = 2.0e8;

/// Speed error of a statement of `s` about collisions of two of its cars, predicted by
/// the energy balance at the peak with element k of two sides `k_side` (½·(m/2)·v² =
/// 2·A(F) + F²/2k, k = k_side/2; β_k's small losses left out): a Collision's speed at its
/// force, or the least speed a stated closure can have (the gear closing on its last
/// stated point). None for the statements that do not depend on k.
fn predicted_error(s: &Spec, claim: &Claim, k_side: f64) -> Option<f64> {
    // A booster's force depends on the rate: the quasi-static balance does not hold.
    if s.booster.is_some() {
        return None;
    }
    let k = 0.5 * k_side;
    let speed = |mass: f64, energy: f64, force: f64| (4.0 * (2.0 * energy + force * force / (2.0 * k)) / mass).sqrt();
    match *claim {
        Claim::Collision { mass, speed: v, force } => {
            let e = s.statements.iter().find_map(|st| match st.claim {
                Claim::Capacity { force: f, energy } if f == force => Some(energy),
                _ => None,
            })?;
            Some(speed(mass, e, force) / v - 1.0)
        }
        Claim::ClosesAt { mass, speed: v } => {
            let Shape::Stiffening { at, .. } = s.shape else { return None };
            let (f, e) = *at.last()?;
            Some((speed(mass, e, f) / v - 1.0).max(0.0))
        }
        _ => None,
    }
}

/// Stiffness of one car side of a class: for the freight classes, the value at which the
/// largest error of the class's collision statements is least (every predicted speed
/// falls as k grows, so it is where the largest and the most negative error are equal:
/// bisection in log k). Passenger cars: [`K_SIDE_PASSENGER`].
pub fn class_stiffness(car: Car) -> f64 {
    let claims: Vec<(&Spec, &Claim)> =
        SPECS.iter().filter(|s| s.car == car).flat_map(|s| s.statements.iter().map(move |st| (s, &st.claim))).collect();
    let errors = |k: f64| -> Vec<f64> { claims.iter().filter_map(|(s, c)| predicted_error(s, c, k)).collect() };
    if errors(1e8).is_empty() {
        return K_SIDE_PASSENGER;
    }
    let excess = |k: f64| {
        let e = errors(k);
        e.iter().cloned().fold(f64::NEG_INFINITY, f64::max) + e.iter().cloned().fold(f64::INFINITY, f64::min)
    };
    let (mut lo, mut hi) = (1e7f64.ln(), 1e11f64.ln());
    for _ in 0..60 {
        let mid = 0.5 * (lo + hi);
        if excess(mid.exp()) > 0.0 {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    (0.5 * (lo + hi)).exp()
}

/// Fits a spec: element k from its car class, the loading table in closed form (a
/// stated closure by bisection on simulated collisions).
pub fn fit(s: &Spec, k_side: f64) -> Result<GearData, String> {
    let mut d = data_from(&loading_curve(s, k_side)?, s, k_side);
    if let Some(b) = s.booster {
        d = b.law.with(&d, booster_coefficient(s, &d, b)?);
    }
    if d.eta >= 0.999 || d.eta.is_nan() {
        return Err(format!(
            "{}: the friction part's own eta would be {:.4} (the spring part holds too much of the stated eta)",
            s.id, d.eta
        ));
    }
    Ok(d)
}

/// A booster's coefficient from the statements that fix it, on simulated collisions.
/// Neither a collision's peak force nor the gear's work is monotonic in it (a strong
/// booster peaks at the first contact, a weak one lets the gear close before the
/// force), so: the first sign change of the criterion on a log grid (four points a
/// decade, from the weakest booster up, skipping coefficients at which a stated work's
/// collision closes the gear), then the Illinois iteration in its log. For a stated
/// collision the criterion is the peak's error; for stated works, the largest error plus
/// the most negative one (zero where the largest error is least, as for the class
/// stiffness).
fn booster_coefficient(s: &Spec, d: &GearData, b: BoosterSpec) -> Result<f64, String> {
    let fit = b.fit;
    // The criterion at ln c, and whether a fitted collision closes the gear.
    let criterion = |ln_c: f64| -> (f64, bool) {
        let g = b.law.with(d, ln_c.exp());
        match fit {
            BoosterFit::Collision { mass, speed, force } => (impact(&params_of(&g), mass, mass, speed).peak_force / force - 1.0, false),
            BoosterFit::Works { mass, at, in_pair } => {
                let p = test_coupling(&g, in_pair);
                let (mut hi, mut lo, mut closed) = (f64::NEG_INFINITY, f64::INFINITY, false);
                for &(force, energy) in at {
                    let i = impact(&p, mass, mass, speed_for_force(&p, mass, force));
                    let e = i.gear_work / energy - 1.0;
                    (hi, lo, closed) = (hi.max(e), lo.min(e), closed || i.closed);
                }
                (hi + lo, closed)
            }
            BoosterFit::WorkAtSpeed { mass, speed, energy, in_pair } => {
                let i = impact(&test_coupling(&g, in_pair), mass, mass, speed);
                (i.gear_work / energy - 1.0, i.closed)
            }
        }
    };
    // β_h over 1e3...1e8 N·s²/m²; p₂, whose force is S_f (about 1 MN) times more, over
    // 1e-2...1e2 s²/m².
    let (from, to) = match b.law {
        BoosterLaw::Quadratic => (1e3f64.ln(), 1e8f64.ln()),
        BoosterLaw::Proportional => (1e-2f64.ln(), 1e2f64.ln()),
    };
    let n = (4.0 * (to - from) / std::f64::consts::LN_10).round() as usize;
    let mut last: Option<(f64, f64)> = None;
    for i in 0..=n {
        let x = from + (to - from) * i as f64 / n as f64;
        let (e, closed) = criterion(x);
        if closed {
            last = None;
            continue;
        }
        if let Some((x0, e0)) = last {
            if (e > 0.0) != (e0 > 0.0) {
                let ln_c =
                    crate::numeric::illinois((x0, e0), (x, e), None, |x| criterion(x).0, |a, b, e| e.abs() < 1e-9 || (b - a).abs() < 1e-12);
                return Ok(ln_c.exp());
            }
        }
        last = Some((x, e));
    }
    Err(format!("{}: no booster coefficient in {:.0e}...{:.0e} meets {fit:?}", s.id, from.exp(), to.exp()))
}

/// Mass of a cut at rest that a vehicle of `moving` at `speed` meets with the peak
/// `force` through `p` (the peak rises with the cut's mass: bisection in its log over
/// 0.01...1000 times the vehicle's), with that collision; None if even the heaviest cut
/// stays below the force.
fn cut_for_force(p: &CouplingParams, moving: f64, speed: f64, force: f64) -> Option<(f64, Impact)> {
    let (mut lo, mut hi) = ((0.01 * moving).ln(), (1e3 * moving).ln());
    if impact(p, hi.exp(), moving, speed).peak_force < force {
        return None;
    }
    for _ in 0..40 {
        let mid = 0.5 * (lo + hi);
        if impact(p, mid.exp(), moving, speed).peak_force < force {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    let m = (0.5 * (lo + hi)).exp();
    Some((m, impact(p, m, moving, speed)))
}

/// A stated work in [`lo`, `hi`] with the collision's `condition`, for the table.
fn stated_work(lo: f64, hi: f64, condition: &str, mass: f64, in_pair: bool) -> String {
    let range = if lo == hi { format!("{:.1} kJ", lo * 1e-3) } else { format!("{:.0}...{:.0} kJ", lo * 1e-3, hi * 1e-3) };
    let against = if in_pair { ", against a run-in Sh-2-V" } else { "" };
    format!("{range} {condition} ({:.0} t cars{against})", mass * 1e-3)
}

/// Relative error of `value` against the range [`lo`, `hi`]: 0 inside, else against the
/// nearer end.
fn range_error(value: f64, lo: f64, hi: f64) -> f64 {
    if value < lo {
        value / lo - 1.0
    } else if value > hi {
        value / hi - 1.0
    } else {
        0.0
    }
}

/// Fits every preset, in [`SPECS`] order.
pub fn fit_all() -> Result<Vec<GearData>, String> {
    let k: Vec<(Car, f64)> = Car::ALL.iter().map(|&c| (c, class_stiffness(c))).collect();
    SPECS.iter().map(|s| fit(s, k.iter().find(|(c, _)| *c == s.car).unwrap().1)).collect()
}

/// One row of the calibration table.
#[derive(Clone, Debug)]
pub struct Row {
    pub statement: &'static str,
    pub line: u32,
    pub stated: String,
    pub preset: String,
    /// Relative error, or None for a bound that holds.
    pub error: Option<f64>,
}

impl Row {
    /// The error column: the error, or "bound holds".
    pub fn error_text(&self) -> String {
        self.error.map_or("bound holds".to_string(), |e| format!("{:+.2} %", 100.0 * e))
    }
}

/// Evaluates every statement of a spec against fitted data.
pub fn evaluate(s: &Spec, d: &GearData) -> Vec<Row> {
    let p = params_of(d);
    let c = &whole_loading(d);
    let stroke = c.stroke();
    s.statements
        .iter()
        .map(|st| {
            let (stated, preset, error) = match st.claim {
                Claim::Capacity { force, energy } => {
                    let e = capacity(c, force);
                    (format!("{:.1} kJ at {:.2} MN", energy * 1e-3, force * 1e-6), format!("{:.1} kJ", e * 1e-3), Some(e / energy - 1.0))
                }
                Claim::ClosureEnergy { energy } => {
                    let e = c.area(stroke);
                    (format!("{:.1} kJ at closure", energy * 1e-3), format!("{:.1} kJ", e * 1e-3), Some(e / energy - 1.0))
                }
                Claim::Collision { mass, speed, force } => {
                    let v = speed_for_force(&p, mass, force);
                    (
                        format!("{:.2} MN at {:.2} m/s ({:.0} t)", force * 1e-6, speed, mass * 1e-3),
                        format!("{:.2} MN at {:.3} m/s", force * 1e-6, v),
                        Some(v / speed - 1.0),
                    )
                }
                Claim::ClosesAt { mass, speed } => {
                    let v = closing_speed(&p, mass);
                    (
                        format!("closes at {speed:.2} m/s ({:.0} t)", mass * 1e-3),
                        format!("closes at {v:.3} m/s, {:.2} MN", c.eval(stroke) * 1e-6),
                        Some(v / speed - 1.0),
                    )
                }
                Claim::EnoughFor { mass, speed, energy } => {
                    let (f, _) = collide(&p, mass, speed);
                    let e = capacity(c, f);
                    (
                        format!("{:.0} kJ enough at {speed:.2} m/s ({:.0} t)", energy * 1e-3, mass * 1e-3),
                        format!("{:.1} kJ per gear, {:.2} MN", e * 1e-3, f * 1e-6),
                        if e <= energy { None } else { Some(e / energy - 1.0) },
                    )
                }
                Claim::InitialForce { force } => {
                    let f = c.eval(0.0);
                    (format!("{:.0} kN", force * 1e-3), format!("{:.0} kN", f * 1e-3), Some(f / force - 1.0))
                }
                Claim::MaxStaticForce { force } => {
                    let f = c.eval(stroke);
                    (
                        format!("at most {:.2} MN", force * 1e-6),
                        format!("{:.3} MN", f * 1e-6),
                        if f <= force { None } else { Some(f / force - 1.0) },
                    )
                }
                Claim::FinalForce { force } => {
                    let f = c.eval(stroke);
                    (format!("{:.2} MN", force * 1e-6), format!("{:.3} MN", f * 1e-6), Some(f / force - 1.0))
                }
                Claim::Fullness { value } => {
                    let f = c.area(stroke) / (c.eval(stroke) * stroke);
                    (format!("{value:.2}"), format!("{f:.3}"), Some(f / value - 1.0))
                }
                Claim::ReturnedAtMost { energy } => {
                    // The unloading line's area, and what the contact stiffness k_b gives
                    // back first (the drop from S_l to S_u along the stuck line, at most
                    // S_l²/2k_b).
                    let back = (1.0 - whole_eta(d)) * c.area(stroke) + c.eval(stroke).powi(2) / (2.0 * d.k_b);
                    (
                        format!("at most {:.1} kJ returned", energy * 1e-3),
                        format!("{:.1} kJ returned from closure", back * 1e-3),
                        if back <= energy { None } else { Some(back / energy - 1.0) },
                    )
                }
                Claim::Eta { value } => {
                    let eta = whole_eta(d);
                    (format!("{value}"), format!("{eta:.3}"), Some(eta / value - 1.0))
                }
                Claim::CollisionWork { mass, force, lo, hi, in_pair } => {
                    let p = test_coupling(d, in_pair);
                    let v = speed_for_force(&p, mass, force);
                    let w = impact(&p, mass, mass, v).gear_work;
                    (
                        stated_work(lo, hi, &format!("under {:.2} MN", force * 1e-6), mass, in_pair),
                        format!("{:.1} kJ in the gear, {:.2} MN at {v:.3} m/s", w * 1e-3, force * 1e-6),
                        Some(range_error(w, lo, hi)),
                    )
                }
                Claim::SpeedWork { mass, speed, lo, hi, in_pair } => {
                    let i = impact(&test_coupling(d, in_pair), mass, mass, speed);
                    (
                        stated_work(lo, hi, &format!("at {speed:.2} m/s"), mass, in_pair),
                        format!("{:.1} kJ in the gear, {:.2} MN, {:.1} mm", i.gear_work * 1e-3, i.peak_force * 1e-6, i.max_gear * 1e3),
                        Some(range_error(i.gear_work, lo, hi)),
                    )
                }
                Claim::AgainstCut { mass, car, speed, force, energy } => {
                    // The coupling of a vehicle of class `car` and a car of the spec's:
                    // their two sides of element k in series.
                    let pc = CouplingParams { k_k: 1.0 / (1.0 / d.k_k + 1.0 / class_stiffness(car)), ..p.clone() };
                    let stated = format!(
                        "{:.0} kJ under {:.2} MN ({:.0} t vehicle, {} class, at {speed:.2} m/s against a cut)",
                        energy * 1e-3,
                        force * 1e-6,
                        mass * 1e-3,
                        car.name()
                    );
                    match cut_for_force(&pc, mass, speed, force) {
                        Some((m, i)) => (
                            stated,
                            format!("{:.1} kJ per gear; the cut, solved for {:.2} MN, {:.0} t", i.gear_work * 1e-3, force * 1e-6, m * 1e-3),
                            Some(i.gear_work / energy - 1.0),
                        ),
                        None => {
                            let f = impact(&pc, 1e3 * mass, mass, speed).peak_force;
                            (stated, format!("at most {:.2} MN against any cut", f * 1e-6), Some(f / force - 1.0))
                        }
                    }
                }
            };
            Row { statement: st.text, line: st.line, stated, preset, error }
        })
        .collect()
}

/// The calibration table of one preset as HTML rows (for its documentation page).
pub fn table_html(s: &Spec, rows: &[Row]) -> String {
    let mut h = format!("<h3>Calibration of {}</h3><table><tr><th>monograph statement</th><th>line</th><th>stated</th><th>preset gives</th><th>error</th></tr>", s.name);
    for r in rows {
        let e = r.error_text();
        h.push_str(&format!("<tr><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{e}</td></tr>", r.statement, r.line, r.stated, r.preset));
    }
    h.push_str(&format!("</table><p>Choices: {} {}</p>", s.choices, COMMON_CHOICES));
    h
}

/// Rust source of `catalogue/fitted.rs` for fitted data (written by the calibration tool).
pub fn fitted_source(fitted: &[GearData]) -> String {
    let table = |t: &[(f64, f64); MAX_POINTS]| {
        let cells: Vec<String> = t.iter().map(|(x, s)| format!("({x:?}, {s:?})")).collect();
        format!("[{}]", cells.join(", "))
    };
    let mut out = String::from(
        "// Written by `cargo run --release -p railfmu-calibrate` from `SPECS`: do not edit.\n\
// The test `catalogue_is_current` re-runs the fit and fails when this file is stale.\n\n\
/// Fitted presets, in `SPECS` order.\npub const FITTED: [GearData; ",
    );
    out.push_str(&format!("{}] = [\n", fitted.len()));
    for (d, s) in fitted.iter().zip(SPECS.iter()) {
        out.push_str(&format!(
            "    // {}\n    GearData {{\n        loading: {},\n        n: {},\n        eta: {:?},\n        unloading: {},\n        n_u: {},\n        k_b: {:?},\n        k_k: {:?},\n        beta_k: {:?},\n        gap: {:?},\n        n_gears: {},\n        c_housing: {:?},\n        g_housing: {:?},\n        spring: {},\n        n_s: {},\n        booster_beta: {:?},\n        booster_valve: {:?},\n        booster_p2: {:?},\n    }},\n",
            s.name,
            table(&d.loading),
            d.n,
            d.eta,
            table(&d.unloading),
            d.n_u,
            d.k_b,
            d.k_k,
            d.beta_k,
            d.gap,
            d.n_gears,
            d.c_housing,
            d.g_housing,
            table(&d.spring),
            d.n_s,
            d.booster_beta,
            d.booster_valve,
            d.booster_p2
        ));
    }
    out.push_str("];\n");
    out
}

/// The calibration table of every preset as Markdown (`fmu/CALIBRATION.md`).
pub fn calibration_markdown(fitted: &[GearData]) -> String {
    let mut md = String::from(
        "# Draft-gear catalogue: calibration against the monograph\n\n\
Written by `cargo run --release -p railfmu-calibrate`; the test `catalogue_is_current` checks it is current.\n\
Each preset is fitted without hand tuning (`src/models/friction_gear/catalogue/`). Element k is one structure\n\
stiffness per car side and car class, shared by every preset of the class: for freight cars the value at which the\n\
largest speed error of the class's collision statements is least (predicted by the energy balance at the peak force).\n\
A coupling's element k is its car sides in series (k_k/n_gears), so a coupling of two cars and the same coupling\n\
split into one FMU per car agree. The gear's loading line goes through the stated energy capacities in closed form;\n\
where a closure speed is stated, the line stiffens, and where it reaches its stated point is solved by bisection on\n\
simulated collisions. Energy capacity is the area under the quasi-static loading line up to the force (10.1, line\n\
2688); collision and closure speeds come from simulated collisions of two equal cars, one at rest, both with the\n\
preset's gear (velocity Verlet, 0.1 ms). A gear with a booster (a force that rises with the rate: the hydro-friction\n\
booster's beta_h*v^2, or for the elastomer gears a part proportional to the gear's force, p2*S*v^2) has its coefficient\n\
fitted to stated collisions; a capacity stated beside collision tests is 10.1's W_e, the gear's work up to its largest\n\
compression in the collision that reaches the force, both cars with the gear or, as 10.1's car-collision test has it,\n\
against a run-in Sh-2-V on the hammer car. Errors are against the stated value (against the nearer end of a stated\n\
range); a bound is named where the wording is one (\"enough for\").\n\n",
    );
    md.push_str(&format!("Common choices: {COMMON_CHOICES}\n\n"));
    md.push_str("| car class | k_k per car side MN/m | beta_k per side kN s/m | from |\n|---|---|---|---|\n");
    for car in Car::ALL {
        let k = SPECS.iter().zip(fitted).find(|(s, _)| s.car == car).map(|(_, d)| d.k_k);
        let from: Vec<&str> = SPECS
            .iter()
            .filter(|s| s.car == car && s.statements.iter().any(|st| predicted_error(s, &st.claim, 1e8).is_some()))
            .map(|s| s.id)
            .collect();
        let from = if from.is_empty() { "no collision stated: 200 MN/m per side (100 MN/m for two)".to_string() } else { from.join(", ") };
        if let Some(k) = k {
            md.push_str(&format!("| {} | {:.1} | {:.0} | {from} |\n", car.name(), k * 1e-6, BETA_SIDE * 1e-3));
        }
    }
    md.push('\n');
    md.push_str("| preset | statement | line | stated | preset gives | error |\n|---|---|---|---|---|---|\n");
    for (d, s) in fitted.iter().zip(SPECS.iter()) {
        for r in evaluate(s, d) {
            let e = r.error_text();
            md.push_str(&format!("| {} | {} | {} | {} | {} | {} |\n", s.id, r.statement, r.line, r.stated, r.preset, e));
        }
    }
    md.push_str("\n| preset | car | stroke mm | S_l(0) kN | S_l(stroke) kN | eta | k_k per side MN/m | choices |\n|---|---|---|---|---|---|---|---|\n");
    for (d, s) in fitted.iter().zip(SPECS.iter()) {
        let c = &whole_loading(d);
        md.push_str(&format!(
            "| {} | {} | {:.1} | {:.0} | {:.0} | {:.3} | {:.1} | {} |\n",
            s.id,
            s.car.name(),
            c.stroke() * 1e3,
            c.eval(0.0) * 1e-3,
            c.eval(c.stroke()) * 1e-3,
            whole_eta(d),
            d.k_k * 1e-6,
            s.choices
        ));
    }
    md.push_str(NOT_IN_THE_CATALOGUE);
    md
}

/// The gears of chapter 1 that have no preset here, and why.
const NOT_IN_THE_CATALOGUE: &str = "
## Chapter 1's gears without a preset

| gear | lines | what the text gives | why no preset |
|---|---|---|---|
| Sh-6-TO-4U | 448-450 | its assembly only: Sh-6-TO-4 with the housing and removable bottom held by dowels instead of the coupling bolt (the print calls it an option of itself: OCR for Sh-6-TO-4) | no figure of its own; the friction unit is Sh-6-TO-4's: use `DraftGear_Sh6TO4_*` |
| PMKP-110's polymer support | 406-431 | five polyester elastomer blocks in place of PMK-110A's springs, over 20 kJ instead of 12 kJ | no stiffness or hysteresis of the blocks; the gear as a whole is `DraftGear_PMKP110`, whose 19 kJ returned from closure (with its eta 0.8, the contact stiffness's part included) agrees with a support of over 20 kJ. The 12 kJ of PMK-110A's spring set bounds that preset's return (its eta) |
| H-60 / H-100 (Cardwell Westinghouse) | 522-544 | plate friction unit with a hydraulic insert and a straight differential valve (valve 6 on spring 2); strokes 82.5 / 121.2 mm; 110...120 / 130...140 kJ under 2.25 MN; the insert almost doubles the capacity of the spring-friction H-50 / H-80 (line 522); line 535 gives H-60 100 kJ under about 2.3 MN | no characteristic of the friction unit, the insert or the car is given, and the statements cannot all be met by a booster on a straight friction line. Measured (two 100 t cars, the eight-wheel class's element k): the collision's peak comes where the gear stops, its booster at rest, so each gear's work up to a peak F is at most F times the stroke x_f(F) at which the friction unit alone reaches F, 1.9 times the quasi-static capacity of a straight line from 100 kN; on a grid of beta_h from 3e4 to 4.4e6 N s2/m2 the booster reached at most 1.49 times it (friction unit of 57.5 kJ under 2.25 MN, H-60's stroke) and 1.52 times (80 kJ); a booster proportional to the friction unit's force (p2 from 0.1 to 30 s2/m2, against a run-in Sh-2-V as in 10.1's car-collision test) at most 1.13 times. 'Almost doubles' needs a friction line that stiffens strongly, which the text does not give. Line 535's 100 kJ under about 2.3 MN is less than line 544's 110...120 kJ under the lower 2.25 MN, which no gear can be (the capacity under a force grows with the force) |
| DC-12A, SR-24 (elastomer) | 659-693 | DC-12A: 120 kJ under 1.6 MN over its 110 mm stroke (Figure 1.42, static and dynamic curves not given as numbers); SR-24: 82 mm, 117 kJ under 2.25 MN, 3.18 MN at 3.12 m/s for loaded cars of unstated mass | no static characteristic for either (the elastomer presets EPA-120 and 73ZW are built on their static lines, with the booster's part proportional to the elastomer's force for the throttling), and SR-24's speed has no car mass; APE-120I is named beside EPA-120 without figures of its own |
| Freightmaster (hydraulic) | 733-749 | strokes 178 / 254 / 381 mm; 2.23 MN at 4.73 / 5.8 m/s (no car mass) | a hydraulic end-of-car gear; no car mass for its speeds |
";

/// The statements to check through the packaged FMUs, as JSON (`fmu/catalogue_claims.json`,
/// read by the fmpy suite): preset id → list of claims with SI numbers.
pub fn claims_json() -> String {
    let mut out = String::from("{\n");
    for (i, s) in SPECS.iter().enumerate() {
        let claims: Vec<String> = s
            .statements
            .iter()
            .filter_map(|st| match st.claim {
                Claim::Capacity { force, energy } => {
                    Some(format!("{{\"kind\": \"capacity\", \"force\": {force:?}, \"energy\": {energy:?}, \"line\": {}}}", st.line))
                }
                Claim::ClosureEnergy { energy } => {
                    Some(format!("{{\"kind\": \"closure_energy\", \"energy\": {energy:?}, \"line\": {}}}", st.line))
                }
                Claim::Collision { mass, speed, force } => Some(format!(
                    "{{\"kind\": \"collision\", \"mass\": {mass:?}, \"speed\": {speed:?}, \"force\": {force:?}, \"line\": {}}}",
                    st.line
                )),
                Claim::ClosesAt { mass, speed } => {
                    Some(format!("{{\"kind\": \"closes_at\", \"mass\": {mass:?}, \"speed\": {speed:?}, \"line\": {}}}", st.line))
                }
                Claim::ReturnedAtMost { energy } => {
                    Some(format!("{{\"kind\": \"returned_at_most\", \"energy\": {energy:?}, \"line\": {}}}", st.line))
                }
                Claim::CollisionWork { mass, force, lo, hi, in_pair } => Some(format!(
                    "{{\"kind\": \"collision_work\", \"mass\": {mass:?}, \"force\": {force:?}, \"lo\": {lo:?}, \"hi\": {hi:?}, \"in_pair\": {in_pair}, \"line\": {}}}",
                    st.line
                )),
                Claim::SpeedWork { mass, speed, lo, hi, in_pair } => Some(format!(
                    "{{\"kind\": \"speed_work\", \"mass\": {mass:?}, \"speed\": {speed:?}, \"lo\": {lo:?}, \"hi\": {hi:?}, \"in_pair\": {in_pair}, \"line\": {}}}",
                    st.line
                )),
                // The coupling's k_k is per car side, halved for two cars: the two sides in
                // series are written as the equal side that gives the same coupling.
                Claim::AgainstCut { mass, car, speed, force, energy } => Some(format!(
                    "{{\"kind\": \"against_cut\", \"mass\": {mass:?}, \"speed\": {speed:?}, \"force\": {force:?}, \"energy\": {energy:?}, \"k_k\": {:?}, \"line\": {}}}",
                    2.0 / (1.0 / class_stiffness(s.car) + 1.0 / class_stiffness(car)),
                    st.line
                )),
                _ => None,
            })
            .collect();
        out.push_str(&format!("  \"{}\": [{}]{}\n", s.id, claims.join(", "), if i + 1 < SPECS.len() { "," } else { "" }));
    }
    out.push_str("}\n");
    out
}
