//! `thesis all`: the report's index files, every figure it writes and every link in them.

use std::collections::BTreeSet;
use std::path::Path;

mod svgcheck;

/// The thesis figures of Chapters 2-6 the report reproduces.
const EXPECTED: [&str; 38] = [
    "2.3", "2.4", "2.5", "2.6", "2.7", "2.8", "3.8", "3.9", "3.10", "3.12", "3.13", "3.14", "3.2",
    "3.5", "3.11", "4.3", "4.4", "4.5", "4.9", "4.12", "5.8", "5.9", "5.10", "5.11", "5.12",
    "5.15", "5.16", "5.17", "5.18", "5.19", "5.20", "6.4", "6.5", "6.6", "6.7", "6.8", "6.9",
    "6.10",
];

/// The targets of `marker...end` spans in `text` (e.g. `](` ... `)`).
fn targets(text: &str, marker: &str, end: char) -> Vec<String> {
    text.match_indices(marker)
        .filter_map(|(i, _)| {
            let rest = &text[i + marker.len()..];
            rest.find(end).map(|j| rest[..j].to_string())
        })
        .collect()
}

fn check_links(name: &str, text: &str, links: &[String], anchors: &BTreeSet<String>, dir: &Path) {
    for l in links {
        if let Some(a) = l.strip_prefix('#') {
            assert!(anchors.contains(a), "{name}: dead anchor link {l}");
        } else {
            assert!(!l.contains("://"), "{name}: external link {l}");
            assert!(dir.join(l).is_file(), "{name}: dead link {l}");
        }
    }
    assert!(
        !links.is_empty(),
        "{name}: no links in {}",
        &text[..200.min(text.len())]
    );
}

#[test]
fn the_report_names_every_figure_and_every_link_resolves() {
    let dir = std::env::temp_dir().join(format!("thesis_report_{}", std::process::id()));
    thesis::report::write_report(&dir).unwrap();
    let md = std::fs::read_to_string(dir.join("index.md")).unwrap();
    let html = std::fs::read_to_string(dir.join("index.html")).unwrap();
    let mut numbers = BTreeSet::new();
    let mut svgs = Vec::new();
    for e in std::fs::read_dir(&dir).unwrap() {
        let name = e.unwrap().file_name().to_string_lossy().into_owned();
        if name.ends_with(".svg") {
            let text = std::fs::read_to_string(dir.join(&name)).unwrap();
            let fig = svgcheck::check_svg(&name, &text);
            assert!(
                name.starts_with(&format!("fig{}_", fig.number.replace('.', "_"))),
                "{name} is titled Fig. {}",
                fig.number
            );
            assert!(fig.texts.iter().any(|t| t.contains("analogue")), "{name}");
            numbers.insert(fig.number);
            svgs.push(name);
        }
    }
    for n in EXPECTED {
        assert!(
            numbers.contains(n),
            "no figure mirrors Fig. {n}: {numbers:?}"
        );
    }
    // Every figure appears in both index files, the HTML inlining it (one <svg> each).
    for f in &svgs {
        assert!(md.contains(&format!("]({f})")), "index.md lacks {f}");
        assert!(
            html.contains(&format!("href=\"{f}\"")),
            "index.html lacks {f}"
        );
    }
    assert_eq!(html.matches("<svg ").count(), svgs.len());
    assert!(roxmltree::Document::parse(&html.replace("<!DOCTYPE html>", "")).is_ok());
    // A table of contents by chapter.
    for ch in [
        "chapter-2",
        "chapter-3",
        "chapter-4",
        "chapter-5",
        "chapter-6",
    ] {
        assert!(md.contains(&format!("(#{ch})")) && html.contains(&format!("href=\"#{ch}\"")));
    }
    // No dead links.
    let md_anchors: BTreeSet<String> = targets(&md, "<a id=\"", '"').into_iter().collect();
    check_links("index.md", &md, &targets(&md, "](", ')'), &md_anchors, &dir);
    let html_anchors: BTreeSet<String> = targets(&html, " id=\"", '"').into_iter().collect();
    check_links(
        "index.html",
        &html,
        &targets(&html, "href=\"", '"'),
        &html_anchors,
        &dir,
    );
    // Settling times: real values or why not, never the window's 2.000 placeholder.
    let methods: Vec<&str> = md
        .lines()
        .filter(|l| l.starts_with("| reference |"))
        .collect();
    assert!(!methods.is_empty());
    assert!(methods[0].contains("not settled in 2 s"), "{}", methods[0]);
    assert!(
        !md.contains("| 2.000 |"),
        "a saturated settling time is printed"
    );
    let _ = std::fs::remove_dir_all(&dir);
}
