//! The one coupling interface of every one-dimensional railfmu FMU.
//!
//! A coupling FMU sits between body 1 and body 2 along one axis:
//! * input `q = x1 − x2` [m]: relative displacement (positive = extension, tension);
//! * input `v = dq/dt` [m/s]: relative velocity; within a communication step the
//!   FMU moves `q` as `q + v·τ`, so set both at every communication point;
//! * output `S` [N]: the coupling force, positive in tension. It acts as `−S` on
//!   body 1 and `+S` on body 2, so the power into the element is `S·v`;
//! * outputs `W` (work done on the element, `∫S·v dt`), `E_abs` (energy dissipated
//!   in it), `P_diss` (dissipated power) and `E_stored` (elastic energy it still holds),
//!   so that `W = E_abs + E_stored` at every instant.
//!
//! These seven variables have the same names, value references (0-6), units and
//! meaning in every FMU of the project, so a host swaps one gear for another without
//! rewiring. Model-specific variables follow from value reference 7 on.

use crate::fmi::meta::{Causality, VarType, Variable};

/// Value references of the common interface.
pub const Q: usize = 0;
pub const V: usize = 1;
pub const S: usize = 2;
pub const W: usize = 3;
pub const E_ABS: usize = 4;
pub const P_DISS: usize = 5;
pub const E_STORED: usize = 6;
/// First value reference free for model-specific variables.
pub const FIRST_MODEL_VR: usize = 7;

/// The range every displacement input accepts [m]: far beyond any coupling's travel,
/// and small enough that no force or energy overflows.
pub const DISPLACEMENT_LIMIT: f64 = 100.0;
/// The range every rate input accepts [m/s].
pub const RATE_LIMIT: f64 = 1000.0;

/// A displacement input (with its rate) or a rate input, within the limits above.
pub const fn input(
    name: &'static str,
    unit: &'static str,
    display: &'static str,
    rate: Option<&'static str>,
    description: &'static str,
) -> Variable {
    let limit = if rate.is_some() { DISPLACEMENT_LIMIT } else { RATE_LIMIT };
    Variable {
        name,
        ty: VarType::Real,
        causality: Causality::Input,
        start: 0.0,
        min: Some(-limit),
        max: Some(limit),
        unit,
        display_unit: display,
        description,
        rate,
        feedthrough: false,
        depends_on: None,
        enumeration: None,
    }
}

/// The common variables, in value-reference order; a model's table starts with them.
pub const INTERFACE: [Variable; 7] = [
    input(
        "q",
        "m",
        "mm",
        Some("v"),
        "Relative displacement q = x1 - x2 of the coupled bodies (positive = extension/tension, negative = compression)",
    ),
    input("v", "m/s", "", None, "Relative velocity v = dq/dt = v1 - v2; within a step q moves as q + v*tau"),
    Variable::output(
        "S",
        "N",
        "kN",
        None,
        true,
        "Coupling force, positive in tension: acts as -S on body 1 and +S on body 2; power into the element is S*v",
    ),
    Variable::output("W", "J", "kJ", None, true, "Work done on the coupling by the bodies, integral of S*v dt"),
    Variable::output("E_abs", "J", "kJ", Some(0.0), true, "Energy absorbed (dissipated) in the coupling since the start"),
    // Power of the last sub-step of positive length: an instantaneous displacement has none.
    Variable::output("P_diss", "W", "kW", Some(0.0), true, "Dissipated power at the end of the last step").depending_on(&[]),
    Variable::output("E_stored", "J", "kJ", Some(0.0), true, "Elastic energy still stored in the coupling (W = E_abs + E_stored)"),
];

/// A model's variable table: the interface followed by `extra`. `N` must be
/// `7 + extra.len()` (checked at compile time when used in a `const`).
pub const fn table<const N: usize>(extra: &[Variable]) -> [Variable; N] {
    assert!(N == INTERFACE.len() + extra.len(), "table length must be 7 + extra.len()");
    let mut out = [INTERFACE[0]; N];
    let mut i = 0;
    while i < N {
        out[i] = if i < INTERFACE.len() { INTERFACE[i] } else { extra[i - INTERFACE.len()] };
        i += 1;
    }
    out
}

