//! `SpoolAbsorber`: the spool-controlled hydro-pneumatic shock absorber of Figure 9.2 as
//! an FMU with the coupling interface and one more input, the car's acceleration
//! `a_car` (9.46). A host that leaves it at 0 gets the absorber controlled by its force
//! alone. `n_gears` identical absorbers in series.
//!
//! Chapter 9 prints no numbers for this absorber. The defaults are a design around the
//! GA-500's gas force of Table 9.1 (S_R0 = 0.1 MN, r = 8 1/m, n = 1.7): with the spool shut
//! β = 1.0 MN·s²/m², three times the shunting optimum 0.5·m·r = 0.34 MN·s²/m² of (9.17)
//! for 85 t cars in the p₂ form (chapter 9 puts the optimum for trains at 2.5-4 times the
//! shunting one); fully open the ports pass twice the area (β/4). The calibrated port's
//! β_k = 0.95·β_closed makes the car's acceleration the governing signal (line 2535): the
//! spool (2 kg) opens above 15 m/s² and is fully open at 40 m/s², so light cars, which
//! the same force accelerates more, get the lower resistance, as (9.17) asks (the optimum
//! grows with the mass). Without the acceleration input the pressure behind port 22 opens
//! it above 0.25 m/s of compression rate, but only until β has come down to β_k (about
//! 0.3 mm of its 10 mm, 5 % less resistance).

use super::{Absorber, Params};
use crate::coupling;
use crate::fmi::meta::{ModelDocs, ModelMeta, Variable};
use crate::fmi::CouplingModel;
use crate::models::approx_hydro_gas::Approx;

const fn par(name: &'static str, start: f64, min: f64, max: f64, unit: &'static str, display: &'static str, d: &'static str) -> Variable {
    Variable::parameter(name, start, min, max, unit, display, d)
}

const N_VARS: usize = 32;

static VARIABLES: [Variable; N_VARS] = VARS;
const VARS: [Variable; N_VARS] = coupling::table(&[
    coupling::input(
        "a_car",
        "m/s2",
        "",
        None,
        "Acceleration of the car that carries the absorber, along its axis, positive from the coupling into the car (9.46); 0: force control alone",
    ),
    Variable::output("x_gear", "m", "mm", Some(0.0), true, "Plunger travel q_a of one absorber (9.44)"),
    Variable::output("q_spool", "m", "mm", Some(0.0), false, "Spool travel from its stop (9.45)"),
    Variable::output("beta_ports", "N.s2/m2", "kN.s2/m2", Some(0.0), false, "Resistance of the ports at the plunger's and the spool's travel (9.44)"),
    Variable::output("S_R", "N", "kN", Some(0.0), true, "Gas force of one absorber"),
    Variable::integer_parameter("n_gears", 2, 1, 4, "Identical absorbers in series in the coupling (2: those of two cars)"),
    par("S_R0", 0.1e6, 1.0, 1e8, "N", "MN", "Gas pre-tension (the GA-500's S_0 of Table 9.1)"),
    par("r", 8.0, 0.01, 1e3, "1/m", "", "r of the gas force S_R0 (1 - r q)^-n (Table 9.1, GA-500)"),
    par("n", 1.7, 1.0001, 5.0, "", "", "Polytropic index of the gas force (Table 9.1, GA-500)"),
    par("stroke", 0.115, 1e-4, 1.0, "m", "mm", "Plunger stroke to its stop (0.92/r)"),
    par("k_liquid", 320e6, 1e5, 1e13, "N/m", "MN/m", "Liquid stiffness in series (the GA-500's k_f, line 1651)"),
    par("k_k", 1e12, 1e5, 1e13, "N/m", "MN/m", "Structure element k in series (default stiff)"),
    par("kappa_0", 0.05, 0.0, 0.9, "", "", "Plunger seal friction (6.1)"),
    par("beta_closed", 1.0e6, 1.0, 1e12, "N.s2/m2", "kN.s2/m2", "Resistance with the spool shut: the one chosen for trains (3 x the shunting optimum)"),
    par("area_ratio", 2.0, 1.0, 100.0, "", "", "Port area fully open over shut, f_open/f_closed (beta_open = beta_closed/ratio^2)"),
    par("port_taper", 0.0, 0.0, 0.95, "", "", "Share by which the ports' area narrows over the plunger's stroke, f(q_a, q_spool) of (9.44): f ~ 1 - port_taper*q_a/stroke (0: the spool alone)"),
    par("beta_k", 0.95e6, 0.0, 1e12, "N.s2/m2", "kN.s2/m2", "Resistance beta_k of the calibrated port 22 (9.46): close to beta_closed, so that the car acceleration governs (line 2535)"),
    par("m_spool", 2.0, 1e-4, 100.0, "kg", "g", "Spool mass m_spool (9.45)"),
    par("S_0spool", 30.0, 0.0, 1e7, "N", "", "Spool spring pre-tension S_0spool (9.45): opens above 15 m/s2 of car acceleration (the pressure alone opens it a little above 0.25 m/s)"),
    par("k_spool", 5e3, 0.0, 1e9, "N/m", "kN/mm", "Spool spring stiffness k_spool (9.45): fully open at 40 m/s2"),
    par("travel_spool", 0.01, 1e-5, 0.5, "m", "mm", "Spool travel between its stops 15 and 16"),
    par("psi_R", 0.01, 0.0, 1.0, "", "", "psi_R: spool to floating piston area ratio (9.45)"),
    par("psi_y", 0.01, 0.0, 1.0, "", "", "psi_y: spool to piston 4 area ratio (9.46)"),
    par("h_max", 1e-4, 1e-7, 1e-2, "s", "ms", "Largest internal sub-step (the spool's period is about 125 ms)"),
    crate::models::yoke::ARRANGEMENT,
]);

