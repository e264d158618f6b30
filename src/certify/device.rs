//! The device under test: a packaged FMU opened as an external host would (unzip, read
//! modelDescription.xml, load the binary), checked for the coupling interface, with the
//! bench's parameter settings.

use std::io::Read;
use std::path::{Path, PathBuf};
use std::sync::Arc;

use quick_xml::events::Event;

use crate::fmi::meta::DeviceKind;
use crate::import::{Library, Slave};

/// A scalar variable as the model description declares it.
#[derive(Clone, Debug, PartialEq)]
pub struct VarInfo {
    pub name: String,
    pub vr: u32,
    pub causality: String,
    /// "Real", "Integer", "Boolean", …
    pub kind: String,
    pub start: Option<f64>,
}

/// A packaged FMU, loaded.
#[derive(Clone)]
pub struct Device {
    pub path: PathBuf,
    pub model: String,
    pub guid: String,
    pub vars: Vec<VarInfo>,
    /// The extracted binary, and the library loaded from it.
    pub binary: PathBuf,
    pub lib: Arc<Library>,
    /// Parameter settings applied to every instance: (name, value).
    pub sets: Vec<(String, f64)>,
    /// The device kind the FMU declares (railfmu's vendor annotation); None for an FMU
    /// that declares none (another tool's).
    pub kind: Option<DeviceKind>,
    /// The FMU-state capabilities it declares.
    pub states: States,
}

/// How a procedure drives a device.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Mount {
    /// The coupling interface: q and v in, S out.
    Coupling,
    /// An inclined damper's fixing points (InclinedDamper): the drive moves them apart
    /// along Z (Delta, Delta_dot), the force is read along the drive (S_z); the damper's
    /// axis lies as its geometry (h0, d0) puts it, so an oblique setting of its fixing
    /// heads (10.1.1) is a d0 ≠ 0.
    FixingPointsZ,
}

/// The fixing-point interface of an inclined damper, driven along Z.
const FIXING_POINTS_Z: [(&str, &str, &str); 3] = [
    ("Delta", "input", "relative displacement of the fixing points along Z [m]"),
    ("Delta_dot", "input", "its rate [m/s]"),
    ("S_z", "output", "the force along Z [N]"),
];

/// The variables of the coupling interface the bench needs, and what it can use.
const REQUIRED: [(&str, &str, &str); 3] = [
    ("q", "input", "relative displacement [m], compression negative"),
    ("v", "input", "relative velocity [m/s]"),
    ("S", "output", "coupling force [N], compression negative"),
];

impl Device {
    /// Opens `fmu` (the importer extracts it into a folder of its own).
    pub fn open(fmu: &Path) -> Result<Device, String> {
        let name = fmu.display().to_string();
        let f = std::fs::File::open(fmu).map_err(|e| format!("{name}: {e}"))?;
        let mut z = zip::ZipArchive::new(f).map_err(|e| format!("{name}: not an FMU archive ({e})"))?;
        let mut xml = String::new();
        z.by_name("modelDescription.xml")
            .map_err(|e| format!("{name}: no modelDescription.xml ({e})"))?
            .read_to_string(&mut xml)
            .map_err(|e| format!("{name}: {e}"))?;
        // The importer's own reading of the description is lossy (no units, bounds or
        // enumeration items): the bench reads what it needs itself.
        let (model, guid, vars, kind, states) = parse(&xml).map_err(|e| format!("{name}: modelDescription.xml: {e}"))?;
        let lib = Library::open(fmu)?;
        let binary = lib.binary()?;
        if !binary.exists() {
            return Err(format!("{name}: no binaries/linux64/{model}.so: the bench runs linux64 binaries"));
        }
        Ok(Device { path: fmu.to_path_buf(), model, guid, vars, binary, lib, sets: vec![], kind, states })
    }

    /// Refuses a device that cannot get and set (and, with `serialize`, serialize) FMU
    /// states, which `procedure` needs, with a message that says why.
    pub fn require_states(&self, serialize: bool, procedure: &str, why: &str) -> Result<(), String> {
        let missing = if !self.states.get_and_set {
            Some("canGetAndSetFMUstate")
        } else if serialize && !self.states.serialize {
            Some("canSerializeFMUstate")
        } else {
            None
        };
        match missing {
            Some(flag) => Err(format!("{}: {procedure} needs an FMU with {flag}=\"true\" ({why})", self.path.display())),
            None => Ok(()),
        }
    }

