//! The generated modelDescription.xml parses, declares every variable once,
//! and its start values are the binary's defaults.

use std::collections::HashSet;

use activearm::model::{Inputs, Parameters};
use activearm::variables::{variables, Kind, RealAccess, Variable};
use model_description::model_description_xml;

fn with_document(check: impl FnOnce(roxmltree::Document)) {
    let xml = model_description_xml();
    let document = roxmltree::Document::parse(&xml).expect("modelDescription.xml parses");
    check(document);
}

fn scalar_variables<'a>(doc: &'a roxmltree::Document) -> Vec<roxmltree::Node<'a, 'a>> {
    doc.descendants()
        .filter(|n| n.has_tag_name("ScalarVariable"))
        .collect()
}

fn type_element<'a>(node: roxmltree::Node<'a, 'a>) -> roxmltree::Node<'a, 'a> {
    node.children()
        .find(|c| c.is_element())
        .expect("a ScalarVariable has a type element")
}

#[test]
fn header_names_the_model() {
    with_document(|doc| {
        let root = doc.root_element();
        assert_eq!(root.tag_name().name(), "fmiModelDescription");
        assert_eq!(root.attribute("fmiVersion"), Some("2.0"));
        assert_eq!(root.attribute("guid"), Some(activearm::GUID));
        assert_eq!(root.attribute("modelName"), Some(activearm::MODEL_NAME));
        assert_eq!(root.attribute("version"), Some(activearm::VERSION));
        let cs = doc
            .descendants()
            .find(|n| n.has_tag_name("CoSimulation"))
            .expect("CoSimulation element");
        assert_eq!(
            cs.attribute("modelIdentifier"),
            Some(activearm::MODEL_IDENTIFIER)
        );
        assert_eq!(cs.attribute("canGetAndSetFMUstate"), Some("true"));
        assert_eq!(cs.attribute("canSerializeFMUstate"), Some("true"));
    });
}

#[test]
fn every_variable_appears_once_with_unique_value_references() {
    with_document(|doc| {
        let nodes = scalar_variables(&doc);
        assert_eq!(nodes.len(), variables().len());
        let mut names = HashSet::new();
        let mut references = HashSet::new();
        for (node, v) in nodes.iter().zip(variables()) {
            assert_eq!(node.attribute("name"), Some(v.name.as_str()));
            assert!(names.insert(v.name.clone()), "{} twice", v.name);
            let vr: u32 = node.attribute("valueReference").unwrap().parse().unwrap();
            assert_eq!(vr, v.value_reference);
            let base_type = match type_element(*node).tag_name().name() {
                "Enumeration" => "Integer",
                other => other,
            };
            assert!(
                references.insert((base_type, vr)),
                "{base_type} value reference {vr} twice"
            );
        }
    });
}

fn default_real(v: &Variable) -> Option<f64> {
    match v.kind {
        Kind::Real { access, .. } => match access {
            RealAccess::Parameter(get, _) => Some(get(&Parameters::default())),
            RealAccess::Input(get, _) => Some(get(&Inputs::default())),
            _ => None,
        },
        _ => None,
    }
}

#[test]
fn start_values_are_the_binary_defaults() {
    with_document(|doc| {
        for (node, v) in scalar_variables(&doc).iter().zip(variables()) {
            let start = type_element(*node).attribute("start");
            match v.kind {
                Kind::Real { .. } => match default_real(v) {
                    Some(expected) => {
                        let start: f64 = start.expect("start").parse().unwrap();
                        assert_eq!(start.to_bits(), expected.to_bits(), "{}", v.name);
                    }
                    None => {
                        assert_eq!(start, None, "{} is calculated", v.name);
                        assert_eq!(node.attribute("initial"), Some("calculated"));
                    }
                },
                Kind::Boolean(b) => {
                    let expected = (b.get)(&Parameters::default());
                    assert_eq!(start, Some(if expected { "true" } else { "false" }));
                }
                Kind::Enumeration(e) => {
                    let expected = (e.get)(&Parameters::default());
                    let start: i32 = start.expect("start").parse().unwrap();
                    assert_eq!(start, expected, "{}", v.name);
                }
            }
        }
    });
}

#[test]
fn units_and_display_units_are_defined() {
    with_document(|doc| {
        let defined: HashSet<&str> = doc
            .descendants()
            .filter(|n| n.has_tag_name("Unit"))
            .filter_map(|n| n.attribute("name"))
            .collect();
        let display: HashSet<&str> = doc
            .descendants()
            .filter(|n| n.has_tag_name("DisplayUnit"))
            .filter_map(|n| n.attribute("name"))
            .collect();
        for node in scalar_variables(&doc) {
            let t = type_element(node);
            if let Some(unit) = t.attribute("unit") {
                assert!(defined.contains(unit), "unit {unit} undefined");
            }
            if let Some(unit) = t.attribute("displayUnit") {
                assert!(display.contains(unit), "display unit {unit} undefined");
            }
        }
    });
}

#[test]
fn enumeration_items_are_declared() {
    with_document(|doc| {
        let items: Vec<(i32, &str)> = doc
            .descendants()
            .filter(|n| n.has_tag_name("Item"))
            .map(|n| {
                (
                    n.attribute("value").unwrap().parse().unwrap(),
                    n.attribute("name").unwrap(),
                )
            })
            .collect();
        let expected: Vec<(i32, &str)> = activearm::variables::CONTROLLER_MODE_ITEMS
            .iter()
            .chain(activearm::variables::BODY_PRESET_ITEMS)
            .chain(activearm::variables::ARM_SIDE_ITEMS)
            .map(|(value, name, _)| (*value, *name))
            .collect();
        assert_eq!(items, expected);
    });
}

#[test]
fn model_structure_lists_every_output() {
    with_document(|doc| {
        let outputs: Vec<usize> = variables()
            .iter()
            .enumerate()
            .filter(|(_, v)| v.causality == activearm::variables::Causality::Output)
            .map(|(i, _)| i + 1)
            .collect();
        let inputs: HashSet<usize> = variables()
            .iter()
            .enumerate()
            .filter(|(_, v)| v.causality == activearm::variables::Causality::Input)
            .map(|(i, _)| i + 1)
            .collect();
        for section in ["Outputs", "InitialUnknowns"] {
            let node = doc
                .descendants()
                .find(|n| n.has_tag_name(section))
                .unwrap_or_else(|| panic!("{section} missing"));
            let unknowns: Vec<roxmltree::Node> =
                node.children().filter(|c| c.is_element()).collect();
            let indices: Vec<usize> = unknowns
                .iter()
                .map(|u| u.attribute("index").unwrap().parse().unwrap())
                .collect();
            assert_eq!(indices, outputs, "{section}");
            for u in unknowns.iter().filter(|_| section == "Outputs") {
                for d in u.attribute("dependencies").unwrap().split_whitespace() {
                    assert!(inputs.contains(&d.parse().unwrap()), "{d} is no input");
                }
            }
        }
    });
}

#[test]
fn log_categories_are_the_fmi_layers() {
    with_document(|doc| {
        let declared: Vec<(&str, &str)> = doc
            .descendants()
            .filter(|n| n.has_tag_name("Category"))
            .map(|n| {
                (
                    n.attribute("name").unwrap(),
                    n.attribute("description").unwrap(),
                )
            })
            .collect();
        assert_eq!(declared, activearm::fmi::LOG_CATEGORIES);
    });
}
