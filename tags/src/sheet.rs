//! Printable marker sheets: one tag36h11 tag per page at true physical size, as SVG (exact
//! millimetres) and PDF (svg2pdf, fonts from DejaVu), with the survey points, the marker
//! axes, the id and a scale bar drawn outside the tag's white quiet border.
//!
//! Marker frame (shared with footmark-survey): origin at the bottom-left corner of the
//! black square of the upright tag, x along its bottom edge to the right, y along its left
//! edge upwards, z out of the sheet; metres.

use crate::error::{Result, TagsError};
use crate::family::{tag36h11_pattern, BLACK_CELLS, TOTAL_CELLS};
use footmark_core::atomic::write_bytes_atomic;
use nalgebra::Vector2;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::sync::Arc;

/// Folder the sheet fonts are loaded from (Debian's fonts-dejavu-core).
pub const FONT_DIR: &str = "/usr/share/fonts/truetype/dejavu";
/// Font family used for all text on a sheet.
pub const FONT_FAMILY: &str = "DejaVu Sans";

/// A survey point drawn on the sheet.
#[derive(Debug, Clone, PartialEq)]
pub struct SurveyPoint {
    /// Label printed next to it (`O`, `X1`, ...).
    pub label: String,
    /// Position in the marker frame \[m\] (z = 0, on the sheet plane).
    pub p_marker: Vector2<f64>,
}

/// How sheets are drawn: one value, one call ([`SheetSpec::svg`], [`SheetSpec::write`]).
#[derive(Debug, Clone, PartialEq)]
pub struct SheetSpec {
    /// Edge of the tag's black square \[m\] (what AprilTag calls the tag size). Default 0.28.
    pub size_m: f64,
    /// White margin around the tag's quiet border \[m\]. Default 0.02.
    pub margin_m: f64,
    /// Length of the scale bar \[m\]. Default 0.1.
    pub scale_bar_m: f64,
    /// Survey points in the marker frame; default: footmark-survey's default layout (origin
    /// corner O, x1 and y1 at the edge midpoints, x2 and y2 at the far corners).
    pub survey_points: Vec<SurveyPoint>,
}

impl Default for SheetSpec {
    fn default() -> Self {
        Self::with_size(0.28)
    }
}

/// Files written for one tag.
#[derive(Debug, Clone, PartialEq, Eq, serde::Serialize)]
pub struct SheetFiles {
    /// The tag id.
    pub id: u32,
    /// The SVG file.
    pub svg: PathBuf,
    /// The PDF file.
    pub pdf: PathBuf,
}

impl SheetSpec {
    /// The default sheet for a tag of black-square edge `size_m` \[m\], with the survey
    /// points of footmark-survey's default layout for that size.
    pub fn with_size(size_m: f64) -> Self {
        Self::with_layout(
            size_m,
            &footmark_survey::layout::MarkerLayout::square_tag(size_m),
        )
    }

    /// A sheet whose survey points are those of a footmark-survey marker layout (the
    /// x and y of each role's nominal point, marker frame \[m\]; labels O, X1, X2, Y1, Y2).
    pub fn with_layout(size_m: f64, layout: &footmark_survey::layout::MarkerLayout) -> Self {
        use footmark_survey::Role;
        let survey_points = Role::ALL
            .iter()
            .filter_map(|&role| {
                layout.point(role).map(|p| SurveyPoint {
                    label: match role {
                        Role::Origin => "O".to_string(),
                        r => r.name().to_ascii_uppercase(),
                    },
                    p_marker: Vector2::new(p.x, p.y),
                })
            })
            .collect();
        Self {
            size_m,
            margin_m: 0.02,
            scale_bar_m: 0.1,
            survey_points,
        }
    }

