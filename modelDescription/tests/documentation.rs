//! The documentation page is well-formed and lists every variable.

use activearm::variables::variables;
use model_description::documentation_html;

#[test]
fn documentation_lists_every_variable() {
    let html = documentation_html();
    let options = roxmltree::ParsingOptions {
        allow_dtd: true,
        ..Default::default()
    };
    let document =
        roxmltree::Document::parse_with_options(&html, options).expect("index.html is well-formed");
    let first_cells: Vec<&str> = document
        .descendants()
        .filter(|n| n.has_tag_name("tr"))
        .filter_map(|row| row.children().find(|c| c.has_tag_name("td")))
        .filter_map(|cell| cell.text())
        .collect();
    let names: Vec<&str> = variables().iter().map(|v| v.name.as_str()).collect();
    assert_eq!(first_cells, names);
    assert!(html.contains(activearm::GUID));
}
