//! SVG to PDF (svg2pdf) and PNG (resvg), with the DejaVu fonts mapped so that text is
//! kept: without a mapped font svg2pdf silently drops every `<text>`. Also assembles a
//! multi-page PDF from placed SVGs (pdf-writer), page units in pt (1/72 in).

use crate::error::ReportError;
use pdf_writer::{Content, Finish, Name, Pdf, Rect, Ref, TextStr};
use std::collections::HashMap;
use std::path::{Path, PathBuf};
use svg2pdf::usvg;

/// Where fonts-dejavu-core installs its fonts.
pub const DEJAVU_DIR: &str = "/usr/share/fonts/truetype/dejavu";

/// Holds the SVG parsing options with the fonts loaded; reuse one for many figures.
pub struct Renderer {
    options: usvg::Options<'static>,
    font_dir: PathBuf,
}

/// An SVG placed on a PDF page: top-left corner and size \[pt\], measured from the top
/// left of the page.
#[derive(Debug, Clone)]
pub struct Placed {
    /// Name used in error messages.
    pub name: String,
    /// The SVG document.
    pub svg: String,
    /// Left edge \[pt\].
    pub x_pt: f64,
    /// Top edge \[pt\] from the top of the page.
    pub y_pt: f64,
    /// Width \[pt\].
    pub width_pt: f64,
    /// Height \[pt\].
    pub height_pt: f64,
}

/// One PDF page \[pt\].
#[derive(Debug, Clone)]
pub struct Page {
    /// Page width \[pt\].
    pub width_pt: f64,
    /// Page height \[pt\].
    pub height_pt: f64,
    /// What is drawn on it.
    pub items: Vec<Placed>,
}

/// Size [SVG user units] of an SVG document as usvg reads it.
pub fn svg_size(r: &Renderer, name: &str, svg: &str) -> Result<(f64, f64), ReportError> {
    let t = r.parse(name, svg)?;
    Ok((f64::from(t.size().width()), f64::from(t.size().height())))
}

impl Renderer {
    /// Loads the fonts of [`DEJAVU_DIR`] (or of `$FOOTMARK_FONT_DIR` when set) and maps
    /// the generic families (sans-serif, serif, monospace) to DejaVu.
    pub fn new() -> Result<Self, ReportError> {
        let dir = std::env::var_os("FOOTMARK_FONT_DIR")
            .map(PathBuf::from)
            .unwrap_or_else(|| PathBuf::from(DEJAVU_DIR));
        Self::with_font_dir(&dir)
    }

    /// Loads every font file under `dir`; fails with [`ReportError::NoFonts`] when none is
    /// found (so text can never vanish silently).
    pub fn with_font_dir(dir: &Path) -> Result<Self, ReportError> {
        let mut options = usvg::Options::default();
        let db = options.fontdb_mut();
        db.load_fonts_dir(dir);
        if db.is_empty() {
            return Err(ReportError::NoFonts {
                dir: dir.to_path_buf(),
            });
        }
        let family = |db: &usvg::fontdb::Database, want: &str| -> Option<String> {
            db.faces()
                .flat_map(|f| f.families.iter().map(|(n, _)| n.clone()))
                .find(|n| n == want)
        };
        let sans = family(db, "DejaVu Sans").or_else(|| {
            db.faces()
                .next()
                .and_then(|f| f.families.first().map(|(n, _)| n.clone()))
        });
        if let Some(sans) = sans {
            db.set_sans_serif_family(sans.clone());
            db.set_serif_family(family(db, "DejaVu Serif").unwrap_or_else(|| sans.clone()));
            db.set_monospace_family(family(db, "DejaVu Sans Mono").unwrap_or_else(|| sans.clone()));
            options.font_family = sans;
        }
        Ok(Renderer {
            options,
            font_dir: dir.to_path_buf(),
        })
    }

    /// The font directory in use.
    pub fn font_dir(&self) -> &Path {
        &self.font_dir
    }

    /// Parses an SVG document.
    pub fn parse(&self, name: &str, svg: &str) -> Result<usvg::Tree, ReportError> {
        usvg::Tree::from_str(svg, &self.options).map_err(|e| ReportError::Svg {
            name: name.to_string(),
            message: e.to_string(),
        })
    }

    /// One-page PDF of an SVG (page size = SVG size, 1 user unit = 1 pt).
    pub fn svg_to_pdf(&self, name: &str, svg: &str) -> Result<Vec<u8>, ReportError> {
        let tree = self.parse(name, svg)?;
        let (w, h) = (
            f64::from(tree.size().width()),
            f64::from(tree.size().height()),
        );
        self.document(
            name,
            &[Page {
                width_pt: w,
                height_pt: h,
                items: vec![Placed {
                    name: name.to_string(),
                    svg: svg.to_string(),
                    x_pt: 0.0,
                    y_pt: 0.0,
                    width_pt: w,
                    height_pt: h,
                }],
            }],
        )
    }

