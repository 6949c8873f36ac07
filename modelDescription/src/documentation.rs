//! Writes an FMU's `documentation/index.html`: what the model is, the work
//! it reproduces, its frames and signs, model-specific sections, what every
//! Enumeration item means, every variable (from its [`ModelInfo`]), the
//! validation, the limitations, worked examples, the sources and the build
//! it documents. The page is generic ([`Page`], [`documentation_page`]);
//! ActiveArm's text is here, another FMU brings its own [`Page`].

use std::io;

use activearm::model::body::{REFERENCE_BODY_MASS, REFERENCE_STATURE};
use activearm::model::joint::{PassiveJoint, ELBOW_RANGE, PRONATION_RANGE};
use activearm::model::segments::{self, SegmentInertia};
use activearm::model::Parameters;
use activearm::variables::{variables, Kind, BODY_PRESET_ITEMS, CONTROLLER_MODE_ITEMS};
use fmi2::description::{format_real, ModelInfo, ScalarVariable, VariableType};
use quick_xml::events::{BytesDecl, BytesEnd, BytesStart, BytesText, Event};
use quick_xml::Writer;

use crate::activearm_info::activearm_info;
use crate::xml::{origin, DateSource, Origin, SHORT_COMMIT_LENGTH};

type Html = Writer<Vec<u8>>;

/// An FMU's own text of its documentation page.
pub struct Page<'a> {
    pub overview: &'a [&'a str],
    /// The publication the model reproduces, if any.
    pub source_paper: Option<&'a Citation<'a>>,
    /// Frames, signs and units.
    pub frames: &'a [&'a str],
    /// Model-specific sections, after the frames (controller modes, range
    /// of motion, ...).
    pub sections: Vec<Section>,
    pub validation: Option<&'a Validation<'a>>,
    pub limitations: &'a [&'a str],
    pub examples: &'a [Example<'a>],
    pub sources: &'a [&'a str],
}

/// A publication. A part the project's copy of it does not state is `None`
/// and the page says so (rather than guess it).
pub struct Citation<'a> {
    pub title: &'a str,
    pub authors: Option<&'a str>,
    pub venue: Option<&'a str>,
    pub year: Option<&'a str>,
    /// Where the citation is taken from.
    pub provenance: &'a str,
    /// What the model takes from it.
    pub use_in_model: &'a [&'a str],
}

impl Citation<'_> {
    /// "Authors (year): Title. Venue.", the parts known; the unknown ones
    /// named as such.
    pub fn reference(&self) -> String {
        let mut reference = String::new();
        if let Some(authors) = self.authors {
            reference.push_str(authors);
            reference.push(' ');
        }
        if let Some(year) = self.year {
            reference.push_str(&format!("({year})"));
        }
        if !reference.is_empty() {
            reference = format!("{}: ", reference.trim_end());
        }
        reference.push_str(self.title);
        reference.push('.');
        if let Some(venue) = self.venue {
            reference.push_str(&format!(" {venue}."));
        }
        let missing: Vec<&str> = [
            ("authors", self.authors),
            ("venue", self.venue),
            ("year", self.year),
        ]
        .iter()
        .filter(|(_, value)| value.is_none())
        .map(|(name, _)| *name)
        .collect();
        if !missing.is_empty() {
            reference.push_str(&format!(
                " ({}: not stated in the project's copy of the paper)",
                missing.join(", ")
            ));
        }
        reference
    }
}

/// A section of the page: an anchor, a heading and its content.
pub struct Section {
    pub id: String,
    pub heading: String,
    pub blocks: Vec<Block>,
}

/// Content of a [`Section`].
pub enum Block {
    Paragraph(String),
    List(Vec<String>),
    /// A header row and rows of cells.
    Table(Vec<String>, Vec<Vec<String>>),
}

/// A validation summary: figures the crate does not compute, with where
/// they come from.
pub struct Validation<'a> {
    /// Where the figures are copied from (document and commit).
    pub provenance: &'a str,
    pub met: &'a [&'a str],
    /// Targets missed, and what the model does not reproduce.
    pub missed: &'a [&'a str],
    /// How to get the full report.
    pub full_report: &'a str,
}

/// A worked example.
pub struct Example<'a> {
    pub title: &'a str,
    /// What it does, where to run it, what it needs.
    pub description: &'a str,
    /// "python", "bash", ...: the code's language.
    pub language: &'a str,
    pub code: &'a str,
    /// Its output, when run as described (its last lines, for a run that
    /// also logs); `None` for an example that prints nothing to compare.
    pub expected_output: Option<&'a str>,
}

/// Anchors of the page's generic sections.
pub mod anchors {
    pub const SOURCE_PAPER: &str = "source-paper";
    pub const FRAMES: &str = "frames";
    pub const ENUMERATIONS: &str = "enumerations";
    pub const VARIABLES: &str = "variables";
    pub const VALIDATION: &str = "validation";
    pub const LIMITATIONS: &str = "limitations";
    pub const EXAMPLES: &str = "examples";
    pub const SOURCES: &str = "sources";
    pub const BUILD: &str = "build";
}

/// ActiveArm's `documentation/index.html`.
pub fn documentation_html() -> String {
    documentation_page(&activearm_page(), &activearm_info())
}

/// The `documentation/index.html` of an FMU.
pub fn documentation_page(page: &Page, info: &ModelInfo) -> String {
    let mut html = Writer::new_with_indent(Vec::new(), b' ', 1);
    write_page(&mut html, page, info, &origin()).expect("writing HTML to memory cannot fail");
    String::from_utf8(html.into_inner()).expect("the writer produces UTF-8")
}

fn write_page(html: &mut Html, page: &Page, info: &ModelInfo, build: &Origin) -> io::Result<()> {
    html.write_event(Event::Decl(BytesDecl::new("1.0", Some("UTF-8"), None)))?;
    html.write_event(Event::DocType(BytesText::from_escaped("html")))?;
    html.create_element("html")
        .with_attribute(("xmlns", "http://www.w3.org/1999/xhtml"))
        .with_attribute(("lang", "en"))
        .write_inner_content(|html| {
            html.create_element("head").write_inner_content(|html| {
                html.create_element("meta")
                    .with_attribute(("charset", "UTF-8"))
                    .write_empty()?;
                text(html, "title", info.model_name)?;
                text(
                    html,
                    "style",
                    "body{font-family:sans-serif;max-width:70em;margin:auto}\
                     table{border-collapse:collapse}td,th{border:1px solid #999;padding:2px 6px}\
                     pre{background:#f4f4f4;padding:6px;overflow-x:auto}\
                     .provenance{font-style:italic}",
                )
            })?;
            html.create_element("body")
                .write_inner_content(|html| write_body(html, page, info, build))?;
            Ok(())
        })?;
    Ok(())
}

