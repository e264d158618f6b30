//! `VariableGasMassGear`: the draft gear of chapter 8 (Figure 8.1) as an FMU with the
//! coupling interface; `n_gears` identical gears in series, as for the other gears.
//!
//! Chapter 8 describes the gear and its model but prints no parameter set, so the
//! defaults are a documented design of the size of the GA-500 (each variable says where
//! its value comes from): F0 = 0.02 m², stroke 120 mm, the working chamber 2.6 l at
//! 2.5 MPa (S_in = 50 kN), the receiver 4 l at 5 MPa ("several times higher", line
//! 1849), the maximum pressure valve at 8 MPa (S_GR = 160 kN, above the receiver as
//! line 1849 requires), the minimum pressure valve at the filling pressure (it "maintains
//! the nominal pressure level", line 1850), seal friction κ = 0.1 of rubber seals (line
//! 1960).

use super::{Gear, Mode, Params, Valve};
use crate::coupling;
use crate::fmi::meta::{ModelDocs, ModelMeta, Variable};
use crate::fmi::{CouplingModel, Event};
use crate::gas::nitrogen::MOLAR_MASS;
use crate::gas::{Law, RangeWatch};
use crate::thermal::{ThermalNode, ThermalParams};

const fn par(name: &'static str, start: f64, min: f64, max: f64, unit: &'static str, display: &'static str, d: &'static str) -> Variable {
    Variable::parameter(name, start, min, max, unit, display, d)
}

const fn out(name: &'static str, unit: &'static str, display: &'static str, min: Option<f64>, d: &'static str) -> Variable {
    Variable::output(name, unit, display, min, true, d)
}

const N_VARS: usize = 52;

