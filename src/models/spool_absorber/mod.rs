//! The spool-controlled hydro-pneumatic shock absorber of chapter 9 (Figure 9.2, invention
//! [160], (9.44)-(9.46)), plain Rust. The FMU is in [`fmu`].
//!
//! Reduced to the plunger (area F0), compression positive:
//! * the liquid column and element k in series (stiffness k*) carry S = k*·(u − q_a)
//!   from the compression u to the plunger travel q_a; the plunger seal S_0 = S/(1 + κ₀·sign u̇)
//!   (6.1);
//! * (9.44): the liquid passes the spool's ports 9, 13 of area f(q_spool) (and the much
//!   smaller calibrated ports in parallel): S_0 − S_R = β(q_spool)·q̇_a|q̇_a| with
//!   β = β_closed·(f_closed/f)², f rising linearly from f_closed to f_open over the spool's
//!   travel Δ_spool (the (9.44) form β = ρF0³/(2μ²f²) with the area ratio as parameter),
//!   and narrowing with the plunger's travel q_a by the share `port_taper` over the stroke
//!   ((9.44)'s f(q_a, q_spool); 0 by default), both taken at the sub-step's start;
//! * the gas of chamber 6 behind the floating piston: S_R = S_R0·(1 − r·q_a)^(−n), the gas
//!   force of (9.9);
//! * (9.45): the spool (mass m_s) held at its stop while S_y − ψ_R·S_R ≤ S_0spool, else
//!   m_s·q̈_s = S_y − ψ_R·S_R − S_0spool − k_s·q_s, between its stops 0 and Δ_spool
//!   (inelastic stops);
//! * (9.46): the control force S_y = m_s·a_car + ψ_y·(S_0 − β_k·q̇_a²): the car's
//!   acceleration on the spool's mass and the pressure behind the calibrated port 22.
//!   (9.46) prints m_s·ȧ_car; a force needs m_s·a_car, read so. The plunger seal's sign
//!   in (6.1) is taken from the compression rate u̇, as in every model here.
//!   That pressure is read as bounded below by chamber 7's (S_R): cavity 20 lies between
//!   the calibrated ports 22 and 23 and drains into chamber 7, so (9.46) taken literally,
//!   with the spool open and β < β_k, would give a cavity emptier than where it drains.
//!
//! With ψ_y = ψ_R = ψ the pressure opens the spool when ψ·((β − β_k)·q̇_a²) exceeds its
//! pre-tension, a valve that feels the rate of compression; that drive vanishes once the
//! opening has brought β down to β_k, so with β_k close to β_closed (the defaults) the
//! pressure alone opens it only a little and the car's acceleration governs. Train-like slow loading leaves it shut at the
//! resistance chosen for trains; impacts open it. The monograph gives no numbers for this
//! absorber: the defaults (in [`fmu`]) are a documented design.
//!
//! Energy: E_stored = ½·S²/k* + the gas's Π(q_a) (9.4); the spool's own energy (some
//! joules, drawn from the liquid's pressure) is part of the throttling, E_abs = W − E_stored.

pub mod fmu;

use crate::models::approx_hydro_gas::Approx;

/// The fixed data of one absorber (SI).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Params {
    /// The gas force S_R0·(1 − r·q)^(−n) ((9.9)'s gas part; its p₂ and ξ unused).
    pub gas: Approx,
    pub stroke: f64,
    pub k_series: f64,
    pub kappa_0: f64,
    /// β with the spool shut and the area ratio f_open/f_closed.
    pub beta_closed: f64,
    pub area_ratio: f64,
    /// Share by which the ports' area narrows over the plunger's stroke (9.44)'s
    /// dependence of f on q_a: f ∝ 1 − taper·q_a/stroke.
    pub port_taper: f64,
    pub beta_k: f64,
    pub spool_mass: f64,
    pub spool_preload: f64,
    pub spool_stiffness: f64,
    pub spool_travel: f64,
    pub psi_r: f64,
    pub psi_y: f64,
}

impl Params {
    /// β(q_a, q_spool) of (9.44), β = ρF0³/(2μ²f²): the port area f(q_a, q_spool) =
    /// f_closed·(1 + (ratio − 1)·q_spool/Δ_spool)·(1 − taper·q_a/stroke), so β =
    /// β_closed·(f_closed/f)².
    pub fn beta(&self, q_a: f64, q_spool: f64) -> f64 {
        let s = (q_spool / self.spool_travel).clamp(0.0, 1.0);
        let plunger = 1.0 - self.port_taper * (q_a / self.stroke).clamp(0.0, 1.0);
        let f = (1.0 + (self.area_ratio - 1.0) * s) * plunger;
        self.beta_closed / (f * f)
    }
}