/// The page's sections in order: (anchor, heading), for the contents.
fn contents<'p>(page: &'p Page, info: &ModelInfo) -> Vec<(&'p str, &'p str)> {
    let mut entries = Vec::new();
    if page.source_paper.is_some() {
        entries.push((anchors::SOURCE_PAPER, "Source paper"));
    }
    entries.push((anchors::FRAMES, "Frames and signs"));
    for section in &page.sections {
        entries.push((section.id.as_str(), section.heading.as_str()));
    }
    if !enumeration_variables(info).is_empty() {
        entries.push((anchors::ENUMERATIONS, "Enumerations"));
    }
    entries.push((anchors::VARIABLES, "Variables"));
    if page.validation.is_some() {
        entries.push((anchors::VALIDATION, "Validation summary"));
    }
    if !page.limitations.is_empty() {
        entries.push((anchors::LIMITATIONS, "Limitations"));
    }
    if !page.examples.is_empty() {
        entries.push((anchors::EXAMPLES, "Examples"));
    }
    entries.push((anchors::SOURCES, "Sources"));
    entries.push((anchors::BUILD, "This build"));
    entries
}

fn write_body(html: &mut Html, page: &Page, info: &ModelInfo, build: &Origin) -> io::Result<()> {
    let title = format!("{} {}", info.model_name, build.version(info.version));
    text(html, "h1", &title)?;
    text(html, "p", info.description)?;
    for paragraph in page.overview {
        text(html, "p", paragraph)?;
    }
    html.create_element("nav").write_inner_content(|html| {
        text(html, "h2", "Contents")?;
        html.create_element("ul").write_inner_content(|html| {
            for (id, heading) in contents(page, info) {
                let href = format!("#{id}");
                html.create_element("li").write_inner_content(|html| {
                    html.create_element("a")
                        .with_attribute(("href", href.as_str()))
                        .write_text_content(BytesText::new(heading))?;
                    Ok(())
                })?;
            }
            Ok(())
        })?;
        Ok(())
    })?;
    if let Some(citation) = page.source_paper {
        section(html, anchors::SOURCE_PAPER, "Source paper", |html| {
            write_citation(html, citation)
        })?;
    }
    section(html, anchors::FRAMES, "Frames and signs", |html| {
        list(html, page.frames)
    })?;
    for s in &page.sections {
        section(html, &s.id, &s.heading, |html| {
            for block in &s.blocks {
                write_block(html, block)?;
            }
            Ok(())
        })?;
    }
    if !enumeration_variables(info).is_empty() {
        section(html, anchors::ENUMERATIONS, "Enumerations", |html| {
            write_enumerations(html, info)
        })?;
    }
    section(html, anchors::VARIABLES, "Variables", |html| {
        write_variable_table(html, info)
    })?;
    if let Some(validation) = page.validation {
        section(html, anchors::VALIDATION, "Validation summary", |html| {
            write_validation(html, validation)
        })?;
    }
    if !page.limitations.is_empty() {
        section(html, anchors::LIMITATIONS, "Limitations", |html| {
            list(html, page.limitations)
        })?;
    }
    if !page.examples.is_empty() {
        section(html, anchors::EXAMPLES, "Examples", |html| {
            for example in page.examples {
                write_example(html, example)?;
            }
            Ok(())
        })?;
    }
    section(html, anchors::SOURCES, "Sources", |html| {
        list(html, page.sources)
    })?;
    section(html, anchors::BUILD, "This build", |html| {
        write_build(html, info, build)
    })
}

/// `<section id=..><h2>heading</h2>...</section>`.
fn section(
    html: &mut Html,
    id: &str,
    heading: &str,
    content: impl FnOnce(&mut Html) -> io::Result<()>,
) -> io::Result<()> {
    html.create_element("section")
        .with_attribute(("id", id))
        .write_inner_content(|html| {
            text(html, "h2", heading)?;
            content(html)
        })?;
    Ok(())
}

fn text(html: &mut Html, tag: &str, content: &str) -> io::Result<()> {
    html.create_element(tag)
        .write_text_content(BytesText::new(content))?;
    Ok(())
}

fn list<S: AsRef<str>>(html: &mut Html, items: &[S]) -> io::Result<()> {
    html.create_element("ul").write_inner_content(|html| {
        for item in items {
            text(html, "li", item.as_ref())?;
        }
        Ok(())
    })?;
    Ok(())
}

fn table<S: AsRef<str>>(html: &mut Html, header: &[S], rows: &[Vec<String>]) -> io::Result<()> {
    html.create_element("table").write_inner_content(|html| {
        html.create_element("tr").write_inner_content(|html| {
            for heading in header {
                text(html, "th", heading.as_ref())?;
            }
            Ok(())
        })?;
        for row in rows {
            html.create_element("tr").write_inner_content(|html| {
                for cell in row {
                    text(html, "td", cell)?;
                }
                Ok(())
            })?;
        }
        Ok(())
    })?;
    Ok(())
}

fn write_block(html: &mut Html, block: &Block) -> io::Result<()> {
    match block {
        Block::Paragraph(p) => text(html, "p", p),
        Block::List(items) => list(html, items),
        Block::Table(header, rows) => table(html, header, rows),
    }
}

/// `<pre><code class="language-..">` with nothing between the tags: the
/// writer's indentation would be part of the preformatted text.
fn preformatted(html: &mut Html, class: &str, content: &str) -> io::Result<()> {
    html.write_event(Event::Start(BytesStart::new("pre")))?;
    // An empty text keeps the writer from breaking the line before <code>.
    html.write_event(Event::Text(BytesText::new("")))?;
    html.write_event(Event::Start(
        BytesStart::new("code").with_attributes([("class", class)]),
    ))?;
    html.write_event(Event::Text(BytesText::new(content)))?;
    html.write_event(Event::End(BytesEnd::new("code")))?;
    html.write_event(Event::Text(BytesText::new("")))?;
    html.write_event(Event::End(BytesEnd::new("pre")))?;
    Ok(())
}

