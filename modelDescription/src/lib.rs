//! ActiveArm's model description and FMU documentation, written from the
//! variable declaration [`activearm::variables`] so that the XML, the
//! documentation and the binary cannot disagree.

pub mod dependencies;
pub mod documentation;
pub mod units;
pub mod xml;

pub use documentation::documentation_html;
pub use xml::model_description_xml;

/// The model's one-line description.
pub const DESCRIPTION: &str = "Actively controlled human forearm (elbow flexion, \
    pronation) with nine Hill-type muscles and the source paper's PID controller";
