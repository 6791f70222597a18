//! The assembled report: every figure as SVG, PDF and PNG, every table as Markdown, CSV
//! and LaTeX, one multi-page `report.pdf` (header page listing inputs, version and
//! seeds; each figure and table with its caption) and an `index.html` showing the SVGs.

use crate::armse::ArmseFigure;
use crate::classification::ClassificationFigure;
use crate::confusion::ConfusionFigure;
use crate::error::ReportError;
use crate::figure::Figure;
use crate::fscore::{FscoreFigure, ThresholdSweep};
use crate::hallway::HallwayFigure;
use crate::mocap::MocapFigure;
use crate::pdf::{Page, Placed, Renderer};
use crate::precision_recall::PrecisionRecallFigure;
use crate::speed::SpeedFigure;
use crate::survey_map::SurveyMapFigure;
use crate::tables::{self, SubjectGamma, Table, ViconEvalSet};
use footmark_core::table2::Table2;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// Everything a report can show; every part is optional (absent parts are listed as
/// missing in the header page). This is also the JSON schema of `report-input.json`.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct ReportInput {
    /// Report title.
    pub title: String,
    /// Software version that produced the results.
    pub version: String,
    /// Input files or data sets, as the reader should see them.
    pub inputs: Vec<String>,
    /// Random seeds by purpose (simulation, training, ...).
    pub seeds: BTreeMap<String, u64>,
    /// Free-form notes printed on the header page.
    pub notes: Vec<String>,
    /// Fig. 4b-d.
    pub hallway: Option<HallwayFigure>,
    /// Fig. 5a.
    pub mocap: Option<MocapFigure>,
    /// Fig. 5b.
    pub speed: Option<SpeedFigure>,
    /// Fig. 5c, 5d and (unless `table1` is given) Table I.
    pub sweeps: Vec<ThresholdSweep>,
    /// Table I as tuned (takes precedence over the optima of `sweeps`).
    pub table1: Vec<SubjectGamma>,
    /// Fig. 6.
    pub confusion: Option<ConfusionFigure>,
    /// Fig. 3.
    pub classification: Option<ClassificationFigure>,
    /// Survey map and summary table.
    pub survey: Option<SurveyMapFigure>,
    /// Table II of each benchmark campaign (the benchmark's own [`Table2`], one error
    /// column per variant). Rows of the layout before footmark's results.json version 2
    /// (`trial`, `error_walk_m`, ...) are an error saying how to regenerate the file.
    #[serde(deserialize_with = "table2_tables")]
    pub table2: Vec<Table2>,
    /// Motion-capture evaluations (`footmark vicon-eval` runs), per trial: their tables
    /// and the per-trial ARMSE figure.
    pub vicon_eval: Vec<ViconEvalSet>,
    /// Real studies (benchmark campaigns of every ground truth, dense scorings): per-trial
    /// track figures, error growth, error CDF, closure bars, per-trial tables and findings
    /// (added in report-input format version 2).
    pub campaigns: Vec<crate::campaign::CampaignFigures>,
}

/// Reads `table2`: a list of [`Table2`]; a row of the former layout is named as such.
fn table2_tables<'de, D: serde::Deserializer<'de>>(d: D) -> Result<Vec<Table2>, D::Error> {
    use serde::de::Error;
    let values = Vec::<serde_json::Value>::deserialize(d)?;
    (values.into_iter().enumerate())
        .map(|(i, v)| {
            if v.get("trial").is_some() && v.get("error_walk_m").is_some() {
                return Err(D::Error::custom(format!(
                    "table2[{i}]: a Table II row of the layout before footmark's bench results \
                     version 2 (`trial`, `error_walk_m`, ...); Table II is now the benchmark's \
                     table with one column per variant: regenerate this file with `footmark demo`, \
                     or run `footmark report` on the folder of the campaign's results.json"
                )));
            }
            serde_json::from_value(v).map_err(|e| D::Error::custom(format!("table2[{i}]: {e}")))
        })
        .collect()
}

/// Files written for one figure.
#[derive(Debug, Clone, Serialize)]
pub struct FigureFiles {
    /// The figure (title, labels, caption).
    #[serde(flatten)]
    pub figure: Figure,
    /// SVG file.
    pub svg: PathBuf,
    /// One-page PDF.
    pub pdf: PathBuf,
    /// PNG preview.
    pub png: PathBuf,
}