/// The absorber's state.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Absorber {
    pub p: Params,
    /// Compression u, plunger travel q_a, its last rate, the force S (compression positive).
    pub u: f64,
    pub q: f64,
    pub rate: f64,
    pub s: f64,
    /// Spool travel and speed.
    pub spool: f64,
    pub spool_speed: f64,
    /// Energy dissipated so far (the work is this plus the stored energy, so that
    /// W = E_abs + E_stored holds exactly and E_abs never falls by rounding).
    pub absorbed: f64,
    pub power: f64,
}

impl Absorber {
    pub fn new(p: Params) -> Absorber {
        Absorber { p, u: 0.0, q: 0.0, rate: 0.0, s: 0.0, spool: 0.0, spool_speed: 0.0, absorbed: 0.0, power: 0.0 }
    }

    pub fn gas_force(&self) -> f64 {
        self.p.gas.gas_force(self.q.min(self.p.stroke))
    }

    /// E_stored (module documentation).
    pub fn stored(&self) -> f64 {
        0.5 * self.s * self.s / self.p.k_series + self.p.gas.gas_energy(self.q)
    }

    /// Moves to compression `u1` over `dt` with the car's acceleration `a_car`.
    pub fn move_to(&mut self, u1: f64, a_car: f64, dt: f64) {
        let p = self.p;
        let (k, sr) = (p.k_series, self.gas_force());
        let fr = 1.0 + p.kappa_0 * crate::coupling::direction(self.u, u1);
        let beta = p.beta(self.q, self.spool);
        // (9.44) with S at the end of the step: β·r|r| + c·r = A − S_R, A the plunger-side
        // force with the plunger held, c = k*·dt/(1 ± κ₀).
        let a = k * (u1 - self.q) / fr;
        let c = k * dt / fr;
        let d = a - sr;
        let y = crate::numeric::stable_root(beta, c, d.abs());
        let rate = if d >= 0.0 {
            y
        } else if a + c * y < 0.0 {
            // Lifted off the liquid (S would pull): the gas alone pushes the plunger back.
            -(sr / beta).sqrt()
        } else {
            -y
        };
        let q1 = (self.q + rate * dt).clamp(0.0, p.stroke);
        let s1 = (k * (u1 - q1)).max(0.0);
        // The work along the model's own path is the stored energy's change plus the
        // throttling and seal friction (S − S̄_R)·Δq, S̄_R = ΔΠ/Δq the gas's mean force,
        // which the plunger's motion makes ≥ 0.
        let dq = q1 - self.q;
        let d_gas = p.gas.gas_energy(q1) - p.gas.gas_energy(self.q);
        let dissipated = if dq == 0.0 { 0.0 } else { ((s1 - d_gas / dq) * dq).max(0.0) };
        if dt > 0.0 {
            self.rate = (q1 - self.q) / dt;
        }
        // (9.45)-(9.46): the spool, semi-implicit Euler between its stops.
        if dt > 0.0 {
            let s0 = s1 / fr;
            // The cavity between the calibrated ports drains into chamber 7: its pressure
            // lies between that of cavity 21 and that of chamber 7 (the gas force S_R).
            let cavity = (s0 - p.beta_k * self.rate * self.rate).max(p.gas.gas_force(q1.min(p.stroke)));
            let control = p.spool_mass * a_car + p.psi_y * cavity;
            let drive = control - p.psi_r * p.gas.gas_force(q1.min(p.stroke));
            let held = self.spool <= 0.0 && drive <= p.spool_preload;
            if held {
                self.spool_speed = 0.0;
            } else {
                let accel = (drive - p.spool_preload - p.spool_stiffness * self.spool) / p.spool_mass;
                self.spool_speed += accel * dt;
                self.spool += self.spool_speed * dt;
                if self.spool <= 0.0 || self.spool >= p.spool_travel {
                    self.spool = self.spool.clamp(0.0, p.spool_travel);
                    self.spool_speed = 0.0;
                }
            }
        }
        self.q = q1;
        self.s = s1;
        self.u = u1;
        self.absorbed += dissipated;
        if dt > 0.0 {
            self.power = dissipated / dt;
        }
    }
}
