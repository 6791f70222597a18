//! The map JSON's `format` and `version`: written on every map, checked on reading, and
//! maps of older versions (no `format`: version 0) still read.

use footmark_survey::chain::MarkerFitter;
use footmark_survey::instrument::InstrumentSpec;
use footmark_survey::layout::Layout;
use footmark_survey::map::{MarkerMap, SCHEMA_VERSION};
use footmark_survey::pipeline::Surveyor;
use footmark_survey::sim::simulate_hallway_survey;
use std::path::Path;

fn simulated_map() -> MarkerMap {
    let sim = simulate_hallway_survey(1, &InstrumentSpec::ms50());
    Surveyor::new(MarkerFitter::new(Layout::default()))
        .run(&sim.forward, Some(&sim.backward))
        .unwrap()
        .map
}

fn read_err(text: &str) -> String {
    match MarkerMap::from_json_str(text, Path::new("m.json")) {
        Ok(_) => panic!("expected an error"),
        Err(e) => e.to_string(),
    }
}

#[test]
fn a_map_names_its_format_and_version_and_keeps_schema_version() {
    let text = simulated_map().to_json_string();
    let v: serde_json::Value = serde_json::from_str(&text).unwrap();
    assert_eq!(v["format"], "footmark-map");
    assert_eq!(
        <footmark_survey::map::MarkerMap as footmark_core::format::Format>::FORMAT,
        "footmark-map"
    );
    assert_eq!(
        v["version"],
        <footmark_survey::map::MarkerMap as footmark_core::format::Format>::VERSION
    );
    // older footmark versions read maps by schema_version alone: still written
    assert_eq!(v["schema_version"], SCHEMA_VERSION);
}

#[test]
fn a_map_without_format_is_read_as_version_0() {
    let map = simulated_map();
    let text = map.to_json_string();
    let legacy = text
        .replacen("  \"format\": \"footmark-map\",\n", "", 1)
        .replacen("  \"version\": 1,\n", "", 1);
    assert_ne!(legacy, text);
    let v: serde_json::Value = serde_json::from_str(&legacy).unwrap();
    assert!(v.get("format").is_none() && v.get("version").is_none());
    let back = MarkerMap::from_json_str(&legacy, Path::new("old.json")).unwrap();
    let now = MarkerMap::from_json_str(&text, Path::new("new.json")).unwrap();
    assert_eq!(back, now);
    // and written again, it is a current map
    assert_eq!(back.to_json_string(), now.to_json_string());
    assert!(back
        .to_json_string()
        .contains("\"format\": \"footmark-map\""));
}

#[test]
fn a_wrong_format_or_version_is_an_error_naming_the_file_and_the_field() {
    let text = simulated_map().to_json_string();
    let other = text.replacen("\"footmark-map\"", "\"footmark-tune\"", 1);
    assert_eq!(
        read_err(&other),
        "m.json: `format`: \"footmark-tune\" is not a marker map (expected \"footmark-map\")"
    );
    let v2 = text.replacen("\"version\": 1,", "\"version\": 2,", 1);
    assert_eq!(
        read_err(&v2),
        "m.json: `version`: footmark-map version 2 is not supported (this program reads version 1)"
    );
    let no_version = text.replacen("  \"version\": 1,\n", "", 1);
    assert_eq!(
        read_err(&no_version),
        "m.json: `version`: expected the footmark-map version number"
    );
    // a result of another command (its own format, no schema_version) is named as such
    assert_eq!(
        read_err(r#"{"format": "footmark-vicon-eval", "version": 1, "trials": []}"#),
        "m.json: `format`: \"footmark-vicon-eval\" is not a marker map (expected \"footmark-map\")"
    );
    assert_eq!(
        read_err(r#"{"markers": []}"#),
        "m.json: not a marker map: no `format` (expected \"footmark-map\") and no `schema_version`"
    );
}
