//! The generic FMI 2.0 Co-Simulation layer: any [`CouplingModel`] becomes an FMU.

pub mod abi;
mod export;
pub mod instance;
pub mod log;
pub mod meta;
pub mod model;
pub mod snapshot;
pub mod uri;

pub use model::{CouplingModel, Event};