const VARIABLES: [Variable; N_VARS] = coupling::with_net_absorbed(coupling::table(&[
    out(
        "x_gear",
        "m",
        "mm",
        Some(0.0),
        "Travel x of the power piston of one gear, closed at `stroke` (the working chamber's volume V_1 = V_10 - F0*x, (8.3))",
    ),
    out("m_gas_1", "kg", "g", Some(0.0), "Gas mass in the working chamber 1 (8.13)"),
    out("p_gas_1", "Pa", "MPa", Some(0.0), "Gas pressure in the working chamber 1 (8.28)"),
    out("T_gas_1", "K", "degC", Some(0.0), "Gas temperature in the working chamber 1 (8.26)"),
    out("m_gas_2", "kg", "g", Some(0.0), "Gas mass in the receiver 2 (8.14)"),
    out("p_gas_2", "Pa", "MPa", Some(0.0), "Gas pressure in the receiver 2 (8.29)"),
    out("T_gas_2", "K", "degC", Some(0.0), "Gas temperature in the receiver 2 (8.27)"),
    out(
        "G_valve",
        "kg/s",
        "g/s",
        None,
        "Gas mass flow through valve 11 in the last sub-step, positive from chamber 1 into the receiver (8.38)",
    ),
    out(
        "choked",
        "",
        "",
        Some(0.0),
        "1 when that flow was critical (outlet to inlet pressure below the critical ratio, Figure 8.3), else 0",
    ),
    out("T_housing", "K", "degC", Some(0.0), "Temperature of housing and oil: the wall of (8.18)-(8.19)"),
    out("Q_ambient", "J", "kJ", None, "Heat given off to the car (ambient) by all gears"),
    Variable::integer_parameter("n_gears", 2, 1, 4, "Identical gears in series in the coupling (2: the gears of two cars)"),
    par("plunger_area", 0.02, 1e-4, 1.0, "m2", "cm2", "Power piston area F0 (8.1) (design choice: 160 mm bore)"),
    par("stroke", 0.12, 1e-3, 1.0, "m", "mm", "Stroke Delta of the power piston to closure (design choice)"),
    par("k_liquid", 320e6, 1e5, 1e12, "N/m", "MN/m", "Stiffness of the liquid column (as the GA-500's k_f, line 1651)"),
    par("k_k", 1e12, 1e5, 1e13, "N/m", "MN/m", "Structure element k in series (default stiff)"),
    par("kappa_0", 0.05, 0.0, 0.9, "", "", "Seal friction of the sleeve in the housing (fluoroplastic, 0.05, line 1960)"),
    par(
        "kappa",
        0.1,
        0.0,
        0.9,
        "",
        "",
        "Seal friction of the floating piston, band on the gas force, heat into gas 1 (8.20) (rubber, 0.1, line 1960)",
    ),
    par("volume_1", 2.6e-3, 1e-6, 1.0, "m3", "l", "Rest volume V_10 of the working chamber 1 (8.3) (design choice)"),
    par("p0_1", 2.5e6, 1e4, 50e6, "Pa", "MPa", "Filling (nominal) pressure of chamber 1 at T_fill: S_in = F0*p0_1 (Figure 8.2)"),
    par("volume_2", 4e-3, 1e-6, 1.0, "m3", "l", "Volume V_20 of the receiver 2 (8.3) (design choice)"),
    par("p0_2", 5e6, 1e4, 100e6, "Pa", "MPa", "Filling pressure of the receiver at T_fill (several times p0_1, line 1849)"),
    par("T_fill", 293.15, 150.0, 500.0, "K", "degC", "Temperature at which the chambers were filled to p0_1, p0_2"),
    par(
        "p_max",
        8e6,
        1e4,
        100e6,
        "Pa",
        "MPa",
        "Setting of the maximum pressure valve, above p0_2 (line 1849): S_GR = F0*p_max (Figure 8.2)",
    ),
    par("area_max", 30e-6, 0.0, 1e-2, "m2", "mm2", "Flow area f of the fully open maximum pressure valve (8.38) (design choice)"),
    par("p_min", 2.5e6, 1e4, 100e6, "Pa", "MPa", "Setting of the minimum pressure valve: the nominal pressure of chamber 1 (line 1850)"),
    par("area_min", 10e-6, 0.0, 1e-2, "m2", "mm2", "Flow area f of the fully open minimum pressure valve (8.38) (design choice)"),
    par("valve_band", 0.05, 1e-4, 1.0, "", "", "Pressure beyond the setting, as a fraction of it, at which a valve is fully open"),
    par("xi_valve", 2.0, 1.0, 100.0, "", "", "Resistance coefficient xi of the valve channel (8.38) (a sharp-edged passage)"),
    par(
        "beta_in",
        1.5e6,
        1.0,
        1e12,
        "N.s2/m2",
        "kN.s2/m2",
        "Resistance of the control port 7 on the forward stroke, reduced to F0 (1.5 MN at 1 m/s: two gears at a 2 m/s impact)",
    ),
    par("beta_out", 0.375e6, 1.0, 1e12, "N.s2/m2", "kN.s2/m2", "Resistance of the control port 7 on the back stroke"),
    par("S_safety", 1.5e6, 0.0, 1e8, "N", "MN", "Hydraulic force S_g at which the safety valve 4 opens (Figure 8.2) (design choice)"),
    par("beta_safety", 0.02e6, 1.0, 1e12, "N.s2/m2", "kN.s2/m2", "Resistance of the open safety valve, reduced to F0 (design choice)"),
    Variable::integer_parameter(
        "gas_law",
        2,
        0,
        5,
        "Gas law: 0 ideal, 1 nitrogen Table 5.1, 2 approximation (8.40), 3 Van der Waals, 4 Dieterici, 5 the choice at each moment of chapters 5 and 7 (ideal, Van der Waals, Dieterici by V against nu*b, blended across each switch)",
    ),
    Variable::integer_parameter("thermal", 2, 0, 2, "Thermal mode: 0 adiabatic, 1 isothermal, 2 heat exchange (8.17)-(8.27)"),
    par("alpha_gas_1", 5.0, 0.0, 1e5, "W/K", "", "Heat transfer alpha_g1 of gas 1 to the wall (8.18) (150 W/m2K x 0.033 m2)"),
    par("alpha_gas_2", 8.0, 0.0, 1e5, "W/K", "", "Heat transfer alpha_g2 of the receiver gas to the wall (8.19) (150 W/m2K x 0.055 m2)"),
    par("alpha_ex", 2.0, 0.0, 1e5, "W/K", "", "Heat exchange alpha_EX between the two gases through the intermediate bottom (8.17)"),
    par("C_housing", 4e4, 1.0, 1e8, "J/K", "kJ/K", "Heat capacity of housing and oil of one gear (about 80 kg of steel)"),
    par("alpha", 10.0, 0.0, 1e6, "W/K", "", "Heat transfer of one gear's housing to the car (ambient)"),
    par("T_ambient", 293.15, 150.0, 500.0, "K", "degC", "Ambient (car) temperature T_ext (8.18)"),
    par("T_start", 293.15, 150.0, 500.0, "K", "degC", "Temperature of gas and housing at the start"),
    par("h_max", 1e-3, 1e-7, 1e-2, "s", "ms", "Largest internal sub-step"),
    par(
        "tolerance",
        3e-7,
        0.0,
        1e-3,
        "m",
        "mm",
        "Local error bound of one sub-step as piston travel (error control; the valve's gas flow as the travel that changes gas 1 alike); 0: fixed sub-steps of h_max",
    ),
    crate::models::yoke::ARRANGEMENT,
]));

