//! Writes an FMU's `modelDescription.xml` from its [`ModelInfo`] (the same
//! writer for every FMU of the workspace), with the origin of the build
//! ([`origin`]): the git commit in `version` and `generationTool`, the
//! commit's date as `generationDateAndTime`.

use std::io;

use fmi2::description::{
    format_real, Causality, EnumerationType, ModelInfo, ScalarVariable, VariableType,
};
use fmi2::LOG_CATEGORIES;
use quick_xml::events::{BytesDecl, Event};
use quick_xml::Writer;

use crate::units::{unit, Unit, UNITS};

pub(crate) type Xml = Writer<Vec<u8>>;

/// The complete FMI 2.0 model description of `info`.
pub fn write_model_description(info: &ModelInfo) -> String {
    let mut xml = Writer::new_with_indent(Vec::new(), b' ', 2);
    write_document(&mut xml, info).expect("writing XML to memory cannot fail");
    String::from_utf8(xml.into_inner()).expect("the XML writer produces UTF-8")
}

/// The root element's attributes that both FMI versions write alike, in
/// order: `fmiVersion`, the name, the token (`token`: `guid` in 2.0,
/// `instantiationToken` in 3.0), description, author, version, license,
/// tool, date (omitted rather than false when the build has none) and the
/// naming convention.
pub(crate) fn root_attributes(
    info: &ModelInfo,
    fmi_version: &str,
    token: &'static str,
) -> Vec<(&'static str, String)> {
    let build = origin();
    let mut attributes = vec![
        ("fmiVersion", fmi_version.to_string()),
        ("modelName", info.model_name.to_string()),
        (token, info.guid.to_string()),
        ("description", info.description.to_string()),
        ("author", "ActiveArm developers".to_string()),
        ("version", build.version(info.version)),
        ("license", "MIT".to_string()),
        ("generationTool", build.generation_tool()),
    ];
    if let Some(date) = build.date_time() {
        attributes.push(("generationDateAndTime", date));
    }
    attributes.push(("variableNamingConvention", "structured".to_string()));
    attributes
}

fn write_document(xml: &mut Xml, info: &ModelInfo) -> io::Result<()> {
    xml.write_event(Event::Decl(BytesDecl::new("1.0", Some("UTF-8"), None)))?;
    let mut attributes = root_attributes(info, "2.0", "guid");
    attributes.push(("numberOfEventIndicators", "0".to_string()));
    let attributes = attributes
        .iter()
        .map(|(name, value)| (*name, value.as_str()));
    xml.create_element("fmiModelDescription")
        .with_attributes(attributes)
        .write_inner_content(|xml| {
            write_model_exchange(xml, info)?;
            write_co_simulation(xml, info)?;
            write_unit_definitions(xml, info)?;
            write_type_definitions(xml, info)?;
            write_log_categories(xml)?;
            write_default_experiment(xml, info)?;
            write_model_variables(xml, info)?;
            write_model_structure(xml, info)
        })?;
    Ok(())
}

/// Where the date of a build comes from.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum DateSource {
    /// The commit's (committer) date.
    Git,
    /// SOURCE_DATE_EPOCH at build time, without git.
    SourceDateEpoch,
}

/// The origin of this build, found by `build.rs` when the crate was
/// compiled: the same tree always gives the same values, whenever it is
/// built.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Origin {
    /// Full hash of the commit built; `None` without git.
    pub commit: Option<&'static str>,
    /// The working tree had uncommitted changes to tracked files: the build
    /// is the commit plus those changes.
    pub dirty: bool,
    /// Seconds since 1970-01-01T00:00:00Z: the commit's date, else
    /// SOURCE_DATE_EPOCH; `None` if neither is known.
    pub epoch: Option<i64>,
    pub date_source: Option<DateSource>,
}

/// Hex digits of the commit in `version`.
pub const SHORT_COMMIT_LENGTH: usize = 12;