    fn check(&self) -> Result<()> {
        let bad = |name, value: f64, reason| TagsError::BadParameter {
            name,
            value: value.to_string(),
            reason,
        };
        if !(self.size_m.is_finite() && self.size_m >= 0.01 && self.size_m <= 2.0) {
            return Err(bad("size_m", self.size_m, "must be between 0.01 and 2 m"));
        }
        if !(self.margin_m.is_finite() && self.margin_m >= 0.0 && self.margin_m <= 1.0) {
            return Err(bad("margin_m", self.margin_m, "must be between 0 and 1 m"));
        }
        if !(self.scale_bar_m.is_finite() && self.scale_bar_m > 0.0 && self.scale_bar_m <= 1.0) {
            return Err(bad("scale_bar_m", self.scale_bar_m, "must be in (0, 1] m"));
        }
        Ok(())
    }

    /// Page size \[mm\] (width, height).
    pub fn page_mm(&self) -> (f64, f64) {
        let (w, _, footer) = self.layout_mm();
        (w, w + footer)
    }

    /// (page width, offset of the black square's top-left corner from the page corner, footer height) \[mm\].
    fn layout_mm(&self) -> (f64, f64, f64) {
        let s = self.size_m * 1000.0;
        let cell = s / BLACK_CELLS as f64;
        let m = self.margin_m * 1000.0 + 12.0; // room for labels and axes
        let w = s + 2.0 * cell + 2.0 * m;
        let footer = 30.0;
        (w, m + cell, footer)
    }

    /// The sheet of tag `id` as an SVG document in millimetres.
    pub fn svg(&self, id: u32) -> Result<String> {
        self.check()?;
        let pattern = tag36h11_pattern(id)?;
        let g = self.geometry();
        let mut o = String::new();
        g.write_header(&mut o, id);
        g.write_tag(&mut o, &pattern.cells);
        g.write_survey_points(&mut o, &self.survey_points);
        g.write_axes(&mut o);
        g.write_footer(&mut o, id, self.scale_bar_m * 1000.0);
        Ok(o)
    }

    /// Where things go on the page \[mm\].
    fn geometry(&self) -> SheetGeometry {
        let s = self.size_m * 1000.0;
        let cell = s / BLACK_CELLS as f64;
        let (w, off, _) = self.layout_mm();
        let (pw, ph) = self.page_mm();
        SheetGeometry {
            s,
            cell,
            w,
            off,
            pw,
            ph,
        }
    }

    /// The sheet of tag `id` as a PDF whose page is the SVG's physical size.
    pub fn pdf(&self, id: u32) -> Result<Vec<u8>> {
        let svg = self.svg(id)?;
        let mut opt = usvg::Options::default();
        {
            let db = Arc::make_mut(&mut opt.fontdb);
            db.load_fonts_dir(FONT_DIR);
            if db.faces().next().is_none() {
                return Err(TagsError::Pdf {
                    id,
                    reason: format!("no fonts found in {FONT_DIR} (install fonts-dejavu-core)"),
                });
            }
            db.set_sans_serif_family(FONT_FAMILY);
        }
        let tree = usvg::Tree::from_str(&svg, &opt).map_err(|e| TagsError::Pdf {
            id,
            reason: e.to_string(),
        })?;
        // usvg works at 96 px per inch; a PDF point is 1/72 inch.
        let page = svg2pdf::PageOptions { dpi: 96.0 };
        svg2pdf::to_pdf(&tree, svg2pdf::ConversionOptions::default(), page).map_err(|e| {
            TagsError::Pdf {
                id,
                reason: e.to_string(),
            }
        })
    }

    /// Write `tag36h11-<id>.svg` and `.pdf` for every id into `dir` (created if needed),
    /// each file atomically.
    pub fn write(&self, ids: &[u32], dir: &Path) -> Result<Vec<SheetFiles>> {
        std::fs::create_dir_all(dir).map_err(|cause| TagsError::Write {
            path: dir.to_path_buf(),
            cause,
        })?;
        let mut files = Vec::with_capacity(ids.len());
        for &id in ids {
            let svg_path = dir.join(format!("tag36h11-{id}.svg"));
            let pdf_path = dir.join(format!("tag36h11-{id}.pdf"));
            write_bytes_atomic(&svg_path, self.svg(id)?.as_bytes())
                .map_err(TagsError::write(&svg_path))?;
            write_bytes_atomic(&pdf_path, &self.pdf(id)?).map_err(TagsError::write(&pdf_path))?;
            files.push(SheetFiles {
                id,
                svg: svg_path,
                pdf: pdf_path,
            });
        }
        Ok(files)
    }
}

