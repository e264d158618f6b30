//! (9.2)-(9.7) for a general dissipation function φ(v): the largest compression, the
//! largest force and the rebound of a collision m·q̈ + S_R(q)·(1 + φ(q̇)) = 0, of which
//! (9.8)-(9.13) are the closed forms for φ = p₂·v² (and (9.18)-(9.24) another model).
//!
//! * (9.3)-(9.4): m·Φ(v₀) = Π(q_m), Φ(v) = ∫₀^v v/(1 + φ(v)) dv, Π(q) = ∫₀^q S_R dq.
//! * (9.5): the rebound speed v₁ from m·Φ_r(v₁) = Π(q_m), Φ_r the same integral with the
//!   release branch of φ (the text's "Φ(v₀) = Φ(v₁)" with Φ taken on each branch: the
//!   gear gives back on the way out what the gas holds at q_m, through the release
//!   resistance), and η = 1 − v₁²/v₀².
//! * (9.6)-(9.7): the force S_R(q)·(1 + φ(v)) along the compression peaks at q_s, v_s with
//!   m·[Φ(v₀) − Φ(v_s)] = Π(q_s) and dS_R/dq = S_R²/(m·v)·dφ/dv (the force's time
//!   derivative zero), or else at q_m (S_R(q_m)) or at contact (S_R(0)·(1 + φ(v₀))).
//!
//! Φ is integrated by Simpson's rule in v, Π in q; q_s by bisection on the sign of
//! dS/dq along the path v(q) that the first equation gives.

use super::Approx;

/// φ on the compression and on the release branch, as functions of the speed ≥ 0.
pub struct Dissipation<'a> {
    pub compressing: &'a dyn Fn(f64) -> f64,
    pub releasing: &'a dyn Fn(f64) -> f64,
}

/// What (9.3)-(9.7) give for one collision.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct General {
    pub q_m: f64,
    pub q_s: f64,
    pub s_m: f64,
    /// Rebound speed v₁ of one gear [m/s] and η of (9.5).
    pub v1: f64,
    pub eta: f64,
}

/// Φ(v) = ∫₀^v v/(1 + φ) dv by Simpson's rule (400 intervals: 1e-12 of Φ where 1 + φ ≥ 1,
/// the compression).
fn big_phi(phi: &dyn Fn(f64) -> f64, v: f64) -> f64 {
    crate::numeric::simpson(0.0, v, 400, |x| x / (1.0 + phi(x)))
}

/// Φ on the release branch, by adaptive Simpson: near the branch's cut-off (1 + φ → 0)
/// the integrand grows without bound, and the rebound speed sits there when the gas
/// holds much energy.
fn big_phi_release(phi: &dyn Fn(f64) -> f64, v: f64) -> f64 {
    let f = |x: f64| x / (1.0 + phi(x));
    let rough = crate::numeric::simpson(0.0, v, 16, f).abs().max(1e-300);
    crate::numeric::adaptive_simpson(&f, 0.0, v, 1e-11 * rough, 40)
}

/// The x in [lo, hi] where `f` changes sign from `f(lo)`'s ([`crate::numeric::bisect`]).
fn sign_change(lo: f64, hi: f64, f: impl Fn(f64) -> f64) -> f64 {
    let side = f(lo) > 0.0;
    crate::numeric::bisect(lo, hi, |x| (f(x) > 0.0) == side)
}

/// (9.3)-(9.7) for the gas force of `a` ((9.9)'s S_R) and the dissipation `d`, one gear
/// of mass `m` hit at `v0`.
pub fn collision(a: &Approx, d: &Dissipation, m: f64, v0: f64) -> General {
    let q_top = (1.0 - 1e-9) / a.r;
    let phi0 = big_phi(d.compressing, v0);
    // (9.3): Π(q_m) = m·Φ(v₀), Π in closed form.
    let q_m = sign_change(0.0, q_top, |q| a.gas_energy(q) - m * phi0);
    // The speed at q along the compression: Φ(v) = Φ(v₀) − Π(q)/m.
    let speed_at = |q: f64| {
        let target = phi0 - a.gas_energy(q) / m;
        if target <= 0.0 {
            0.0
        } else {
            sign_change(0.0, v0, |v| big_phi(d.compressing, v) - target)
        }
    };
    let force = |q: f64| a.gas_force(q) * (1.0 + (d.compressing)(speed_at(q)));
    // (9.7)'s second equation as the sign of dS/dq along the path: S_R' − S_R²·φ'/(m·v).
    let slope = |q: f64| {
        let v = speed_at(q);
        let h = 1e-6 * v0;
        let dphi = ((d.compressing)(v + h) - (d.compressing)((v - h).max(0.0))) / (v + h - (v - h).max(0.0));
        let s_r = a.gas_force(q);
        a.s0 * a.n * a.r * (1.0 - a.r * q).powf(-a.n - 1.0) - s_r * s_r * dphi / (m * v.max(1e-300))
    };
    // The force rises while dS/dq > 0: from contact, if at all, up to q_s, where (9.7)
    // holds, or up to q_m if it rises all the way.
    let q_end = q_m * (1.0 - 1e-9);
    let (q_s, s_m) = if slope(0.0) <= 0.0 {
        (0.0, force(0.0))
    } else if slope(q_end) >= 0.0 {
        (q_m, force(q_end))
    } else {
        let q_s = sign_change(0.0, q_end, slope);
        (q_s, force(q_s))
    };
    // (9.5): m·Φ_r(v₁) = Π(q_m) on the release branch, below the speed at which the
    // release branch's 1 + φ reaches 0 (Φ_r grows without bound there).
    let pi_m = a.gas_energy(q_m);
    let alive = |v: f64| 1.0 + (d.releasing)(v) > 0.0;
    let cut = if alive(1e3) { 1e3 } else { crate::numeric::bisect(0.0, 1e3, alive) * (1.0 - 1e-9) };
    let v1 = if m * big_phi_release(d.releasing, cut) <= pi_m {
        cut
    } else {
        sign_change(0.0, cut, |v| m * big_phi_release(d.releasing, v) - pi_m)
    };
    General { q_m, q_s, s_m, v1, eta: 1.0 - (v1 / v0).powi(2) }
}

/// (9.5) for (9.9)'s φ: Φ_r(v) = −ln(1 − ξ·p₂·v²)/(2·ξ·p₂) on release, so
/// v₁² = (1 − exp(−2·ξ·p₂·Π(q_m)/m))/(ξ·p₂) (2·Π(q_m)/m without release resistance).
pub fn rebound_speed(a: &Approx, m: f64, q_m: f64) -> f64 {
    let pi = a.gas_energy(q_m);
    let c = a.xi * a.p2;
    if c == 0.0 {
        (2.0 * pi / m).sqrt()
    } else {
        (-(-2.0 * c * pi / m).exp_m1() / c).sqrt()
    }
}