fn non_empty(value: &'static str) -> Option<&'static str> {
    (!value.is_empty()).then_some(value)
}

/// The origin of this build (see `build.rs`).
pub fn origin() -> Origin {
    Origin {
        commit: non_empty(env!("MODEL_DESCRIPTION_COMMIT")),
        dirty: !env!("MODEL_DESCRIPTION_DIRTY").is_empty(),
        epoch: non_empty(env!("MODEL_DESCRIPTION_EPOCH"))
            .map(|e| e.parse().expect("build.rs writes an integer")),
        date_source: match env!("MODEL_DESCRIPTION_DATE_SOURCE") {
            "git" => Some(DateSource::Git),
            "SOURCE_DATE_EPOCH" => Some(DateSource::SourceDateEpoch),
            _ => None,
        },
    }
}

impl Origin {
    /// The commit as the model description names it: the full hash, with
    /// "-dirty" appended for a tree with uncommitted changes.
    pub fn commit_label(&self) -> Option<String> {
        let dirty = if self.dirty { "-dirty" } else { "" };
        self.commit.map(|c| format!("{c}{dirty}"))
    }

    /// The model's version with the commit as SemVer build metadata:
    /// "0.1.0+g<12 hex digits>" ("...-dirty" for a modified tree); the
    /// version alone without git.
    pub fn version(&self, version: &str) -> String {
        let Some(commit) = self.commit else {
            return version.to_string();
        };
        let short = &commit[..SHORT_COMMIT_LENGTH.min(commit.len())];
        let dirty = if self.dirty { "-dirty" } else { "" };
        // SemVer allows one '+': further build identifiers follow a '.'.
        let separator = if version.contains('+') { '.' } else { '+' };
        format!("{version}{separator}g{short}{dirty}")
    }

    /// `generationTool`: this crate, and the commit it was built from.
    pub fn generation_tool(&self) -> String {
        let tool = format!("ActiveArm model_description {}", env!("CARGO_PKG_VERSION"));
        match self.commit_label() {
            Some(commit) => format!("{tool} (commit {commit})"),
            None => format!("{tool} (no git commit known)"),
        }
    }

    /// `generationDateAndTime` (xs:dateTime in UTC).
    pub fn date_time(&self) -> Option<String> {
        self.epoch.map(utc_date_time)
    }
}

/// Seconds since 1970-01-01T00:00:00Z as xs:dateTime in UTC,
/// "YYYY-MM-DDThh:mm:ssZ" (years 0-9999).
pub fn utc_date_time(epoch: i64) -> String {
    let days = epoch.div_euclid(86_400);
    let seconds = epoch.rem_euclid(86_400);
    let (year, month, day) = civil_date(days);
    format!(
        "{year:04}-{month:02}-{day:02}T{:02}:{:02}:{:02}Z",
        seconds / 3600,
        seconds % 3600 / 60,
        seconds % 60
    )
}

/// The proleptic Gregorian date `days` after 1970-01-01: counted in
/// 400-year cycles (146 097 days) of years that begin on 1 March, so that
/// the leap day is the last day of a year.
fn civil_date(days: i64) -> (i64, i64, i64) {
    // Days since 0000-03-01.
    let shifted = days + 719_468;
    let cycle = shifted.div_euclid(146_097);
    let day_of_cycle = shifted.rem_euclid(146_097);
    let year_of_cycle =
        (day_of_cycle - day_of_cycle / 1460 + day_of_cycle / 36_524 - day_of_cycle / 146_096) / 365;
    let day_of_year =
        day_of_cycle - (365 * year_of_cycle + year_of_cycle / 4 - year_of_cycle / 100);
    // Months from March: 31, 30, 31, 30, 31, 31, 30, 31, 30, 31, 31, 29/28.
    let month_from_march = (5 * day_of_year + 2) / 153;
    let day = day_of_year - (153 * month_from_march + 2) / 5 + 1;
    let month = if month_from_march < 10 {
        month_from_march + 3
    } else {
        month_from_march - 9
    };
    let year = year_of_cycle + 400 * cycle + i64::from(month <= 2);
    (year, month, day)
}

fn write_model_exchange(xml: &mut Xml, info: &ModelInfo) -> io::Result<()> {
    if !info.model_exchange {
        return Ok(());
    }
    xml.create_element("ModelExchange")
        .with_attributes([
            ("modelIdentifier", info.model_identifier),
            ("needsExecutionTool", "false"),
            // It records the delay line's history there.
            ("completedIntegratorStepNotNeeded", "false"),
            ("canBeInstantiatedOnlyOncePerProcess", "false"),
            ("canNotUseMemoryManagementFunctions", "true"),
            ("canGetAndSetFMUstate", "true"),
            ("canSerializeFMUstate", "true"),
            ("providesDirectionalDerivative", "false"),
        ])
        .write_empty()?;
    Ok(())
}

fn write_co_simulation(xml: &mut Xml, info: &ModelInfo) -> io::Result<()> {
    xml.create_element("CoSimulation")
        .with_attributes([
            ("modelIdentifier", info.model_identifier),
            ("needsExecutionTool", "false"),
            ("canHandleVariableCommunicationStepSize", "true"),
            ("canInterpolateInputs", "false"),
            ("maxOutputDerivativeOrder", "0"),
            ("canRunAsynchronuously", "false"),
            ("canBeInstantiatedOnlyOncePerProcess", "false"),
            ("canNotUseMemoryManagementFunctions", "true"),
            ("canGetAndSetFMUstate", "true"),
            ("canSerializeFMUstate", "true"),
            ("providesDirectionalDerivative", "false"),
        ])
        .write_empty()?;
    Ok(())
}

/// The units the variables use, in the order of [`UNITS`].
pub fn used_units(info: &ModelInfo) -> Vec<&'static Unit> {
    UNITS
        .iter()
        .filter(|u| info.variables.iter().any(|v| real_unit(v) == Some(u.name)))
        .collect()
}

