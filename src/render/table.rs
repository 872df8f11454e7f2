//! One table model, rendered by small pure functions to Markdown, HTML and aligned console
//! text, so that a table is built once from the analysis and every format shows the same
//! cells.

use std::fmt::Write as _;

use super::xml;

/// A cell's text and, optionally, a class the HTML renderer attaches (`pass`, `fail`, ...).
#[derive(Clone, Debug, PartialEq)]
pub struct Cell {
    pub text: String,
    pub class: Option<&'static str>,
}

impl<T: Into<String>> From<T> for Cell {
    fn from(text: T) -> Cell {
        Cell {
            text: text.into(),
            class: None,
        }
    }
}

impl Cell {
    pub fn with_class(text: impl Into<String>, class: &'static str) -> Cell {
        Cell {
            text: text.into(),
            class: Some(class),
        }
    }
}

/// A header and rows; the first column is text (left-aligned), the rest are values.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Table {
    pub header: Vec<String>,
    pub rows: Vec<Vec<Cell>>,
}

impl Table {
    pub fn new(header: &[&str]) -> Table {
        Table {
            header: header.iter().map(|s| s.to_string()).collect(),
            rows: Vec::new(),
        }
    }

    pub fn row(&mut self, cells: Vec<Cell>) {
        debug_assert_eq!(cells.len(), self.header.len());
        self.rows.push(cells);
    }

    /// A GitHub-flavoured Markdown table (`|` in cells escaped).
    pub fn markdown(&self) -> String {
        let esc = |s: &str| s.replace('|', "\\|");
        let mut s = String::new();
        let _ = writeln!(
            s,
            "| {} |",
            self.header
                .iter()
                .map(|h| esc(h))
                .collect::<Vec<_>>()
                .join(" | ")
        );
        let _ = writeln!(s, "|{}", "---|".repeat(self.header.len()));
        for row in &self.rows {
            let cells: Vec<String> = row.iter().map(|c| esc(&c.text)).collect();
            let _ = writeln!(s, "| {} |", cells.join(" | "));
        }
        s
    }

    /// An HTML table (XML-escaped; classes on cells that have one, and `text` on the cells
    /// of text columns, which the report's style aligns left).
    pub fn html(&self) -> String {
        let numeric = self.numeric_columns();
        let mut s = String::from("<table>\n<tr>");
        for (h, &num) in self.header.iter().zip(&numeric) {
            let align = if num { "" } else { " class=\"text\"" };
            let _ = write!(s, "<th{align}>{}</th>", xml(h));
        }
        s.push_str("</tr>\n");
        for row in &self.rows {
            s.push_str("<tr>");
            for (c, &num) in row.iter().zip(&numeric) {
                let class = match (c.class, num) {
                    (Some(class), _) => format!(" class=\"{class}\""),
                    (None, false) => " class=\"text\"".into(),
                    (None, true) => String::new(),
                };
                let _ = write!(s, "<td{class}>{}</td>", xml(&c.text));
            }
            s.push_str("</tr>\n");
        }
        s.push_str("</table>\n");
        s
    }

    /// Whether each column is numeric: every cell a number, "-" or empty.
    fn numeric_columns(&self) -> Vec<bool> {
        (0..self.header.len())
            .map(|i| {
                self.rows.iter().all(|r| {
                    let t = r[i].text.as_str();
                    t == "-" || t.is_empty() || t.parse::<f64>().is_ok()
                })
            })
            .collect()
    }

    /// Plain text with columns padded to their widest cell, `indent` before each line: text
    /// columns left-aligned, numeric ones (every cell a number or "-") right-aligned.
    pub fn text(&self, indent: &str) -> String {
        let numeric = self.numeric_columns();
        let widths: Vec<usize> = (0..self.header.len())
            .map(|i| {
                self.rows
                    .iter()
                    .map(|r| r[i].text.chars().count())
                    .chain([self.header[i].chars().count()])
                    .max()
                    .unwrap_or(0)
            })
            .collect();
        let line = |cells: Vec<&str>| {
            let padded: Vec<String> = cells
                .iter()
                .zip(&widths)
                .enumerate()
                .map(|(i, (c, &w))| {
                    if numeric[i] {
                        format!("{c:>w$}")
                    } else {
                        format!("{c:<w$}")
                    }
                })
                .collect();
            format!("{indent}{}\n", padded.join("  ").trim_end())
        };
        let mut s = line(self.header.iter().map(String::as_str).collect());
        for row in &self.rows {
            s.push_str(&line(row.iter().map(|c| c.text.as_str()).collect()));
        }
        s
    }
}