crate::value_refs!(
    &VARIABLES;
    X_GEAR = "x_gear",
    M_GAS_1 = "m_gas_1",
    P_GAS_1 = "p_gas_1",
    T_GAS_1 = "T_gas_1",
    M_GAS_2 = "m_gas_2",
    P_GAS_2 = "p_gas_2",
    T_GAS_2 = "T_gas_2",
    G_VALVE = "G_valve",
    CHOKED = "choked",
    T_HOUSING = "T_housing",
    Q_AMBIENT = "Q_ambient",
    N_GEARS = "n_gears",
    AREA = "plunger_area",
    STROKE = "stroke",
    K_LIQUID = "k_liquid",
    K_K = "k_k",
    KAPPA_0 = "kappa_0",
    KAPPA = "kappa",
    VOLUME_1 = "volume_1",
    P0_1 = "p0_1",
    VOLUME_2 = "volume_2",
    P0_2 = "p0_2",
    T_FILL = "T_fill",
    P_MAX = "p_max",
    AREA_MAX = "area_max",
    P_MIN = "p_min",
    AREA_MIN = "area_min",
    BAND = "valve_band",
    XI = "xi_valve",
    BETA_IN = "beta_in",
    BETA_OUT = "beta_out",
    S_SAFETY = "S_safety",
    BETA_SAFETY = "beta_safety",
    GAS_LAW = "gas_law",
    THERMAL = "thermal",
    ALPHA_GAS_1 = "alpha_gas_1",
    ALPHA_GAS_2 = "alpha_gas_2",
    ALPHA_EX = "alpha_ex",
    C_HOUSING = "C_housing",
    ALPHA = "alpha",
    T_AMBIENT = "T_ambient",
    T_START = "T_start",
    H_MAX = "h_max",
    TOLERANCE = "tolerance",
);

