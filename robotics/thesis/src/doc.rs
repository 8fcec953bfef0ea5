//! The report as a document: headings, paragraphs, tables, figures and links, written once
//! and rendered twice, as Markdown (`index.md`, for a code-hosting page) and as one
//! self-contained HTML file (`index.html`, the figures inline, a table of contents by
//! chapter).

use std::fmt::Write as _;
use std::path::Path;

use crate::error::{Result, ThesisError};
use crate::figures::Drawn;

/// One block of the report.
#[derive(Clone, Debug, PartialEq)]
pub enum Block {
    /// A chapter heading (level 2) or a section heading (level 3), with its anchor.
    Heading {
        /// 2 or 3.
        level: u8,
        /// The text.
        text: String,
        /// The anchor (letters, digits, `-`).
        id: String,
    },
    /// A paragraph; `` `code` `` spans are kept.
    Para(String),
    /// A table: header cells and rows.
    Table {
        /// Header cells.
        head: Vec<String>,
        /// Rows of cells.
        rows: Vec<Vec<String>>,
    },
    /// A figure written into the report directory.
    Figure(Drawn),
    /// Links to result files in the report directory: `(file, what it holds)`.
    Files(Vec<(String, String)>),
}

/// A table-of-contents entry: a chapter's title and anchor, and its figures' titles and
/// anchors.
type TocEntry = (String, String, Vec<(String, String)>);

/// The report: a title, an introduction and the blocks.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Doc {
    /// The title.
    pub title: String,
    /// The opening paragraph.
    pub intro: String,
    /// The blocks in order.
    pub blocks: Vec<Block>,
}

/// The anchor of a figure: its file stem.
pub fn figure_id(d: &Drawn) -> String {
    d.file.trim_end_matches(".svg").replace(['.', '_'], "-")
}

fn escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

/// Inline HTML of a paragraph's text: escaped, `` `code` `` as `<code>`.
fn inline_html(s: &str) -> String {
    let mut out = String::new();
    for (k, part) in s.split('`').enumerate() {
        if k % 2 == 1 {
            let _ = write!(out, "<code>{}</code>", escape(part));
        } else {
            out.push_str(&escape(part));
        }
    }
    out
}

/// A table cell for Markdown (a `|` would split it).
fn md_cell(s: &str) -> String {
    s.replace('|', "\\|")
}

impl Doc {
    /// The table of contents: each chapter heading with its figures.
    fn toc(&self) -> Vec<TocEntry> {
        let mut toc: Vec<TocEntry> = Vec::new();
        for b in &self.blocks {
            match b {
                Block::Heading { level: 2, text, id } => {
                    toc.push((text.clone(), id.clone(), Vec::new()))
                }
                Block::Figure(d) => {
                    if let Some(last) = toc.last_mut() {
                        last.2.push((d.title.clone(), figure_id(d)));
                    }
                }
                _ => {}
            }
        }
        toc
    }

    /// The report as Markdown.
    pub fn markdown(&self) -> String {
        let mut s = format!("# {}\n\n{}\n\n## Contents\n\n", self.title, self.intro);
        for (text, id, figs) in self.toc() {
            let _ = writeln!(s, "- [{text}](#{id})");
            for (t, fid) in figs {
                let _ = writeln!(s, "  - [{t}](#{fid})");
            }
        }
        s.push('\n');
        for b in &self.blocks {
            match b {
                Block::Heading { level, text, id } => {
                    let _ = writeln!(
                        s,
                        "<a id=\"{id}\"></a>\n\n{} {text}\n",
                        "#".repeat(*level as usize)
                    );
                }
                Block::Para(p) => {
                    let _ = writeln!(s, "{p}\n");
                }
                Block::Table { head, rows } => {
                    let cells = |r: &[String]| -> String {
                        r.iter().map(|c| format!(" {} |", md_cell(c))).collect()
                    };
                    let _ = writeln!(s, "|{}", cells(head));
                    let _ = writeln!(s, "|{}", "---|".repeat(head.len()));
                    for r in rows {
                        let _ = writeln!(s, "|{}", cells(r));
                    }
                    s.push('\n');
                }
                Block::Figure(d) => {
                    let _ = writeln!(
                        s,
                        "<a id=\"{}\"></a>\n\n![{}]({})\n\n**{}.** {}\n",
                        figure_id(d),
                        d.title,
                        d.file,
                        d.title,
                        d.caption
                    );
                }
                Block::Files(files) => {
                    let list: Vec<String> = files
                        .iter()
                        .map(|(f, what)| format!("[`{f}`]({f}) ({what})"))
                        .collect();
                    let _ = writeln!(s, "Results: {}.\n", list.join(", "));
                }
            }
        }
        s
    }

