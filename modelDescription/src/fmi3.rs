//! Writes an FMU's FMI 3.0 `modelDescription.xml` from the same
//! [`ModelInfo`] as the FMI 2.0 one, with FMI 3.0's value references
//! ([`fmi3::value_references`]: `time` 0, Float64 = the Real reference,
//! Boolean 100 000 + r, Enumeration 200 000 + r), `<ModelExchange>` (if the
//! model provides it) and `<CoSimulation>` without event mode, and the
//! build's origin as the FMI 2.0 writer states it ([`crate::xml::origin`]).

use std::io;

use ::fmi3::value_references::{self as vr, BaseType};
use fmi2::description::{
    format_real, Causality, ModelInfo, ScalarVariable, Variability, VariableType,
};
use fmi2::LOG_CATEGORIES;
use quick_xml::events::{BytesDecl, Event};
use quick_xml::Writer;

use crate::activearm_info::activearm_info;
use crate::units::{Unit, UNITS};
use crate::xml::{
    enumeration_types, root_attributes, used_units, write_default_experiment, write_items,
    write_units, Xml,
};

/// ActiveArm's FMI 3.0 `modelDescription.xml`.
pub fn model_description_xml() -> String {
    write_model_description(&activearm_info())
}

/// The complete FMI 3.0 model description of `info`.
pub fn write_model_description(info: &ModelInfo) -> String {
    let mut xml = Writer::new_with_indent(Vec::new(), b' ', 2);
    write_document(&mut xml, info).expect("writing XML to memory cannot fail");
    String::from_utf8(xml.into_inner()).expect("the XML writer produces UTF-8")
}

/// The FMI 3.0 value reference of `v` (see [`fmi3::value_references`]).
pub fn value_reference(v: &ScalarVariable) -> u32 {
    let base = match v.declared {
        VariableType::Real { .. } => BaseType::Real,
        VariableType::Boolean => BaseType::Boolean,
        VariableType::Enumeration(_) => BaseType::Integer,
    };
    vr::fmi3(base, v.value_reference).unwrap_or_else(|| {
        panic!(
            "{} (value reference {}) does not fit FMI 3.0's value reference ranges",
            v.name, v.value_reference
        )
    })
}

fn variable<'a>(info: &'a ModelInfo, name: &str) -> &'a ScalarVariable {
    info.variables
        .iter()
        .find(|v| v.name == name)
        .unwrap_or_else(|| panic!("{name} is no variable"))
}

fn write_document(xml: &mut Xml, info: &ModelInfo) -> io::Result<()> {
    xml.write_event(Event::Decl(BytesDecl::new("1.0", Some("UTF-8"), None)))?;
    let attributes = root_attributes(info, "3.0", "instantiationToken");
    let attributes = attributes
        .iter()
        .map(|(name, value)| (*name, value.as_str()));
    xml.create_element("fmiModelDescription")
        .with_attributes(attributes)
        .write_inner_content(|xml| {
            write_interfaces(xml, info)?;
            write_unit_definitions(xml, info)?;
            write_type_definitions(xml, info)?;
            write_log_categories(xml)?;
            write_default_experiment(xml, info)?;
            write_model_variables(xml, info)?;
            write_model_structure(xml, info)
        })?;
    Ok(())
}

/// The capability flags both interfaces declare.
const COMMON_CAPABILITIES: [(&str, &str); 7] = [
    ("needsExecutionTool", "false"),
    ("canBeInstantiatedOnlyOncePerProcess", "false"),
    ("canGetAndSetFMUState", "true"),
    ("canSerializeFMUState", "true"),
    ("providesDirectionalDerivatives", "false"),
    ("providesAdjointDerivatives", "false"),
    ("providesPerElementDependencies", "false"),
];

fn write_interfaces(xml: &mut Xml, info: &ModelInfo) -> io::Result<()> {
    let identifier = ("modelIdentifier", info.model_identifier);
    if info.model_exchange {
        xml.create_element("ModelExchange")
            .with_attribute(identifier)
            .with_attributes(COMMON_CAPABILITIES)
            .with_attributes([
                // It records the delay line's history there.
                ("needsCompletedIntegratorStep", "true"),
                ("providesEvaluateDiscreteStates", "false"),
            ])
            .write_empty()?;
    }
    xml.create_element("CoSimulation")
        .with_attribute(identifier)
        .with_attributes(COMMON_CAPABILITIES)
        .with_attributes([
            ("canHandleVariableCommunicationStepSize", "true"),
            ("maxOutputDerivativeOrder", "0"),
            ("providesIntermediateUpdate", "false"),
            ("mightReturnEarlyFromDoStep", "false"),
            ("canReturnEarlyAfterIntermediateUpdate", "false"),
            ("hasEventMode", "false"),
            ("providesEvaluateDiscreteStates", "false"),
        ])
        .write_empty()?;
    Ok(())
}

/// The unit of `time`, the independent variable.
const TIME_UNIT: &str = "s";

