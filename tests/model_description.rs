//! The generated modelDescription.xml against the metadata and against the binary:
//! the two must never drift.

mod common;

use quick_xml::events::Event;
use quick_xml::Reader;
use railfmu::fmi::log::Status;
use railfmu::fmi::meta::{Causality, VarType};
use railfmu::import::Slave;
use railfmu::models::catalogue;
use railfmu::models::units::unit;
use railfmu_model_description::{documentation_html, model_description_xml, model_description_xml_at};

/// (name, valueReference, causality, start) of every ScalarVariable, and the GUID.
type ScalarVariable = (String, u32, String, Option<f64>);

fn parse(xml: &str) -> (String, Vec<ScalarVariable>) {
    let mut r = Reader::from_str(xml);
    let (mut guid, mut vars) = (String::new(), vec![]);
    loop {
        match r.read_event().expect("well-formed XML") {
            Event::Eof => break,
            Event::Start(e) | Event::Empty(e) => {
                let attr = |k: &str| {
                    e.attributes().flatten().find(|a| a.key.as_ref() == k.as_bytes()).map(|a| a.unescape_value().unwrap().into_owned())
                };
                match e.name().as_ref() {
                    b"fmiModelDescription" => guid = attr("guid").unwrap(),
                    b"ScalarVariable" => vars.push((
                        attr("name").unwrap(),
                        attr("valueReference").unwrap().parse().unwrap(),
                        attr("causality").unwrap(),
                        None,
                    )),
                    b"Real" | b"Integer" => {
                        if let (Some(v), Some(s)) = (vars.last_mut(), attr("start")) {
                            v.3 = Some(s.parse().unwrap());
                        }
                    }
                    _ => {}
                }
            }
            _ => {}
        }
    }
    (guid, vars)
}

#[test]
fn packaged_xml_is_the_generated_one_and_matches_the_binary() {
    for e in catalogue() {
        let m = e.meta;
        m.self_check().unwrap();
        let id = m.model_identifier;
        let packaged = String::from_utf8(common::fmu_member(id, "modelDescription.xml")).unwrap();
        // The same text but for the time of generation, which the packer chose.
        let at = packaged.split("generationDateAndTime=\"").nth(1).and_then(|r| r.split('"').next()).expect("generationDateAndTime");
        assert!(at.len() == 20 && at.ends_with('Z'), "{id}: generationDateAndTime {at}");
        let xml = model_description_xml_at(m, at);
        assert_eq!(packaged, xml, "{id}: packaged XML differs from the generator's: repack");
        let (guid, vars) = parse(&xml);
        assert_eq!(guid, m.guid());
        assert_eq!(vars.len(), m.variables.len());
        // The binary accepts this GUID and serves these start values at these references.
        let lib = common::load(m);
        assert_eq!(lib.guid(), guid);
        let mut s = Slave::instantiate(&lib, &format!("md-{id}"), false).unwrap();
        assert_eq!(s.setup(0.0, None).unwrap(), Status::Ok);
        assert_eq!(s.enter_initialization().unwrap(), Status::Ok);
        for ((name, vr, causality, start), v) in vars.iter().zip(m.variables) {
            assert_eq!((name.as_str(), *vr as usize, causality.as_str()), (v.name, m.vr(v.name).unwrap() as usize, v.causality.as_str()));
            if v.causality == Causality::Output {
                assert!(start.is_none(), "{name}: outputs are calculated, no start");
                continue;
            }
            let served = match v.ty {
                VarType::Real => s.get_real(&[*vr]).unwrap().1[0],
                VarType::Integer => s.get_integer(&[*vr]).unwrap().1[0] as f64,
            };
            assert_eq!(Some(served), *start, "{id}.{name}: binary serves {served}, XML says {start:?}");
        }
    }
}

#[test]
fn every_fmu_declares_its_device_kind() {
    // Issue 15 (9): the bench's procedures refuse a device of another kind from this.
    use railfmu::fmi::meta::DeviceKind;
    for e in catalogue() {
        let m = e.meta;
        let d = common::device(m.model_identifier);
        assert_eq!(d.kind, Some(m.kind), "{}", m.model_identifier);
        let expected = match m.model_identifier {
            "HydraulicDamper" | "InclinedDamper" => DeviceKind::Damper,
            "WedgeSpringSet" | "WedgeSpringSet3D" => DeviceKind::Suspension,
            "SpringDamper" | "MaxwellElement" | "HydraulicMember" => DeviceKind::Element,
            _ => DeviceKind::DraftGear,
        };
        assert_eq!(m.kind, expected, "{}", m.model_identifier);
    }
}