crate::value_refs!(
    &VARS;
    X_GEAR = "x_gear",
    Q_SPOOL = "q_spool",
    BETA_PORTS = "beta_ports",
    S_R = "S_R",
    N_GEARS = "n_gears",
    S_R0 = "S_R0",
    R = "r",
    N = "n",
    STROKE = "stroke",
    K_LIQUID = "k_liquid",
    K_K = "k_k",
    KAPPA_0 = "kappa_0",
    BETA_CLOSED = "beta_closed",
    AREA_RATIO = "area_ratio",
    PORT_TAPER = "port_taper",
    BETA_K = "beta_k",
    M_SPOOL = "m_spool",
    S_0SPOOL = "S_0spool",
    K_SPOOL = "k_spool",
    TRAVEL = "travel_spool",
    PSI_R = "psi_R",
    PSI_Y = "psi_y",
    H_MAX = "h_max",
);

pub static META: ModelMeta = ModelMeta {
    model_identifier: "SpoolAbsorber",
    model_name: "railfmu.SpoolAbsorber",
    description: "Spool-controlled hydro-pneumatic shock absorber (monograph chapter 9, Figure 9.2, (9.44)-(9.46)) with the car's acceleration as a control input",
    variables: &VARIABLES,
    units: crate::models::units::RAILWAY,
    default_stop_time: 2.0,
    default_step_size: 1e-3,
    kind: crate::fmi::meta::DeviceKind::DraftGear,
    docs: ModelDocs {
        summary: "A gas-sprung plunger whose oil passes the ports of a spool. The spool is held shut by its spring while the compression \
is slow, as in a train, so the resistance stays the one chosen for trains; the pressure behind a calibrated port and the car's acceleration \
push it open at impacts, lowering the resistance to what a collision needs. The car's acceleration is a third input (a_car); left at 0 \
the spool follows the force alone. In a yoke (arrangement 0, the default) the absorber is compressed by |q| in draft and buff alike (a_car mirrored with q); n_gears absorbers in series.",
        source: "Manashkin, Myamlin, Prikhodko (2007), chapter 9 (lines 2491-2543), invention [160]; parameters are a documented design \
(the chapter prints none).",
        equations: &[
            ("(6.1)", "S = k*(u - q_a), S_0 = S/(1 + kappa_0 sign du/dt)."),
            (
                "(9.44)",
                "S_0 - S_R = beta(q_a, q_spool) dq_a/dt |dq_a/dt|, beta = beta_closed (f_closed/f)^2, f(q_a, q_spool) linear in q_spool \
(by area_ratio) times (1 - port_taper q_a/stroke).",
            ),
            ("(9.45)", "m_spool d2q_spool/dt2 = S_y - psi_R S_R - S_0spool - k_spool q_spool once S_y - psi_R S_R > S_0spool, between its stops."),
            ("(9.46)", "S_y = m_spool a_car + psi_y (S_0 - beta_k (dq_a/dt)^2)."),
            ("energy", "E_stored = S^2/(2 k*) + the gas's Pi(q_a) (9.4); E_abs = W - E_stored."),
        ],
        defaults: "<ul><li>Gas force: the GA-500 of Table 9.1.</li><li>beta_closed: 3 x the shunting optimum (9.17) for 85 t cars \
(chapter 9: 2.5-4 x for trains); area ratio 2 (beta/4 open); beta_k 0.95 beta_closed so that the car acceleration governs.</li>\
<li>Spool: 2 kg, psi = 0.01, opening at 15 m/s2 and fully open at 40 m/s2, 10 mm travel: a design.</li></ul>",
        example: "Two 40 t cars at 2.5 m/s with the car acceleration fed to a_car: about 1.07 MN, against 1.18 MN with the spool \
locked (S_0spool very large), which keeps the train's resistance.",
        computed: None,
    },
};

/// The FMU model.
#[derive(Clone, Debug)]
pub struct SpoolAbsorber {
    a: Absorber,
    n: f64,
    h_max: f64,
}

