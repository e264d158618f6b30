//! `SpringDamper` FMU: a linear Kelvin-Voigt element, S = k·q + c·v (the form of (I.5)).
//! It is the reference "trivial FMU" for measuring the FMI layer's own cost, and a
//! check that the layer serves any model through the same coupling interface.

use crate::coupling;
use crate::fmi::meta::{vr_of, ModelDocs, ModelMeta, Variable};
use crate::fmi::CouplingModel;

pub const K: usize = vr_of(&VARIABLES, "k");
pub const C: usize = vr_of(&VARIABLES, "c");

const VARIABLES: [Variable; 9] = {
    let mut v = coupling::table(&[
        Variable::parameter("k", 1.0e7, 1.0, 1e13, "N/m", "MN/m", "Stiffness k of the spring"),
        Variable::parameter("c", 1.0e4, 0.0, 1e10, "N.s/m", "kN.s/m", "Viscous coefficient c of the damper"),
    ]);
    // What follows the inputs at the same instant: the spring's energy follows q, the
    // damper's power follows v, and nothing is dissipated in no time.
    v[coupling::S] = v[coupling::S].depending_on(&["q", "v"]);
    v[coupling::W] = v[coupling::W].depending_on(&["q"]);
    v[coupling::E_ABS] = v[coupling::E_ABS].depending_on(&[]);
    v[coupling::P_DISS] = v[coupling::P_DISS].depending_on(&["v"]);
    v[coupling::E_STORED] = v[coupling::E_STORED].depending_on(&["q"]);
    v
};

pub static META: ModelMeta = ModelMeta {
    model_identifier: "SpringDamper",
    model_name: "railfmu.SpringDamper",
    description: "Linear spring and viscous damper in parallel, S = k*q + c*v: the trivial reference FMU",
    variables: &VARIABLES,
    units: crate::models::units::RAILWAY,
    default_stop_time: 1.0,
    default_step_size: 1e-3,
    kind: crate::fmi::meta::DeviceKind::Element,
    docs: ModelDocs {
        summary: "Linear spring and viscous damper in parallel (Kelvin-Voigt element). It carries the same coupling \
interface as every railfmu FMU and serves as the trivial reference when measuring the cost of the FMI layer.",
        source: "Form of the structure element k of the Introduction, (I.5): S = k_k*q_k + beta_k*dq_k/dt.",
        equations: &[("(I.5)", "S = k*q + c*v, E_stored = k*q^2/2, P_diss = c*v^2.")],
        defaults: "<ul><li><b>k</b> = 10 MN/m, <b>c</b> = 10 kN s/m: round numbers of the order of a draft gear coupling.</li></ul>",
        example: "A 50 t body on the element, released from q = 10 mm: it oscillates at sqrt(k/m) = 14.1 rad/s with damping ratio c/(2 sqrt(k m)) = 0.7 %.",
        computed: None,
    },
};

/// State: the last input and the energy integrals.
#[derive(Clone, Debug)]
pub struct SpringDamper {
    k: f64,
    c: f64,
    q: f64,
    v: f64,
    work: f64,
    absorbed: f64,
}

impl SpringDamper {
    fn force(&self) -> f64 {
        self.k * self.q + self.c * self.v
    }
}

impl CouplingModel for SpringDamper {
    fn variants() -> &'static [&'static ModelMeta] {
        static VARIANTS: [&ModelMeta; 1] = [&META];
        &VARIANTS
    }

    fn new(values: &[f64]) -> Result<Self, String> {
        if values[K] <= 0.0 {
            return Err(format!("k = {} N/m: must be > 0", values[K]));
        }
        let q0 = values[coupling::Q];
        // W starts at the energy stored by the start displacement, so W = E_abs + E_stored.
        Ok(SpringDamper { k: values[K], c: values[C], q: q0, v: values[coupling::V], work: 0.5 * values[K] * q0 * q0, absorbed: 0.0 })
    }

    fn max_substep(&self) -> f64 {
        // Exact for any step: the velocity is constant within a step.
        f64::INFINITY
    }

    fn substep(&mut self, inputs: &[f64], dt: f64) {
        let (q, v) = (inputs[0], inputs[1]);
        // Spring work exactly, damper work c·v² over the step (v constant within it).
        let spring = 0.5 * self.k * (q * q - self.q * self.q);
        let damper = self.c * v * v * dt;
        self.work += spring + damper;
        self.absorbed += damper;
        self.q = q;
        self.v = v;
    }

    fn write_outputs(&self, values: &mut [f64]) {
        let stored = 0.5 * self.k * self.q * self.q;
        let o =
            coupling::Outputs { force: self.force(), work: self.work, absorbed: self.absorbed, power: self.c * self.v * self.v, stored };
        coupling::write_interface(values, &o);
    }

    fn save_state(&self) -> Vec<f64> {
        vec![self.q, self.v, self.work, self.absorbed]
    }

    fn load_state(&mut self, s: &[f64]) -> Result<(), String> {
        let &[q, v, work, absorbed] = s else {
            return Err(format!("expected 4 state values, got {}", s.len()));
        };
        if s.iter().any(|x| !x.is_finite()) {
            return Err("state holds a non-finite value".into());
        }
        (self.q, self.v, self.work, self.absorbed) = (q, v, work, absorbed);
        Ok(())
    }
}