fn write_citation(html: &mut Html, citation: &Citation) -> io::Result<()> {
    text(html, "p", &citation.reference())?;
    let unknown = "not stated in the project's copy of the paper";
    html.create_element("dl").write_inner_content(|html| {
        for (term, value) in [
            ("Title", Some(citation.title)),
            ("Authors", citation.authors),
            ("Venue", citation.venue),
            ("Year", citation.year),
        ] {
            text(html, "dt", term)?;
            text(html, "dd", value.unwrap_or(unknown))?;
        }
        Ok(())
    })?;
    html.create_element("p")
        .with_attribute(("class", "provenance"))
        .write_text_content(BytesText::new(citation.provenance))?;
    list(html, citation.use_in_model)
}

/// The Enumeration variables, in their order.
fn enumeration_variables(info: &ModelInfo) -> Vec<&ScalarVariable> {
    info.variables
        .iter()
        .filter(|v| matches!(v.declared, VariableType::Enumeration(_)))
        .collect()
}

/// One table per Enumeration variable: every item's value, name and meaning.
fn write_enumerations(html: &mut Html, info: &ModelInfo) -> io::Result<()> {
    text(
        html,
        "p",
        "Every Enumeration parameter and what each of its items means (from the model's \
         variable declaration, as in modelDescription.xml). Hosts such as fmpy set an \
         Enumeration by its value (an Integer), not by the item's name.",
    )?;
    for v in enumeration_variables(info) {
        let VariableType::Enumeration(e) = v.declared else {
            continue;
        };
        let id = format!("enumeration-{}", v.name);
        html.create_element("div")
            .with_attribute(("id", id.as_str()))
            .write_inner_content(|html| {
                let heading = format!("{} (type {})", v.name, e.name);
                text(html, "h3", &heading)?;
                text(html, "p", &v.description)?;
                let rows: Vec<Vec<String>> = e
                    .items
                    .iter()
                    .map(|(value, name, description)| {
                        let start = v.start.as_deref() == Some(value.to_string().as_str());
                        vec![
                            value.to_string(),
                            name.to_string(),
                            description.to_string(),
                            if start { "default" } else { "" }.to_string(),
                        ]
                    })
                    .collect();
                table(html, &["Value", "Item", "Meaning", "Start value"], &rows)
            })?;
    }
    Ok(())
}

fn write_variable_table(html: &mut Html, info: &ModelInfo) -> io::Result<()> {
    const HEADER: [&str; 7] = [
        "Name",
        "Causality",
        "Unit",
        "Start",
        "Min",
        "Max",
        "Description",
    ];
    let rows: Vec<Vec<String>> = info.variables.iter().map(|v| row(v).to_vec()).collect();
    table(html, &HEADER, &rows)
}

/// The table cells of one variable.
pub fn row(v: &ScalarVariable) -> [String; 7] {
    let causality = v.causality.name();
    let bound = |b: Option<f64>| b.map(format_real).unwrap_or_default();
    let (unit, min, max) = match v.declared {
        VariableType::Real { unit, min, max, .. } => (unit.to_string(), bound(min), bound(max)),
        VariableType::Boolean => (String::new(), String::new(), String::new()),
        VariableType::Enumeration(e) => (e.name.to_string(), String::new(), String::new()),
    };
    [
        v.name.clone(),
        causality.to_string(),
        unit,
        v.start.clone().unwrap_or_else(|| "calculated".to_string()),
        min,
        max,
        v.description.clone(),
    ]
}

fn write_validation(html: &mut Html, validation: &Validation) -> io::Result<()> {
    html.create_element("p")
        .with_attribute(("class", "provenance"))
        .write_text_content(BytesText::new(validation.provenance))?;
    text(html, "h3", "Met")?;
    list(html, validation.met)?;
    text(html, "h3", "Missed, or not reproduced")?;
    list(html, validation.missed)?;
    text(html, "p", validation.full_report)
}

fn write_example(html: &mut Html, example: &Example) -> io::Result<()> {
    html.create_element("div")
        .with_attribute(("class", "example"))
        .write_inner_content(|html| {
            text(html, "h3", example.title)?;
            text(html, "p", example.description)?;
            preformatted(
                html,
                &format!("language-{}", example.language),
                example.code,
            )?;
            if let Some(output) = example.expected_output {
                text(html, "p", "Expected output:")?;
                preformatted(html, "output", output)?;
            }
            Ok(())
        })?;
    Ok(())
}

/// What the page and modelDescription.xml say of the build, and what the
/// marks mean.
fn write_build(html: &mut Html, info: &ModelInfo, build: &Origin) -> io::Result<()> {
    let version = build.version(info.version);
    let mut facts = vec![if build.commit.is_some() {
        format!(
            "Version: {version} (modelDescription.xml's version: the model's version {}, then \
             \"+g\" and the first {SHORT_COMMIT_LENGTH} hex digits of the commit)",
            info.version
        )
    } else {
        format!("Version: {version}")
    }];
    facts.push(match build.commit_label() {
        Some(commit) => format!("Commit: {commit}"),
        None => "Commit: not known (built without git, e.g. from a source archive)".to_string(),
    });
    facts.push(match (build.date_time(), build.date_source) {
        (Some(date), Some(DateSource::Git)) => format!(
            "Date: {date}, the commit's date (modelDescription.xml's generationDateAndTime)"
        ),
        (Some(date), _) => format!(
            "Date: {date}, from SOURCE_DATE_EPOCH at build time \
             (modelDescription.xml's generationDateAndTime)"
        ),
        (None, _) => "Date: not known (no git and no SOURCE_DATE_EPOCH): modelDescription.xml \
                      has no generationDateAndTime"
            .to_string(),
    });
    facts.push(format!("GUID {}", info.guid));
    list(html, &facts)?;
    if build.dirty {
        text(
            html,
            "p",
            "-dirty: this FMU was built from a working tree whose tracked files differed from \
             the commit named, so it is not exactly that commit (and two such builds on the same \
             commit may differ). Results meant to be traced back should come from a build \
             of a clean commit.",
        )?;
    }
    text(
        html,
        "p",
        "modelDescription.xml names the git commit being built (generationTool: the full hash; \
         version: its first 12 hex digits) and gives the commit's date, not the time of the \
         build, as generationDateAndTime (UTC): building the same tree again gives the same \
         file, so a population study (which hashes modelDescription.xml into its signature) \
         resumes across rebuilds. A tree with uncommitted changes to tracked files is marked \
         \"-dirty\" (the date stays the commit's). Without git the commit is left out and the \
         date taken from SOURCE_DATE_EPOCH if it is set, else generationDateAndTime is \
         omitted rather than given a false value.",
    )
}

