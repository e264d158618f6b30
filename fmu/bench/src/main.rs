//! The hydraulic damper bench test (10.1.1) on a packaged FMU:
//! `cargo run --release -p railfmu-bench -- [FMU] [OUT_DIR]`
//! (defaults: target/fmu/HydraulicDamper.fmu, target/bench/HydraulicDamper). Writes
//! summary.csv (second method and P(S) areas), pv.csv (first method) and ps.csv
//! (working diagrams), with the hot (80 °C) and cold (−60 °C) runs at V2 appended, and
//! the plots pv.png (power characteristic) and ps.png (working diagrams); prints the
//! summary.

use std::io::Read;
use std::path::PathBuf;

mod plot;

use railfmu::bench::{at_temperature, heated, pv_csv, ps_csv, summary_csv, Bench, Dut};
use railfmu::host::Library;

fn main() {
    if let Err(e) = run() {
        eprintln!("damper_bench: {e}");
        std::process::exit(1);
    }
}

/// What the bench needs of a packaged FMU: its GUID, its binary (extracted into `dir`)
/// and its modelDescription.xml, from one read of the archive.
struct Packaged {
    guid: String,
    so: PathBuf,
    xml: String,
}

impl Packaged {
    fn open(fmu: &PathBuf, dir: &std::path::Path) -> Result<Packaged, String> {
        let f = std::fs::File::open(fmu).map_err(|e| format!("{}: {e}", fmu.display()))?;
        let mut z = zip::ZipArchive::new(f).map_err(|e| e.to_string())?;
        let mut xml = String::new();
        z.by_name("modelDescription.xml").map_err(|e| e.to_string())?.read_to_string(&mut xml).map_err(|e| e.to_string())?;
        let guid = attr(&xml, "<fmiModelDescription", "guid").ok_or("no guid")?;
        let id = attr(&xml, "<CoSimulation", "modelIdentifier").ok_or("no modelIdentifier")?;
        let mut bytes = Vec::new();
        z.by_name(&format!("binaries/linux64/{id}.so")).map_err(|e| e.to_string())?.read_to_end(&mut bytes).map_err(|e| e.to_string())?;
        std::fs::create_dir_all(dir).map_err(|e| e.to_string())?;
        let so = dir.join(format!("{id}.so"));
        std::fs::write(&so, bytes).map_err(|e| e.to_string())?;
        Ok(Packaged { guid, so, xml })
    }

    /// The value reference of a variable, if the FMU has it.
    fn vr(&self, name: &str) -> Option<u32> {
        attr(&self.xml, &format!("name=\"{name}\""), "valueReference")?.parse().ok()
    }
}

/// The value of attribute `key` of the first element at or after `anchor`.
fn attr(xml: &str, anchor: &str, key: &str) -> Option<String> {
    let rest = &xml[xml.find(anchor)?..];
    let k = rest.find(&format!("{key}=\""))? + key.len() + 2;
    Some(rest[k..k + rest[k..].find('"')?].to_string())
}

fn run() -> Result<(), String> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..");
    let fmu = args.first().map(PathBuf::from).unwrap_or_else(|| root.join("target/fmu/HydraulicDamper.fmu"));
    let stem = fmu.file_stem().map(|s| s.to_string_lossy().into_owned()).unwrap_or_default();
    let out = args.get(1).map(PathBuf::from).unwrap_or_else(|| root.join("target/bench").join(&stem));
    let packaged = Packaged::open(&fmu, &out)?;
    let t_oil = packaged.vr("T_oil");
    let lib = Library::load(&packaged.so)?;
    let dut = Dut { lib, guid: packaged.guid.clone(), reals: vec![], ints: vec![], t_oil };
    let bench = Bench::default();
    let mut results = bench.run(&dut)?;
    // Hot (bled at V2 until the oil reaches 80 degC) and cold (out of the climatic
    // chamber at -60 degC, the minimum for cold climates) runs at V2.
    if let (Some(t_start), Some(_)) = (packaged.vr("T_start"), t_oil) {
        results.push(heated(&bench, &dut, 353.15)?);
        results.push(at_temperature(&bench, &dut, t_start, 213.15)?);
    }
    for (name, text) in [("summary.csv", summary_csv(&results)), ("pv.csv", pv_csv(&results)), ("ps.csv", ps_csv(&results))] {
        std::fs::write(out.join(name), text).map_err(|e| e.to_string())?;
    }
    if plot::register_font() {
        plot::power_characteristic(&results, &out.join("pv.png"))?;
        plot::working_diagrams(&results, &out.join("ps.png"))?;
    } else {
        eprintln!("damper_bench: no TrueType font (install fonts-dejavu-core or set RAILFMU_FONT): no plots");
    }
    println!("{:>10} {:>14} {:>14} {:>12} {:>10}", "V m/s", "P ext kN", "P comp kN", "area J", "T_oil degC");
    for r in &results {
        let t = r.t_oil.map_or(String::new(), |t| format!("{:.1}", t - 273.15));
        println!("{:>10} {:>14.3} {:>14.3} {:>12.2} {:>10}", r.rate, r.p_extension * 1e-3, r.p_compression * 1e-3, r.area, t);
    }
    if results.len() == 6 {
        let (base, hot, cold) = (&results[1], &results[4], &results[5]);
        println!(
            "V2 = 0.15 m/s: extension force {:+.1} % at 80 degC, {:+.1} % at -60 degC against the run at 20 degC",
            100.0 * (hot.p_extension / base.p_extension - 1.0),
            100.0 * (cold.p_extension / base.p_extension - 1.0)
        );
    }
    println!("written to {}", out.display());
    Ok(())
}
