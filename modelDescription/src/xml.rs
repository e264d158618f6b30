use quick_xml::events::{BytesDecl, BytesEnd, BytesStart, Event};
use quick_xml::Writer;
use railfmu::fmi::meta::{Causality, Enumeration, ModelMeta, VarType, AUTHOR, COPYRIGHT, GENERATOR, LICENSE, LOG_CATEGORIES, VERSION};

type W = Writer<Vec<u8>>;

fn num(x: f64) -> String {
    // Rust's shortest round-trip representation; valid xs:double.
    format!("{x}")
}

fn empty(w: &mut W, name: &str, attrs: &[(&str, String)]) {
    let mut e = BytesStart::new(name);
    for (k, v) in attrs {
        e.push_attribute((*k, v.as_str()));
    }
    w.write_event(Event::Empty(e)).expect("writing to a Vec cannot fail");
}

fn open(w: &mut W, name: &str, attrs: &[(&str, String)]) {
    let mut e = BytesStart::new(name);
    for (k, v) in attrs {
        e.push_attribute((*k, v.as_str()));
    }
    w.write_event(Event::Start(e)).expect("writing to a Vec cannot fail");
}

fn close(w: &mut W, name: &str) {
    w.write_event(Event::End(BytesEnd::new(name))).expect("writing to a Vec cannot fail");
}

/// The generation time for `generationDateAndTime`: `SOURCE_DATE_EPOCH` (seconds since
/// 1970, for reproducible builds) when set, else now; xs:dateTime in UTC.
pub fn generation_time() -> String {
    let now = std::env::var("SOURCE_DATE_EPOCH")
        .ok()
        .and_then(|s| s.trim().parse::<u64>().ok())
        .map(|s| std::time::UNIX_EPOCH + std::time::Duration::from_secs(s))
        .unwrap_or_else(std::time::SystemTime::now);
    humantime::format_rfc3339_seconds(now).to_string()
}

/// The enumeration types the variables of `meta` use, each once, in order of use.
fn enumerations(meta: &ModelMeta) -> Vec<&'static Enumeration> {
    let mut out: Vec<&'static Enumeration> = Vec::new();
    for e in meta.variables.iter().filter_map(|v| v.enumeration) {
        if !out.iter().any(|o| o.name == e.name) {
            out.push(e);
        }
    }
    out
}

/// The complete `modelDescription.xml` of one FMU (FMI 2.0, Co-Simulation only),
/// generated now.
pub fn model_description_xml(meta: &ModelMeta) -> String {
    model_description_xml_at(meta, &generation_time())
}