// ---------------------------------------------------------------------------
// ActiveArm's page.

const OVERVIEW: &[&str] = &[
    "ActiveArm is a two-degree-of-freedom model of a human forearm, elbow flexion/extension \
     and forearm pronation/supination, for vehicle-safety engineers who couple occupant \
     models in FMI simulators: an arm that braces, holds a load or reacts to braking with \
     muscle forces instead of a passive joint. The upper arm is held by the host (its \
     flexion, rate and acceleration and the shoulder's acceleration from vehicle motion \
     are inputs); the loads of the forearm on the upper arm are outputs.",
    "Nine Hill-type muscles act on the two joints: biceps long and short head, triceps \
     long, lateral and medial head, brachialis, brachioradialis, pronator teres and \
     supinator. Their strength, curves and paths (moment arms) follow the MoBL-ARMS model \
     (Holzbaur et al. 2005); the forearm and hand inertia follow de Leva (1996).",
    "Two controllers command the muscles (see Controller modes): the physiological human \
     mode (the default) and the source paper's PID controller (paper mode).",
    "ActiveArm.fmu is an FMI 2.0 FMU for Co-Simulation and Model Exchange; \
     ActiveArm-fmi3.fmu is the same model and library as FMI 3.0 (both interfaces; \
     its value references: time 0, a Float64 keeps its FMI 2.0 reference r, a Boolean \
     is 100000 + r, an Enumeration 200000 + r). In Co-Simulation it integrates with a \
     RK4 method on a global time grid (parameter solver.step_size, sub-stepped where \
     needed), so results \
     do not depend on how the host chooses its communication steps; in Model Exchange the \
     host's solver integrates its 32 continuous states (every part of the model's state), \
     and a change of the inputs made at an event reaches the muscles one neural delay \
     later, announced as a time event. It supports variable communication steps, \
     getting, setting and serializing its state, and several instances per process.",
];

/// The source paper, as the project's copy of it (reference/paper.txt)
/// gives it: title, abstract and keywords, but no authors, venue or year.
pub const SOURCE_PAPER: Citation = Citation {
    title: "Active controlled muscles in numerical model of human arm for movement in two \
            degrees of freedom",
    authors: None,
    venue: None,
    year: None,
    provenance: "Title as in the copy of the paper the project works from (its reference \
                 text, paper.txt), which gives the title, the abstract and the keywords (anatomy, arms, bones, models, \
                 multi body) but names no authors, venue or year; they are therefore not \
                 given here. The paper describes a MADYMO multibody arm (HUMOS2 mesh) with \
                 Hill-type muscles and a PID-based controller, compared with volunteer \
                 experiments (EMG, elbow angle).",
    use_in_model: &[
        "The controller of paper mode: one PID element per degree of freedom on the \
         specified minus the actual angle, its clamped output split over the agonist and \
         antagonist muscle groups.",
        "The validation's main scenario: the fast elbow flexion and back (1.6 rad, \
         \"as fast as possible\"), 0.5-0.7 s in the volunteers, with their peak EMG \
         (biceps 0.87, triceps 0.08).",
        "The muscle set of the two rotations (biceps, triceps, brachialis, \
         brachioradialis, pronator teres, supinator); the muscle data themselves are \
         MoBL-ARMS's, not the paper's.",
    ],
};

const FRAMES: &[&str] = &[
    "World frame fixed to the shoulder/torso: x forward, y left, z up; gravity along -z.",
    "A right arm by default; arm.side = left (2) makes it the right arm's mirror image in \
     the x-z plane. The frame stays the same (y left): for the left arm the model mirrors \
     the y components of hand.force.*, shoulder.acceleration.* and hand.position.*, and the \
     x and z components of hand.moment.*. The joint angles keep their anatomical meaning on \
     both arms.",
    "shoulder.flexion rotates the upper arm about -y at the shoulder joint centre (0: \
     hanging vertically); it is an input, continued between communication points with \
     shoulder.flexion_velocity and shoulder.flexion_acceleration, and the elbow centre moves \
     with it (upper arm length: de Leva 1996, scaled with stature). shoulder.acceleration is \
     the shoulder joint centre's.",
    "Elbow flexion angle: 0 = full extension, positive = flexion (hand forward and up).",
    "Pronation angle about the forearm long axis: 0 = neutral (thumb up at 90 deg elbow \
     flexion), positive = pronation, negative = supination.",
    "All values are in SI units; angles in rad (displayed in deg).",
];

/// What each `controller.mode` item is: (item name, explanation), one per
/// item of [`CONTROLLER_MODE_ITEMS`] (a test checks both ways).
pub const CONTROLLER_MODES: &[(&str, &str)] = &[
    (
        "paper",
        "The source paper's PID-based controller: one PID element per degree of freedom on \
         the specified minus the actual angle (pid.elbow.*, pid.forearm.*), its output \
         clamped to [-1, 1] and split over the agonist and antagonist muscles; \
         cocontraction is added to every muscle's excitation before the 0-1 clamp. \
         Selecting it alone keeps the defaults of the other parameters: the derivative \
         filter and anti-windup (two additions the paper does not describe), the 25 ms \
         neural delay and the activation dynamics. The paper's own configuration is \
         controller.mode = 1 with pid.derivative_filter = false, pid.anti_windup = false, \
         activation_dynamics.enabled = false and neural_delay = 0: then it is the paper's \
         plain PID exactly.",
    ),
    (
        "human",
        "A physiological controller. A voluntary servo (human.servo.*) drives \
         an internal model of the arm (its own inertia, gravity, payload, passive tissue, \
         muscles and activation dynamics) toward the specified angles; the internal \
         model's command reaches the muscles one neural delay later (neural_delay, a pure \
         transport delay, 25 ms by default: the short-latency stretch reflex, 20-30 ms) \
         and through first-order activation dynamics (10 ms activation, 40 ms \
         deactivation). Reflex-like PID feedback (human.pid.*) acts on the difference \
         between the internal model's angles one delay ago and the arm's. Co-contraction \
         is balanced: the weaker muscle group of each joint works at the cocontraction \
         level, the stronger at the level whose moment cancels it, and the reflex gains \
         rise with it. It moves with graded, EMG-like commands, holds loads, tracks smooth \
         targets and has a human-like stiffness (see Validation summary).",
    ),
];

