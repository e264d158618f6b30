//! `MaxwellElement` FMU: a linear spring in series with a linear dashpot, the
//! reference element of viscoelastic couplings (the series form of (I.5) with the roles
//! of spring and damper in series rather than in parallel). For hosts it is the
//! simplest coupling with an internal state and a relaxation time τ = c/k.

use crate::coupling;
use crate::fmi::meta::{vr_of, ModelDocs, ModelMeta, Variable};
use crate::fmi::CouplingModel;

const VARIABLES: [Variable; 10] = coupling::table(&[
    // The dashpot does not move in no time: q_c follows no input at the same instant.
    Variable::output("q_c", "m", "mm", None, false, "Stroke of the dashpot (the spring carries q - q_c)"),
    Variable::parameter("k", 1.0e7, 1.0, 1e13, "N/m", "MN/m", "Stiffness k of the spring"),
    Variable::parameter("c", 1.0e5, 1.0, 1e12, "N.s/m", "kN.s/m", "Viscous coefficient c of the dashpot"),
]);
const Q_C: usize = vr_of(&VARIABLES, "q_c");
const K: usize = vr_of(&VARIABLES, "k");
const C: usize = vr_of(&VARIABLES, "c");

pub static META: ModelMeta = ModelMeta {
    model_identifier: "MaxwellElement",
    model_name: "railfmu.MaxwellElement",
    description: "Linear spring in series with a linear dashpot (Maxwell element), solved exactly over each step",
    variables: &VARIABLES,
    units: crate::models::units::RAILWAY,
    default_stop_time: 1.0,
    default_step_size: 1e-3,
    kind: crate::fmi::meta::DeviceKind::Element,
    docs: ModelDocs {
        summary: "A linear spring k in series with a dashpot c: the force relaxes with the time constant tau = c/k at a \
fixed displacement and follows c*v in a slow steady motion. Within a step q moves as q + v*tau, so the dashpot stroke \
obeys c*dq_c/dt = k*(q - q_c) with a linear right-hand side, solved in closed form: results do not depend on the host's step.",
        source: "Series form of the structure element of the Introduction, (I.5): spring and dashpot in series.",
        equations: &[(
            "(I.5), series",
            "S = k*(q - q_c) = c*dq_c/dt; over a step with q = q0 + v*t: S(t) = c*v + (S0 - c*v)*exp(-t/tau), tau = c/k. \
E_stored = S^2/(2k), P_diss = S^2/c, E_abs its integral (exact).",
        )],
        defaults: "<ul><li><b>k</b> = 10 MN/m, <b>c</b> = 100 kN s/m: tau = 10 ms, round numbers of the order of a draft gear \
coupling and its car structure.</li></ul>",
        example: "Two 100 t cars at 1.5 m/s through the element: the spring takes the impact and the dashpot lets it creep; \
the table gives the figures of the packer's run.",
        computed: None,
    },
};

/// State: the dashpot stroke, the last input and the energy integrals.
#[derive(Clone, Debug)]
pub struct MaxwellElement {
    k: f64,
    c: f64,
    q: f64,
    q_c: f64,
    work: f64,
    absorbed: f64,
    power: f64,
}

impl MaxwellElement {
    fn force(&self) -> f64 {
        self.k * (self.q - self.q_c)
    }
}

impl CouplingModel for MaxwellElement {
    fn variants() -> &'static [&'static ModelMeta] {
        static VARIANTS: [&ModelMeta; 1] = [&META];
        &VARIANTS
    }

    fn new(values: &[f64]) -> Result<Self, String> {
        let (k, c) = (values[K], values[C]);
        // At the start the dashpot has not moved: the start displacement is all spring,
        // and W starts at the energy it stores.
        let q = values[coupling::Q];
        Ok(MaxwellElement { k, c, q, q_c: 0.0, work: 0.5 * k * q * q, absorbed: 0.0, power: 0.0 })
    }

    fn max_substep(&self) -> f64 {
        // Exact for any step: the closed form below.
        f64::INFINITY
    }

    fn substep(&mut self, inputs: &[f64], dt: f64) {
        let (q, v) = (inputs[0], inputs[1]);
        if dt == 0.0 {
            // An instantaneous displacement moves the spring only.
            self.work += 0.5 * self.k * ((q - self.q_c).powi(2) - (self.q - self.q_c).powi(2));
            self.q = q;
            return;
        }
        // c*dq_c/dt = k*(q0 + v*t - q_c): the force S = k*(q - q_c) obeys dS/dt = k*v - S/tau.
        let s0 = self.force();
        let stored0 = 0.5 * s0 * s0 / self.k;
        let tau = self.c / self.k;
        let sv = self.c * v;
        let s1 = sv + (s0 - sv) * (-dt / tau).exp();
        // Dissipation ∫S²/c dt in closed form: S = sv + a*exp(-t/tau), a = s0 - sv.
        let a = s0 - sv;
        let one_minus_e = -(-dt / tau).exp_m1();
        let one_minus_e2 = -(-2.0 * dt / tau).exp_m1();
        let heat = (sv * sv * dt + 2.0 * sv * a * tau * one_minus_e + a * a * tau / 2.0 * one_minus_e2) / self.c;
        self.q = q;
        self.q_c = q - s1 / self.k;
        let stored1 = 0.5 * s1 * s1 / self.k;
        self.absorbed += heat;
        self.work += heat + (stored1 - stored0);
        self.power = s1 * s1 / self.c;
    }

    fn write_outputs(&self, values: &mut [f64]) {
        let s = self.force();
        let stored = 0.5 * s * s / self.k;
        coupling::write_interface(
            values,
            &coupling::Outputs { force: s, work: self.work, absorbed: self.absorbed, power: self.power, stored },
        );
        values[Q_C] = self.q_c;
    }

    fn save_state(&self) -> Vec<f64> {
        vec![self.q, self.q_c, self.work, self.absorbed, self.power]
    }

    fn load_state(&mut self, s: &[f64]) -> Result<(), String> {
        let &[q, q_c, work, absorbed, power] = s else {
            return Err(format!("expected 5 state values, got {}", s.len()));
        };
        if s.iter().any(|x| !x.is_finite()) || absorbed < 0.0 || power < 0.0 {
            return Err("state outside the model's domain".into());
        }
        (self.q, self.q_c, self.work, self.absorbed, self.power) = (q, q_c, work, absorbed, power);
        Ok(())
    }
}