    /// PNG of an SVG at `scale` pixels per user unit.
    pub fn svg_to_png(&self, name: &str, svg: &str, scale: f32) -> Result<Vec<u8>, ReportError> {
        let png_err = |message: String| ReportError::Png {
            name: name.to_string(),
            message,
        };
        if !(scale.is_finite() && scale > 0.0) {
            return Err(png_err(format!("scale must be > 0, got {scale}")));
        }
        let tree = self.parse(name, svg)?;
        let w = (tree.size().width() * scale).ceil() as u32;
        let h = (tree.size().height() * scale).ceil() as u32;
        let mut pixmap = resvg::tiny_skia::Pixmap::new(w.max(1), h.max(1))
            .ok_or_else(|| png_err(format!("cannot allocate a {w} x {h} image")))?;
        resvg::render(
            &tree,
            resvg::tiny_skia::Transform::from_scale(scale, scale),
            &mut pixmap.as_mut(),
        );
        pixmap.encode_png().map_err(|e| png_err(e.to_string()))
    }

    /// One SVG document of the whole page: every placed SVG nested as an `<svg>` element
    /// at its place (a single XObject per page, so the page shares one font subset).
    pub fn compose_page(&self, page: &Page) -> Result<String, ReportError> {
        let mut out = format!(
            "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{w}\" height=\"{h}\" viewBox=\"0 0 {w} {h}\">\n\
             <rect width=\"{w}\" height=\"{h}\" fill=\"white\"/>\n",
            w = page.width_pt,
            h = page.height_pt
        );
        for item in &page.items {
            let tree = self.parse(&item.name, &item.svg)?;
            let (w, h) = (tree.size().width(), tree.size().height());
            let bad = || ReportError::Svg {
                name: item.name.clone(),
                message: "no <svg> root element".into(),
            };
            let start = item.svg.find("<svg").ok_or_else(bad)?;
            let open_end = start + item.svg[start..].find('>').ok_or_else(bad)?;
            let close = item.svg.rfind("</svg>").ok_or_else(bad)?;
            if close < open_end {
                return Err(bad());
            }
            out.push_str(&format!(
                "<svg x=\"{:.3}\" y=\"{:.3}\" width=\"{:.3}\" height=\"{:.3}\" viewBox=\"0 0 {w} {h}\" preserveAspectRatio=\"none\">",
                item.x_pt, item.y_pt, item.width_pt, item.height_pt
            ));
            out.push_str(&item.svg[open_end + 1..close]);
            out.push_str("</svg>\n");
        }
        out.push_str("</svg>\n");
        Ok(out)
    }

    /// A multi-page PDF: each page is composed into one SVG ([`Self::compose_page`]) and
    /// converted into one form XObject filling the page. Deterministic (no dates, no
    /// random ids).
    pub fn document(&self, title: &str, pages: &[Page]) -> Result<Vec<u8>, ReportError> {
        let mut alloc = Ref::new(1);
        let catalog_id = alloc.bump();
        let tree_id = alloc.bump();
        let info_id = alloc.bump();
        let page_ids: Vec<Ref> = pages.iter().map(|_| alloc.bump()).collect();
        let content_ids: Vec<Ref> = pages.iter().map(|_| alloc.bump()).collect();
        let mut pdf = Pdf::new();
        pdf.catalog(catalog_id).pages(tree_id);
        pdf.pages(tree_id)
            .kids(page_ids.iter().copied())
            .count(page_ids.len() as i32);
        pdf.document_info(info_id)
            .title(TextStr(title))
            .producer(TextStr("footmark-reports (svg2pdf)"));
        let mut chunks = Vec::new();
        for (k, page) in pages.iter().enumerate() {
            let name = format!("{title}, page {}", k + 1);
            let svg = self.compose_page(page)?;
            let tree = self.parse(&name, &svg)?;
            let (chunk, id) = svg2pdf::to_chunk(&tree, svg2pdf::ConversionOptions::default())
                .map_err(|e| ReportError::Pdf {
                    name: name.clone(),
                    message: e.to_string(),
                })?;
            let mut map = HashMap::new();
            let chunk = chunk.renumber(|old| *map.entry(old).or_insert_with(|| alloc.bump()));
            let id = *map.get(&id).ok_or_else(|| ReportError::Pdf {
                name: name.clone(),
                message: "svg2pdf returned an XObject outside its chunk".into(),
            })?;
            let mut content = Content::new();
            content.save_state();
            content.transform([
                page.width_pt as f32,
                0.0,
                0.0,
                page.height_pt as f32,
                0.0,
                0.0,
            ]);
            content.x_object(Name(b"S0"));
            content.restore_state();
            chunks.push(chunk);
            let names = [("S0".to_string(), id)];
            let mut p = pdf.page(page_ids[k]);
            p.media_box(Rect::new(
                0.0,
                0.0,
                page.width_pt as f32,
                page.height_pt as f32,
            ));
            p.parent(tree_id);
            p.contents(content_ids[k]);
            let mut res = p.resources();
            let mut xo = res.x_objects();
            for (n, id) in &names {
                xo.pair(Name(n.as_bytes()), *id);
            }
            xo.finish();
            res.finish();
            p.finish();
            pdf.stream(content_ids[k], &content.finish());
        }
        for c in &chunks {
            pdf.extend(c);
        }
        Ok(canonical_resource_order(pdf.finish()))
    }
}

