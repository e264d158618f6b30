//! Shared helpers of the Rust integration tests: they use the packaged archives in
//! `target/fmu/` (built by `cargo run --release -p railfmu-pack`), as a host would.
#![allow(dead_code)]

pub mod suite;

use std::io::Read;
use std::path::PathBuf;
use std::sync::Arc;

use railfmu::certify::Device;
use railfmu::fmi::meta::ModelMeta;
use railfmu::import::Library;

pub fn target_dir() -> PathBuf {
    std::env::var_os("CARGO_TARGET_DIR").map(PathBuf::from).unwrap_or_else(|| PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("target"))
}

pub fn fmu_path(id: &str) -> PathBuf {
    target_dir().join("fmu").join(format!("{id}.fmu"))
}

/// Reads one member of a packaged FMU.
pub fn fmu_member(id: &str, member: &str) -> Vec<u8> {
    let path = fmu_path(id);
    let f =
        std::fs::File::open(&path).unwrap_or_else(|e| panic!("{}: {e}; run `cargo run --release -p railfmu-pack` first", path.display()));
    let mut z = zip::ZipArchive::new(f).expect("a zip archive");
    let mut m = z.by_name(member).unwrap_or_else(|e| panic!("{id}.fmu has no {member}: {e}"));
    let mut bytes = Vec::new();
    m.read_to_end(&mut bytes).expect("readable member");
    bytes
}

/// A packaged FMU opened by the certification bench (model description read, interface
/// checkable), by model identifier.
pub fn device(id: &str) -> Device {
    Device::open(&fmu_path(id)).unwrap_or_else(|e| panic!("{e}; run `cargo run --release -p railfmu-pack` first"))
}

/// The packaged FMU of `meta`, imported (rust-fmi extracts it into a folder of its own
/// that lives as long as the handle).
pub fn load(meta: &ModelMeta) -> Arc<Library> {
    Library::open(&fmu_path(meta.model_identifier)).unwrap_or_else(|e| panic!("{e}; run `cargo run --release -p railfmu-pack` first"))
}