pub static META: ModelMeta = ModelMeta {
    model_identifier: "VariableGasMassGear",
    model_name: "railfmu.VariableGasMassGear",
    description: "Hydro-gas draft gear with a variable gas quantity in its working chamber (monograph chapter 8): gas masses, pressures and temperatures of working chamber and receiver as states",
    variables: &VARIABLES,
    units: crate::models::units::RAILWAY,
    default_stop_time: 2.0,
    default_step_size: 1e-3,
    kind: crate::fmi::meta::DeviceKind::DraftGear,
    docs: ModelDocs {
        summary: "The sleeve presses oil through the control port behind a floating piston that compresses nitrogen in the working \
chamber. Above the setting of the maximum pressure valve gas passes into the receiver, which caps the gas force at S_GR = F0*p_max; on \
the way back the minimum pressure valve refills the working chamber from the receiver to its nominal pressure, so the gear always returns \
with the force S_in. At impacts the throttled oil adds its resistance, capped by the safety valve at S_g. The gas flow through the \
valves is the real-gas flow of (8.30)-(8.38), critical (choked) below the critical pressure ratio. In a yoke (arrangement 0, the default) the gear is compressed by |q| in draft and buff alike; \
n_gears gears in series.",
        source: "Manashkin, Myamlin, Prikhodko (2007), chapter 8 (lines 1828-2164), invention [148]; parameters are a documented design \
(the chapter prints none).",
        equations: &[
            ("(4.3), (4.27)", "S = k*(u - x); S/(1 + kappa_0 sign du/dt) - F0*p_1*(1 +/- kappa) = beta*dx/dt*|dx/dt| (+ the safety valve beyond S_g)."),
            ("(8.1), (8.3)", "S_R = F0*p_1; V_1 = V_10 - F0*x, V_2 = V_20."),
            ("(8.2), (8.40)", "p_i V_i = z(p_i, T_i) nu_i R T_i, z by (8.40) by default (or Table 5.1, ideal, Van der Waals, Dieterici)."),
            ("(8.10), (8.13)-(8.14)", "d nu_1/dt = -G_v, d nu_2/dt = G_v."),
            ("(8.11)-(8.12)", "First approximation: the isentrope per mole, dT/dv = -T (dp/dT)_v / C_v, of the gas that stays or is compressed by the inflow."),
            ("(8.15)-(8.16)", "The receiving chamber gains G_v*(h_source - h_own)*dt; h = C_v T + u_res + p V/nu (C_p*(T_1 - T_2) for the ideal gas)."),
            ("(8.17)-(8.27)", "Heat between the gases -alpha_EX (T_1 - T_2) dt, to the wall -alpha_gi (T_ai/2 + T_i/2 - T_wall) dt, seal friction and throttling into gas 1; T_i = T_ai + dQ_i/(nu_i C_v)."),
            ("(8.30)-(8.31)", "p (v - b) = R T for the flow, b = (z(p_mean, T) - 1) R T / p_mean."),
            ("(8.34)-(8.37)", "Jet density rho(sigma) = rho sigma^(1/k)/(1 - b rho/mu (1 - sigma^(1/k))); v^2 = 2 p/rho [k/(k-1)(1 - b rho/mu)(1 - sigma^((k-1)/k)) + b rho/mu (1 - sigma)] (the solution of (8.36); (8.37) as printed has a sign and a factor 2 wrong)."),
            ("(8.38)", "G = xi^(-1/2) f rho(sigma) v(sigma), held at its maximum below the critical ratio sigma_cr (0.528 for the ideal gas)."),
            ("stepping", "Backward-Euler sub-steps for the piston, the gas force linearised by its stiffness along the isentrope; the \
valve's gas flow explicit, at most half of what would close it; sub-steps by error control, local error below `tolerance` as piston \
travel (3e-7 m: a 2 m/s collision's peak force within 0.15 % of a 10 us grid)."),
            ("energy", "E_stored = liquid and element k + the work gas 1 returns expanding with the valves shut; E_abs = W - E_stored (throttling of oil \
and gas, friction, heat given off, and the energy moved into the receiver)."),
        ],
        defaults: "<ul><li>Chapter 8 gives no numbers: F0, stroke, volumes, valve settings and areas, port resistances are a design of \
GA-500 size, each documented with its variable.</li><li>Valve settings follow lines 1849-1850: p_max above the receiver's pressure, p_min \
the nominal pressure.</li><li>kappa: rubber 0.1, fluoroplastic 0.05 (line 1960).</li></ul>",
        example: "Slow compression (isothermal, line 1 of Figure 8.2): the force rises from S_in = 50 kN and levels at S_GR = 160 kN while \
gas passes into the receiver; on release the gear returns, refilled to its nominal pressure. At 2 m/s the oil's resistance adds up to \
S_g = 1.5 MN.",
        computed: None,
    },
};

