//! The one table writer: CSV fields, Markdown tables, LaTeX escaping and the one LaTeX
//! table layout ([`LatexTable`]) shared by the tuning table (Table I), the campaign's
//! Table II and the report's tables.
//!
//! Cells are text formatted by the caller (numbers, emphasis); this module only lays them
//! out and escapes them for the target format.

/// Alignment of a Markdown column (its delimiter cell).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Align {
    /// `---` (the renderer's default, left).
    Default,
    /// `---:` (right, for numbers).
    Right,
}

/// One CSV field: quoted (with `"` doubled) when it holds `,`, `"` or a newline (RFC 4180).
pub fn csv_field(s: &str) -> String {
    if s.contains([',', '"', '\n']) {
        format!("\"{}\"", s.replace('"', "\"\""))
    } else {
        s.to_string()
    }
}

/// One CSV line (fields escaped by [`csv_field`], joined by `,`, ending in `\n`).
pub fn csv_line<S: AsRef<str>>(fields: &[S]) -> String {
    let mut s = fields
        .iter()
        .map(|f| csv_field(f.as_ref()))
        .collect::<Vec<_>>()
        .join(",");
    s.push('\n');
    s
}

/// A Markdown cell: `|` escaped as `\|`.
pub fn markdown_cell(s: &str) -> String {
    s.replace('|', "\\|")
}

/// A GitHub-flavoured Markdown table: the header line, the delimiter line from `align`
/// (one per column) and one line per row, each `| a | b |`; every cell escaped by
/// [`markdown_cell`]. Rows shorter than the header are written as they are.
pub fn markdown_table<H: AsRef<str>, C: AsRef<str>>(
    header: &[H],
    align: &[Align],
    rows: &[Vec<C>],
) -> String {
    let line = |cells: Vec<String>| format!("| {} |\n", cells.join(" | "));
    let mut s = line(header.iter().map(|h| markdown_cell(h.as_ref())).collect());
    s.push('|');
    for a in align {
        s.push_str(match a {
            Align::Default => "---|",
            Align::Right => "---:|",
        });
    }
    s.push('\n');
    for r in rows {
        s.push_str(&line(r.iter().map(|c| markdown_cell(c.as_ref())).collect()));
    }
    s
}

/// Text escaped for LaTeX: `& % $ # _ { }` get a backslash, `~ ^ \` become
/// `\textasciitilde{}`, `\textasciicircum{}`, `\textbackslash{}`; the Greek letters the
/// tables use (γ, σ, β) and `×` become math, the en dash `–` becomes `--`.
pub fn latex_escape(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    for ch in s.chars() {
        match ch {
            '\\' => out.push_str("\\textbackslash{}"),
            '&' | '%' | '$' | '#' | '_' | '{' | '}' => {
                out.push('\\');
                out.push(ch);
            }
            '~' => out.push_str("\\textasciitilde{}"),
            '^' => out.push_str("\\textasciicircum{}"),
            'γ' => out.push_str("$\\gamma$"),
            'σ' => out.push_str("$\\sigma$"),
            'β' => out.push_str("$\\beta$"),
            '×' => out.push_str("$\\times$"),
            '–' => out.push_str("--"),
            _ => out.push(ch),
        }
    }
    out
}

/// A LaTeX `table` in the project's one layout: `\begin{table}[placement]`,
/// `\centering`, caption, label, a `tabular` with booktabs rules (`\toprule`, the
/// header lines, `\midrule` between groups of rows, `\bottomrule` after the last row,
/// each rule on the line of the row it follows), then `\end{table}`.
///
/// Every text is LaTeX already (escape user text with [`latex_escape`]).
#[derive(Debug, Clone, PartialEq, Eq, Default)]
pub struct LatexTable {
    /// Float placement, e.g. `t` (empty: `[]`).
    pub placement: String,
    /// Caption (LaTeX).
    pub caption: String,
    /// Label, e.g. `tab:endRMSE`.
    pub label: String,
    /// `tabular` column specification, e.g. `lrr`.
    pub columns: String,
    /// Header lines: the line's LaTeX (cells joined by `&`, without the closing `\\`) and
    /// the rule written after its `\\` (`\midrule` for the last one, `\cline{4-6}`, ...).
    pub header: Vec<(String, String)>,
    /// The body, in groups separated by `\midrule`.
    pub groups: Vec<LatexGroup>,
}

/// A group of body rows of a [`LatexTable`].
#[derive(Debug, Clone, PartialEq, Eq, Default)]
pub struct LatexGroup {
    /// The group's title, written as an extra first column: on the first row, spanning
    /// the group's rows with `\multirow` when it has more than one; empty on the others.
    /// `None`: the rows have no such column.
    pub title: Option<String>,
    /// Rows of cells (LaTeX), joined by ` & `.
    pub rows: Vec<Vec<String>>,
}