fn real_unit(variable: &ScalarVariable) -> Option<&'static str> {
    match variable.declared {
        VariableType::Real { unit, .. } => Some(unit),
        _ => None,
    }
}

fn write_unit_definitions(xml: &mut Xml, info: &ModelInfo) -> io::Result<()> {
    write_units(xml, info, &used_units(info))
}

/// `UnitDefinitions` with `units` (both FMI versions write them alike),
/// after checking that every unit a variable names is defined.
pub(crate) fn write_units(xml: &mut Xml, info: &ModelInfo, units: &[&Unit]) -> io::Result<()> {
    for v in &info.variables {
        if let Some(name) = real_unit(v) {
            assert!(unit(name).is_some(), "unit {name} of {} undefined", v.name);
        }
    }
    xml.create_element("UnitDefinitions")
        .write_inner_content(|xml| {
            for u in units {
                xml.create_element("Unit")
                    .with_attribute(("name", u.name))
                    .write_inner_content(|xml| {
                        let exponents: Vec<(&str, String)> =
                            u.base.iter().map(|(b, e)| (*b, e.to_string())).collect();
                        xml.create_element("BaseUnit")
                            .with_attributes(exponents.iter().map(|(b, e)| (*b, e.as_str())))
                            .write_empty()?;
                        for d in u.display_units {
                            let factor = d.factor.to_string();
                            xml.create_element("DisplayUnit")
                                .with_attributes([("name", d.name), ("factor", factor.as_str())])
                                .write_empty()?;
                        }
                        Ok(())
                    })?;
            }
            Ok(())
        })?;
    Ok(())
}

/// The enumeration types the variables declare, each once (by type name).
pub(crate) fn enumeration_types(info: &ModelInfo) -> Vec<EnumerationType> {
    let mut types: Vec<EnumerationType> = Vec::new();
    for v in &info.variables {
        if let VariableType::Enumeration(e) = v.declared {
            if !types.iter().any(|t| t.name == e.name) {
                types.push(e);
            }
        }
    }
    types
}

fn write_type_definitions(xml: &mut Xml, info: &ModelInfo) -> io::Result<()> {
    let types = enumeration_types(info);
    if types.is_empty() {
        return Ok(());
    }
    xml.create_element("TypeDefinitions")
        .write_inner_content(|xml| {
            for e in &types {
                xml.create_element("SimpleType")
                    .with_attribute(("name", e.name))
                    .write_inner_content(|xml| {
                        xml.create_element("Enumeration")
                            .write_inner_content(|xml| write_items(xml, e))?;
                        Ok(())
                    })?;
            }
            Ok(())
        })?;
    Ok(())
}