    /// Refuses a device without the coupling interface, or one that declares another
    /// kind than `kind`, for `procedure` (a device that declares none is taken: an export
    /// of another tool).
    pub fn require_kind(&self, kind: DeviceKind, procedure: &str) -> Result<(), String> {
        // A damper may also be mounted at an inclined damper's fixing points; every other
        // device takes the coupling interface.
        if kind == DeviceKind::Damper {
            self.drive_interface()?;
        } else {
            self.check_interface()?;
        }
        match self.kind {
            Some(k) if k != kind => Err(format!(
                "{} ({}) declares itself a {}: {procedure} needs a {}",
                self.path.display(),
                self.model,
                k.describe(),
                kind.describe()
            )),
            _ => Ok(()),
        }
    }

    pub fn var(&self, name: &str) -> Option<&VarInfo> {
        self.vars.iter().find(|v| v.name == name)
    }

    /// The value references of q, v and S; fails with every missing piece of the
    /// coupling interface named.
    pub fn check_interface(&self) -> Result<[u32; 3], String> {
        let found = self.interface(&REQUIRED);
        if let [Some(q), Some(v), Some(s)] = found {
            return Ok([q, v, s]);
        }
        let missing: Vec<String> =
            REQUIRED.iter().zip(found).filter(|(_, f)| f.is_none()).map(|((n, c, what), _)| format!("{c} `{n}` ({what})")).collect();
        Err(format!("{} ({}) does not follow the coupling interface: missing Real {}", self.path.display(), self.model, missing.join(", ")))
    }

    /// The value references of an interface's Real variables (name, causality), each
    /// where the FMU has it.
    fn interface(&self, table: &[(&str, &str, &str); 3]) -> [Option<u32>; 3] {
        table.map(|(n, c, _)| self.var(n).filter(|v| v.causality == c && v.kind == "Real").map(|v| v.vr))
    }

    /// The value references a rig drives (displacement, rate, force) and how: the
    /// coupling interface where the FMU has it, else an inclined damper's fixing points
    /// along Z; an error naming what is missing otherwise.
    pub fn drive_interface(&self) -> Result<([u32; 3], Mount), String> {
        match self.check_interface() {
            Ok(vrs) => Ok((vrs, Mount::Coupling)),
            Err(e) => match self.interface(&FIXING_POINTS_Z) {
                [Some(d), Some(dd), Some(s)] => Ok(([d, dd, s], Mount::FixingPointsZ)),
                _ => Err(format!("{e} (nor the fixing-point interface Delta, Delta_dot, S_z of an inclined damper)")),
            },
        }
    }

    /// A parameter's value for the instances: the bench's setting, else its start value.
    pub fn value_of(&self, name: &str) -> Option<f64> {
        self.sets.iter().find(|(n, _)| n == name).map(|s| s.1).or_else(|| self.var(name).and_then(|v| v.start))
    }

    /// How the device is mounted, for a report.
    pub fn mount_description(&self, mount: Mount) -> String {
        match mount {
            Mount::Coupling => "the coupling interface: q and v driven, S measured".into(),
            Mount::FixingPointsZ => {
                let (h0, d0) = (self.value_of("h0").unwrap_or(f64::NAN), self.value_of("d0").unwrap_or(f64::NAN));
                format!(
                    "the fixing points driven apart along Z (Delta, Delta_dot), the force S_z measured along the drive; the axis at h0 = {h0} m, d0 = {d0} m, {:.1} deg from the drive (an oblique setting of the fixing heads: d0)",
                    d0.atan2(h0).to_degrees()
                )
            }
        }
    }

    /// Sets parameter `name` for every instance; fails for unknown names and for
    /// variables that are not parameters.
    pub fn set(&mut self, name: &str, value: f64) -> Result<(), String> {
        match self.var(name) {
            Some(v) if v.causality == "parameter" && !value.is_finite() => {
                Err(format!("{}: {name} = {value}: not a finite number", self.model))
            }
            Some(v) if v.causality == "parameter" && v.kind != "Real" && value.fract() != 0.0 => {
                Err(format!("{}: {name} = {value}: an {} parameter takes whole numbers", self.model, v.kind))
            }
            Some(v) if v.causality == "parameter" => {
                self.sets.retain(|(n, _)| n != name);
                self.sets.push((name.to_string(), value));
                Ok(())
            }
            Some(v) => Err(format!("{}: `{name}` is an {}, not a parameter", self.model, v.causality)),
            None => Err(format!("{}: no variable `{name}`", self.model)),
        }
    }

