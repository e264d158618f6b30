//! One registration: every family of `railfmu::families!` has its cdylib crate in `fmu/`
//! (the workspace takes `fmu/*`), and every cdylib crate there is a registered family,
//! so a typo fails here rather than at packaging.

use std::collections::BTreeSet;
use std::path::Path;

use railfmu::models::catalogue;

/// `[lib] name` of every cdylib crate in `fmu/`.
fn cdylib_crates() -> BTreeSet<String> {
    let fmu = Path::new(env!("CARGO_MANIFEST_DIR")).join("fmu");
    let mut names = BTreeSet::new();
    for dir in std::fs::read_dir(&fmu).unwrap().flatten() {
        let Ok(toml) = std::fs::read_to_string(dir.path().join("Cargo.toml")) else { continue };
        if !toml.contains("\"cdylib\"") {
            continue;
        }
        let lib = toml.split("[lib]").nth(1).expect("a [lib] section");
        let name = lib.split("name = \"").nth(1).and_then(|r| r.split('"').next()).expect("a lib name");
        names.insert(name.to_string());
    }
    names
}

#[test]
fn every_family_has_its_crate_and_every_crate_its_family() {
    let families: BTreeSet<String> = catalogue().iter().map(|e| e.binary.to_string()).collect();
    let crates = cdylib_crates();
    assert_eq!(families, crates, "railfmu::families! and the cdylib crates in fmu/ differ");
}