/// The parameters of one gear, every one checked.
pub fn params(values: &[f64]) -> Result<Params, String> {
    let law = Law::from_parameter(values[GAS_LAW])?;
    let f0 = values[AREA];
    let (v1, v2) = (values[VOLUME_1], values[VOLUME_2]);
    let stroke = values[STROKE];
    if f0 * stroke >= v1 {
        return Err(format!(
            "plunger_area*stroke = {} m3 must be < volume_1 = {v1} m3 (the piston would close the working chamber)",
            f0 * stroke
        ));
    }
    let (p01, p02, p_max, p_min) = (values[P0_1], values[P0_2], values[P_MAX], values[P_MIN]);
    if p_max <= p02 {
        return Err(format!("p_max = {p_max} Pa must be above the receiver's filling p0_2 = {p02} Pa (line 1849)"));
    }
    if p_min >= p_max {
        return Err(format!("p_min = {p_min} Pa must be below p_max = {p_max} Pa"));
    }
    let (t_fill, t_start) = (values[T_FILL], values[T_START]);
    let mut moles = [0.0; 2];
    for (i, (p0, v)) in [(p01, v1), (p02, v2)].into_iter().enumerate() {
        let g = crate::gas::GasSpec::filled_at(law.clone(), v, p0, t_fill, t_start, crate::gas::Thermal::Adiabatic)
            .map_err(|e| format!("chamber {}: {e}", i + 1))?;
        moles[i] = g.moles;
    }
    let mode = match values[THERMAL] as i64 {
        0 => Mode::Adiabatic,
        1 => Mode::Isothermal,
        2 => Mode::Exchange,
        c => return Err(format!("thermal = {c}: must be 0, 1 or 2")),
    };
    let (k_k, k_lq) = (values[K_K], values[K_LIQUID]);
    let band = values[BAND];
    Ok(Params {
        law,
        mode,
        plunger_area: f0,
        stroke,
        k_series: k_k * k_lq / (k_k + k_lq),
        kappa_0: values[KAPPA_0],
        kappa: values[KAPPA],
        volume: [v1, v2],
        moles,
        t_start,
        max_valve: Valve { set: p_max, band, area: values[AREA_MAX] },
        min_valve: Valve { set: p_min, band, area: values[AREA_MIN] },
        xi: values[XI],
        beta_in: values[BETA_IN],
        beta_out: values[BETA_OUT],
        safety_force: values[S_SAFETY],
        beta_safety: values[BETA_SAFETY],
        alpha_gas: [values[ALPHA_GAS_1], values[ALPHA_GAS_2]],
        alpha_exchange: values[ALPHA_EX],
        housing: ThermalParams { capacity: values[C_HOUSING], conductance: values[ALPHA], ambient: values[T_AMBIENT] },
        tolerance: values[TOLERANCE],
    })
}

/// The FMU model: `n_gears` identical gears in series.
#[derive(Clone, Debug)]
pub struct VariableGasMassGear {
    g: Gear,
    n: f64,
    h_max: f64,
    watch: RangeWatch<2>,
    events: Vec<Event>,
}

