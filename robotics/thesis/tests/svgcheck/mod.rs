#![allow(dead_code)]
//! A parse of the SVG figures the app writes: well-formed XML, the thesis figure named in the
//! title, axis labels with units, a legend where several series are drawn.

use std::collections::BTreeSet;

/// What a figure shows a reader.
#[derive(Debug)]
pub struct SvgFigure {
    /// The thesis figure named in the title (`"5.10"`).
    pub number: String,
    /// Every text on it, trimmed.
    pub texts: Vec<String>,
    /// Axis labels with a unit (`t [s]`).
    pub unit_labels: Vec<String>,
}

/// Parses `svg` and checks it as a report figure; panics naming `file` and the problem.
pub fn check_svg(file: &str, svg: &str) -> SvgFigure {
    let doc = roxmltree::Document::parse(svg)
        .unwrap_or_else(|e| panic!("{file} is not well-formed XML: {e}"));
    assert!(
        doc.root_element().has_tag_name("svg"),
        "{file}: root is not <svg>"
    );
    let texts: Vec<String> = doc
        .descendants()
        .filter(|n| n.has_tag_name("text"))
        .map(|n| n.text().unwrap_or("").trim().to_string())
        .collect();
    let title = texts
        .iter()
        .find(|t| t.starts_with("Fig. ") || t.starts_with("Figs. "))
        .unwrap_or_else(|| panic!("{file}: no title naming a thesis figure in {texts:?}"));
    let number: String = title
        .split_whitespace()
        .nth(1)
        .unwrap_or("")
        .chars()
        .take_while(|c| c.is_ascii_digit() || *c == '.')
        .collect();
    assert!(
        number.contains('.'),
        "{file}: title `{title}` has no figure number"
    );
    let unit_labels: Vec<String> = texts
        .iter()
        .filter(|t| t.contains(" [") && t.ends_with(']') && !t.starts_with("Fig"))
        .cloned()
        .collect();
    assert!(
        unit_labels.len() >= 2,
        "{file}: fewer than two axis labels with units in {texts:?}"
    );
    // Several series colours (greys are axes, grids and robot drawings): a legend box
    // (white, slightly transparent) with entries.
    let grey = |c: &str| {
        let h = c.trim_start_matches('#');
        h.len() == 6 && h[0..2] == h[2..4] && h[2..4] == h[4..6]
    };
    let colours: BTreeSet<&str> = doc
        .descendants()
        .filter(|n| n.has_tag_name("polyline"))
        .filter_map(|n| n.attribute("stroke"))
        .filter(|c| !grey(c))
        .collect();
    let legend = doc
        .descendants()
        .any(|n| n.has_tag_name("rect") && n.attribute("opacity") == Some("0.85"));
    assert!(
        colours.len() < 2 || legend,
        "{file}: {} line colours but no legend",
        colours.len()
    );
    SvgFigure {
        number,
        texts,
        unit_labels,
    }
}
