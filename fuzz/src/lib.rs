//! The C-ABI fuzz driver, shared by the libFuzzer targets (see `driver.rs`).
mod driver;
pub use driver::drive;
