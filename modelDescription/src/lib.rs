//! Generates `modelDescription.xml` (quick-xml) and `documentation/index.html` from the
//! same [`ModelMeta`] that the binary serves, so the two cannot drift: the GUID the
//! binary checks at `fmi2Instantiate` is computed from that metadata too.

mod docs;
mod xml;

pub use docs::documentation_html;
pub use xml::{generation_time, model_description_xml, model_description_xml_at};
