//! Two cars through one coupling: the physics directly, for the fits and tests.

use super::*;

/// What [`two_car_collision`] measured.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Impact {
    pub peak_force: f64,
    pub closed: bool,
    /// Largest compression of a gear of the first set [m].
    pub max_gear: f64,
    /// Coupling compression x2 − x1 at which a force first appeared [m].
    pub first_contact: f64,
    /// Work done on one gear of the first set up to its largest compression [J]: the
    /// energy W_e that 10.1's car-collision test reads off the gear's force-stroke
    /// diagram against the largest force P_max, the capacity "under" that force (for a
    /// rate-dependent gear it is not the quasi-static area, and its force may peak
    /// before the largest compression).
    pub gear_work: f64,
}

/// Two cars of `mass` each, the hammer car (body 2) at `speed` against the other at
/// rest, through the coupling `c` (which keeps its state: collisions can follow one
/// another). Velocity Verlet at step `h` with `n_sub` sub-steps, until the cars are back
/// at q = 0 or 3 s have passed. The physics directly, for fits and tests.
pub fn two_car_collision(c: &mut Coupling, mass: f64, speed: f64, h: f64, n_sub: usize) -> Impact {
    collision(c, mass, mass, speed, h, n_sub)
}

/// As [`two_car_collision`], with a car of `at_rest` [kg] (body 1) struck by one of
/// `moving` [kg] (body 2) at `speed`: a locomotive against a cut, say.
pub fn collision(c: &mut Coupling, at_rest: f64, moving: f64, speed: f64, h: f64, n_sub: usize) -> Impact {
    let (mut x1, mut x2, mut v1, mut v2) = (0.0f64, 0.0f64, 0.0f64, speed);
    let mut impact = Impact { peak_force: 0.0, closed: false, max_gear: 0.0, first_contact: f64::NAN, gear_work: 0.0 };
    let (mut force, mut t) = (c.force(), 0.0);
    let (mut gear_work, mut x_gear) = (0.0, c.gear_compression());
    while t < 3.0 {
        let v1h = v1 - force / at_rest * 0.5 * h;
        let v2h = v2 + force / moving * 0.5 * h;
        let q0 = x1 - x2;
        for k in 1..=n_sub {
            let before = c.force().abs();
            c.move_to(q0 + (v1h - v2h) * h * k as f64 / n_sub as f64, h / n_sub as f64);
            // The gear's work by the trapezoid of its force over each sub-step.
            let x = c.gear_compression();
            gear_work += 0.5 * (before + c.force().abs()) * (x - x_gear);
            x_gear = x;
        }
        force = c.force();
        if impact.first_contact.is_nan() && force != 0.0 {
            impact.first_contact = x2 - x1;
        }
        x1 += v1h * h;
        x2 += v2h * h;
        v1 = v1h - force / at_rest * 0.5 * h;
        v2 = v2h + force / moving * 0.5 * h;
        t += h;
        impact.peak_force = impact.peak_force.max(force.abs());
        if c.gear_compression() > impact.max_gear {
            impact.max_gear = c.gear_compression();
            impact.gear_work = gear_work;
        }
        impact.closed |= c.branch() == Branch::Closed;
        if x1 - x2 >= 0.0 && t > h {
            break;
        }
    }
    impact
}
