//! Static description of a model: the single source from which both the binary's
//! value-reference table and the generated `modelDescription.xml` are made.
//!
//! Value references are the positions of the variables in [`ModelMeta::variables`];
//! the instance keeps every variable's value in one `Vec<f64>` indexed by them.

use crate::hash::fnv1a_128;

/// FMI 2.0 base type of a variable.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum VarType {
    Real,
    Integer,
}

/// FMI 2.0 causality (the subset our coupling models use).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Causality {
    /// Fixed parameter: set before initialization, validated at `fmi2ExitInitializationMode`.
    Parameter,
    Input,
    Output,
}

impl Causality {
    pub fn as_str(self) -> &'static str {
        match self {
            Causality::Parameter => "parameter",
            Causality::Input => "input",
            Causality::Output => "output",
        }
    }
}

/// One model variable. All physical values are SI; `display_unit` names the monograph's unit.
#[derive(Clone, Copy, Debug)]
pub struct Variable {
    pub name: &'static str,
    pub ty: VarType,
    pub causality: Causality,
    /// Start value (parameters, inputs) or the value reported before the first step (outputs).
    pub start: f64,
    pub min: Option<f64>,
    pub max: Option<f64>,
    /// Name of a unit in the model's [`ModelMeta::units`] ("1" for dimensionless Reals,
    /// "" for Integers).
    pub unit: &'static str,
    pub display_unit: &'static str,
    pub description: &'static str,
    /// For an input displacement: the name of the input that is its rate. Within a
    /// communication step the layer moves such inputs as `q(t+τ) = q + v·τ`.
    pub rate: Option<&'static str>,
    /// For outputs: whether the value depends on the inputs at the same instant
    /// (direct feedthrough), which is what `<ModelStructure>` declares. By default an
    /// output follows the displacement inputs only: the layer applies new inputs between
    /// steps as an instantaneous displacement, in which rates act on nothing.
    pub feedthrough: bool,
    /// With `feedthrough`: the inputs it depends on, by name, where not the default.
    pub depends_on: Option<&'static [&'static str]>,
    /// For an Integer that codes named states: its enumeration type (declared in
    /// `<TypeDefinitions>`, served through `fmi2GetInteger`).
    pub enumeration: Option<&'static Enumeration>,
}

/// Constants holding value references by variable name, checked at compile time:
/// `value_refs!(&VARIABLES; STROKE = "stroke", T_GAS_1 = "T_gas_1");`.
#[macro_export]
macro_rules! value_refs {
    ($table:expr; $($c:ident = $n:literal),* $(,)?) => { $(const $c: usize = $crate::fmi::meta::vr_of($table, $n);)* };
}

/// The value reference of the variable `name` in `table`, resolved at compile time:
/// `const K: usize = vr_of(&VARIABLES, "k");` ties a model's constants to its table's
/// order (a name that is not there stops the build).
pub const fn vr_of(table: &[Variable], name: &str) -> usize {
    let mut i = 0;
    while i < table.len() {
        if str_eq(table[i].name, name) {
            return i;
        }
        i += 1;
    }
    panic!("vr_of: no variable of that name in the table")
}

/// String equality usable in constants.
pub const fn str_eq(a: &str, b: &str) -> bool {
    let (a, b) = (a.as_bytes(), b.as_bytes());
    if a.len() != b.len() {
        return false;
    }
    let mut i = 0;
    while i < a.len() {
        if a[i] != b[i] {
            return false;
        }
        i += 1;
    }
    true
}

/// An FMI 2.0 enumeration type: items numbered 0, 1, 2, ... in order.
#[derive(Clone, Copy, Debug)]
pub struct Enumeration {
    pub name: &'static str,
    /// (item name, description) in value order.
    pub items: &'static [(&'static str, &'static str)],
}

/// The unit of dimensionless Real variables.
pub const DIMENSIONLESS: &str = "1";