/// What holds in both controller modes at initialization.
const INITIALIZATION: &[&str] = &[
    "fmi2ExitInitializationMode starts the arm at rest: every controller state \
     (integrals, filters, activations, internal model, delay line) in the static \
     equilibrium of the start posture under the start inputs.",
    "It then analyses the linearised closed loop (delay included) at that posture, and \
     with controller.check_vehicle_loads = true (default) the hold under a sustained 1 g \
     braking and a 1 g push. With controller.adapt_gains = true (default) it scales the \
     feedback gains where the loop would decay slower than 1 1/s (0.3 1/s in the paper's \
     own configuration), and the braking hold must decay too.",
    "Where the loop grows or decays slowly all the same, it logs a warning naming the \
     gains, the posture, the delay and the co-contraction. Read the FMU's log: a run with \
     such a warning is outside what the model was shown to hold.",
];

/// Controller modes: each item with its explanation, and initialization.
fn controller_section() -> Section {
    let defaults = Parameters::default();
    let start = enumeration_start("controller.mode", &defaults);
    let rows = CONTROLLER_MODE_ITEMS
        .iter()
        .map(|(value, name, _)| {
            let explanation = CONTROLLER_MODES
                .iter()
                .find(|(item, _)| item == name)
                .map(|(_, text)| *text)
                .unwrap_or_else(|| panic!("controller mode {name} is not explained"));
            let default = if Some(*value) == start {
                ", the default"
            } else {
                ""
            };
            format!("{name} ({value}{default}): {explanation}")
        })
        .collect();
    Section {
        id: "controller-modes".to_string(),
        heading: "Controller modes".to_string(),
        blocks: vec![
            Block::Paragraph(
                "controller.mode chooses how the muscles are commanded. With fmpy: \
                 start_values={\"controller.mode\": 1} (1 = paper, 2 = human)."
                    .to_string(),
            ),
            Block::List(rows),
            Block::Paragraph("In both modes:".to_string()),
            Block::List(INITIALIZATION.iter().map(|s| s.to_string()).collect()),
        ],
    }
}

/// The start value of an Enumeration parameter.
fn enumeration_start(name: &str, parameters: &Parameters) -> Option<i32> {
    variables().iter().find_map(|v| match v.kind {
        Kind::Enumeration(e) if v.name == name => Some((e.get)(parameters)),
        _ => None,
    })
}

/// `parameters` with an Enumeration parameter set to `value`.
fn with_enumeration(name: &str, value: i32, parameters: &Parameters) -> Parameters {
    let mut p = parameters.clone();
    let set = variables().iter().find_map(|v| match v.kind {
        Kind::Enumeration(e) if v.name == name => Some(e.set),
        _ => None,
    });
    let set = set.unwrap_or_else(|| panic!("{name} is no Enumeration"));
    assert!(set(&mut p, value), "{name} = {value} is no item");
    p
}

/// Heading of the range-of-motion section's table.
pub const RANGE_OF_MOTION_HEADER: [&str; 7] = [
    "Joint",
    "Angle",
    "Minimum (rad)",
    "Maximum (rad)",
    "Minimum (deg)",
    "Maximum (deg)",
    "Source",
];

fn range_row(joint: &str, angle: &str, range: (f64, f64), source: &str) -> Vec<String> {
    vec![
        joint.to_string(),
        angle.to_string(),
        format!("{:.4}", range.0),
        format!("{:.4}", range.1),
        format!("{:.1}", range.0.to_degrees()),
        format!("{:.1}", range.1.to_degrees()),
        source.to_string(),
    ]
}

/// The ranges of motion: the model's own constants (src/model/joint.rs).
fn range_of_motion_section() -> Section {
    let (elbow, forearm) = (PassiveJoint::elbow(), PassiveJoint::forearm());
    let rows = vec![
        range_row(
            "Elbow flexion/extension",
            "elbow.angle (0 = full extension, + = flexion)",
            ELBOW_RANGE,
            "MoBL-ARMS 4.1's range, whose moment arms the muscle paths are fitted to; active \
             flexion reaches about 140 deg (Boone & Azen 1979), but the paths have no data \
             there",
        ),
        range_row(
            "Forearm pronation/supination",
            "forearm.angle (+ = pronation, - = supination)",
            PRONATION_RANGE,
            "about +-80 deg: pronation 76-80 deg, supination 80-82 deg (Boone & Azen 1979; \
             AAOS)",
        ),
    ];
    let upper_arm = activearm_info()
        .variables
        .into_iter()
        .find(|v| v.name == "shoulder.flexion")
        .and_then(|v| match v.declared {
            VariableType::Real {
                min: Some(min),
                max: Some(max),
                ..
            } => Some((min, max)),
            _ => None,
        });
    let mut blocks = vec![Block::Table(
        RANGE_OF_MOTION_HEADER
            .iter()
            .map(|s| s.to_string())
            .collect(),
        rows,
    )];
    blocks.push(Block::List(vec![
        format!(
            "The limits are smooth, stiff end stops, not hard constraints: a moment of {} N.m \
             (elbow) and {} N.m (pronation) pushes back at the limit, growing by a factor e \
             every {} rad beyond it and decaying likewise inside it. Passive damping {} N.m.s/rad \
             (MoBL-ARMS), friction {} N.m (elbow) and {} N.m (pronation), an assumption.",
            elbow.end_stop_moment,
            forearm.end_stop_moment,
            elbow.end_stop_decay,
            elbow.damping,
            elbow.friction_moment,
            forearm.friction_moment
        ),
        "The specified angles elbow.target and forearm.target are clamped to these ranges; \
         the start posture (elbow.angle_start, forearm.angle_start) must lie within them."
            .to_string(),
        match upper_arm {
            Some((min, max)) => format!(
                "The upper arm (input shoulder.flexion) may take {min:.4} to {max:.4} rad; \
                 the shoulder joint itself is the host's."
            ),
            None => "The upper arm's orientation is the host's.".to_string(),
        },
    ]));
    Section {
        id: "range-of-motion".to_string(),
        heading: "Range of motion".to_string(),
        blocks,
    }
}