/// `E_abs` of a coupling whose net absorbed energy can fall: a gas that exchanges heat
/// turns some of the heat of a warmer wall back into work, and a receiver gives back gas
/// it took (chapters 7, 8). No lower bound: the conformance suites check that E_abs never
/// decreases only where it keeps `min = 0`.
pub const NET_ABSORBED: Variable = Variable::output(
    "E_abs",
    "J",
    "kJ",
    None,
    true,
    "Net energy absorbed since the start, W - E_stored: dissipation less the work that heat from a warmer wall (or gas from a receiver) gives back, so it can fall",
);

/// `table` with [`NET_ABSORBED`] in place of the interface's `E_abs`.
pub const fn with_net_absorbed<const N: usize>(mut t: [Variable; N]) -> [Variable; N] {
    t[E_ABS] = NET_ABSORBED;
    t
}

/// The sign of a change from `from` to `to`: 1, −1, or 0 when it stays (the direction a
/// seal's friction opposes).
pub fn direction(from: f64, to: f64) -> f64 {
    if to > from {
        1.0
    } else if to < from {
        -1.0
    } else {
        0.0
    }
}

/// The common outputs of a coupling at one instant.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Outputs {
    /// Coupling force S [N], positive in tension.
    pub force: f64,
    /// Work done on the element W [J].
    pub work: f64,
    /// Energy dissipated E_abs [J].
    pub absorbed: f64,
    /// Dissipated power P_diss [W].
    pub power: f64,
    /// Elastic energy E_stored [J].
    pub stored: f64,
}

/// Writes the common outputs.
pub fn write_interface(values: &mut [f64], o: &Outputs) {
    values[S] = o.force;
    values[W] = o.work;
    values[E_ABS] = o.absorbed;
    values[P_DISS] = o.power;
    values[E_STORED] = o.stored;
}

/// The interface as an HTML fragment for every FMU's documentation page.
pub const INTERFACE_HTML: &str = "<p>Body 1 and body 2 are coupled along one axis. Inputs: \
<code>q = x1 - x2</code> [m] (positive = extension/tension) and <code>v = dq/dt</code> [m/s]; within a \
communication step the FMU moves <code>q</code> as <code>q + v&middot;&tau;</code>, so the host sets both at every \
communication point. Output <code>S</code> [N] is positive in tension and acts as <code>-S</code> on body 1 and \
<code>+S</code> on body 2: the power into the element is <code>S&middot;v</code>. Draft gears act alike in tension \
and compression, <code>S(-q) = -S(q)</code>. Energy outputs: <code>W = &int;S&middot;v dt</code> (work done on the \
element), <code>E_abs</code> (dissipated), <code>E_stored</code> (elastic), with <code>W = E_abs + E_stored</code>, and \
<code>P_diss</code> (dissipated power). These seven variables have value references 0-6 and the same names, units and \
meaning in every one-directional railfmu FMU (every FMU with the inputs <code>q</code> and <code>v</code>).</p>";

/// The interface section of a documentation page: the common one-directional interface
/// where the model has it, otherwise the model's own inputs and outputs from its table.
pub fn interface_html(meta: &crate::fmi::meta::ModelMeta) -> String {
    if has_interface(meta) {
        return INTERFACE_HTML.to_string();
    }
    use crate::fmi::meta::Causality;
    let list = |c: Causality| -> String {
        let items: Vec<String> = meta
            .variables
            .iter()
            .enumerate()
            .filter(|(_, v)| v.causality == c)
            .map(|(vr, v)| format!("<code>{}</code> (vr {vr})", v.name))
            .collect();
        items.join(", ")
    };
    let rates: Vec<String> = meta
        .variables
        .iter()
        .filter_map(|v| v.rate.map(|r| format!("<code>{}</code> moves as <code>{0} + {r}&middot;&tau;</code>", v.name)))
        .collect();
    format!(
        "<p>This FMU acts in more than one direction and does <b>not</b> have the one-directional interface of the other \
railfmu FMUs (<code>q</code>, <code>v</code>, <code>S</code> at value references 0-2): wire it by the names and value references \
below. Inputs: {}. Within a communication step {}, so the host sets every displacement and its rate at every \
communication point. Outputs: {}. The energy outputs keep <code>W = E_abs + E_stored</code>.</p>",
        list(Causality::Input),
        rates.join("; "),
        list(Causality::Output)
    )
}

/// Whether a model carries this interface (a one-directional coupling FMU).
pub fn has_interface(meta: &crate::fmi::meta::ModelMeta) -> bool {
    meta.variables.len() >= INTERFACE.len()
        && meta.variables.iter().zip(INTERFACE.iter()).all(|(a, b)| a.name == b.name && a.causality == b.causality)
}