/// [`model_description_xml`] with the given `generationDateAndTime`.
pub fn model_description_xml_at(meta: &ModelMeta, generated: &str) -> String {
    let mut w = Writer::new_with_indent(Vec::new(), b' ', 2);
    w.write_event(Event::Decl(BytesDecl::new("1.0", Some("UTF-8"), None))).expect("Vec");
    open(
        &mut w,
        "fmiModelDescription",
        &[
            ("fmiVersion", "2.0".into()),
            ("modelName", meta.model_name.into()),
            ("guid", meta.guid()),
            ("description", meta.description.into()),
            ("author", AUTHOR.into()),
            ("version", VERSION.into()),
            ("copyright", COPYRIGHT.into()),
            ("license", LICENSE.into()),
            ("generationTool", GENERATOR.into()),
            ("generationDateAndTime", generated.into()),
            ("variableNamingConvention", "flat".into()),
            ("numberOfEventIndicators", "0".into()),
        ],
    );
    // Capability flags: exactly what the FMI layer implements.
    empty(
        &mut w,
        "CoSimulation",
        &[
            ("modelIdentifier", meta.model_identifier.into()),
            ("needsExecutionTool", "false".into()),
            ("canHandleVariableCommunicationStepSize", "true".into()),
            ("canInterpolateInputs", "false".into()),
            ("maxOutputDerivativeOrder", "0".into()),
            ("canRunAsynchronuously", "false".into()),
            ("canBeInstantiatedOnlyOncePerProcess", "false".into()),
            ("canNotUseMemoryManagementFunctions", "true".into()),
            ("canGetAndSetFMUstate", "true".into()),
            ("canSerializeFMUstate", "true".into()),
            ("providesDirectionalDerivative", "false".into()),
        ],
    );
    open(&mut w, "UnitDefinitions", &[]);
    // Only the units this FMU's variables use.
    for u in meta.used_units() {
        open(&mut w, "Unit", &[("name", u.name.into())]);
        let mut base = Vec::new();
        for (k, e) in [("kg", u.kg), ("m", u.m), ("s", u.s), ("K", u.k), ("rad", u.rad)] {
            if e != 0 {
                base.push((k, e.to_string()));
            }
        }
        empty(&mut w, "BaseUnit", &base);
        for d in u.display.iter().filter(|d| meta.variables.iter().any(|v| v.unit == u.name && v.display_unit == d.name)) {
            let mut a = vec![("name", d.name.to_string()), ("factor", num(d.factor))];
            if d.offset != 0.0 {
                a.push(("offset", num(d.offset)));
            }
            empty(&mut w, "DisplayUnit", &a);
        }
        close(&mut w, "Unit");
    }
    close(&mut w, "UnitDefinitions");
    let types = enumerations(meta);
    if !types.is_empty() {
        open(&mut w, "TypeDefinitions", &[]);
        for e in &types {
            open(&mut w, "SimpleType", &[("name", e.name.into())]);
            open(&mut w, "Enumeration", &[]);
            for (value, (name, description)) in e.items.iter().enumerate() {
                empty(
                    &mut w,
                    "Item",
                    &[("name", name.to_string()), ("value", value.to_string()), ("description", description.to_string())],
                );
            }
            close(&mut w, "Enumeration");
            close(&mut w, "SimpleType");
        }
        close(&mut w, "TypeDefinitions");
    }
    open(&mut w, "LogCategories", &[]);
    for c in LOG_CATEGORIES {
        empty(&mut w, "Category", &[("name", c.name.into()), ("description", c.description.into())]);
    }
    close(&mut w, "LogCategories");
    empty(
        &mut w,
        "DefaultExperiment",
        &[("startTime", "0".into()), ("stopTime", num(meta.default_stop_time)), ("stepSize", num(meta.default_step_size))],
    );
    // The device kind, for procedures that test one kind only (FMI 2.0 places tool
    // annotations between DefaultExperiment and ModelVariables).
    open(&mut w, "VendorAnnotations", &[]);
    open(&mut w, "Tool", &[("name", "railfmu".into())]);
    empty(&mut w, "DeviceKind", &[("value", meta.kind.as_str().into())]);
    close(&mut w, "Tool");
    close(&mut w, "VendorAnnotations");
    open(&mut w, "ModelVariables", &[]);
    for (vr, v) in meta.variables.iter().enumerate() {
        let variability = match (v.causality, v.ty) {
            (Causality::Parameter, _) => "fixed",
            (_, VarType::Integer) => "discrete",
            (_, VarType::Real) => "continuous",
        };
        let mut a = vec![
            ("name", v.name.to_string()),
            ("valueReference", vr.to_string()),
            ("description", v.description.to_string()),
            ("causality", v.causality.as_str().to_string()),
            ("variability", variability.to_string()),
        ];
        match v.causality {
            Causality::Parameter => a.push(("initial", "exact".into())),
            Causality::Output => a.push(("initial", "calculated".into())),
            Causality::Input => {}
        }
        open(&mut w, "ScalarVariable", &a);
        let mut t = Vec::new();
        if !v.unit.is_empty() {
            t.push(("unit", v.unit.to_string()));
            if !v.display_unit.is_empty() {
                t.push(("displayUnit", v.display_unit.to_string()));
            }
        }
        let int = |x: f64| (x as i64).to_string();
        let fmt = |x: f64| if v.ty == VarType::Integer { int(x) } else { num(x) };
        if let Some(m) = v.min {
            t.push(("min", fmt(m)));
        }
        if let Some(m) = v.max {
            t.push(("max", fmt(m)));
        }
        if v.causality != Causality::Output {
            t.push(("start", fmt(v.start)));
        }
        let element = match (v.ty, v.enumeration) {
            (_, Some(e)) => {
                t.insert(0, ("declaredType", e.name.to_string()));
                "Enumeration"
            }
            (VarType::Integer, None) => "Integer",
            (VarType::Real, None) => "Real",
        };
        empty(&mut w, element, &t);
        close(&mut w, "ScalarVariable");
    }
    close(&mut w, "ModelVariables");

    // ModelStructure: indices are 1-based positions in ModelVariables.
    let index = |vr: usize| (vr + 1).to_string();
    let knowns: Vec<String> =
        meta.variables.iter().enumerate().filter(|(_, v)| v.causality != Causality::Output).map(|(i, _)| index(i)).collect();
    open(&mut w, "ModelStructure", &[]);
    open(&mut w, "Outputs", &[]);
    for (vr, v) in meta.variables.iter().enumerate().filter(|(_, v)| v.causality == Causality::Output) {
        let deps: Vec<String> = meta.inputs().filter(|&i| v.depends_on_input(&meta.variables[i])).map(index).collect();
        let deps = deps.join(" ");
        empty(&mut w, "Unknown", &[("index", index(vr)), ("dependencies", deps)]);
    }
    close(&mut w, "Outputs");
    open(&mut w, "InitialUnknowns", &[]);
    for (vr, _) in meta.variables.iter().enumerate().filter(|(_, v)| v.causality == Causality::Output) {
        // At initialization every output is computed from the parameters and the inputs.
        empty(&mut w, "Unknown", &[("index", index(vr)), ("dependencies", knowns.join(" "))]);
    }
    close(&mut w, "InitialUnknowns");
    close(&mut w, "ModelStructure");
    close(&mut w, "fmiModelDescription");
    let mut s = String::from_utf8(w.into_inner()).expect("quick-xml writes UTF-8");
    s.push('\n');
    s
}