impl LatexTable {
    /// The table as LaTeX text (one line per header line and row, ending in `\n`).
    pub fn render(&self) -> String {
        let mut s = format!(
            "\\begin{{table}}[{}]\n\\centering\n\\caption{{{}}}\n\\label{{{}}}\n\\begin{{tabular}}{{{}}}\n\\toprule\n",
            self.placement, self.caption, self.label, self.columns
        );
        for (line, rule) in &self.header {
            s.push_str(&format!("{line} \\\\ {rule}\n"));
        }
        let groups: Vec<&LatexGroup> = self.groups.iter().filter(|g| !g.rows.is_empty()).collect();
        let n = groups.len();
        for (gi, g) in groups.into_iter().enumerate() {
            let span = g.rows.len();
            for (i, row) in g.rows.iter().enumerate() {
                let mut cells: Vec<String> = Vec::with_capacity(row.len() + 1);
                if let Some(t) = &g.title {
                    cells.push(match (i, span) {
                        (0, 1) => t.clone(),
                        (0, _) => format!("\\multirow{{{span}}}{{*}}{{{t}}}"),
                        _ => String::new(),
                    });
                }
                cells.extend(row.iter().cloned());
                s.push_str(&cells.join(" & "));
                s.push_str(" \\\\");
                if i + 1 == span {
                    s.push_str(if gi + 1 == n {
                        " \\bottomrule"
                    } else {
                        " \\midrule"
                    });
                }
                s.push('\n');
            }
        }
        if n == 0 {
            s.push_str("\\bottomrule\n");
        }
        s.push_str("\\end{tabular}\n\\end{table}\n");
        s
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn csv_quotes_only_when_needed() {
        assert_eq!(csv_field("s1"), "s1");
        assert_eq!(csv_field("a,b"), "\"a,b\"");
        assert_eq!(csv_field("say \"hi\""), "\"say \"\"hi\"\"\"");
        assert_eq!(csv_field("two\nlines"), "\"two\nlines\"");
        assert_eq!(csv_line(&["x", "1,5", ""]), "x,\"1,5\",\n");
    }

    #[test]
    fn markdown_lays_out_and_escapes_pipes() {
        let t = markdown_table(
            &["Name", "Value"],
            &[Align::Default, Align::Right],
            &[vec!["a|b", "1.00"], vec!["c", "**2.00**"]],
        );
        assert_eq!(
            t,
            "| Name | Value |\n|---|---:|\n| a\\|b | 1.00 |\n| c | **2.00** |\n"
        );
    }

    #[test]
    fn latex_escapes_specials_and_greek() {
        assert_eq!(
            latex_escape("50% of a_b & {c} #1 $x ~^\\"),
            "50\\% of a\\_b \\& \\{c\\} \\#1 \\$x \\textasciitilde{}\\textasciicircum{}\\textbackslash{}"
        );
        assert_eq!(
            latex_escape("γ × 10^5 – σ, β"),
            "$\\gamma$ $\\times$ 10\\textasciicircum{}5 -- $\\sigma$, $\\beta$"
        );
    }

    #[test]
    fn latex_layout_rules_groups_and_multirow() {
        let t = LatexTable {
            placement: "t".into(),
            caption: "Cap".into(),
            label: "tab:x".into(),
            columns: "ccc".into(),
            header: vec![("A & B & C".into(), "\\midrule".into())],
            groups: vec![
                LatexGroup {
                    title: Some("G1".into()),
                    rows: vec![vec!["1".into(), "2".into()], vec!["3".into(), "4".into()]],
                },
                LatexGroup {
                    title: Some("G2".into()),
                    rows: vec![vec!["5".into(), "6".into()]],
                },
            ],
        };
        assert_eq!(
            t.render(),
            "\\begin{table}[t]\n\\centering\n\\caption{Cap}\n\\label{tab:x}\n\\begin{tabular}{ccc}\n\\toprule\n\
             A & B & C \\\\ \\midrule\n\\multirow{2}{*}{G1} & 1 & 2 \\\\\n & 3 & 4 \\\\ \\midrule\n\
             G2 & 5 & 6 \\\\ \\bottomrule\n\\end{tabular}\n\\end{table}\n"
        );
        let plain = LatexTable {
            groups: vec![LatexGroup {
                title: None,
                rows: vec![vec!["a".into(), "b".into()]],
            }],
            ..t.clone()
        };
        assert!(plain
            .render()
            .contains("\\midrule\na & b \\\\ \\bottomrule\n"));
        let empty = LatexTable {
            groups: Vec::new(),
            ..t
        };
        assert!(empty
            .render()
            .contains("\\midrule\n\\bottomrule\n\\end{tabular}"));
    }
}