/// True for a resource-dictionary entry line such as `      /xo12 61 0 R`.
fn is_resource_entry(line: &[u8]) -> bool {
    let t = line.trim_ascii_start();
    if t.len() == line.len() || !t.starts_with(b"/") || !t.ends_with(b" 0 R") {
        return false;
    }
    let body = &t[1..t.len() - 4];
    let Some(sp) = body.iter().position(|&b| b == b' ') else {
        return false;
    };
    let (name, num) = (&body[..sp], &body[sp + 1..]);
    !name.is_empty()
        && name.iter().all(|b| b.is_ascii_alphanumeric())
        && !num.is_empty()
        && num.iter().all(|b| b.is_ascii_digit())
}

/// svg2pdf writes the entries of each resource dictionary in hash order, so two runs
/// give different (equivalent) bytes. Sorting every run of consecutive entry lines
/// outside streams makes the output byte-identical; line lengths are unchanged, so the
/// cross-reference offsets stay valid.
pub fn canonical_resource_order(pdf: Vec<u8>) -> Vec<u8> {
    let mut out = Vec::with_capacity(pdf.len());
    let mut pos = 0;
    while pos < pdf.len() {
        // The next stream body is copied verbatim.
        const START: &[u8] = b">>\nstream\n";
        let next_stream = find(&pdf[pos..], START).map(|i| pos + i + START.len());
        let text_end = next_stream.unwrap_or(pdf.len());
        sort_entry_runs(&pdf[pos..text_end], &mut out);
        match next_stream {
            Some(body) => {
                let end = find(&pdf[body..], b"\nendstream")
                    .map(|i| body + i)
                    .unwrap_or(pdf.len());
                out.extend_from_slice(&pdf[body..end]);
                pos = end;
            }
            None => pos = pdf.len(),
        }
    }
    out
}

fn find(hay: &[u8], needle: &[u8]) -> Option<usize> {
    hay.windows(needle.len()).position(|w| w == needle)
}

fn sort_entry_runs(text: &[u8], out: &mut Vec<u8>) {
    let lines: Vec<&[u8]> = text.split_inclusive(|&b| b == b'\n').collect();
    let mut i = 0;
    while i < lines.len() {
        let entry = |l: &[u8]| l.ends_with(b"\n") && is_resource_entry(&l[..l.len() - 1]);
        if entry(lines[i]) {
            let mut j = i;
            while j < lines.len() && entry(lines[j]) {
                j += 1;
            }
            let mut run: Vec<&[u8]> = lines[i..j].to_vec();
            run.sort();
            for l in run {
                out.extend_from_slice(l);
            }
            i = j;
        } else {
            out.extend_from_slice(lines[i]);
            i += 1;
        }
    }
}

/// One character of a PDF page as a reader places it: its page (1-based), text, start
/// and end x and baseline y \[pt, PDF user space, origin bottom left\] and font size \[pt\].
#[derive(Debug, Clone, PartialEq)]
pub struct PlacedChar {
    /// Page number, 1-based.
    pub page: u32,
    /// The character.
    pub text: String,
    /// Start of the glyph \[pt\].
    pub x0: f64,
    /// End of the glyph (start plus its advance) \[pt\].
    pub x1: f64,
    /// Baseline \[pt\].
    pub y: f64,
    /// Font size in user space \[pt\].
    pub size: f64,
}

/// A page's media box \[pt\]: (left, bottom, right, top).
pub type MediaBox = (f64, f64, f64, f64);

/// The media box of each page (by page number) and every placed character of a PDF.
pub type PdfText = (Vec<(u32, MediaBox)>, Vec<PlacedChar>);