/// Page geometry of one sheet \[mm\], page y down: what the SVG's parts share.
struct SheetGeometry {
    /// Edge of the black square.
    s: f64,
    /// Edge of one tag cell.
    cell: f64,
    /// Page width (the footer sits below `w`).
    w: f64,
    /// Offset of the black square's top-left corner from the page corner.
    off: f64,
    /// Page width and height.
    pw: f64,
    ph: f64,
}

impl SheetGeometry {
    /// Marker frame \[m\] -> page [mm, y down].
    fn page(&self, p: &Vector2<f64>) -> (f64, f64) {
        (self.off + p.x * 1000.0, self.off + self.s - p.y * 1000.0)
    }

    /// Top-left corner of the white quiet ring \[mm\] (x and y alike).
    fn q0(&self) -> f64 {
        self.off - self.cell
    }

    /// XML declaration, the `<svg>` element, title and white page.
    fn write_header(&self, o: &mut String, id: u32) {
        let (pw, ph, s) = (self.pw, self.ph, self.s);
        let _ = writeln!(
            o,
            r#"<?xml version="1.0" encoding="UTF-8"?>
<svg xmlns="http://www.w3.org/2000/svg" width="{pw:.4}mm" height="{ph:.4}mm" viewBox="0 0 {pw:.4} {ph:.4}" font-family="{FONT_FAMILY}">
<title>tag36h11 id {id}, {s:.1} mm</title>
<rect x="0" y="0" width="{pw:.4}" height="{ph:.4}" fill="white"/>"#
        );
    }

    /// The tag: white quiet ring then black cells, merged into runs per row.
    fn write_tag(&self, o: &mut String, cells: &[[bool; TOTAL_CELLS]; TOTAL_CELLS]) {
        let (q0, cell) = (self.q0(), self.cell);
        let _ = writeln!(
            o,
            r#"<g id="tag" fill="black" shape-rendering="crispEdges">"#
        );
        for (r, row) in cells.iter().enumerate() {
            let mut c = 0;
            while c < TOTAL_CELLS {
                if row[c] {
                    let start = c;
                    while c < TOTAL_CELLS && row[c] {
                        c += 1;
                    }
                    let _ = writeln!(
                        o,
                        r#"<rect x="{:.4}" y="{:.4}" width="{:.4}" height="{:.4}"/>"#,
                        q0 + start as f64 * cell,
                        q0 + r as f64 * cell,
                        (c - start) as f64 * cell,
                        cell
                    );
                } else {
                    c += 1;
                }
            }
        }
        let _ = writeln!(o, "</g>");
    }

    /// Survey points: ticks and labels outside the quiet border, pointing at the point.
    fn write_survey_points(&self, o: &mut String, points: &[SurveyPoint]) {
        let _ = writeln!(
            o,
            r#"<g id="survey-points" stroke="red" stroke-width="0.3" fill="red" font-size="3">"#
        );
        for sp in points {
            self.write_survey_point(o, sp);
        }
        let _ = writeln!(o, "</g>");
    }