impl CouplingModel for SpoolAbsorber {
    fn variants() -> &'static [&'static ModelMeta] {
        static VARIANTS: [&ModelMeta; 1] = [&META];
        &VARIANTS
    }

    fn new(v: &[f64]) -> Result<Self, String> {
        let gas = Approx { s0: v[S_R0], r: v[R], n: v[N], p2: 0.0, xi: 0.0 };
        let stroke = v[STROKE];
        if gas.r * stroke >= 1.0 {
            return Err(format!("r*stroke = {} * {stroke}: must be < 1 (the gas volume would vanish)", gas.r));
        }
        let (k_k, k_lq) = (v[K_K], v[K_LIQUID]);
        let p = Params {
            gas,
            stroke,
            k_series: k_k * k_lq / (k_k + k_lq),
            kappa_0: v[KAPPA_0],
            beta_closed: v[BETA_CLOSED],
            area_ratio: v[AREA_RATIO],
            port_taper: v[PORT_TAPER],
            beta_k: v[BETA_K],
            spool_mass: v[M_SPOOL],
            spool_preload: v[S_0SPOOL],
            spool_stiffness: v[K_SPOOL],
            spool_travel: v[TRAVEL],
            psi_r: v[PSI_R],
            psi_y: v[PSI_Y],
        };
        if p.beta_k >= p.beta_closed {
            return Err(format!(
                "beta_k = {} must be below beta_closed = {} (the calibrated port is the smaller resistance)",
                p.beta_k, p.beta_closed
            ));
        }
        let n = v[N_GEARS];
        let mut a = Absorber::new(p);
        a.move_to((-v[coupling::Q]).max(0.0) / n, 0.0, 0.0);
        Ok(SpoolAbsorber { a, n, h_max: v[H_MAX] })
    }

    fn max_substep(&self) -> f64 {
        self.h_max
    }

    fn substep(&mut self, inputs: &[f64], dt: f64) {
        // The inputs in value-reference order: q, v, a_car.
        self.a.move_to(-inputs[0] / self.n, inputs[2], dt);
    }

    fn write_outputs(&self, values: &mut [f64]) {
        let (a, n) = (&self.a, self.n);
        let stored = a.stored();
        coupling::write_interface(
            values,
            &coupling::Outputs {
                force: -a.s,
                work: n * (a.absorbed + stored),
                absorbed: n * a.absorbed,
                power: n * a.power,
                stored: n * stored,
            },
        );
        values[X_GEAR] = a.q;
        values[Q_SPOOL] = a.spool;
        values[BETA_PORTS] = a.p.beta(a.q, a.spool);
        values[S_R] = a.gas_force();
    }

    fn save_state(&self) -> Vec<f64> {
        let a = &self.a;
        vec![a.u, a.q, a.rate, a.s, a.spool, a.spool_speed, a.absorbed, a.power]
    }

    fn load_state(&mut self, s: &[f64]) -> Result<(), String> {
        let [u, q, rate, f, spool, speed, absorbed, power] = *s else { return Err(format!("expected 8 state values, got {}", s.len())) };
        let a = &mut self.a;
        if s.iter().any(|x| !x.is_finite())
            || !(0.0..=a.p.stroke).contains(&q)
            || !(0.0..=a.p.spool_travel).contains(&spool)
            || f < 0.0
            || absorbed < 0.0
        {
            return Err("state outside the model's domain".into());
        }
        (a.u, a.q, a.rate, a.s, a.spool, a.spool_speed, a.absorbed, a.power) = (u, q, rate, f, spool, speed, absorbed, power);
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn held_compressions_stay_finite() {
        // A held compression settles until the plunger's force balance is exactly 0.0;
        // the previews (dt = 0) the FMI layer takes then must not divide 0 by 0.
        let v: Vec<f64> = VARS.iter().map(|x| x.start).collect();
        let mut seed = 0x9e37_79b9_7f4a_7c15u64;
        let mut next = move || {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            (seed >> 11) as f64 / (1u64 << 53) as f64
        };
        let mut out = vec![0.0; N_VARS];
        for _ in 0..100 {
            let mut m = SpoolAbsorber::new(&v).unwrap();
            let (depth, rate) = (0.2 * next(), 0.05 + next());
            let (dt, mut q) = (1e-4, 0.0);
            for _ in 0..6000 {
                q = (q - rate * dt).max(-depth);
                m.substep(&[q, 0.0, 0.0], dt);
                m.substep(&[q, 0.0, 0.0], 0.0);
            }
            m.write_outputs(&mut out);
            assert!(out.iter().all(|x| x.is_finite()), "{out:?}");
        }
    }

    #[test]
    fn bad_parameters_are_named() {
        let mut v: Vec<f64> = VARS.iter().map(|x| x.start).collect();
        v[BETA_K] = 2e6;
        assert!(SpoolAbsorber::new(&v).unwrap_err().contains("beta_k"));
        let mut v: Vec<f64> = VARS.iter().map(|x| x.start).collect();
        v[STROKE] = 0.2;
        assert!(SpoolAbsorber::new(&v).unwrap_err().contains("r*stroke"));
    }
}