/// Heading of the anthropometry section's table.
pub const ANTHROPOMETRY_HEADER: [&str; 7] = [
    "body.preset",
    "Stature (m)",
    "Body mass (kg)",
    "Length scale",
    "Mass scale",
    "Forearm and hand mass (kg)",
    "Their inertia about the elbow (kg.m2)",
];

/// Body sizes and segment data: the presets as the model resolves them,
/// de Leva's fractions as the model uses them.
fn anthropometry_section() -> Section {
    let defaults = Parameters::default();
    let start = enumeration_start("body.preset", &defaults);
    let rows = BODY_PRESET_ITEMS
        .iter()
        .map(|(value, name, _)| {
            let p = with_enumeration("body.preset", *value, &defaults);
            let (stature, mass) = p.body_size();
            let scale = p.body_scale();
            let segments = SegmentInertia::of_body(&scale, 1.0, 0.0);
            let label = if Some(*value) == start {
                format!("{name} ({value}, default: body.stature, body.mass)")
            } else {
                format!("{name} ({value})")
            };
            vec![
                label,
                format!("{stature:.3}"),
                format!("{mass:.1}"),
                format!("{:.3}", scale.length),
                format!("{:.3}", scale.mass),
                format!("{:.3}", segments.mass),
                format!("{:.4}", segments.elbow_inertia(0.0).0),
            ]
        })
        .collect();
    let percent = |fraction: f64| format!("{:.2} %", 100.0 * fraction);
    let millimetres = |metres: f64| format!("{:.1} mm", 1000.0 * metres);
    Section {
        id: "anthropometry".to_string(),
        heading: "Anthropometry".to_string(),
        blocks: vec![
            Block::Paragraph(format!(
                "The reference body is de Leva's (1996) adult male, {REFERENCE_STATURE} m and \
                 {REFERENCE_BODY_MASS} kg (Zatsiorsky-Seluyanov's segment data as adjusted by \
                 de Leva); MoBL-ARMS 4.1's muscle paths are taken as his. Segment data \
                 (de Leva 1996, Table 4, male):"
            )),
            Block::List(vec![
                format!(
                    "Forearm: {} of body mass, length {}, centre of mass at {} of its length \
                     from the elbow, radii of gyration {} (transverse), {} (longitudinal).",
                    percent(segments::FOREARM_MASS_FRACTION),
                    millimetres(segments::FOREARM_LENGTH),
                    percent(segments::FOREARM_COM_FRACTION),
                    percent(segments::FOREARM_GYRATION_TRANSVERSE),
                    percent(segments::FOREARM_GYRATION_LONGITUDINAL)
                ),
                format!(
                    "Hand: {} of body mass, length {} (wrist to 3rd metacarpale), centre of \
                     mass at {} from the wrist, radii of gyration {} (sagittal), {} \
                     (transverse), {} (longitudinal): the hand is flat, so the elbow's inertia \
                     depends on pronation.",
                    percent(segments::HAND_MASS_FRACTION),
                    millimetres(segments::HAND_LENGTH),
                    percent(segments::HAND_COM_FRACTION),
                    percent(segments::HAND_GYRATION_SAGITTAL),
                    percent(segments::HAND_GYRATION_TRANSVERSE),
                    percent(segments::HAND_GYRATION_LONGITUDINAL)
                ),
                format!(
                    "Upper arm: {} from the shoulder to the elbow joint centre (only the \
                     elbow's path about a moving shoulder uses it). The radius's share of the \
                     forearm's mass that turns in pronation is {} (an assumption).",
                    millimetres(segments::UPPER_ARM_LENGTH),
                    percent(segments::RADIUS_SHARE_OF_FOREARM)
                ),
            ]),
            Block::Paragraph(format!(
                "Body size: body.preset, or body.stature and body.mass with body.preset = \
                 custom. Lengths (segments, muscle paths, moment arms, optimal fibre and \
                 tendon slack lengths) scale with stature / {REFERENCE_STATURE} m; segment \
                 masses with body mass / {REFERENCE_BODY_MASS} kg (de Leva's fractions), so \
                 inertias with mass x stature squared; maximum isometric forces with body \
                 mass (upper-limb muscle volume grows with height x mass, Holzbaur et al. \
                 2007; PCSA = volume / fibre length). The presets are the Hybrid III family's \
                 statures and masses (NHTSA specifications; Schneider et al. 1983). The \
                 female keeps the male segment fractions, as the Hybrid III small female is \
                 a scaled male. The joints' passive properties and the controller's gains do \
                 not scale with size."
            )),
            Block::Paragraph(
                "The presets as the model resolves them (no payload, segment.mass_scale 1; \
                 inertia at neutral pronation):"
                    .to_string(),
            ),
            Block::Table(
                ANTHROPOMETRY_HEADER.iter().map(|s| s.to_string()).collect(),
                rows,
            ),
        ],
    }
}