/// An enumeration type's `Item` elements (FMI 2.0 and 3.0 alike).
pub(crate) fn write_items(xml: &mut Xml, e: &EnumerationType) -> io::Result<()> {
    for (value, item, description) in e.items {
        let value = value.to_string();
        xml.create_element("Item")
            .with_attributes([
                ("name", *item),
                ("value", value.as_str()),
                ("description", *description),
            ])
            .write_empty()?;
    }
    Ok(())
}

fn write_log_categories(xml: &mut Xml) -> io::Result<()> {
    xml.create_element("LogCategories")
        .write_inner_content(|xml| {
            for (name, description) in LOG_CATEGORIES {
                xml.create_element("Category")
                    .with_attributes([("name", *name), ("description", *description)])
                    .write_empty()?;
            }
            Ok(())
        })?;
    Ok(())
}

/// `DefaultExperiment` (FMI 2.0 and 3.0 alike).
pub(crate) fn write_default_experiment(xml: &mut Xml, info: &ModelInfo) -> io::Result<()> {
    let (start, stop, step) = info.default_experiment;
    let (start, stop, step) = (start.to_string(), stop.to_string(), step.to_string());
    xml.create_element("DefaultExperiment")
        .with_attributes([
            ("startTime", start.as_str()),
            ("stopTime", stop.as_str()),
            ("stepSize", step.as_str()),
        ])
        .write_empty()?;
    Ok(())
}

/// FMI attribute values of causality, variability and initial.
fn classification(v: &ScalarVariable) -> (&'static str, &'static str, Option<&'static str>) {
    let initial = match v.causality {
        Causality::Parameter => Some("exact"),
        // FMI 2.0 forbids `initial` on inputs.
        Causality::Input => None,
        Causality::Output | Causality::Local => Some("calculated"),
    };
    (v.causality.name(), v.variability.name(), initial)
}

fn write_model_variables(xml: &mut Xml, info: &ModelInfo) -> io::Result<()> {
    xml.create_element("ModelVariables")
        .write_inner_content(|xml| {
            for (index, v) in info.variables.iter().enumerate() {
                xml.write_event(Event::Comment(quick_xml::events::BytesText::new(&format!(
                    " index {} ",
                    index + 1
                ))))?;
                // A derivative names its state by the state's index.
                let derivative = v
                    .derivative_of
                    .as_deref()
                    .map(|state| index_of(info, state));
                write_variable(xml, v, derivative.as_deref())?;
            }
            Ok(())
        })?;
    Ok(())
}

/// The 1-based index of the variable `name` in ModelVariables.
fn index_of(info: &ModelInfo, name: &str) -> String {
    info.variables
        .iter()
        .position(|v| v.name == name)
        .map(|i| (i + 1).to_string())
        .unwrap_or_else(|| panic!("{name} is no variable"))
}

fn write_variable(xml: &mut Xml, v: &ScalarVariable, derivative: Option<&str>) -> io::Result<()> {
    let (causality, variability, initial) = classification(v);
    let value_reference = v.value_reference.to_string();
    let mut attributes = vec![
        ("name", v.name.as_str()),
        ("valueReference", value_reference.as_str()),
        ("description", v.description.as_str()),
        ("causality", causality),
        ("variability", variability),
    ];
    if let Some(initial) = initial {
        attributes.push(("initial", initial));
    }
    let element = xml
        .create_element("ScalarVariable")
        .with_attributes(attributes);
    element
        .write_inner_content(|xml| write_type_element(xml, v, v.start.as_deref(), derivative))?;
    Ok(())
}