fn write_unit_definitions(xml: &mut Xml, info: &ModelInfo) -> io::Result<()> {
    let used: Vec<&str> = used_units(info).iter().map(|u| u.name).collect();
    let units: Vec<&Unit> = UNITS
        .iter()
        .filter(|u| u.name == TIME_UNIT || used.contains(&u.name))
        .collect();
    write_units(xml, info, &units)
}

fn write_type_definitions(xml: &mut Xml, info: &ModelInfo) -> io::Result<()> {
    let types = enumeration_types(info);
    if types.is_empty() {
        return Ok(());
    }
    xml.create_element("TypeDefinitions")
        .write_inner_content(|xml| {
            for e in &types {
                xml.create_element("EnumerationType")
                    .with_attribute(("name", e.name))
                    .write_inner_content(|xml| write_items(xml, e))?;
            }
            Ok(())
        })?;
    Ok(())
}

fn write_log_categories(xml: &mut Xml) -> io::Result<()> {
    xml.create_element("LogCategories")
        .write_inner_content(|xml| {
            for (name, description) in LOG_CATEGORIES {
                // The status names of FMI 3.0 (fmi3Error, ...).
                let description = description.replace("fmi2", "fmi3");
                xml.create_element("Category")
                    .with_attributes([("name", *name), ("description", description.as_str())])
                    .write_empty()?;
            }
            Ok(())
        })?;
    Ok(())
}

/// FMI 3.0 causality, variability and initial of `v`: Booleans and
/// Enumerations are discrete where FMI 2.0 says continuous (FMI 3.0 keeps
/// `continuous` for floating-point variables); inputs and parameters are
/// `exact`, outputs and locals (states, derivatives) `calculated`.
fn classification(v: &ScalarVariable) -> (&'static str, &'static str, &'static str) {
    let float = matches!(v.declared, VariableType::Real { .. });
    let variability = match v.variability {
        Variability::Fixed => "fixed",
        Variability::Continuous if float => "continuous",
        Variability::Continuous => "discrete",
    };
    match v.causality {
        Causality::Parameter => ("parameter", variability, "exact"),
        Causality::Input => ("input", variability, "exact"),
        Causality::Output => ("output", variability, "calculated"),
        Causality::Local => ("local", variability, "calculated"),
    }
}

fn write_model_variables(xml: &mut Xml, info: &ModelInfo) -> io::Result<()> {
    let time = vr::TIME.to_string();
    xml.create_element("ModelVariables")
        .write_inner_content(|xml| {
            xml.create_element("Float64")
                .with_attributes([
                    ("name", "time"),
                    ("valueReference", time.as_str()),
                    ("description", "Simulation time"),
                    ("causality", "independent"),
                    ("variability", "continuous"),
                    ("unit", TIME_UNIT),
                ])
                .write_empty()?;
            for v in &info.variables {
                // A derivative names its state by the state's reference.
                let derivative = v
                    .derivative_of
                    .as_deref()
                    .map(|state| value_reference(variable(info, state)).to_string());
                write_variable(xml, v, derivative.as_deref())?;
            }
            Ok(())
        })?;
    Ok(())
}

fn write_variable(xml: &mut Xml, v: &ScalarVariable, derivative: Option<&str>) -> io::Result<()> {
    let (causality, variability, initial) = classification(v);
    let value_reference = value_reference(v).to_string();
    let (min, max) = match v.declared {
        VariableType::Real { min, max, .. } => (min.map(format_real), max.map(format_real)),
        _ => (None, None),
    };
    let mut attributes = vec![
        ("name", v.name.as_str()),
        ("valueReference", value_reference.as_str()),
        ("description", v.description.as_str()),
        ("causality", causality),
        ("variability", variability),
        ("initial", initial),
    ];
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
            "Float64"
        }
        VariableType::Boolean => "Boolean",
        VariableType::Enumeration(e) => {
            attributes.push(("declaredType", e.name));
            "Enumeration"
        }
    };
    if initial != "calculated" {
        if let Some(start) = &v.start {
            attributes.push(("start", start));
        }
    }
    if let Some(state) = derivative {
        attributes.push(("derivative", state));
    }
    xml.create_element(tag)
        .with_attributes(attributes)
        .write_empty()?;
    Ok(())
}

/// The continuous states (Model Exchange), in the order of the derivatives.
fn states(info: &ModelInfo) -> Vec<&ScalarVariable> {
    if !info.model_exchange {
        return Vec::new();
    }
    info.derivatives()
        .filter_map(|d| d.derivative_of.as_deref())
        .map(|state| variable(info, state))
        .collect()
}

