//! The one table writer: CSV fields, Markdown tables and LaTeX escaping shared by the
//! tuning table (Table I), the campaign's Table II and the report's tables.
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
}