const fn real_unit(unit: &'static str) -> &'static str {
    if unit.is_empty() {
        DIMENSIONLESS
    } else {
        unit
    }
}

impl Variable {
    /// A Real parameter with its physical bounds.
    pub const fn parameter(
        name: &'static str,
        start: f64,
        min: f64,
        max: f64,
        unit: &'static str,
        display_unit: &'static str,
        description: &'static str,
    ) -> Self {
        Variable {
            name,
            ty: VarType::Real,
            causality: Causality::Parameter,
            start,
            min: Some(min),
            max: Some(max),
            unit: real_unit(unit),
            display_unit,
            description,
            rate: None,
            feedthrough: false,
            depends_on: None,
            enumeration: None,
        }
    }

    /// An Integer parameter with bounds.
    pub const fn integer_parameter(name: &'static str, start: i32, min: i32, max: i32, description: &'static str) -> Self {
        Variable {
            name,
            ty: VarType::Integer,
            causality: Causality::Parameter,
            start: start as f64,
            min: Some(min as f64),
            max: Some(max as f64),
            unit: "",
            display_unit: "",
            description,
            rate: None,
            feedthrough: false,
            depends_on: None,
            enumeration: None,
        }
    }

    /// A Real output; `feedthrough` says whether it follows the inputs at the same instant.
    pub const fn output(
        name: &'static str,
        unit: &'static str,
        display_unit: &'static str,
        min: Option<f64>,
        feedthrough: bool,
        description: &'static str,
    ) -> Self {
        Variable {
            name,
            ty: VarType::Real,
            causality: Causality::Output,
            start: 0.0,
            min,
            max: None,
            unit: real_unit(unit),
            display_unit,
            description,
            rate: None,
            feedthrough,
            depends_on: None,
            enumeration: None,
        }
    }

    /// An Integer output (discrete state such as a branch code) with its range.
    pub const fn integer_output(name: &'static str, min: i32, max: i32, description: &'static str) -> Self {
        Variable {
            name,
            ty: VarType::Integer,
            causality: Causality::Output,
            start: 0.0,
            min: Some(min as f64),
            max: Some(max as f64),
            unit: "",
            display_unit: "",
            description,
            rate: None,
            feedthrough: true,
            depends_on: None,
            enumeration: None,
        }
    }

    /// An output coded by `e`'s items (0 .. items.len() - 1), declared as an Enumeration.
    pub const fn enumeration_output(name: &'static str, e: &'static Enumeration, description: &'static str) -> Self {
        let mut v = Variable::integer_output(name, 0, e.items.len() as i32 - 1, description);
        v.enumeration = Some(e);
        v
    }

    /// The same output, depending at the same instant on `inputs` only (none: `&[]`).
    pub const fn depending_on(self, inputs: &'static [&'static str]) -> Self {
        let mut v = self;
        v.feedthrough = !inputs.is_empty();
        v.depends_on = Some(inputs);
        v
    }

    /// Whether this output depends on `input` at the same instant.
    pub fn depends_on_input(&self, input: &Variable) -> bool {
        self.feedthrough && self.depends_on.map_or(input.rate.is_some(), |d| d.contains(&input.name))
    }

    /// Check a value for this variable against its type and bounds; the message names both.
    pub fn check(&self, value: f64) -> Result<(), String> {
        if !value.is_finite() {
            return Err(format!("{} = {} is not a finite number", self.name, value));
        }
        if self.ty == VarType::Integer && value.fract() != 0.0 {
            return Err(format!("{} = {} is not an integer", self.name, value));
        }
        let below = self.min.is_some_and(|m| value < m);
        let above = self.max.is_some_and(|m| value > m);
        if below || above {
            return Err(format!(
                "{} = {} {} is outside the allowed range [{}, {}]",
                self.name,
                value,
                self.unit,
                self.min.map_or("-inf".to_string(), |m| m.to_string()),
                self.max.map_or("inf".to_string(), |m| m.to_string()),
            ));
        }
        Ok(())
    }
}

/// A display unit: `display = factor·value + offset` (FMI 2.0 convention).
#[derive(Clone, Copy, Debug)]
pub struct DisplayUnit {
    pub name: &'static str,
    pub factor: f64,
    pub offset: f64,
}

/// An SI unit with its base-unit exponents (kg, m, s, K) and the monograph's display units.
#[derive(Clone, Copy, Debug)]
pub struct Unit {
    pub name: &'static str,
    pub kg: i32,
    pub m: i32,
    pub s: i32,
    pub k: i32,
    pub rad: i32,
    pub display: &'static [DisplayUnit],
}

/// A log category declared in `<LogCategories>`.
#[derive(Clone, Copy, Debug)]
pub struct LogCategory {
    pub name: &'static str,
    pub description: &'static str,
}