/// ModelStructure: each output with its dependencies, the continuous
/// states' derivatives (on all knowns: no `dependencies`), and the initial
/// unknowns (outputs, states and derivatives, all calculated; on all
/// knowns).
///
/// An output's knowns in FMI 3.0 are the inputs, the parameters, the
/// continuous states and `time`: listed are the inputs it depends on
/// directly (`ScalarVariable::dependencies`, as the FMI 2.0 description
/// states them), every parameter and every continuous state (the model
/// does not say which of them an output depends on; a superset is
/// allowed), not `time` (the model is autonomous).
fn write_model_structure(xml: &mut Xml, info: &ModelInfo) -> io::Result<()> {
    let states = states(info);
    let parameters: Vec<u32> = info
        .variables
        .iter()
        .filter(|v| v.causality == Causality::Parameter)
        .map(value_reference)
        .collect();
    let output_dependencies = |v: &ScalarVariable| -> String {
        let mut knowns: Vec<u32> = v
            .dependencies
            .iter()
            .map(|name| value_reference(variable(info, name)))
            .chain(parameters.iter().copied())
            .chain(states.iter().map(|s| value_reference(s)))
            .collect();
        knowns.sort_unstable();
        knowns.dedup();
        let knowns: Vec<String> = knowns.iter().map(u32::to_string).collect();
        knowns.join(" ")
    };
    let element = |xml: &mut Xml, tag: &str, v: &ScalarVariable, dependencies: Option<&str>| {
        let reference = value_reference(v).to_string();
        let mut attributes = vec![("valueReference", reference.as_str())];
        if let Some(dependencies) = dependencies {
            attributes.push(("dependencies", dependencies));
        }
        xml.create_element(tag)
            .with_attributes(attributes)
            .write_empty()
            .map(drop)
    };
    xml.create_element("ModelStructure")
        .write_inner_content(|xml| {
            let outputs = info
                .variables
                .iter()
                .filter(|v| v.causality == Causality::Output);
            for v in outputs {
                element(xml, "Output", v, Some(&output_dependencies(v)))?;
            }
            if info.model_exchange {
                for d in info.derivatives() {
                    element(xml, "ContinuousStateDerivative", d, None)?;
                }
            }
            let initial = info.variables.iter().filter(|v| {
                v.causality == Causality::Output
                    || (v.derivative_of.is_some() && info.model_exchange)
                    || states.iter().any(|s| s.name == v.name)
            });
            for v in initial {
                element(xml, "InitialUnknown", v, None)?;
            }
            Ok(())
        })?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use std::collections::HashSet;

    use super::*;

    #[test]
    fn references_are_unique_and_the_structure_names_declared_variables() {
        let info = activearm_info();
        let xml = write_model_description(&info);
        let document = roxmltree::Document::parse(&xml).unwrap();
        let root = document.root_element();
        assert_eq!(root.attribute("fmiVersion"), Some("3.0"));
        assert_eq!(root.attribute("instantiationToken"), Some(info.guid));
        let variables: Vec<_> = root
            .children()
            .find(|n| n.has_tag_name("ModelVariables"))
            .unwrap()
            .children()
            .filter(|n| n.is_element())
            .collect();
        assert_eq!(variables.len(), info.variables.len() + 1);
        let first = &variables[0];
        assert_eq!(
            (first.attribute("name"), first.attribute("causality")),
            (Some("time"), Some("independent"))
        );
        let references: Vec<u32> = variables
            .iter()
            .map(|v| v.attribute("valueReference").unwrap().parse().unwrap())
            .collect();
        let unique: HashSet<u32> = references.iter().copied().collect();
        assert_eq!(unique.len(), references.len(), "value references repeat");
        for (node, v) in variables[1..].iter().zip(&info.variables) {
            let expected = match v.declared {
                VariableType::Real { .. } => ("Float64", v.value_reference),
                VariableType::Boolean => ("Boolean", vr::BOOLEAN_BASE + v.value_reference),
                VariableType::Enumeration(_) => {
                    ("Enumeration", vr::ENUMERATION_BASE + v.value_reference)
                }
            };
            let reference: u32 = node.attribute("valueReference").unwrap().parse().unwrap();
            assert_eq!((node.tag_name().name(), reference), expected, "{}", v.name);
            assert_eq!(node.attribute("name"), Some(v.name.as_str()));
        }
        // Every reference in ModelStructure (and every `derivative`) is a
        // declared variable; one Output per output, one derivative per state.
        let structure = root
            .children()
            .find(|n| n.has_tag_name("ModelStructure"))
            .unwrap();
        let mut outputs = 0;
        let mut derivatives = 0;
        for node in structure.children().filter(|n| n.is_element()) {
            let mut named = vec![node.attribute("valueReference").unwrap()];
            named.extend(
                node.attribute("dependencies")
                    .unwrap_or("")
                    .split_whitespace(),
            );
            for r in named {
                assert!(unique.contains(&r.parse().unwrap()), "{r}");
            }
            outputs += usize::from(node.has_tag_name("Output"));
            derivatives += usize::from(node.has_tag_name("ContinuousStateDerivative"));
        }
        let declared_outputs = info
            .variables
            .iter()
            .filter(|v| v.causality == Causality::Output)
            .count();
        assert_eq!(outputs, declared_outputs);
        assert_eq!(derivatives, info.derivatives().count());
        assert_eq!(derivatives, 32);
        for node in &variables {
            if let Some(state) = node.attribute("derivative") {
                assert!(unique.contains(&state.parse().unwrap()));
            }
        }
    }
}