    /// Sets `name` if the FMU has it and the user has not set it.
    pub fn set_default(&mut self, name: &str, value: f64) -> bool {
        if self.var(name).is_some_and(|v| v.causality == "parameter") && !self.sets.iter().any(|(n, _)| n == name) {
            self.sets.push((name.to_string(), value));
            true
        } else {
            false
        }
    }

    /// The value a parameter will have: the bench's setting, else the start value.
    pub fn value(&self, name: &str) -> Option<f64> {
        self.sets.iter().find(|(n, _)| n == name).map(|s| s.1).or_else(|| self.var(name)?.start)
    }

    /// The value reference of output `name`, if the FMU has it.
    pub fn output(&self, name: &str) -> Option<u32> {
        self.var(name).filter(|v| v.causality == "output" && v.kind == "Real").map(|v| v.vr)
    }

    /// The first Real output among `names`.
    pub fn output_of(&self, names: &[&str]) -> Option<(u32, String)> {
        names.iter().find_map(|n| self.output(n).map(|vr| (vr, n.to_string())))
    }

    /// The first temperature output (T_housing, T_oil, …).
    pub fn temperature(&self) -> Option<(u32, String)> {
        self.vars.iter().find(|v| v.causality == "output" && v.kind == "Real" && v.name.starts_with("T_")).map(|v| (v.vr, v.name.clone()))
    }

    /// The structural stroke St_k: parameter `stroke`, else the last junction of a
    /// tabulated loading line (`x_<n_points>`), with that of a spring part in series
    /// (`xs_<n_points_s>`) where there is one.
    pub fn structural_stroke(&self) -> Option<f64> {
        if let Some(s) = self.value("stroke") {
            return Some(s);
        }
        let last = |count: &str, x: &str| -> Option<f64> {
            let n = self.value(count)? as i64;
            if n == 0 {
                Some(0.0)
            } else {
                self.value(&format!("{x}_{n}"))
            }
        };
        Some(last("n_points", "x")? + last("n_points_s", "xs").unwrap_or(0.0))
    }

    /// A fresh instance, initialized with the bench's settings.
    pub fn instance(&self, name: &str) -> Result<Slave, String> {
        self.instance_with(name, &[])
    }

    /// A fresh instance with the bench's settings and the start values `start` (such as a
    /// start displacement q), by value reference.
    pub fn instance_with(&self, name: &str, start: &[(u32, f64)]) -> Result<Slave, String> {
        let (mut reals, mut ints) = (start.to_vec(), vec![]);
        for (n, value) in &self.sets {
            let v = self.var(n).ok_or_else(|| format!("no variable `{n}`"))?;
            match v.kind.as_str() {
                "Real" => reals.push((v.vr, *value)),
                "Integer" | "Enumeration" | "Boolean" => ints.push((v.vr, *value as i32)),
                k => return Err(format!("{}: cannot set `{n}` of type {k}", self.model)),
            }
        }
        Slave::ready(&self.lib, name, &reals, &ints).map_err(|e| format!("{}: {e}", self.model))
    }
}

/// modelIdentifier, GUID and scalar variables of a model description, its device kind,
/// and whether it can get and set (and serialize) FMU states.
type Parsed = (String, String, Vec<VarInfo>, Option<DeviceKind>, States);

/// The FMU-state capabilities a model description declares.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct States {
    pub get_and_set: bool,
    pub serialize: bool,
}