/// The categories every railfmu FMU declares and honours.
pub const LOG_CATEGORIES: &[LogCategory] = &[
    LogCategory { name: "logStatusError", description: "Errors: bad parameters, bad inputs, illegal calls" },
    LogCategory { name: "logStatusWarning", description: "Warnings: values accepted but unusual" },
    LogCategory { name: "logEvents", description: "Discrete events of the model (e.g. branch changes of a characteristic)" },
    LogCategory { name: "logCalls", description: "Every FMI function call (verbose)" },
];

/// Documentation that goes into `documentation/index.html`.
#[derive(Clone, Copy, Debug)]
pub struct ModelDocs {
    /// One paragraph: what the model is.
    pub summary: &'static str,
    /// Monograph chapter and lines.
    pub source: &'static str,
    /// The equations implemented, each with what the code does with it (HTML allowed).
    pub equations: &'static [(&'static str, &'static str)],
    /// How every default parameter was derived (HTML allowed).
    pub defaults: &'static str,
    /// A worked example (HTML allowed).
    pub example: &'static str,
    /// HTML the packer computes for the page by running the model's own code (e.g. a
    /// preset's calibration against the monograph); `None` for most models.
    pub computed: Option<fn(&ModelMeta) -> String>,
}

/// Everything that describes one FMU.
#[derive(Clone, Copy, Debug)]
pub struct ModelMeta {
    pub model_identifier: &'static str,
    pub model_name: &'static str,
    pub description: &'static str,
    pub variables: &'static [Variable],
    /// The units (with their display units) the variables name: the models' table
    /// ([`crate::models::units::RAILWAY`]) or one of a model's own.
    pub units: &'static [Unit],
    /// Default experiment: stop time and communication step size [s]. Every railfmu FMU
    /// uses 1 s and 1 ms (one collision, or a few damper cycles at 1-10 Hz), so that
    /// a host's default run of any of them is alike.
    pub default_stop_time: f64,
    pub default_step_size: f64,
    /// What device the FMU is, for the procedures that test one kind only.
    pub kind: DeviceKind,
    pub docs: ModelDocs,
}

/// The kind of device an FMU models, declared in its model description (a railfmu
/// vendor annotation) so that a test procedure can refuse a device it is not made for:
/// the draft-gear procedures of 10.1.2 a damper, the damper bench of 10.1.1 a draft gear.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum DeviceKind {
    /// A draft gear or shock absorber between cars (chapters 1, 2, 5-9).
    DraftGear,
    /// A hydraulic oscillation damper of a bogie or car body (chapter 4, 10.1.1).
    Damper,
    /// A spring set of a bogie's suspension (chapter 3).
    Suspension,
    /// A generic force element (a spring-damper, a Maxwell element, the general member).
    Element,
}

impl DeviceKind {
    pub const ALL: [DeviceKind; 4] = [DeviceKind::DraftGear, DeviceKind::Damper, DeviceKind::Suspension, DeviceKind::Element];

    /// The name in the model description.
    pub fn as_str(self) -> &'static str {
        match self {
            DeviceKind::DraftGear => "draft-gear",
            DeviceKind::Damper => "damper",
            DeviceKind::Suspension => "suspension",
            DeviceKind::Element => "element",
        }
    }

    /// In words, for messages.
    pub fn describe(self) -> &'static str {
        match self {
            DeviceKind::DraftGear => "draft gear",
            DeviceKind::Damper => "damper",
            DeviceKind::Suspension => "suspension spring set",
            DeviceKind::Element => "generic force element",
        }
    }

    /// The kind of a model description's name.
    pub fn parse(name: &str) -> Option<DeviceKind> {
        DeviceKind::ALL.into_iter().find(|k| k.as_str() == name)
    }
}

/// Version of the generator and of the FMI layer; part of the GUID.
pub const GENERATOR: &str = concat!("railfmu ", env!("CARGO_PKG_VERSION"));

/// Who made the FMUs and under what terms (`<fmiModelDescription>`'s attributes).
pub const AUTHOR: &str = "railfmu developers";
pub const VERSION: &str = env!("CARGO_PKG_VERSION");
pub const LICENSE: &str = "MIT OR Apache-2.0";
pub const COPYRIGHT: &str = "Copyright (c) 2026 railfmu developers";

impl ModelMeta {
    /// Every variable's start value, by value reference: the value table of a fresh
    /// instance.
    pub fn start_values(&self) -> Vec<f64> {
        self.variables.iter().map(|v| v.start).collect()
    }