/// Files written for one table.
#[derive(Debug, Clone, Serialize)]
pub struct TableFiles {
    /// Table name.
    pub name: String,
    /// Markdown file.
    pub markdown: PathBuf,
    /// CSV file.
    pub csv: PathBuf,
    /// LaTeX file.
    pub latex: PathBuf,
}

/// What [`write_report`] wrote.
#[derive(Debug, Clone, Serialize)]
pub struct ReportOutput {
    /// The report PDF.
    pub pdf: PathBuf,
    /// The HTML index.
    pub index_html: PathBuf,
    /// Per-figure files.
    pub figures: Vec<FigureFiles>,
    /// Per-table files.
    pub tables: Vec<TableFiles>,
    /// Parts of the input that were absent.
    pub missing: Vec<String>,
    /// Pages of the report PDF.
    pub pages: usize,
}

/// The figures and tables of a report input, and what it lacks.
#[derive(Debug, Clone)]
pub struct Rendered {
    /// Figures in report order.
    pub figures: Vec<Figure>,
    /// Tables in report order.
    pub tables: Vec<Table>,
    /// Names of the absent parts.
    pub missing: Vec<String>,
}

/// The report's Table II of each campaign; a second one of the same metric is named
/// `<name>_2`, and so on.
fn render_table2(t2: &[Table2]) -> Result<Vec<Table>, ReportError> {
    let mut tabs: Vec<Table> = Vec::new();
    for t in t2 {
        let mut tab = tables::table2_errors(t)?;
        let same = tabs
            .iter()
            .filter(|x| x.name.starts_with(&tab.name))
            .count();
        if same > 0 {
            tab.name = format!("{}_{}", tab.name, same + 1);
        }
        tabs.push(tab);
    }
    Ok(tabs)
}

/// Renders every figure and table present in `input`; also lists the absent parts.
pub fn render_all(input: &ReportInput) -> Result<Rendered, ReportError> {
    let mut figs = Vec::new();
    let mut tabs = Vec::new();
    let mut missing = Vec::new();
    macro_rules! part {
        ($opt:expr, $name:expr) => {
            match &$opt {
                Some(f) => figs.push(f.render()?),
                None => missing.push($name.to_string()),
            }
        };
    }
    part!(input.classification, "Fig. 3 (classification)");
    part!(input.hallway, "Fig. 4b-d (hallway trajectories)");
    part!(input.mocap, "Fig. 5a (motion-capture trajectory)");
    part!(input.speed, "Fig. 5b (foot speed)");
    if !input.table1.is_empty() {
        tabs.push(tables::table1_from_gammas(&input.table1)?);
    }
    if input.sweeps.is_empty() {
        missing.push("Fig. 5c and 5d (threshold sweeps)".into());
        if input.table1.is_empty() {
            missing.push("Table I (optimal gamma)".into());
        }
    } else {
        figs.push(
            FscoreFigure {
                sweeps: input.sweeps.clone(),
            }
            .render()?,
        );
        figs.push(
            PrecisionRecallFigure {
                sweeps: input.sweeps.clone(),
            }
            .render()?,
        );
        if input.table1.is_empty() {
            tabs.push(tables::table1_optimal_gamma(&input.sweeps)?);
        }
    }
    part!(input.confusion, "Fig. 6 (confusion matrix)");
    match &input.survey {
        Some(s) => {
            figs.push(s.render()?);
            tabs.push(tables::survey_summary(s)?);
        }
        None => missing.push("survey map and summary".into()),
    }
    if input.table2.is_empty() {
        missing.push("Table II (benchmark)".into());
    } else {
        tabs.extend(render_table2(&input.table2)?);
    }
    if !input.vicon_eval.is_empty() {
        figs.push(
            ArmseFigure {
                sets: input.vicon_eval.clone(),
            }
            .render()?,
        );
    }
    if let Some(t) = crate::real_findings::real_thresholds_table(&input.vicon_eval)? {
        tabs.push(t);
    }
    for set in &input.vicon_eval {
        tabs.push(tables::vicon_eval_table(set)?);
    }
    for c in &input.campaigns {
        let (f, m) = c.render()?;
        figs.extend(f);
        missing.extend(m);
        tabs.push(c.trials_table()?);
        tabs.extend(c.findings_table());
    }
    Ok(Rendered {
        figures: figs,
        tables: tabs,
        missing,
    })
}

fn write_file(path: &Path, bytes: &[u8]) -> Result<(), ReportError> {
    footmark_core::atomic::write_atomic(path, |w| w.write_all(bytes)).map_err(|source| {
        ReportError::Io {
            path: path.to_path_buf(),
            source,
        }
    })
}