fn parse(xml: &str) -> Result<Parsed, String> {
    let mut r = quick_xml::Reader::from_str(xml);
    let (mut model, mut guid, mut vars) = (None, None, Vec::<VarInfo>::new());
    let (mut in_var, mut in_railfmu, mut kind) = (false, false, None);
    let mut states = States::default();
    loop {
        let ev = r.read_event().map_err(|e| e.to_string())?;
        let (e, empty) = match &ev {
            Event::Start(e) => (e, false),
            Event::Empty(e) => (e, true),
            Event::End(e) if e.name().as_ref() == b"ScalarVariable" => {
                in_var = false;
                continue;
            }
            Event::End(e) if e.name().as_ref() == b"Tool" => {
                in_railfmu = false;
                continue;
            }
            Event::Eof => break,
            _ => continue,
        };
        let attr = |key: &str| -> Option<String> {
            e.try_get_attribute(key).ok().flatten().and_then(|a| a.unescape_value().ok()).map(|v| v.into_owned())
        };
        match e.name().as_ref() {
            b"fmiModelDescription" => guid = attr("guid"),
            b"CoSimulation" => {
                model = attr("modelIdentifier");
                let yes = |key: &str| attr(key).as_deref() == Some("true");
                states = States { get_and_set: yes("canGetAndSetFMUstate"), serialize: yes("canSerializeFMUstate") };
            }
            b"Tool" => in_railfmu = !empty && attr("name").as_deref() == Some("railfmu"),
            b"DeviceKind" if in_railfmu => {
                let name = attr("value").unwrap_or_default();
                kind = Some(DeviceKind::parse(&name).ok_or_else(|| format!("unknown railfmu DeviceKind `{name}`"))?);
            }
            b"ScalarVariable" => {
                let name = attr("name").ok_or("a ScalarVariable without a name")?;
                let vr = attr("valueReference").and_then(|v| v.parse().ok()).ok_or_else(|| format!("`{name}` has no valueReference"))?;
                let causality = attr("causality").unwrap_or_else(|| "local".into());
                vars.push(VarInfo { name, vr, causality, kind: String::new(), start: None });
                in_var = !empty;
            }
            kind if in_var => {
                if let Some(v) = vars.last_mut() {
                    if v.kind.is_empty() {
                        v.kind = String::from_utf8_lossy(kind).into_owned();
                        v.start = attr("start").and_then(|s| s.parse().ok());
                    }
                }
            }
            _ => {}
        }
    }
    Ok((model.ok_or("no CoSimulation modelIdentifier")?, guid.ok_or("no guid")?, vars, kind, states))
}

#[cfg(test)]
mod tests {
    use super::*;

    const HEAD: &str = r#"<?xml version="1.0"?><fmiModelDescription fmiVersion="2.0" modelName="m" guid="{g}">
<CoSimulation modelIdentifier="M"/>"#;
    const VARS: &str = r#"<ModelVariables><ScalarVariable name="q" valueReference="0" causality="input"><Real start="0"/></ScalarVariable></ModelVariables></fmiModelDescription>"#;

    #[test]
    fn the_device_kind_is_read_from_railfmus_annotation_only() {
        let with = |tools: &str| format!("{HEAD}<VendorAnnotations>{tools}</VendorAnnotations>{VARS}");
        let ours = r#"<Tool name="railfmu"><DeviceKind value="damper"/></Tool>"#;
        let theirs = r#"<Tool name="other"><DeviceKind value="draft-gear"/></Tool>"#;
        assert_eq!(parse(&with(ours)).unwrap().3, Some(DeviceKind::Damper));
        assert_eq!(parse(&with(&format!("{theirs}{ours}"))).unwrap().3, Some(DeviceKind::Damper));
        // Another tool's export: no kind, taken by every procedure.
        assert_eq!(parse(&with(theirs)).unwrap().3, None);
        assert_eq!(parse(&format!("{HEAD}{VARS}")).unwrap().3, None);
        let (model, _, vars, _, states) = parse(&format!("{HEAD}{VARS}")).unwrap();
        assert_eq!(states, States::default(), "no capability declared");
        let can = HEAD.replace(r#"modelIdentifier="M""#, r#"modelIdentifier="M" canGetAndSetFMUstate="true" canSerializeFMUstate="true""#);
        assert_eq!(parse(&format!("{can}{VARS}")).unwrap().4, States { get_and_set: true, serialize: true });
        assert_eq!((model.as_str(), vars.len(), vars[0].kind.as_str()), ("M", 1, "Real"));
        assert!(parse(&with(r#"<Tool name="railfmu"><DeviceKind value="car"/></Tool>"#))
            .unwrap_err()
            .contains("unknown railfmu DeviceKind `car`"));
    }
}