    /// The units of [`ModelMeta::units`] that the variables name, in table order.
    pub fn used_units(&self) -> impl Iterator<Item = &'static Unit> + '_ {
        self.units.iter().filter(|u| self.variables.iter().any(|v| v.unit == u.name))
    }

    /// A unit of [`ModelMeta::units`] by name.
    pub fn unit(&self, name: &str) -> Option<&'static Unit> {
        self.units.iter().find(|u| u.name == name)
    }

    /// Value reference of a variable by name.
    pub fn vr(&self, name: &str) -> Option<u32> {
        self.variables.iter().position(|v| v.name == name).map(|i| i as u32)
    }

    pub fn variable(&self, vr: u32) -> Option<&'static Variable> {
        self.variables.get(vr as usize)
    }

    /// Value references of the inputs, in declaration order.
    pub fn inputs(&self) -> impl Iterator<Item = usize> + '_ {
        self.variables.iter().enumerate().filter(|(_, v)| v.causality == Causality::Input).map(|(i, _)| i)
    }

    /// Deterministic GUID derived from everything the description says: the same
    /// metadata always gives the same GUID, any change gives another one.
    pub fn guid(&self) -> String {
        let mut text = format!(
            "{}|{}|{}|{}|{}|{}|{}\n",
            GENERATOR,
            self.model_identifier,
            self.model_name,
            self.description,
            self.default_stop_time,
            self.default_step_size,
            self.kind.as_str()
        );
        for v in self.variables {
            text.push_str(&format!(
                "{}|{:?}|{:?}|{:e}|{:?}|{:?}|{}|{}|{}|{:?}|{}|{:?}|{:?}\n",
                v.name,
                v.ty,
                v.causality,
                v.start,
                v.min,
                v.max,
                v.unit,
                v.display_unit,
                v.description,
                v.rate,
                v.feedthrough,
                v.depends_on,
                v.enumeration.map(|e| (e.name, e.items))
            ));
        }
        for u in self.used_units() {
            text.push_str(&format!("{:?}\n", u));
        }
        let h = fnv1a_128(text.as_bytes()).to_be_bytes();
        let hex: String = h.iter().map(|b| format!("{b:02x}")).collect();
        format!("{{{}-{}-{}-{}-{}}}", &hex[0..8], &hex[8..12], &hex[12..16], &hex[16..20], &hex[20..32])
    }

    /// Checks the table itself: unique names, known units, start values within bounds,
    /// rate inputs that exist. Run by tests and by the packer before writing anything.
    pub fn self_check(&self) -> Result<(), String> {
        for (i, v) in self.variables.iter().enumerate() {
            if self.variables[..i].iter().any(|w| w.name == v.name) {
                return Err(format!("{}: variable name {} used twice", self.model_identifier, v.name));
            }
            if !v.unit.is_empty() {
                let u = self.unit(v.unit).ok_or_else(|| format!("{}: unknown unit {}", v.name, v.unit))?;
                if !v.display_unit.is_empty() && !u.display.iter().any(|d| d.name == v.display_unit) {
                    return Err(format!("{}: display unit {} is not defined for {}", v.name, v.display_unit, v.unit));
                }
            }
            if v.causality != Causality::Output {
                v.check(v.start).map_err(|e| format!("{}: start value: {e}", self.model_identifier))?;
            }
            if let Some(r) = v.rate {
                let rv = self.vr(r).and_then(|i| self.variable(i));
                if !rv.is_some_and(|rv| rv.causality == Causality::Input) {
                    return Err(format!("{}: rate {} of {} is not an input", self.model_identifier, r, v.name));
                }
            }
            if let Some(d) = v.depends_on {
                if let Some(x) = d.iter().find(|x| !self.vr(x).is_some_and(|i| self.variables[i as usize].causality == Causality::Input)) {
                    return Err(format!("{}: {} depends on {x}, which is not an input", self.model_identifier, v.name));
                }
            }
            if v.ty == VarType::Real && v.unit.is_empty() {
                return Err(format!("{}: Real {} has no unit (\"1\" if dimensionless)", self.model_identifier, v.name));
            }
            if v.description.is_empty() {
                return Err(format!("{}: {} has no description", self.model_identifier, v.name));
            }
        }
        Ok(())
    }
}