#[test]
fn guid_changes_with_the_description() {
    let m = railfmu::models::friction_gear::META;
    let mut vars = m.variables.to_vec();
    vars[12].start *= 1.01;
    let changed = railfmu::fmi::meta::ModelMeta { variables: Box::leak(vars.into_boxed_slice()), ..m };
    assert_ne!(changed.guid(), m.guid());
    assert_eq!(m.guid(), railfmu::models::friction_gear::META.guid(), "deterministic");
}

#[test]
fn display_units_convert_to_the_monographs_units() {
    // display = factor * SI + offset, as FMI 2.0 defines it.
    let conv = |u: &str, d: &str, x: f64| {
        let du = unit(u).unwrap().display.iter().find(|k| k.name == d).unwrap();
        du.factor * x + du.offset
    };
    assert_eq!(conv("m", "mm", 0.09), 90.0);
    assert_eq!(conv("N", "kN", 2.5e3), 2.5);
    assert_eq!(conv("N", "MN", 2.0e6), 2.0);
    assert_eq!(conv("J", "kJ", 6.0e4), 60.0);
    assert!((conv("K", "degC", 353.15) - 80.0).abs() < 1e-12);
    assert_eq!(conv("Pa", "MPa", 1.0e8), 100.0);
    assert_eq!(conv("N/m", "MN/m", 1.0e8), 100.0);
    // And the XML declares them so, and only the units and display units it uses.
    let xml = model_description_xml(&railfmu::models::friction_gear::META);
    for needle in [r#"<DisplayUnit name="mm" factor="1000"/>"#, r#"<DisplayUnit name="degC" factor="1" offset="-273.15"/>"#] {
        assert!(xml.contains(needle), "missing {needle}");
    }
    assert!(!xml.contains(r#"<Unit name="Pa">"#), "the friction gear has no pressure");
    for e in catalogue() {
        let xml = model_description_xml(e.meta);
        let units: Vec<&str> = xml.split("<Unit name=\"").skip(1).filter_map(|r| r.split('"').next()).collect();
        for u in units {
            assert!(e.meta.variables.iter().any(|v| v.unit == u), "{}: unit {u} declared but unused", e.meta.model_identifier);
        }
        for v in e.meta.variables.iter().filter(|v| v.ty == VarType::Real) {
            assert!(!v.unit.is_empty(), "{}: {} has no unit", e.meta.model_identifier, v.name);
        }
        for key in ["author", "version", "copyright", "license", "generationDateAndTime"] {
            assert!(xml.contains(&format!(" {key}=\"")), "{}: no {key}", e.meta.model_identifier);
        }
    }
}

#[test]
fn outputs_declare_the_inputs_they_follow_at_the_same_instant() {
    // ModelStructure indices are 1-based: q = 1, v = 2; S = 3, P_diss = 6.
    let unknown = |xml: &str, index: usize| -> String {
        let outputs = xml.split("<Outputs>").nth(1).unwrap().split("</Outputs>").next().unwrap();
        let tag = outputs.split("<Unknown").find(|u| u.contains(&format!("index=\"{index}\""))).unwrap().to_string();
        tag.split("dependencies=\"").nth(1).unwrap().split('"').next().unwrap().to_string()
    };
    let gear = model_description_xml(&railfmu::models::friction_gear::META);
    assert_eq!(unknown(&gear, 3), "1", "a gear's force follows q, not v, at the same instant");
    assert_eq!(unknown(&gear, 6), "", "no power in no time");
    let spring = model_description_xml(&railfmu::models::spring_damper::META);
    assert_eq!(unknown(&spring, 3), "1 2", "S = k*q + c*v");
    assert_eq!(unknown(&spring, 5), "", "E_abs: nothing is dissipated in no time");
    assert_eq!(unknown(&spring, 6), "2", "P_diss = c*v^2");
}

#[test]
fn documentation_lists_every_variable_and_equation() {
    for e in catalogue() {
        let html = documentation_html(e.meta, "<p>example</p>");
        let packaged = String::from_utf8(common::fmu_member(e.meta.model_identifier, "documentation/index.html")).unwrap();
        for v in e.meta.variables {
            assert!(html.contains(&format!("<code>{}</code>", v.name)) && packaged.contains(&format!("<code>{}</code>", v.name)));
        }
        for (eq, _) in e.meta.docs.equations {
            assert!(packaged.contains(eq), "{eq}");
        }
        if railfmu::coupling::has_interface(e.meta) {
            assert!(packaged.contains("peak force"), "worked example results are in the packaged page");
        }
        assert!(packaged.contains(e.meta.docs.example), "the worked example is in the page");
    }
}