/// The validation summary. NOT computed by this crate: the figures are
/// copied by hand from README.md's "Status" section as of commit 91cc177
/// (`bash scripts/report.sh` and the examples on the code it describes).
/// Update them together with the README.
pub const VALIDATION: Validation = Validation {
    provenance: "Figures copied from README.md's Status section as of commit 91cc177, not \
                 computed when this page was generated; the default configuration (human \
                 mode, activation dynamics, 25 ms delay) unless said otherwise.",
    met: &[
        "Full report: human mode meets 201/201 targets in sample and 71/71 out of sample \
         (eleven conditions added after the tuning, run before the model saw them).",
        "Fast elbow flexion and back (the paper's experiment, 1.6 rad): 0.674-0.676 s in \
         sample, 0.674-0.675 s out of sample (volunteers 0.5-0.7 s); peak biceps excitation \
         0.900 (the voluntary command's soft limit, reached in every condition) and \
         triceps at most 0.077 (volunteers' EMG 0.87 and 0.08); pronation held within \
         0.049 rad (limit 0.05, the closest margin).",
        "Steps overshoot at most 0.042 rad with steady-state error at most 2e-7 rad; drops \
         are back within 0.02 rad after at most 0.94 s; sine tracking 0.078 rad RMS \
         (target 0.08).",
        "Relaxed stiffness at 90 deg: 14.5-20.6 N.m/rad 150 ms after a 1 N.m step (target \
         10-100 N.m/rad), 3.3 times stiffer with co-contraction 0.3.",
        "1 g braking: the elbow is back within 1.63 s relaxed and 0.51 s braced; in the \
         braking system (VehiclePulse to ActiveArm) the peak flexion is 0.250 rad relaxed \
         and 0.082 rad braced.",
        "Body sizes (human mode, nothing tuned on them): 50th and 95th percentile male meet \
         every target (333/333 and 131/131).",
        "Stability: human mode holds all 486 postures (elbow, pronation, \
         shoulder, payload, co-contraction) at 15, 25 and 50 ms delay; every posture not \
         held in any mode is warned about at initialization.",
        "Solver: at the default step the first condition of every human-mode validation \
         scenario is within 1e-5 \
         rad of a 100 times finer step on both angles (the fast flexion 2.9e-6 rad at the \
         elbow and 5.2e-6 rad in pronation).",
    ],
    missed: &[
        "Paper mode, literal (the paper's plain PID; gains tuned by the paper's method, \
         modes.toml): the fast flexion takes 0.519 s (0.516-0.541 s from other starts and \
         payloads) with the triceps saturated, but the biceps peaks at 0.847 without \
         saturating: the paper's role split subtracts the forearm PID's pronation hold \
         (0.14 at rest) from the biceps. With its two additions and no physiology it takes \
         0.52 s with saturated biceps and triceps; with physiological settings its adapted \
         gains (weak enough to hold every posture) stop the fast flexion short (peak 1.49 rad \
         from 0.2 rad), pronation deviating 0.36 rad.",
        "Stability grid: every mode behind physiology (human, the paper's literal \
         controller, the paper's with its additions) holds all 486 postures at 15, 25 and \
         50 ms. Where the muscles cannot hold the start posture, initialization warns and \
         names where the arm comes to rest.",
        "5th percentile female: 330/333 in sample, 129/131 out of sample. Missed: relaxed \
         stiffness 8.0 N.m/rad (target 10-100) and its decay; the \
         1 kg drop with 0.5 kg at shoulder 0.5 rad recovers in 1.21 s (limit 1 s).",
        "Solver accuracy of 1e-5 rad against a 100 times finer step: met in all 40 \
         (scenario, mode) runs. Both paper modes without delay sub-step where the local \
         error estimate asks; the paper's controller behind a delay runs sub-steps of at \
         most 0.25 ms (worst 6.3e-6 rad; at 0.5 ms it missed three runs by up to 2.8e-5).",
        "Speed: at 1e-5 rad on both angles the default is about 5.4 times faster than the \
         equivalent MuJoCo model (with joint friction) in quiet interleaved runs (4.8 times \
         in one taken while the machine was slow): the 5 times asked hold with little \
         margin, not in every run; only about 3.3 times faster than the cheaper \
         frictionless one.",
        "Population studies: the overhead against the FMU's own compute is 10-11 % with 1 \
         worker and 21-23 % with 2 (aim at most 10 %); 2 workers scale 1.57-1.80 times (aim \
         1.8, met in one run of two).",
        "OMSimulator: the braking SSP's annotation for it is checked against its sources, not \
         run (it was not installable where this was written).",
        "Relaxed forearm: it comes to rest 0.039 rad below the angle where MoBL's passive \
         moment carries it. In the elbow pendulum test of Son et al. 1993 (40 healthy \
         subjects) it swings faster: peak angular velocities 8.13 and 6.08 rad/s against \
         6.19 +- 1.34 and 5.17 +- 1.03 (+1.4 and +0.9 SD; released at 0.05 rad, an \
         assumption, as the source gives no angle; 0.9 and 0.3 SD released at 0.2 rad).",
    ],
    full_report: "The full report, every metric in and out of sample for each mode and body \
                  size with plots: bash scripts/report.sh (writes results/report/report.md). \
                  The status, with the conditions and what was tuned on what, is in \
                  README.md, section Status.",
};

const LIMITATIONS: &[&str] = &[
    "Two degrees of freedom only: elbow flexion/extension and forearm \
     pronation/supination. The wrist and hand are rigid; the upper arm is the host's (its \
     own inertia too): elbow.reaction.* is the load the forearm puts on it.",
    "Tuned in sample: every condition of the validation's original list was used while \
     human mode was tuned; the out-of-sample evidence is eleven conditions within the same \
     ranges. Elsewhere (other postures, loads, delays, body sizes) the model is \
     extrapolated.",
    "The stability analysis and gain adaptation at initialization look at the start \
     posture and shoulder angle only (with the 1 g braking and push holds): a run that \
     moves far from them, for example raising the upper arm far, is not covered. Human \
     mode's internal model knows the upper arm's posture but not the inertial loads of its \
     motion or of the vehicle, which feedback meets.",
    "Initialization warns about postures whose loop grows or decays slowly (for example \
     125-178 of the 486 grid postures in human mode, mostly under a 1 g push); results of \
     such runs need care.",
    "Body size scales de Leva's male geometrically (lengths with stature, masses and \
     strength with body mass); the female keeps male segment fractions, and the passive \
     joint properties and controller gains do not scale with size. The 5th percentile \
     female misses 3 of 333 targets in sample and 2 of 131 out of sample (see Validation \
     summary).",
    "The elbow range stops at 130 deg (MoBL-ARMS's data), short of the about 140 deg of \
     active flexion.",
    "Passive joint damping is MoBL-ARMS's; friction and the end stops are assumptions, \
     not fitted to the measured relaxed swings (the pendulum test, where the model swings \
     0.3-1.4 SD faster than healthy subjects, depending on the assumed release).",
    "Paper mode, literal, reproduces the paper's movement but not its saturated biceps \
     (see Validation summary); the paper's controller behind physiological delays is \
     warned about at most postures.",
    "Accuracy: the default step meets 1e-5 rad in all 40 validation runs. Coarse steps \
     are sub-stepped automatically; without delay also where a step's local error \
     estimate exceeds 1e-7 rad, and the paper's controller behind a delay always in \
     sub-steps of at most 0.25 ms (about twice the cost). A step on which the neural \
     delay is no whole number of steps can lose this accuracy.",
    "Bracing is the input cocontraction, a level the host sets: the model does not decide \
     when or how strongly an occupant braces.",
    "The FMU runs only on the platforms of its binaries folder.",
];

