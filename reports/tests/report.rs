//! The assembled report: files, page count, captions and header in the PDF text,
//! index.html showing every SVG, and byte-identical output for the same input.

mod common;

use footmark_reports::input_file::read_input;
use footmark_reports::report::write_report;

/// Text without whitespace, typographic ligatures (which the PDF font may use) spelled out.
fn squash(s: &str) -> String {
    s.replace('\u{fb01}', "fi")
        .replace('\u{fb02}', "fl")
        .chars()
        .filter(|c| !c.is_whitespace())
        .collect()
}

#[test]
fn report_directory_is_complete_and_deterministic() {
    let input = common::input();
    let a = tempfile::tempdir().unwrap();
    let b = tempfile::tempdir().unwrap();
    let out = write_report(&input, a.path(), 1.0).unwrap();
    assert!(out.missing.is_empty(), "{:?}", out.missing);
    assert_eq!(out.figures.len(), 9);
    // Tables I, II, the survey summary, the real-data findings of the two vicon-eval runs
    // (reports::real_findings) and the two runs' per-trial tables
    assert_eq!(out.tables.len(), 6);
    assert_eq!(out.pages, 1 + 9 + 6);
    for f in &out.figures {
        for p in [&f.svg, &f.pdf, &f.png] {
            assert!(std::fs::metadata(p).unwrap().len() > 500, "{}", p.display());
        }
    }
    for t in &out.tables {
        for p in [&t.markdown, &t.csv, &t.latex] {
            assert!(std::fs::metadata(p).unwrap().len() > 50, "{}", p.display());
        }
    }

    // The PDF has one page per part; its text holds the header and every caption start.
    let pdf = std::fs::read(&out.pdf).unwrap();
    let text = squash(&common::pdf_text("report", &pdf));
    for needle in [
        "footmarksyntheticreport",
        "footmarkversion0.1.0",
        "simulation:7",
        "synthetictestinput",
    ] {
        assert!(text.contains(needle), "{needle} not in report text");
    }
    for (i, f) in out.figures.iter().enumerate() {
        let head: String = format!("Figure {}. {}", i + 1, f.figure.caption)
            .chars()
            .take(40)
            .collect();
        assert!(
            text.contains(&squash(&head)),
            "caption {head:?} not in report text"
        );
        assert!(
            text.contains(&squash(&f.figure.title)),
            "title {:?} not in report",
            f.figure.title
        );
    }
    let doc_pages = count_pages(&pdf);
    assert_eq!(doc_pages, 16);

    // index.html shows every SVG and links every table.
    let html = std::fs::read_to_string(&out.index_html).unwrap();
    for f in &out.figures {
        assert!(html.contains(&format!("<img src=\"figures/{}.svg\"", f.figure.name)));
    }
    for t in &out.tables {
        assert!(html.contains(&format!("tables/{}.csv", t.name)));
    }

    // Same input -> byte-identical files.
    write_report(&input, b.path(), 1.0).unwrap();
    for rel in [
        "report.pdf",
        "index.html",
        "figures/survey_map.svg",
        "figures/survey_map.png",
        "tables/table2_furthest_point_error.csv",
    ] {
        let same = std::fs::read(a.path().join(rel)).unwrap()
            == std::fs::read(b.path().join(rel)).unwrap();
        assert!(same, "{rel} differs between two runs");
    }
}

/// The /Count of the page tree (written by pdf-writer as `/Count N`).
fn count_pages(pdf: &[u8]) -> usize {
    let s = String::from_utf8_lossy(pdf);
    let i = s.find("/Count ").expect("page tree count");
    s[i + 7..]
        .chars()
        .take_while(|c| c.is_ascii_digit())
        .collect::<String>()
        .parse()
        .unwrap()
}

#[test]
fn absent_parts_are_listed_and_input_json_errors_name_the_file() {
    let mut input = common::input();
    input.confusion = None;
    input.table2.clear();
    let d = tempfile::tempdir().unwrap();
    let out = write_report(&input, d.path(), 1.0).unwrap();
    assert_eq!(
        out.missing,
        ["Fig. 6 (confusion matrix)", "Table II (benchmark)"]
    );
    let text = squash(&common::pdf_text(
        "report",
        &std::fs::read(&out.pdf).unwrap(),
    ));
    assert!(text.contains("Notintheseresults"));

    let bad = d.path().join("report-input.json");
    std::fs::write(&bad, "{\"sweeps\": 3}").unwrap();
    // as the command line prints it: the file, then the parser's error (the source)
    let err = read_input(&bad).unwrap_err();
    let e = format!("{err}: {}", std::error::Error::source(&err).unwrap());
    assert!(
        e.starts_with(&format!(
            "{}: invalid type: integer `3`, expected a sequence",
            bad.display()
        )),
        "{e}"
    );
}