#[cfg(feature = "pdf-text")]
struct Collect {
    page: u32,
    boxes: Vec<(u32, MediaBox)>,
    chars: Vec<PlacedChar>,
}

#[cfg(feature = "pdf-text")]
impl pdf_extract::OutputDev for Collect {
    fn begin_page(
        &mut self,
        page_num: u32,
        media_box: &pdf_extract::MediaBox,
        _art_box: Option<(f64, f64, f64, f64)>,
    ) -> Result<(), pdf_extract::OutputError> {
        self.page = page_num;
        let b = media_box;
        self.boxes.push((page_num, (b.llx, b.lly, b.urx, b.ury)));
        Ok(())
    }
    fn end_page(&mut self) -> Result<(), pdf_extract::OutputError> {
        Ok(())
    }
    fn output_character(
        &mut self,
        trm: &pdf_extract::Transform,
        width: f64,
        _spacing: f64,
        font_size: f64,
        char: &str,
    ) -> Result<(), pdf_extract::OutputError> {
        let scale = (trm.m11 * trm.m22 - trm.m12 * trm.m21).abs().sqrt();
        self.chars.push(PlacedChar {
            page: self.page,
            text: char.to_string(),
            x0: trm.m31,
            x1: trm.m31 + width * font_size * trm.m11,
            y: trm.m32,
            size: font_size * scale,
        });
        Ok(())
    }
    fn begin_word(&mut self) -> Result<(), pdf_extract::OutputError> {
        Ok(())
    }
    fn end_word(&mut self) -> Result<(), pdf_extract::OutputError> {
        Ok(())
    }
    fn end_line(&mut self) -> Result<(), pdf_extract::OutputError> {
        Ok(())
    }
}

/// Every character of a PDF with its position, and each page's media box: what a test
/// checks to show that no text runs off its page or over other text. `name` names the PDF
/// in errors. Feature `pdf-text` (pdf-extract; off in the release build, on for tests).
#[cfg(feature = "pdf-text")]
pub fn text_positions(name: &str, pdf: &[u8]) -> Result<PdfText, ReportError> {
    let fail = |e: String| ReportError::Pdf {
        name: name.to_string(),
        message: format!("reading text positions failed: {e}"),
    };
    let doc = pdf_extract::Document::load_mem(pdf).map_err(|e| fail(e.to_string()))?;
    let mut c = Collect {
        page: 0,
        boxes: Vec::new(),
        chars: Vec::new(),
    };
    pdf_extract::output_doc(&doc, &mut c).map_err(|e| fail(e.to_string()))?;
    Ok((c.boxes, c.chars))
}

/// The characters of `chars` that lie (partly) outside their page's media box, and the
/// pairs of characters on one baseline of one page whose glyphs overlap by more than
/// `tolerance_pt` (text drawn over text), as messages.
pub fn text_layout_faults(
    boxes: &[(u32, MediaBox)],
    chars: &[PlacedChar],
    tolerance_pt: f64,
) -> Vec<String> {
    let mut out = Vec::new();
    for c in chars.iter().filter(|c| !c.text.trim().is_empty()) {
        let Some((_, b)) = boxes.iter().find(|(p, _)| *p == c.page) else {
            out.push(format!(
                "page {}: '{}' on a page without a media box",
                c.page, c.text
            ));
            continue;
        };
        let (lo, hi) = (c.x0.min(c.x1), c.x0.max(c.x1));
        if lo < b.0 - 0.01 || hi > b.2 + 0.01 || c.y < b.1 || c.y + c.size * 0.75 > b.3 {
            out.push(format!(
                "page {}: '{}' at ({:.1}, {:.1}) is outside the page ({:.0} x {:.0} pt)",
                c.page,
                c.text,
                c.x0,
                c.y,
                b.2 - b.0,
                b.3 - b.1
            ));
        }
    }
    let mut lines: std::collections::BTreeMap<(u32, i64), Vec<&PlacedChar>> =
        std::collections::BTreeMap::new();
    for c in chars.iter().filter(|c| !c.text.trim().is_empty()) {
        lines
            .entry((c.page, (c.y * 10.0).round() as i64))
            .or_default()
            .push(c);
    }
    for ((page, _), mut cs) in lines {
        cs.sort_by(|a, b| a.x0.total_cmp(&b.x0));
        for w in cs.windows(2) {
            if w[1].x0 < w[0].x1 - tolerance_pt {
                out.push(format!(
                    "page {page}: '{}' at x = {:.1} overlaps '{}' ending at x = {:.1} (y = {:.1})",
                    w[1].text, w[1].x0, w[0].text, w[0].x1, w[0].y
                ));
            }
        }
    }
    out
}
