//! `cargo run --release -p railfmu-pack`: builds every FMU's cdylib (release), writes
//! `target/fmu/<ModelIdentifier>.fmu` for each, prints what it built, then runs the
//! demo (a car collision) through each packaged archive.
//!
//! Options: `--no-build` (use the libraries already in target/release),
//! `--no-demo`.

use std::fs;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::Command;
use std::sync::Arc;

use railfmu::import::{collision, Collision, Library, Slave};
use railfmu::models::catalogue;
use railfmu_model_description::{documentation_html, generation_time, model_description_xml_at};

/// The demo scenario: two 100 t cars, the hammer car at 1.5 m/s, 1 ms steps.
const DEMO_MASS: f64 = 100e3;
const DEMO_SPEED: f64 = 1.5;
const DEMO_STEP: f64 = 1e-3;

fn workspace_root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..").canonicalize().expect("workspace root exists")
}

fn target_dir(root: &Path) -> PathBuf {
    std::env::var_os("CARGO_TARGET_DIR").map(PathBuf::from).unwrap_or_else(|| root.join("target"))
}

/// Builds every cdylib of the workspace (each family's crate in `fmu/`) in one go.
fn build(root: &Path) -> Result<(), String> {
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
    let st = Command::new(cargo)
        .current_dir(root)
        .args(["build", "--release", "--workspace", "--lib", "--exclude", "fmu-broken-state"])
        .status()
        .map_err(|e| format!("cannot run cargo: {e}"))?;
    st.success().then_some(()).ok_or_else(|| format!("cargo build failed: {st}"))
}

fn run_demo(lib: &Arc<Library>) -> Result<Collision, String> {
    let mut s = Slave::ready(lib, "demo", &[], &[])?;
    collision(&mut s, DEMO_MASS, DEMO_MASS, DEMO_SPEED, DEMO_STEP, 2.0)
}

fn example_html(c: &Collision) -> String {
    format!(
        "<table><tr><th>quantity</th><th>value</th></tr>\
<tr><td>cars</td><td>2 x {:.0} t, hammer car at {} m/s, 1 ms communication step</td></tr>\
<tr><td>peak force |S|</td><td>{:.1} kN</td></tr>\
<tr><td>maximum coupling compression -q</td><td>{:.1} mm</td></tr>\
<tr><td>kinetic energy before / after</td><td>{:.2} kJ / {:.2} kJ</td></tr>\
<tr><td>absorbed energy E_abs</td><td>{:.2} kJ</td></tr>\
<tr><td>{}</td><td>{:.3} m/s after {:.3} s</td></tr></table>",
        DEMO_MASS * 1e-3,
        DEMO_SPEED,
        c.peak_force * 1e-3,
        c.max_compression * 1e3,
        c.kinetic_before * 1e-3,
        c.kinetic_after * 1e-3,
        c.absorbed * 1e-3,
        if c.separated { "separation speed" } else { "not separated at the end of the run; relative speed" },
        c.separation_speed,
        c.duration
    )
}

fn write_fmu(path: &Path, id: &str, xml: &str, so: &[u8], docs: &str) -> Result<(), String> {
    use zip::write::SimpleFileOptions;
    let file = fs::File::create(path).map_err(|e| format!("{}: {e}", path.display()))?;
    let mut z = zip::ZipWriter::new(file);
    // Fixed timestamps (the zip crate's default epoch) keep the archive reproducible.
    let opts = SimpleFileOptions::default().compression_method(zip::CompressionMethod::Deflated);
    let so_opts = opts.unix_permissions(0o755);
    for (name, data, o) in [
        ("modelDescription.xml".to_string(), xml.as_bytes(), opts),
        (format!("binaries/linux64/{id}.so"), so, so_opts),
        ("documentation/index.html".to_string(), docs.as_bytes(), opts),
    ] {
        z.start_file(name, o).map_err(|e| e.to_string())?;
        z.write_all(data).map_err(|e| e.to_string())?;
    }
    z.finish().map_err(|e| e.to_string())?;
    Ok(())
}

/// Extracts the binary from a packaged archive, as a host would.
fn main() {
    if let Err(e) = run() {
        eprintln!("railfmu-pack: {e}");
        std::process::exit(1);
    }
}

fn run() -> Result<(), String> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let root = workspace_root();
    let target = target_dir(&root);
    let entries = catalogue();
    let generated = generation_time();
    for e in &entries {
        e.meta.self_check()?;
    }
    if !args.iter().any(|a| a == "--no-build") {
        build(&root)?;
    }
    let out_dir = target.join("fmu");
    fs::create_dir_all(&out_dir).map_err(|e| e.to_string())?;
    println!("\n{:<30} {:>9} {:>5} {:<40}", "FMU", "size", "vars", "GUID");
    let mut built = Vec::new();
    for e in &entries {
        let id = e.meta.model_identifier;
        let so_path = target.join("release").join(format!("lib{}.so", e.binary));
        let so = fs::read(&so_path).map_err(|err| {
            format!(
                "{}: {err}: no crate builds lib{}.so; add fmu/<name>/ with [lib] name = \"{}\", crate-type = [\"cdylib\"] and \
`railfmu::export_fmu!(<type>);` (see fmu/spring_damper)",
                so_path.display(),
                e.binary,
                e.binary
            )
        })?;
        let xml = model_description_xml_at(e.meta, &generated);
        // The collision demo needs the one-directional coupling interface.
        let mut extra = if railfmu::coupling::has_interface(e.meta) {
            example_html(&run_demo(&Library::from_parts(&xml, &so_path)?).map_err(|err| format!("{id}: worked example failed: {err}"))?)
        } else {
            String::new()
        };
        // Catalogue presets carry their calibration against the monograph.
        if let Some(computed) = e.meta.docs.computed {
            extra.push_str(&computed(e.meta));
        }
        let docs = documentation_html(e.meta, &extra);
        let fmu_path = out_dir.join(format!("{id}.fmu"));
        write_fmu(&fmu_path, id, &xml, &so, &docs)?;
        let size = fs::metadata(&fmu_path).map_err(|e| e.to_string())?.len();
        println!("{:<30} {:>6} kB {:>5} {:<40}", id, size / 1024, e.meta.variables.len(), e.meta.guid());
        built.push(fmu_path);
    }
    println!("written to {}", out_dir.display());
    if args.iter().any(|a| a == "--no-demo") {
        return Ok(());
    }
    println!(
        "\nDemo: two {:.0} t cars, the hammer car at {} m/s, through each packaged FMU (binary extracted from the .fmu):",
        DEMO_MASS * 1e-3,
        DEMO_SPEED
    );
    println!("{:<30} {:>12} {:>14} {:>10} {:>10} {:>12}", "FMU", "peak |S| kN", "max -q mm", "KE0 kJ", "E_abs kJ", "v_sep m/s");
    for (e, fmu) in entries.iter().zip(&built).filter(|(e, _)| railfmu::coupling::has_interface(e.meta)) {
        // The demo runs the packaged archive, opened as a host would.
        let c = run_demo(&Library::open(fmu)?)?;
        println!(
            "{:<30} {:>12.1} {:>14.1} {:>10.2} {:>10.2} {:>12.3}",
            e.meta.model_identifier,
            c.peak_force * 1e-3,
            c.max_compression * 1e3,
            c.kinetic_before * 1e-3,
            c.absorbed * 1e-3,
            c.separation_speed
        );
    }
    Ok(())
}