fn xml(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

/// Wraps `text` into lines of at most `width` characters (broken at spaces; a word
/// longer than a line is broken inside, so that no line runs off the page).
fn wrap(text: &str, width: usize) -> Vec<String> {
    crate::tables::wrap_chars(text, width)
}

/// An SVG text block of `width` pt: lines (text, font size, heading), returns (svg, height).
/// Headings are coloured, not bold: one font face per page keeps the PDF byte-identical
/// between runs (svg2pdf writes several fonts in hash order).
fn text_block(width: f64, lines: &[(String, f64, bool)]) -> (String, f64) {
    let mut y = 0.0;
    let mut body = String::new();
    for (t, size, bold) in lines {
        y += size * 1.35;
        body.push_str(&format!(
            "<text x=\"0\" y=\"{y:.1}\" font-family=\"sans-serif\" font-size=\"{size}\"{}>{}</text>\n",
            if *bold { " fill=\"#1f3a68\"" } else { "" },
            xml(t)
        ));
    }
    let h = y + 6.0;
    (
        format!(
            "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{width}\" height=\"{h:.1}\" viewBox=\"0 0 {width} {h:.1}\">\n{body}</svg>\n"
        ),
        h,
    )
}

const PAGE_W: f64 = 595.0;
const PAGE_H: f64 = 842.0;
const MARGIN: f64 = 48.0;
const CAPTION_SIZE: f64 = 10.0;
/// Characters per caption line at [`CAPTION_SIZE`] across the text width.
const CAPTION_CHARS: usize = 82;

fn caption_lines(label: &str, caption: &str) -> Vec<(String, f64, bool)> {
    wrap(&format!("{label}. {caption}"), CAPTION_CHARS)
        .into_iter()
        .map(|l| (l, CAPTION_SIZE, false))
        .collect()
}

fn header_pages(
    input: &ReportInput,
    figs: &[Figure],
    tabs: &[Table],
    missing: &[String],
) -> Vec<Page> {
    let text_w = PAGE_W - 2.0 * MARGIN;
    let mut lines: Vec<(String, f64, bool)> = vec![
        (
            if input.title.is_empty() {
                "footmark report".to_string()
            } else {
                input.title.clone()
            },
            18.0,
            true,
        ),
        (format!("footmark version {}", input.version), 11.0, false),
        (String::new(), 8.0, false),
        ("Inputs".into(), 12.0, true),
    ];
    if input.inputs.is_empty() {
        lines.push(("(none listed)".into(), 10.0, false));
    }
    for i in &input.inputs {
        for l in wrap(i, CAPTION_CHARS) {
            lines.push((l, 10.0, false));
        }
    }
    lines.push(("Seeds".into(), 12.0, true));
    if input.seeds.is_empty() {
        lines.push(("(none: no random step)".into(), 10.0, false));
    }
    for (k, v) in &input.seeds {
        lines.push((format!("{k}: {v}"), 10.0, false));
    }
    lines.push(("Contents".into(), 12.0, true));
    for f in figs {
        lines.push((format!("figure: {}", f.title), 10.0, false));
    }
    for t in tabs {
        lines.push((format!("table: {}", t.name), 10.0, false));
    }
    if !missing.is_empty() {
        lines.push(("Not in these results".into(), 12.0, true));
        for m in missing {
            lines.push((m.clone(), 10.0, false));
        }
    }
    if !input.notes.is_empty() {
        lines.push(("Notes".into(), 12.0, true));
        for n in &input.notes {
            for l in wrap(n, CAPTION_CHARS) {
                lines.push((l, 10.0, false));
            }
        }
    }
    // as many pages as the lines need
    let room = PAGE_H - 2.0 * MARGIN;
    let mut pages = Vec::new();
    let mut chunk: Vec<(String, f64, bool)> = Vec::new();
    let mut h = 6.0;
    for l in lines {
        let lh = l.1 * 1.35;
        if h + lh > room && !chunk.is_empty() {
            pages.push(std::mem::take(&mut chunk));
            h = 6.0;
        }
        h += lh;
        chunk.push(l);
    }
    pages.push(chunk);
    pages
        .iter()
        .enumerate()
        .map(|(k, lines)| {
            let (svg, h) = text_block(text_w, lines);
            Page {
                width_pt: PAGE_W,
                height_pt: PAGE_H,
                items: vec![Placed {
                    name: if k == 0 {
                        "header".into()
                    } else {
                        format!("header part {}", k + 1)
                    },
                    svg,
                    x_pt: MARGIN,
                    y_pt: MARGIN,
                    width_pt: text_w,
                    height_pt: h,
                }],
            }
        })
        .collect()
}

/// Lays out the report pages: header, then one page per figure (figure then caption),
/// then one page per table (caption then table).
pub fn report_pages(
    r: &Renderer,
    input: &ReportInput,
    figs: &[Figure],
    tabs: &[Table],
    missing: &[String],
) -> Result<Vec<Page>, ReportError> {
    let text_w = PAGE_W - 2.0 * MARGIN;
    let mut pages = header_pages(input, figs, tabs, missing);
    for (i, f) in figs.iter().enumerate() {
        let (w, h) = crate::pdf::svg_size(r, &f.name, &f.svg)?;
        let scale = (text_w / w).min(560.0 / h);
        let (fw, fh) = (w * scale, h * scale);
        let (cap, ch) = text_block(
            text_w,
            &caption_lines(&format!("Figure {}", i + 1), &f.caption),
        );
        pages.push(Page {
            width_pt: PAGE_W,
            height_pt: PAGE_H,
            items: vec![
                Placed {
                    name: f.name.clone(),
                    svg: f.svg.clone(),
                    x_pt: MARGIN + (text_w - fw) / 2.0,
                    y_pt: MARGIN,
                    width_pt: fw,
                    height_pt: fh,
                },
                Placed {
                    name: format!("{} caption", f.name),
                    svg: cap,
                    x_pt: MARGIN,
                    y_pt: MARGIN + fh + 10.0,
                    width_pt: text_w,
                    height_pt: ch,
                },
            ],
        });
    }
    for t in tabs {
        let (cap, ch) = text_block(text_w, &caption_lines(&t.name, &t.caption));
        let room = PAGE_H - 2.0 * MARGIN - ch - 10.0;
        let parts = t.to_svg_pages(text_w, room);
        let n = parts.len();
        for (k, (tsvg, th)) in parts.into_iter().enumerate() {
            let (cap, ch) = if k == 0 {
                (cap.clone(), ch)
            } else {
                text_block(
                    text_w,
                    &caption_lines(&t.name, &format!("(continued, part {} of {n})", k + 1)),
                )
            };
            pages.push(Page {
                width_pt: PAGE_W,
                height_pt: PAGE_H,
                items: vec![
                    Placed {
                        name: format!("{} caption", t.name),
                        svg: cap,
                        x_pt: MARGIN,
                        y_pt: MARGIN,
                        width_pt: text_w,
                        height_pt: ch,
                    },
                    Placed {
                        name: if k == 0 {
                            t.name.clone()
                        } else {
                            format!("{} part {}", t.name, k + 1)
                        },
                        svg: tsvg,
                        x_pt: MARGIN,
                        y_pt: MARGIN + ch + 10.0,
                        width_pt: text_w,
                        height_pt: th,
                    },
                ],
            });
        }
    }
    Ok(pages)
}

fn index_html(input: &ReportInput, figs: &[Figure], tabs: &[Table]) -> String {
    let title = if input.title.is_empty() {
        "footmark report"
    } else {
        input.title.as_str()
    };
    let mut s = format!(
        "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>{t}</title>\n\
         <style>body{{font-family:sans-serif;max-width:60em;margin:2em auto;}}figure{{margin:2em 0;}}\
         img{{max-width:100%;border:1px solid #ddd;}}table{{border-collapse:collapse;}}\
         td,th{{border:1px solid #ccc;padding:0.2em 0.5em;text-align:right;}}</style>\n</head>\n<body>\n\
         <h1>{t}</h1>\n<p>footmark version {v}. Full report: <a href=\"report.pdf\">report.pdf</a>.</p>\n",
        t = xml(title),
        v = xml(&input.version)
    );
    if !input.inputs.is_empty() {
        s.push_str("<h2>Inputs</h2>\n<ul>\n");
        for i in &input.inputs {
            s.push_str(&format!("<li>{}</li>\n", xml(i)));
        }
        s.push_str("</ul>\n");
    }
    if !input.seeds.is_empty() {
        s.push_str("<h2>Seeds</h2>\n<ul>\n");
        for (k, v) in &input.seeds {
            s.push_str(&format!("<li>{}: {v}</li>\n", xml(k)));
        }
        s.push_str("</ul>\n");
    }
    s.push_str("<h2>Figures</h2>\n");
    for (i, f) in figs.iter().enumerate() {
        s.push_str(&format!(
            "<figure id=\"{n}\">\n<img src=\"figures/{n}.svg\" alt=\"{a}\">\n<figcaption>Figure {k}. {c} \
             [<a href=\"figures/{n}.pdf\">PDF</a>, <a href=\"figures/{n}.png\">PNG</a>]</figcaption>\n</figure>\n",
            n = xml(&f.name),
            a = xml(&f.title),
            k = i + 1,
            c = xml(&f.caption)
        ));
    }
    s.push_str("<h2>Tables</h2>\n");
    for t in tabs {
        s.push_str(&format!(
            "<h3 id=\"{}\">{}</h3>\n<table>\n<tr>",
            xml(&t.name),
            xml(&t.caption)
        ));
        for h in &t.header {
            s.push_str(&format!("<th>{}</th>", xml(h)));
        }
        s.push_str("</tr>\n");
        for row in &t.rows {
            s.push_str("<tr>");
            for c in row {
                s.push_str(&format!("<td>{}</td>", xml(&c.display())));
            }
            s.push_str("</tr>\n");
        }
        s.push_str(&format!(
            "</table>\n<p>[<a href=\"tables/{n}.md\">Markdown</a>, <a href=\"tables/{n}.csv\">CSV</a>, \
             <a href=\"tables/{n}.tex\">LaTeX</a>]</p>\n",
            n = xml(&t.name)
        ));
    }
    s.push_str("</body>\n</html>\n");
    s
}

/// Writes the report into `out` (created if needed): `figures/`, `tables/`,
/// `report.pdf`, `index.html` and `report.json` (what was written). PNGs are drawn at
/// `png_scale` pixels per pt.
pub fn write_report(
    input: &ReportInput,
    out: &Path,
    png_scale: f32,
) -> Result<ReportOutput, ReportError> {
    let io = |path: &Path| {
        let path = path.to_path_buf();
        move |source| ReportError::Io { path, source }
    };
    // Everything that can fail on the input happens before anything is written.
    let r = Renderer::new()?;
    let Rendered {
        figures: figs,
        tables: tabs,
        missing,
    } = render_all(input)?;
    let pages = report_pages(&r, input, &figs, &tabs, &missing)?;
    let fig_dir = out.join("figures");
    let tab_dir = out.join("tables");
    std::fs::create_dir_all(&fig_dir).map_err(io(&fig_dir))?;
    std::fs::create_dir_all(&tab_dir).map_err(io(&tab_dir))?;
    let mut fig_files = Vec::new();
    for f in &figs {
        let svg = fig_dir.join(format!("{}.svg", f.name));
        let pdf = fig_dir.join(format!("{}.pdf", f.name));
        let png = fig_dir.join(format!("{}.png", f.name));
        write_file(&svg, f.svg.as_bytes())?;
        write_file(&pdf, &r.svg_to_pdf(&f.name, &f.svg)?)?;
        write_file(&png, &r.svg_to_png(&f.name, &f.svg, png_scale)?)?;
        fig_files.push(FigureFiles {
            figure: f.clone(),
            svg,
            pdf,
            png,
        });
    }
    let mut tab_files = Vec::new();
    for t in &tabs {
        let markdown = tab_dir.join(format!("{}.md", t.name));
        let csv = tab_dir.join(format!("{}.csv", t.name));
        let latex = tab_dir.join(format!("{}.tex", t.name));
        write_file(&markdown, t.to_markdown().as_bytes())?;
        write_file(&csv, t.to_csv().as_bytes())?;
        write_file(&latex, t.to_latex().as_bytes())?;
        tab_files.push(TableFiles {
            name: t.name.clone(),
            markdown,
            csv,
            latex,
        });
    }
    let title = if input.title.is_empty() {
        "footmark report"
    } else {
        input.title.as_str()
    };
    let pdf_path = out.join("report.pdf");
    write_file(&pdf_path, &r.document(title, &pages)?)?;
    let index = out.join("index.html");
    write_file(&index, index_html(input, &figs, &tabs).as_bytes())?;
    let output = ReportOutput {
        pdf: pdf_path,
        index_html: index,
        figures: fig_files,
        tables: tab_files,
        missing,
        pages: pages.len(),
    };
    let manifest = out.join("report.json");
    let json = serde_json::to_vec_pretty(&output).map_err(|source| ReportError::Json {
        path: manifest.clone(),
        source,
    })?;
    write_file(&manifest, &json)?;
    Ok(output)
}

/// The format tag of [`ReportInput`] files (`format`, `version`).
impl footmark_core::format::Format for ReportInput {
    const FORMAT: &'static str = "footmark-report-input";
    const VERSION: u32 = 2;
}