    /// The report as one HTML file, each figure's SVG read from `dir` and inlined.
    pub fn html(&self, dir: &Path) -> Result<String> {
        let mut s = String::new();
        let _ = write!(
            s,
            "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\"/>\n<title>{}</title>\n<style>\nbody {{ font-family: sans-serif; max-width: 1320px; margin: 2em auto; padding: 0 1em; line-height: 1.45; color: #222; }}\ntable {{ border-collapse: collapse; margin: 1em 0; font-size: 0.9em; }}\nth, td {{ border: 1px solid #bbb; padding: 0.25em 0.5em; text-align: left; }}\nth {{ background: #f0f0f0; }}\nfigure {{ margin: 2em 0; }}\nfigure svg {{ max-width: 100%; height: auto; display: block; }}\nfigcaption {{ margin-top: 0.5em; }}\nnav li {{ margin: 0.15em 0; }}\ncode {{ background: #f4f4f4; padding: 0 0.2em; }}\n</style>\n</head>\n<body>\n<h1>{}</h1>\n<p>{}</p>\n<nav>\n<h2>Contents</h2>\n<ul>\n",
            escape(&self.title),
            escape(&self.title),
            inline_html(&self.intro)
        );
        for (text, id, figs) in self.toc() {
            let _ = write!(s, "<li><a href=\"#{id}\">{}</a>", escape(&text));
            if !figs.is_empty() {
                s.push_str("\n<ul>\n");
                for (t, fid) in figs {
                    let _ = writeln!(s, "<li><a href=\"#{fid}\">{}</a></li>", escape(&t));
                }
                s.push_str("</ul>\n");
            }
            s.push_str("</li>\n");
        }
        s.push_str("</ul>\n</nav>\n");
        for b in &self.blocks {
            match b {
                Block::Heading { level, text, id } => {
                    let _ = writeln!(s, "<h{level} id=\"{id}\">{}</h{level}>", escape(text));
                }
                Block::Para(p) => {
                    let _ = writeln!(s, "<p>{}</p>", inline_html(p));
                }
                Block::Table { head, rows } => {
                    s.push_str("<table>\n<tr>");
                    for h in head {
                        let _ = write!(s, "<th>{}</th>", escape(h));
                    }
                    s.push_str("</tr>\n");
                    for r in rows {
                        s.push_str("<tr>");
                        for c in r {
                            let _ = write!(s, "<td>{}</td>", escape(c));
                        }
                        s.push_str("</tr>\n");
                    }
                    s.push_str("</table>\n");
                }
                Block::Figure(d) => {
                    let path = dir.join(&d.file);
                    let svg =
                        std::fs::read_to_string(&path).map_err(|source| ThesisError::Read {
                            path: path.clone(),
                            source,
                        })?;
                    let _ = writeln!(
                        s,
                        "<figure id=\"{}\">\n{}\n<figcaption><strong>{}.</strong> {} (<a href=\"{}\">SVG file</a>)</figcaption>\n</figure>",
                        figure_id(d),
                        svg.trim(),
                        escape(&d.title),
                        inline_html(&d.caption),
                        d.file
                    );
                }
                Block::Files(files) => {
                    let list: Vec<String> = files
                        .iter()
                        .map(|(f, what)| {
                            format!("<a href=\"{f}\"><code>{f}</code></a> ({})", escape(what))
                        })
                        .collect();
                    let _ = writeln!(s, "<p>Results: {}.</p>", list.join(", "));
                }
            }
        }
        s.push_str("</body>\n</html>\n");
        Ok(s)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn both_renderings_carry_the_contents_tables_and_figures() {
        let d = Drawn {
            file: "fig5_10_x.svg".into(),
            title: "Fig. 5.10 analogue: profiles".into(),
            caption: "What it shows & how it differs.".into(),
        };
        let doc = Doc {
            title: "Report".into(),
            intro: "Made by `thesis all`.".into(),
            blocks: vec![
                Block::Heading {
                    level: 2,
                    text: "Chapter 5".into(),
                    id: "chapter-5".into(),
                },
                Block::Table {
                    head: vec!["a".into(), "b".into()],
                    rows: vec![vec!["1 | 2".into(), "<3".into()]],
                },
                Block::Figure(d.clone()),
            ],
        };
        let md = doc.markdown();
        assert!(md.contains("- [Chapter 5](#chapter-5)"), "{md}");
        assert!(
            md.contains("  - [Fig. 5.10 analogue: profiles](#fig5-10-x)"),
            "{md}"
        );
        assert!(
            md.contains("![Fig. 5.10 analogue: profiles](fig5_10_x.svg)"),
            "{md}"
        );
        assert!(md.contains("| 1 \\| 2 | <3 |"), "{md}");
        let dir = std::env::temp_dir().join(format!("thesis_doc_{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        // Without the figure's file the HTML is an error naming it.
        let e = doc.html(&dir).unwrap_err();
        assert!(e.to_string().contains("fig5_10_x.svg"), "{e}");
        std::fs::write(dir.join("fig5_10_x.svg"), "<svg></svg>").unwrap();
        let html = doc.html(&dir).unwrap();
        assert!(
            html.contains("<figure id=\"fig5-10-x\">\n<svg></svg>"),
            "{html}"
        );
        assert!(html.contains("<td>&lt;3</td>") && html.contains("<code>thesis all</code>"));
        assert!(html.contains("What it shows &amp; how it differs."));
        let _ = std::fs::remove_dir_all(&dir);
    }
}