    /// One survey point: its ticks (on an edge) or ring (inside), and its label.
    fn write_survey_point(&self, o: &mut String, sp: &SurveyPoint) {
        let out = self.q0() - 1.0; // just outside the quiet ring (left / top side)
        let bottom = self.off + self.s + self.cell + 1.0;
        let (x, y) = self.page(&sp.p_marker);
        let on_x_edge = sp.p_marker.y.abs() < 1e-12;
        let on_y_edge = sp.p_marker.x.abs() < 1e-12;
        if on_x_edge {
            let _ = writeln!(
                o,
                r#"<line x1="{x:.4}" y1="{bottom:.4}" x2="{x:.4}" y2="{:.4}"/>"#,
                bottom + 5.0
            );
        }
        if on_y_edge {
            let _ = writeln!(
                o,
                r#"<line x1="{out:.4}" y1="{y:.4}" x2="{:.4}" y2="{y:.4}"/>"#,
                out - 5.0
            );
        }
        let (lx, ly) = if on_x_edge && on_y_edge {
            (out - 7.0, bottom + 8.0)
        } else if on_x_edge {
            (x + 0.8, bottom + 5.0)
        } else if on_y_edge {
            (out - 7.0, y - 0.8)
        } else {
            // interior point: a small ring (inside the tag: not recommended)
            let _ = writeln!(o, r#"<circle cx="{x:.4}" cy="{y:.4}" r="1" fill="none"/>"#);
            (x + 1.2, y - 1.2)
        };
        let _ = writeln!(
            o,
            r#"<text x="{lx:.4}" y="{ly:.4}" stroke="none">{} ({:.1}, {:.1}) mm</text>"#,
            sp.label,
            sp.p_marker.x * 1000.0,
            sp.p_marker.y * 1000.0
        );
    }

    /// Marker axes from the origin corner, offset outside the quiet border.
    fn write_axes(&self, o: &mut String) {
        let (ox, oy) = self.page(&Vector2::zeros());
        let ax = (self.s * 0.3).min(60.0);
        let (bx, by) = (ox - self.cell - 9.0, oy + self.cell + 9.0);
        let _ = writeln!(
            o,
            r#"<g id="axes" stroke-width="0.5" font-size="4">
<line x1="{bx:.4}" y1="{by:.4}" x2="{:.4}" y2="{by:.4}" stroke="red"/><path d="M {:.4} {:.4} l 3 -1.2 l 0 2.4 z" transform="rotate(180 {:.4} {by:.4})" fill="red"/>
<text x="{:.4}" y="{:.4}" fill="red">x</text>
<line x1="{bx:.4}" y1="{by:.4}" x2="{bx:.4}" y2="{:.4}" stroke="green"/><path d="M {bx:.4} {:.4} l -1.2 3 l 2.4 0 z" fill="green"/>
<text x="{:.4}" y="{:.4}" fill="green">y</text>
<text x="{:.4}" y="{:.4}" font-size="3">origin: bottom-left corner of the black square; z out of the sheet</text>
</g>"#,
            bx + ax,
            bx + ax,
            by - 0.0,
            bx + ax,
            bx + ax + 1.5,
            by + 1.5,
            by - ax,
            by - ax,
            bx - 1.5,
            by - ax - 1.5,
            bx,
            by + 5.0,
        );
    }

    /// Footer: id, size, scale bar of `sb` \[mm\]; closes the document.
    fn write_footer(&self, o: &mut String, id: u32, sb: f64) {
        let (off, s) = (self.off, self.s);
        let fy = self.w + 6.0;
        let _ = writeln!(
            o,
            r#"<g id="footer" font-size="6">
<text x="{off:.4}" y="{fy:.4}">tag36h11 id {id}</text>
<text x="{:.4}" y="{:.4}" font-size="3.5">black square {s:.1} mm; print at 100 % and check the scale bar</text>
<g id="scale-bar" stroke="black" stroke-width="0.3">
<rect x="{off:.4}" y="{:.4}" width="{sb:.4}" height="2" fill="black"/>"#,
            off,
            fy + 5.0,
            fy + 9.0
        );
        let ticks = (sb / 10.0).floor() as usize;
        for k in 0..=ticks {
            let x = off + k as f64 * 10.0;
            let _ = writeln!(
                o,
                r#"<line x1="{x:.4}" y1="{:.4}" x2="{x:.4}" y2="{:.4}"/>"#,
                fy + 11.0,
                fy + 13.0
            );
        }
        let _ = writeln!(
            o,
            r#"<text x="{:.4}" y="{:.4}" font-size="3.5" stroke="none">{sb:.0} mm</text>
</g>
</g>
</svg>"#,
            off + sb + 2.0,
            fy + 11.0
        );
    }
}
