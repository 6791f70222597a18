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

/// An SVG placed on a PDF page: top-left corner and size [pt], measured from the top
/// left of the page.
#[derive(Debug, Clone)]
pub struct Placed {
    /// Name used in error messages.
    pub name: String,
    /// The SVG document.
    pub svg: String,
    /// Left edge [pt].
    pub x_pt: f64,
    /// Top edge [pt] from the top of the page.
    pub y_pt: f64,
    /// Width [pt].
    pub width_pt: f64,
    /// Height [pt].
    pub height_pt: f64,
}

/// One PDF page [pt].
#[derive(Debug, Clone)]
pub struct Page {
    /// Page width [pt].
    pub width_pt: f64,
    /// Page height [pt].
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
        let (w, h) = (f64::from(tree.size().width()), f64::from(tree.size().height()));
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

    /// A multi-page PDF: each placed SVG becomes a form XObject drawn at its place.
    /// Deterministic (no dates, no random ids).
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
            let mut names = Vec::new();
            let mut content = Content::new();
            for (i, item) in page.items.iter().enumerate() {
                let tree = self.parse(&item.name, &item.svg)?;
                let (chunk, id) =
                    svg2pdf::to_chunk(&tree, svg2pdf::ConversionOptions::default()).map_err(|e| {
                        ReportError::Pdf {
                            name: item.name.clone(),
                            message: e.to_string(),
                        }
                    })?;
                let mut map = HashMap::new();
                let chunk = chunk.renumber(|old| *map.entry(old).or_insert_with(|| alloc.bump()));
                let id = *map.get(&id).ok_or_else(|| ReportError::Pdf {
                    name: item.name.clone(),
                    message: "svg2pdf returned an XObject outside its chunk".into(),
                })?;
                let xname = format!("S{i}");
                content.save_state();
                content.transform([
                    item.width_pt as f32,
                    0.0,
                    0.0,
                    item.height_pt as f32,
                    item.x_pt as f32,
                    (page.height_pt - item.y_pt - item.height_pt) as f32,
                ]);
                content.x_object(Name(xname.as_bytes()));
                content.restore_state();
                names.push((xname, id));
                chunks.push(chunk);
            }
            let mut p = pdf.page(page_ids[k]);
            p.media_box(Rect::new(0.0, 0.0, page.width_pt as f32, page.height_pt as f32));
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
        Ok(pdf.finish())
    }
}