/// The fmpy example: run in the directory holding ActiveArm.fmu.
pub const FMPY_EXAMPLE: Example = Example {
    title: "fmpy: a step of the specified elbow angle",
    description: "Python with fmpy (pip install fmpy numpy), run in the directory that \
                  holds ActiveArm.fmu (target/fmu after cargo run --release -p package). \
                  The specified elbow angle steps from 0.2 rad to 1.2 rad at 0.1 s with \
                  1 kg in the hand; the other inputs keep their start values (fmpy warns \
                  once per input missing from the signal), and the FMU logs the gain \
                  adaptation it chose at initialization. Closed-loop scenarios step the FMU \
                  themselves with fmpy.fmi2.FMU2Slave (scripts/fast_flexion.py).",
    language: "python",
    code: r#"import numpy as np
from fmpy import simulate_fmu

signals = np.array([(0.0, 0.2), (0.1, 0.2), (0.1, 1.2), (1.5, 1.2)],
                   dtype=[("time", float), ("elbow.target", float)])
result = simulate_fmu("ActiveArm.fmu", input=signals, stop_time=1.5,
                      output_interval=1e-3,
                      start_values={"hand.payload_mass": 1.0},
                      output=["elbow.angle", "activation.BIClong"])
print(f"elbow.angle at 1.5 s: {result['elbow.angle'][-1]:.3f} rad")
print(f"peak BIClong activation: {result['activation.BIClong'].max():.2f}")"#,
    expected_output: Some(
        "elbow.angle at 1.5 s: 1.200 rad\n\
         peak BIClong activation: 0.69",
    ),
};

/// The SSP example: the braking system of examples/braking.
pub const SSP_EXAMPLE: Example = Example {
    title: "SSP: the occupant's arm under emergency braking",
    description: "examples/braking couples VehiclePulse (a 1 g emergency braking from \
                  0.1 s) to ActiveArm's input shoulder.acceleration.x in an SSP 1.0 system \
                  with two parameter sets, relaxed (cocontraction 0, the system's default) \
                  and braced (0.3). bash scripts/package.sh builds target/fmu/braking.ssp \
                  (and the same system as the container FMU BrakingSystem.fmu). fmpy 0.3.32's \
                  fmpy.ssp does not apply the system's parameter binding itself: pass the \
                  parameter set. Run in target/fmu; the peak is the elbow's flexion beyond \
                  its start posture (0.2 rad).",
    language: "python",
    code: r#"from fmpy.ssp.simulation import simulate_ssp
from fmpy.ssp.ssd import read_ssd, read_ssv

ssp = "braking.ssp"
occupants = {
    "relaxed": read_ssd(ssp).system.parameterBindings[0].parameterValues[0],
    "braced": read_ssv(ssp, resource="resources/braced.ssv"),
}
for name, parameter_set in occupants.items():
    result = simulate_ssp(ssp, stop_time=2.0, step_size=1e-3,
                          parameter_set=parameter_set)
    peak = result["arm.elbow.angle"].max() - 0.2
    print(f"{name}: peak elbow flexion {peak:.3f} rad")"#,
    expected_output: Some(
        "relaxed: peak elbow flexion 0.250 rad\n\
         braced: peak elbow flexion 0.082 rad",
    ),
};

/// The same system with OMSimulator and the container FMU (not run here:
/// no expected output).
pub const SSP_COMMAND_EXAMPLE: Example = Example {
    title: "SSP from the command line: OMSimulator, or the container FMU with fmpy",
    description: "OMSimulator applies the system's binding (relaxed) itself; its stop time \
                  comes from the flag (default 1 s), not from the system. The braced \
                  occupant needs OMSimulator's Python API (examples/braking/README.md). \
                  OMSimulator was not available where this was written: its command follows \
                  examples/braking/README.md and was not run. The container FMU runs with \
                  fmpy's command line (output interval a multiple of its 1 ms step).",
    language: "bash",
    code: "OMSimulator target/fmu/braking.ssp --stopTime=2 --resultFile=relaxed.mat\n\
           fmpy simulate target/fmu/BrakingSystem.fmu --output-interval 0.001 \\\n    \
           --start-values cocontraction 0.3 --output-file braced.csv",
    expected_output: None,
};

/// ActiveArm's examples, in the page's order.
pub const EXAMPLES: &[Example] = &[FMPY_EXAMPLE, SSP_EXAMPLE, SSP_COMMAND_EXAMPLE];

const SOURCES: &[&str] = &[
    "The source paper: Active controlled muscles in numerical model of human arm for \
     movement in two degrees of freedom (see Source paper: its authors, venue and year are \
     not in the project's copy). Its controller is paper mode; its fast elbow flexion and \
     back, with the volunteers' movement times and EMG, is the validation's main scenario.",
    "Holzbaur K.R.S., Murray W.M., Delp S.L. (2005): A model of the upper extremity for \
     simulating musculoskeletal surgery and analyzing neuromuscular control. Annals of \
     Biomedical Engineering 33(6), 829-840 (MoBL-ARMS, release 4.1: muscle data, moment \
     arms, passive elbow moment); Saul K.R. et al. (2015), Computer Methods in \
     Biomechanics and Biomedical Engineering 18(13), 1445-1458.",
    "Thelen D.G. (2003), Journal of Biomechanical Engineering 125(1), 70-77 (passive \
     exponential, force-velocity); Millard M. et al. (2013), Journal of Biomechanical \
     Engineering 135(2), 021005 (linear passive fibre curve at high strain).",
    "de Leva P. (1996): Adjustments to Zatsiorsky-Seluyanov's segment inertia \
     parameters. Journal of Biomechanics 29(9), 1223-1230.",
    "Holzbaur K.R.S., Murray W.M., Gold G.E., Delp S.L. (2007), Journal of Biomechanics \
     40, 742 (upper-limb muscle volume with height and mass: strength scaling).",
    "Body-size presets: the Hybrid III family's statures and masses (NHTSA \
     specifications; Schneider et al. 1983, UMTRI-83-53).",
    "Modelica Association (2014): Functional Mock-up Interface for Model Exchange and \
     Co-Simulation, version 2.0.",
];

/// ActiveArm's page.
pub fn activearm_page() -> Page<'static> {
    Page {
        overview: OVERVIEW,
        source_paper: Some(&SOURCE_PAPER),
        frames: FRAMES,
        sections: vec![
            controller_section(),
            range_of_motion_section(),
            anthropometry_section(),
        ],
        validation: Some(&VALIDATION),
        limitations: LIMITATIONS,
        examples: EXAMPLES,
        sources: SOURCES,
    }
}
