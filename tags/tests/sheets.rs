//! Marker sheets: true size in SVG and PDF, the id readable in the PDF text, and the
//! drawn tag detected with the right id and size after rasterising the SVG.

use footmark_tags::{DetectorConfig, GrayImage, SheetSpec, TagDetector};
use std::sync::Arc;

#[test]
fn svg_has_true_size_and_detects_as_its_id() {
    let spec = SheetSpec::default();
    let svg = spec.svg(3).unwrap();
    let (w, h) = spec.page_mm();
    assert!(svg.contains(&format!(r#"width="{w:.4}mm" height="{h:.4}mm""#)));
    assert!(svg.contains("tag36h11 id 3"));
    // rasterise at 2 px/mm and detect
    let mut opt = resvg::usvg::Options::default();
    Arc::make_mut(&mut opt.fontdb).load_fonts_dir(footmark_tags::sheet::FONT_DIR);
    let tree = resvg::usvg::Tree::from_str(&svg, &opt).unwrap();
    let scale = 2.0 * 25.4 / 96.0; // usvg px (1/96 in) -> 2 px per mm
    let sz = tree.size();
    let (pw, ph) = (
        (sz.width() * scale).ceil() as u32,
        (sz.height() * scale).ceil() as u32,
    );
    let mut pix = resvg::tiny_skia::Pixmap::new(pw, ph).unwrap();
    pix.fill(resvg::tiny_skia::Color::WHITE);
    resvg::render(
        &tree,
        resvg::tiny_skia::Transform::from_scale(scale, scale),
        &mut pix.as_mut(),
    );
    let data: Vec<u8> = pix.data().chunks_exact(4).map(|p| p[1]).collect(); // green channel
    let img = GrayImage {
        width: pw as usize,
        height: ph as usize,
        data,
    };
    let mut det = TagDetector::new(DetectorConfig::default()).unwrap();
    let found = det.detect(&img).unwrap();
    assert_eq!(found.len(), 1);
    assert_eq!(found[0].id, 3);
    let c = &found[0].corners;
    for i in 0..4 {
        let edge_mm = (c[(i + 1) % 4] - c[i]).norm() / 2.0;
        assert!((edge_mm - 280.0).abs() < 1.0, "edge {i}: {edge_mm} mm");
    }
}

#[test]
fn pdf_page_is_true_size_and_holds_the_id_text() {
    let spec = SheetSpec::with_size(0.16);
    let pdf = spec.pdf(42).unwrap();
    let doc = lopdf::Document::load_mem(&pdf).unwrap();
    let pages = doc.get_pages();
    assert_eq!(pages.len(), 1);
    let (&num, &page_id) = pages.iter().next().unwrap();
    let page = doc.get_dictionary(page_id).unwrap();
    let mb = page.get(b"MediaBox").unwrap().as_array().unwrap();
    let f = |o: &lopdf::Object| {
        o.as_float()
            .or_else(|_| o.as_i64().map(|v| v as f32))
            .unwrap() as f64
    };
    let (w, h) = spec.page_mm();
    let pt = 72.0 / 25.4;
    assert!(
        (f(&mb[2]) - f(&mb[0]) - w * pt).abs() < 0.5,
        "{mb:?} vs {w} mm"
    );
    assert!(
        (f(&mb[3]) - f(&mb[1]) - h * pt).abs() < 0.5,
        "{mb:?} vs {h} mm"
    );
    let _ = num;
    let text = pdf_text(&doc, page_id);
    assert!(text.contains("tag36h11 id 42"), "PDF text: {text:?}");
    assert!(text.contains("100 mm"), "PDF text: {text:?}");
}

#[test]
fn sheets_are_written_for_each_id_and_bad_sizes_fail() {
    let dir = tempfile::tempdir().unwrap();
    let files = SheetSpec::default().write(&[0, 5], dir.path()).unwrap();
    assert_eq!(files.len(), 2);
    for f in &files {
        assert!(std::fs::metadata(&f.svg).unwrap().len() > 1000);
        assert!(std::fs::read(&f.pdf).unwrap().starts_with(b"%PDF"));
    }
    let e = SheetSpec::with_size(-1.0).svg(0).unwrap_err();
    assert_eq!(
        e.to_string(),
        "bad parameter size_m = -1: must be between 0.01 and 2 m"
    );
    let e = SheetSpec::default().svg(9999).unwrap_err();
    assert_eq!(
        e.to_string(),
        "tag id 9999 is not in tag36h11 (valid ids: 0-586)"
    );
}

/// All `<lo> <hi> <dst>` (bfrange) and `<code> <dst>` (bfchar) entries of a ToUnicode CMap.
fn parse_cmap(text: &str) -> std::collections::BTreeMap<u32, char> {
    let mut map = std::collections::BTreeMap::new();
    let hex = |t: &str| -> Vec<u32> {
        t.split(|c| c == '<' || c == '>' || char::is_whitespace(c))
            .filter(|t| !t.is_empty())
            .map(|t| u32::from_str_radix(t, 16).unwrap())
            .collect()
    };
    for (begin, end, n) in [
        ("beginbfrange", "endbfrange", 3),
        ("beginbfchar", "endbfchar", 2),
    ] {
        let mut rest = text;
        while let Some(a) = rest.find(begin) {
            let b = rest[a..].find(end).unwrap() + a;
            for r in hex(&rest[a + begin.len()..b]).chunks(n) {
                if n == 3 {
                    for code in r[0]..=r[1] {
                        map.insert(code, char::from_u32(r[2] + code - r[0]).unwrap());
                    }
                } else {
                    map.insert(r[0], char::from_u32(r[1]).unwrap());
                }
            }
            rest = &rest[b..];
        }
    }
    map
}

/// The page's text, decoded independently of the writer: two-byte glyph codes of the
/// literal strings in the content stream, mapped through the current font's ToUnicode CMap.
fn pdf_text(doc: &lopdf::Document, page_id: lopdf::ObjectId) -> String {
    let mut fonts = std::collections::BTreeMap::new();
    for (name, font) in doc.get_page_fonts(page_id).unwrap() {
        let r = font.get(b"ToUnicode").unwrap().as_reference().unwrap();
        let stream = doc.get_object(r).unwrap().as_stream().unwrap();
        let bytes = stream
            .decompressed_content()
            .unwrap_or_else(|_| stream.content.clone());
        fonts.insert(name, parse_cmap(&String::from_utf8_lossy(&bytes)));
    }
    assert!(!fonts.is_empty(), "no fonts: text was dropped");
    let content = doc.get_page_content(page_id).unwrap();
    let mut out = String::new();
    let mut font: Vec<u8> = Vec::new();
    let mut i = 0;
    while i < content.len() {
        match content[i] {
            b'/' => {
                let j = i
                    + 1
                    + content[i + 1..]
                        .iter()
                        .position(|c| c.is_ascii_whitespace())
                        .unwrap();
                let name = content[i + 1..j].to_vec();
                let line_end = content[j..].iter().position(|&c| c == b'\n').unwrap() + j;
                if content[j..line_end].ends_with(b"Tf") {
                    font = name;
                }
                i = j;
                continue;
            }
            b'(' => {
                let mut bytes = Vec::new();
                i += 1;
                while content[i] != b')' {
                    if content[i] == b'\\' {
                        i += 1;
                        if content[i].is_ascii_digit() {
                            let mut v = 0u32;
                            let mut n = 0;
                            while n < 3 && content[i].is_ascii_digit() {
                                v = v * 8 + u32::from(content[i] - b'0');
                                i += 1;
                                n += 1;
                            }
                            bytes.push(v as u8);
                            continue;
                        }
                        bytes.push(match content[i] {
                            b'n' => b'\n',
                            b'r' => b'\r',
                            b't' => b'\t',
                            b'b' => 0x08,
                            b'f' => 0x0c,
                            c => c,
                        });
                    } else {
                        bytes.push(content[i]);
                    }
                    i += 1;
                }
                let map = &fonts[&font];
                for pair in bytes.chunks(2) {
                    let code = u32::from(pair[0]) << 8 | u32::from(*pair.get(1).unwrap_or(&0));
                    out.push(*map.get(&code).unwrap_or(&'?'));
                }
            }
            _ => {}
        }
        i += 1;
    }
    out
}
