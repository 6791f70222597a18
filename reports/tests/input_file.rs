//! `report-input.json` names its format and format version; a file of an older version
//! (no `format`) still reads, another format or version is an error naming the file.

use footmark_reports::input_file::read_input;
use footmark_reports::input_file::ReportInputFile;
use footmark_reports::report::ReportInput;

fn input() -> ReportInput {
    ReportInput {
        title: "typed".into(),
        version: "0.1.0".into(),
        inputs: vec!["simulated".into()],
        seeds: [("demo".to_string(), 7)].into_iter().collect(),
        notes: vec!["a note".into()],
        ..ReportInput::default()
    }
}

#[test]
fn the_file_names_its_format_and_reads_back() {
    let d = tempfile::tempdir().unwrap();
    let p = d.path().join("report-input.json");
    let v = serde_json::to_value(ReportInputFile::new(&input())).unwrap();
    assert_eq!(v["format"], "footmark-report-input");
    assert_eq!(
        <footmark_reports::report::ReportInput as footmark_core::format::Format>::FORMAT,
        "footmark-report-input"
    );
    assert_eq!(
        v["format_version"],
        <footmark_reports::report::ReportInput as footmark_core::format::Format>::VERSION
    );
    // the software version keeps its field
    assert_eq!(v["version"], "0.1.0");
    std::fs::write(&p, serde_json::to_vec_pretty(&v).unwrap()).unwrap();
    assert_eq!(read_input(&p).unwrap(), input());

    // as an older footmark wrote it: no format, same content
    let mut old = v.clone();
    let o = old.as_object_mut().unwrap();
    o.remove("format");
    o.remove("format_version");
    std::fs::write(&p, serde_json::to_vec_pretty(&old).unwrap()).unwrap();
    assert_eq!(read_input(&p).unwrap(), input());
}

#[test]
fn another_format_or_version_is_an_error_naming_the_file_and_the_field() {
    let d = tempfile::tempdir().unwrap();
    let p = d.path().join("report-input.json");
    let mut v = serde_json::to_value(ReportInputFile::new(&input())).unwrap();
    v["format"] = "footmark-tune".into();
    std::fs::write(&p, v.to_string()).unwrap();
    assert_eq!(
        read_input(&p).unwrap_err().to_string(),
        format!(
            "{}: `format`: \"footmark-tune\" is not a report input (expected \"footmark-report-input\")",
            p.display()
        )
    );
    v["format"] =
        <footmark_reports::report::ReportInput as footmark_core::format::Format>::FORMAT.into();
    // version 1 (before `campaigns`) is still read
    v["format_version"] = 1.into();
    std::fs::write(&p, v.to_string()).unwrap();
    assert!(read_input(&p).unwrap().campaigns.is_empty());
    v["format_version"] = 3.into();
    std::fs::write(&p, v.to_string()).unwrap();
    assert_eq!(
        read_input(&p).unwrap_err().to_string(),
        format!(
            "{}: `format_version`: footmark-report-input version 3 is not supported (this footmark reads versions 1 and 2)",
            p.display()
        )
    );
    // the parser's error is the source: the chain (as the command line prints it) names
    // the file once, then the line and column
    std::fs::write(&p, "{\"format\": ").unwrap();
    let err = read_input(&p).unwrap_err();
    let mut e = err.to_string();
    let mut cur = std::error::Error::source(&err);
    while let Some(c) = cur {
        e.push_str(&format!(": {c}"));
        cur = c.source();
    }
    assert!(e.starts_with(&format!("{}: EOF", p.display())), "{e}");
    assert_eq!(e.matches(&p.display().to_string()).count(), 1, "{e}");
}