fn write_type_element(
    xml: &mut Xml,
    v: &ScalarVariable,
    start: Option<&str>,
    derivative: Option<&str>,
) -> io::Result<()> {
    let (min, max) = match v.declared {
        VariableType::Real { min, max, .. } => (min.map(format_real), max.map(format_real)),
        _ => (None, None),
    };
    let mut attributes: Vec<(&str, &str)> = Vec::new();
    let tag = match v.declared {
        VariableType::Real {
            unit, display_unit, ..
        } => {
            attributes.push(("unit", unit));
            if let Some(display_unit) = display_unit {
                attributes.push(("displayUnit", display_unit));
            }
            if let Some(min) = &min {
                attributes.push(("min", min));
            }
            if let Some(max) = &max {
                attributes.push(("max", max));
            }
            if let Some(state) = derivative {
                attributes.push(("derivative", state));
            }
            "Real"
        }
        VariableType::Boolean => "Boolean",
        VariableType::Enumeration(e) => {
            attributes.push(("declaredType", e.name));
            "Enumeration"
        }
    };
    if let Some(start) = start {
        attributes.push(("start", start));
    }
    xml.create_element(tag)
        .with_attributes(attributes)
        .write_empty()?;
    Ok(())
}

fn write_model_structure(xml: &mut Xml, info: &ModelInfo) -> io::Result<()> {
    let all = &info.variables;
    let index_of = |name: &str| index_of(info, name);
    // Model Exchange: the derivatives (in the states' order), and the
    // states that are not outputs, computed at initialization like them.
    let derivatives: Vec<usize> = all
        .iter()
        .enumerate()
        .filter(|(_, v)| v.derivative_of.is_some())
        .map(|(i, _)| i)
        .collect();
    let state_names: Vec<&str> = all
        .iter()
        .filter_map(|v| v.derivative_of.as_deref())
        .collect();
    let is_state = |v: &ScalarVariable| state_names.contains(&v.name.as_str());
    let state_indices: Vec<String> = all
        .iter()
        .filter(|v| is_state(v))
        .map(|v| index_of(&v.name))
        .collect();
    let initial: Vec<usize> = all
        .iter()
        .enumerate()
        .filter(|(_, v)| {
            v.causality == Causality::Output || is_state(v) || v.derivative_of.is_some()
        })
        .map(|(i, _)| i)
        .collect();
    let outputs: Vec<(usize, &ScalarVariable)> = all
        .iter()
        .enumerate()
        .filter(|(_, v)| v.causality == Causality::Output)
        .collect();
    xml.create_element("ModelStructure")
        .write_inner_content(|xml| {
            xml.create_element("Outputs").write_inner_content(|xml| {
                for (i, v) in &outputs {
                    let index = (i + 1).to_string();
                    // In Model Exchange the continuous states are knowns
                    // too: a state output is its state; every other output
                    // is computed from the states (and its direct inputs).
                    let deps: Vec<String> = if info.model_exchange && is_state(v) {
                        vec![index.clone()]
                    } else {
                        let mut deps: Vec<String> =
                            v.dependencies.iter().map(|name| index_of(name)).collect();
                        if info.model_exchange {
                            deps.extend(state_indices.iter().cloned());
                        }
                        deps.sort_by_key(|d| d.parse::<usize>().unwrap_or(usize::MAX));
                        deps
                    };
                    let deps = deps.join(" ");
                    xml.create_element("Unknown")
                        .with_attributes([("index", index.as_str()), ("dependencies", &deps)])
                        .write_empty()?;
                }
                Ok(())
            })?;
            // The derivatives depend on the states and inputs (no
            // `dependencies` attribute: on all knowns).
            if info.model_exchange && !derivatives.is_empty() {
                xml.create_element("Derivatives")
                    .write_inner_content(|xml| {
                        for i in &derivatives {
                            let index = (i + 1).to_string();
                            xml.create_element("Unknown")
                                .with_attribute(("index", index.as_str()))
                                .write_empty()?;
                        }
                        Ok(())
                    })?;
            }
            // Initial unknowns depend on the parameters and inputs (no
            // `dependencies` attribute: on all knowns): the outputs, and
            // the continuous states and derivatives (locals, calculated).
            xml.create_element("InitialUnknowns")
                .write_inner_content(|xml| {
                    for i in &initial {
                        let index = (i + 1).to_string();
                        xml.create_element("Unknown")
                            .with_attribute(("index", index.as_str()))
                            .write_empty()?;
                    }
                    Ok(())
                })?;
            Ok(())
        })?;
    Ok(())
}
