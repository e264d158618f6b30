//! Shared helpers of the Rust integration tests: they use the packaged archives in
//! `target/fmu/` (built by `cargo run --release -p railfmu-pack`), as a host would.
#![allow(dead_code)]

use std::io::Read;
use std::path::PathBuf;
use std::sync::Arc;

use railfmu::fmi::meta::ModelMeta;
use railfmu::host::Library;

pub fn target_dir() -> PathBuf {
    std::env::var_os("CARGO_TARGET_DIR")
        .map(PathBuf::from)
        .unwrap_or_else(|| PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("target"))
}

pub fn fmu_path(id: &str) -> PathBuf {
    target_dir().join("fmu").join(format!("{id}.fmu"))
}

/// Reads one member of a packaged FMU.
pub fn fmu_member(id: &str, member: &str) -> Vec<u8> {
    let path = fmu_path(id);
    let f = std::fs::File::open(&path)
        .unwrap_or_else(|e| panic!("{}: {e}; run `cargo run --release -p railfmu-pack` first", path.display()));
    let mut z = zip::ZipArchive::new(f).expect("a zip archive");
    let mut m = z.by_name(member).unwrap_or_else(|e| panic!("{id}.fmu has no {member}: {e}"));
    let mut bytes = Vec::new();
    m.read_to_end(&mut bytes).expect("readable member");
    bytes
}

/// Extracts the binary of a packaged FMU into a per-process temp dir and loads it.
pub fn load(meta: &ModelMeta) -> Arc<Library> {
    Library::load(&extracted_binary(meta)).expect("the packaged binary loads")
}

/// Path of the binary extracted from the packaged FMU.
pub fn extracted_binary(meta: &ModelMeta) -> PathBuf {
    let id = meta.model_identifier;
    let bytes = fmu_member(id, &format!("binaries/linux64/{id}.so"));
    let dir = std::env::temp_dir().join(format!("railfmu-tests-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let so = dir.join(format!("{id}.so"));
    if !so.exists() {
        let tmp = dir.join(format!("{id}.so.{:?}", std::thread::current().id()));
        std::fs::write(&tmp, bytes).unwrap();
        std::fs::rename(&tmp, &so).unwrap();
    }
    so
}
