//! Every figure is non-empty and carries its title and axis labels both in the SVG
//! text and in the text read back from its PDF (svg2pdf drops text without fonts).

mod common;

use footmark_reports::pdf::Renderer;
use footmark_reports::report::render_all;
use footmark_reports::Figure;

/// Text without whitespace, typographic ligatures (which the PDF font may use) spelled out.
fn squash(s: &str) -> String {
    s.replace('\u{fb01}', "fi")
        .replace('\u{fb02}', "fl")
        .chars()
        .filter(|c| !c.is_whitespace())
        .collect()
}

fn pdf_text(pdf: &[u8]) -> String {
    common::pdf_text("figure", pdf)
}

fn svg_text(svg: &str) -> String {
    // The text content of every <text> element, concatenated.
    let mut out = String::new();
    for part in svg.split("<text").skip(1) {
        if let Some(start) = part.find('>') {
            if let Some(end) = part[start..].find("</text>") {
                out.push_str(&part[start + 1..start + end]);
                out.push('\n');
            }
        }
    }
    out
}

fn figures() -> Vec<Figure> {
    let r = render_all(&common::input()).expect("render");
    assert!(r.missing.is_empty(), "missing parts: {:?}", r.missing);
    r.figures
}

#[test]
fn all_nine_figures_render() {
    let names: Vec<String> = figures().into_iter().map(|f| f.name).collect();
    assert_eq!(
        names,
        [
            "fig3_classification",
            "fig4_hallway_trajectories",
            "fig5a_mocap_trajectory",
            "fig5b_foot_speed",
            "fig5c_fbeta_vs_gamma",
            "fig5d_precision_recall",
            "fig6_confusion_matrix",
            "survey_map",
            "vicon_armse_per_trial"
        ]
    );
}

#[test]
fn svg_has_title_axis_labels_and_drawing() {
    for f in figures() {
        let text = svg_text(&f.svg);
        assert!(
            text.contains(&f.title),
            "{}: title {:?} not in SVG text",
            f.name,
            f.title
        );
        assert_eq!(f.axis_labels.len(), 2, "{}", f.name);
        for l in &f.axis_labels {
            assert!(
                text.contains(l.as_str()),
                "{}: axis label {l:?} not in SVG text",
                f.name
            );
        }
        // Non-empty: data drawn as polylines, circles or rectangles beyond the frame.
        let marks = f.svg.matches("<polyline").count()
            + f.svg.matches("<circle").count()
            + f.svg.matches("<rect").count()
            + f.svg.matches("<polygon").count();
        assert!(marks >= 3, "{}: only {marks} drawn elements", f.name);
    }
}

#[test]
fn pdf_text_has_title_and_axis_labels() {
    let r = Renderer::new().expect("fonts");
    for f in figures() {
        let pdf = r.svg_to_pdf(&f.name, &f.svg).expect("pdf");
        assert!(pdf.starts_with(b"%PDF-"), "{}", f.name);
        let text = squash(&pdf_text(&pdf));
        for needle in std::iter::once(&f.title).chain(&f.axis_labels) {
            assert!(
                text.contains(&squash(needle)),
                "{}: {needle:?} not in PDF text {text:?}",
                f.name
            );
        }
    }
}

#[test]
fn png_is_a_png_of_the_expected_size() {
    let r = Renderer::new().expect("fonts");
    let f = &figures()[2];
    let png = r.svg_to_png(&f.name, &f.svg, 2.0).expect("png");
    assert_eq!(&png[..8], b"\x89PNG\r\n\x1a\n");
    // IHDR width and height (big endian) = 2 x the SVG size.
    let w = u32::from_be_bytes([png[16], png[17], png[18], png[19]]);
    let h = u32::from_be_bytes([png[20], png[21], png[22], png[23]]);
    assert_eq!((w, h), (2 * 640, 2 * 440));
}

#[test]
fn missing_fonts_is_an_error_not_silent_text_loss() {
    let dir = tempfile::tempdir().unwrap();
    let e = Renderer::with_font_dir(dir.path())
        .err()
        .expect("must fail");
    assert_eq!(
        e.to_string(),
        format!(
            "no fonts found in {}: install fonts-dejavu-core",
            dir.path().display()
        )
    );
}

