use quick_xml::events::{BytesDecl, BytesEnd, BytesStart, Event};
use quick_xml::Writer;
use railfmu::fmi::meta::{Causality, ModelMeta, VarType, GENERATOR, LOG_CATEGORIES, UNITS};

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

/// The complete `modelDescription.xml` of one FMU (FMI 2.0, Co-Simulation only).
pub fn model_description_xml(meta: &ModelMeta) -> String {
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
            ("generationTool", GENERATOR.into()),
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
    for u in UNITS {
        open(&mut w, "Unit", &[("name", u.name.into())]);
        let mut base = Vec::new();
        for (k, e) in [("kg", u.kg), ("m", u.m), ("s", u.s), ("K", u.k)] {
            if e != 0 {
                base.push((k, e.to_string()));
            }
        }
        empty(&mut w, "BaseUnit", &base);
        for d in u.display {
            let mut a = vec![("name", d.name.to_string()), ("factor", num(d.factor))];
            if d.offset != 0.0 {
                a.push(("offset", num(d.offset)));
            }
            empty(&mut w, "DisplayUnit", &a);
        }
        close(&mut w, "Unit");
    }
    close(&mut w, "UnitDefinitions");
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
        empty(&mut w, if v.ty == VarType::Integer { "Integer" } else { "Real" }, &t);
        close(&mut w, "ScalarVariable");
    }
    close(&mut w, "ModelVariables");

    // ModelStructure: indices are 1-based positions in ModelVariables.
    let index = |vr: usize| (vr + 1).to_string();
    let inputs: Vec<String> = meta.inputs().map(index).collect();
    let knowns: Vec<String> = meta
        .variables
        .iter()
        .enumerate()
        .filter(|(_, v)| v.causality != Causality::Output)
        .map(|(i, _)| index(i))
        .collect();
    open(&mut w, "ModelStructure", &[]);
    open(&mut w, "Outputs", &[]);
    for (vr, v) in meta.variables.iter().enumerate().filter(|(_, v)| v.causality == Causality::Output) {
        let deps = if v.feedthrough { inputs.join(" ") } else { String::new() };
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