impl CouplingModel for VariableGasMassGear {
    fn variants() -> &'static [&'static ModelMeta] {
        static VARIANTS: [&ModelMeta; 1] = [&META];
        &VARIANTS
    }

    fn new(values: &[f64]) -> Result<Self, String> {
        let mut g = Gear::new(params(values)?)?;
        let n = values[N_GEARS];
        g.move_to(-values[coupling::Q] / n, 0.0);
        if let Some(why) = &g.failure {
            return Err(format!("at the start displacement q = {} m: {why}", values[coupling::Q]));
        }
        Ok(VariableGasMassGear { g, n, h_max: values[H_MAX], watch: RangeWatch::default(), events: Vec::new() })
    }

    fn max_substep(&self) -> f64 {
        self.h_max
    }

    fn substep(&mut self, inputs: &[f64], dt: f64) {
        self.g.move_to(-inputs[0] / self.n, dt);
        for (i, s) in self.g.gas.iter().enumerate() {
            if let Some(text) = self.watch.check(i, self.g.p.law.as_law(), s.pressure, s.temperature) {
                self.events.push(Event::warning(text));
            }
        }
    }

    fn write_outputs(&self, values: &mut [f64]) {
        let (g, n) = (&self.g, self.n);
        values[coupling::S] = -g.s;
        values[coupling::W] = n * g.work;
        values[coupling::P_DISS] = n * g.power;
        values[X_GEAR] = g.x;
        let [g1, g2] = g.gas;
        (values[M_GAS_1], values[P_GAS_1], values[T_GAS_1]) = (MOLAR_MASS * g1.moles, g1.pressure, g1.temperature);
        (values[M_GAS_2], values[P_GAS_2], values[T_GAS_2]) = (MOLAR_MASS * g2.moles, g2.pressure, g2.temperature);
        values[G_VALVE] = MOLAR_MASS * g.flow;
        values[CHOKED] = f64::from(u8::from(g.choked));
        values[T_HOUSING] = g.housing.temperature;
        values[Q_AMBIENT] = n * g.housing.heat_lost;
    }

    /// Gas 1's returnable work is an integral along its isentrope.
    const DEFERRED_OUTPUTS: &'static [usize] = &[coupling::E_ABS, coupling::E_STORED];

    fn write_deferred_outputs(&self, values: &mut [f64]) {
        let stored = self.g.stored();
        values[coupling::E_STORED] = self.n * stored;
        values[coupling::E_ABS] = self.n * (self.g.work - stored);
    }

    fn save_state(&self) -> Vec<f64> {
        let g = &self.g;
        let mut s = vec![g.u, g.x, g.s, g.work, g.power, g.flow, f64::from(u8::from(g.choked)), g.housing.temperature, g.housing.heat_lost];
        for c in &g.gas {
            s.extend([c.moles, c.volume, c.temperature, c.pressure]);
        }
        s.extend(self.watch.warned.map(|w| f64::from(u8::from(w))));
        s.extend([g.next_dt, g.last_dt, g.last_rate]);
        s
    }

    fn load_state(&mut self, s: &[f64]) -> Result<(), String> {
        if s.len() != 22 {
            return Err(format!("expected 22 state values, got {}", s.len()));
        }
        if s.iter().any(|x| !x.is_finite()) || !(0.0..=self.g.p.stroke).contains(&s[1]) || s[7] <= 0.0 || s[19] < 0.0 || s[20] < 0.0 {
            return Err("state outside the model's domain".into());
        }
        let gas = &s[9..17];
        if gas.chunks(4).any(|c| c[0] <= 0.0 || c[1] <= 0.0 || c[2] <= 0.0 || c[3] < 0.0) {
            return Err("state outside the model's domain (gas moles, volume, temperature or pressure)".into());
        }
        let g = &mut self.g;
        (g.u, g.x, g.s, g.work, g.power, g.flow, g.choked) = (s[0], s[1], s[2], s[3], s[4], s[5], s[6] != 0.0);
        g.housing = ThermalNode::restored(s[7], s[8]);
        for (c, v) in g.gas.iter_mut().zip(gas.chunks(4)) {
            *c = super::Gas { moles: v[0], volume: v[1], temperature: v[2], pressure: v[3] };
        }
        self.watch.warned = [s[17] != 0.0, s[18] != 0.0];
        (g.next_dt, g.last_dt, g.last_rate) = (s[19], s[20], s[21]);
        g.failure = None;
        Ok(())
    }

    fn take_events(&mut self) -> Vec<Event> {
        std::mem::take(&mut self.events)
    }

    fn failure(&self) -> Option<String> {
        self.g.failure.clone()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn defaults() -> Vec<f64> {
        VARIABLES.iter().map(|v| v.start).collect()
    }

    #[test]
    fn bad_settings_are_named() {
        let mut v = defaults();
        v[P_MAX] = 4e6;
        let e = VariableGasMassGear::new(&v).unwrap_err();
        assert!(e.contains("p_max") && e.contains("p0_2"), "{e}");
        let mut v = defaults();
        v[VOLUME_1] = 1e-3;
        let e = VariableGasMassGear::new(&v).unwrap_err();
        assert!(e.contains("volume_1"), "{e}");
        let mut v = defaults();
        v[GAS_LAW] = 7.0;
        assert!(VariableGasMassGear::new(&v).unwrap_err().contains("gas_law"));
    }

    #[test]
    fn the_defaults_make_a_gear() {
        let m = VariableGasMassGear::new(&defaults()).unwrap();
        let s_in = m.g.gas_force();
        assert!((s_in / 50e3 - 1.0).abs() < 1e-6, "S_in = {s_in}");
    }
}