#[test]
fn invalid_inputs_name_the_field() {
    let mut s = common::input().speed.unwrap();
    s.speed_mps.pop();
    assert_eq!(
        s.render().unwrap_err().to_string(),
        "fig5b_foot_speed: t has 400 samples but speed_mps has 399"
    );
    let mut c = common::input().confusion.unwrap();
    c.counts[1].push(3);
    assert_eq!(
        c.render().unwrap_err().to_string(),
        "fig6_confusion_matrix: counts row 1 has 4 columns but there are 3 classes"
    );
    let mut k = common::input().classification.unwrap();
    k.filtered[5] = 9;
    assert_eq!(
        k.render().unwrap_err().to_string(),
        "fig3_classification: filtered[5] = 9 but there are 2 classes"
    );
    let mut sv = common::survey();
    sv.markers[2].cov_xy[(0, 1)] = 1.0;
    assert_eq!(
        sv.render().unwrap_err().to_string(),
        "survey_map: marker 2: cov_xy is not a symmetric positive semi-definite matrix"
    );
}

#[test]
fn armse_figure_orders_trials_by_pyshoe_and_draws_every_point() {
    use footmark_reports::armse::ArmseFigure;
    let sets = common::vicon_sets();
    let f = ArmseFigure { sets: sets.clone() }.render().unwrap();
    assert_eq!(f.axis_labels[0], "trial (sorted by pyshoe ARMSE)");
    assert_eq!(f.axis_labels[1], "2D ARMSE [m] (log scale)");
    // Filled circles: 5 trials of the first run + its legend key; triangles (polygons):
    // 4 trials of the second run + key. Crosses are two lines each: 5 trials + key.
    assert_eq!(f.svg.matches("<circle").count(), 5 + 1);
    assert_eq!(f.svg.matches("<polygon").count(), 4 + 1);
    assert!(f.caption.contains("stored zv_shoe_opt, shoe, γ fscore"));
    let e = ArmseFigure { sets: vec![] }.render().unwrap_err();
    assert_eq!(e.to_string(), "vicon_armse_per_trial: sets is empty");
}

#[test]
fn curves_csv_round_trips_through_the_tune_writer() {
    use footmark_ins::tune::{write_curve_csv, OperatingPoint};
    use footmark_reports::fscore::sweep_of_points;
    use footmark_reports::Motion;
    let d = tempfile::tempdir().unwrap();
    let p = d.path().join("curves-run.csv");
    let pts: Vec<OperatingPoint> = (1..=30)
        .map(|k| {
            let g = 1e3 * 1.3f64.powi(k);
            let (precision, recall) = (1.0 / (1.0 + g * 1e-6), 1.0 - 1.0 / (1.0 + g * 1e-4));
            OperatingPoint {
                gamma: g,
                precision,
                recall,
                f_beta: 1.4 * precision * recall / (0.4 * precision + recall),
                counts: Default::default(),
            }
        })
        .collect();
    write_curve_csv(&p, &pts).unwrap();
    let read = footmark_io::read_curves_csv(&p).unwrap();
    let rows = read
        .iter()
        .map(|c| [c.gamma, c.precision, c.recall, c.f_beta]);
    let s = sweep_of_points("curves-run.csv", "pooled", Motion::Running, 0.4, rows).unwrap();
    assert_eq!(s.gamma, pts.iter().map(|p| p.gamma).collect::<Vec<_>>());
    assert_eq!(s.f_beta, pts.iter().map(|p| p.f_beta).collect::<Vec<_>>());
    assert_eq!(s.recall, pts.iter().map(|p| p.recall).collect::<Vec<_>>());
    let best = (0..pts.len())
        .max_by(|&a, &b| pts[a].f_beta.total_cmp(&pts[b].f_beta))
        .unwrap();
    assert_eq!(s.best_gamma(), Some(pts[best].gamma));
    assert_eq!(s.label(), "pooled, run");
}

#[test]
fn survey_ellipses_are_exaggerated_by_the_smallest_power_of_ten_that_shows_them() {
    let s = common::survey();
    // Largest 1-sigma semi-axis: sqrt(6e-4) = 0.0245 m; 3 % of a 50 m span is 1.5 m, so
    // x10 is too little (0.245 m) and x100 (2.45 m) is the smallest power that shows it.
    assert_eq!(s.ellipse_scale(50.0), 100.0);
    assert_eq!(s.ellipse_scale(0.5), 1.0);
    let f = s.render().unwrap();
    assert!(
        f.svg.contains("1σ ellipse (×100)"),
        "legend names the exaggeration"
    );
    assert!(f.caption.contains("exaggerated 100 times"));
}
