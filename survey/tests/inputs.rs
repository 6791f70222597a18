//! Observation formats (CSV, GSI-16), layout and map files, and every bad-input case.

use footmark_survey::chain::{self, MarkerFitter};
use footmark_survey::formats::csv;
use footmark_survey::gsi::{decode_point_id, write_gsi};
use footmark_survey::instrument::InstrumentSpec;
use footmark_survey::layout::Layout;
use footmark_survey::map::MarkerMap;
use footmark_survey::obs::Survey;
use footmark_survey::pipeline::Surveyor;
use footmark_survey::points::{parse_gsi, read_observations};
use footmark_survey::sim::{simulate_hallway_survey, write_survey_sim};
use footmark_survey::{Role, SurveyError};
use std::path::Path;

fn csv(text: &str) -> Result<Survey, SurveyError> {
    csv::parse_csv(text, Path::new("obs.csv"))
}

fn err(r: Result<impl std::fmt::Debug, SurveyError>) -> String {
    match r {
        Ok(v) => panic!("expected an error, got {v:?}"),
        Err(e) => e.to_string(),
    }
}

/// The five nominal points of the default layout, as CSV lines of `marker` at `station`,
/// translated by `dx` \[m\].
fn marker_lines(station: &str, marker: u32, dx: f64) -> String {
    let l = Layout::default();
    Role::ALL
        .iter()
        .map(|r| {
            let p = l.nominal(marker, *r).unwrap();
            format!("{station},{marker},{r},{},{},{}\n", p.x + dx, p.y, p.z)
        })
        .collect()
}

#[test]
fn csv_reads_metres_and_millimetres() {
    let m = csv(
        "# c\nstation,marker,role,x_m,y_m,z_m\nA,1,origin,1.5,2,3\nA,1,X1,1.6,2,3\nB,2,y2,0,0,0\n",
    )
    .unwrap();
    assert_eq!(m.stations.len(), 2);
    assert_eq!(m.stations[0].points[1].role, Role::X1);
    assert_eq!(m.stations[0].points[0].p_station.x, 1.5);
    let mm = csv("station,marker,role,x_mm,y_mm,z_mm\nA,1,origin,1500,2000,3000\n").unwrap();
    assert!((mm.stations[0].points[0].p_station.y - 2.0).abs() < 1e-15);
}

#[test]
fn csv_errors_name_the_line_and_field() {
    assert_eq!(
        err(csv("station,marker,role,x,y,z\n")),
        "obs.csv:1: header needs coordinate columns x_m,y_m,z_m or x_mm,y_mm,z_mm"
    );
    assert_eq!(
        err(csv("marker,role,x_m,y_m,z_m\n")),
        "obs.csv:1: header has no column 'station' (expected station,marker,role,x_m,y_m,z_m)"
    );
    let h = "station,marker,role,x_m,y_m,z_m\n";
    assert_eq!(
        err(csv(&format!("{h}A,1,origin,1,2,3\nA,1,x3,1,2,3\n"))),
        "obs.csv:3: unknown role 'x3' (expected origin, x1, x2, y1 or y2)"
    );
    assert_eq!(
        err(csv(&format!("{h}A,1,origin,1,2,abc\n"))),
        "obs.csv:2: z 'abc' is not a number"
    );
    assert_eq!(
        err(csv(&format!("{h}A,one,origin,1,2,3\n"))),
        "obs.csv:2: marker 'one' is not an integer id"
    );
    assert_eq!(
        err(csv(&format!("{h}A,1,origin,1,2\n"))),
        "obs.csv:2: expected at least 6 fields, found 5"
    );
    assert_eq!(err(csv(h)), "obs.csv: no observations");
    assert_eq!(
        err(csv(&format!("{h}A,1,origin,1,2,NaN\n"))),
        "obs.csv:2: z 'NaN' is not finite"
    );
}

#[test]
fn gsi16_reads_words_81_to_83_with_unit_codes() {
    // Station 3, marker 12, role y1 (3): id 3*100000 + 12*10 + 3 = 300123.
    let text = "*110001+0000000000300123 81..10+0000000000012345 82..16-0000000000012345 83..18+0000000000012345\n";
    let s = parse_gsi(text, Path::new("a.gsi")).unwrap();
    let p = s.stations[0].points[0];
    assert_eq!(s.stations[0].name, "S3");
    assert_eq!((p.marker, p.role), (12, Role::Y1));
    assert!((p.p_station.x - 12.345).abs() < 1e-12);
    assert!((p.p_station.y + 1.2345).abs() < 1e-12);
    assert!((p.p_station.z - 0.12345).abs() < 1e-12);
    assert_eq!(
        decode_point_id("0000000000000010").unwrap(),
        (0, 1, Role::Origin)
    );
    assert_eq!(
        decode_point_id("17").unwrap_err(),
        "point id '17': role digit 7 is not 0..4"
    );
}

#[test]
fn gsi_errors() {
    // GSI-8 (no '*') is read now; the errors name the file, the line and the word.
    let p = Path::new("a.gsi");
    let e = |t: &str| err(parse_gsi(t, p));
    assert_eq!(
        e("110001+00000010 81..10+00012345\n"),
        "a.gsi:1: block at column 1: no word 82 (northing)"
    );
    let g8 = parse_gsi(
        "110001+00300123 81..10+00012345 82..10+00012345 83..10+00012345\n",
        p,
    )
    .unwrap();
    assert_eq!(g8.stations[0].name, "S3");
    assert_eq!(g8.stations[0].points[0].p_station.x, 12.345);
    assert_eq!(
        e("*110001+0000000000000010 81..12+0000000000012345 82..10+0000000000012345 83..10+0000000000012345\n"),
        "a.gsi:1: word 81 (column 26): unit code '2' is not a length unit (0, 1, 6, 7, 8)"
    );
    assert_eq!(
        e("*110001+0000000000000010 81..10+0000000000012345 82..10+0000000000012345\n"),
        "a.gsi:1: block at column 2: no word 83 (height)"
    );
    assert_eq!(
        e("*81..10+0000000000012345 82..10+0000000000012345 83..10+0000000000012345\n"),
        "a.gsi:1: block at column 2: no point id (word 11)"
    );
    assert_eq!(
        e("*110001+0000000000000010 81..10+000000000012345\n"),
        "a.gsi:1: word 81 (column 26): 22 characters, a GSI-16 word has 23 (index, 4 information characters, sign, 16 data)"
    );
    assert_eq!(
        e("*110001+00000000000000A0 81..10+0000000000012345 82..10+0000000000012345 83..10+0000000000012345\n"),
        "a.gsi:1: word 11 (column 2): point id 'A0' is not numeric (expected station*100000 + marker*10 + role)"
    );
}

#[test]
fn simulated_campaign_round_trips_through_files_and_gsi() {
    let sim = simulate_hallway_survey(7, &InstrumentSpec::ms50());
    let dir = tempfile::tempdir().unwrap();
    write_survey_sim(&sim, dir.path()).unwrap();
    let f = read_observations(&dir.path().join("forward.csv")).unwrap();
    assert_eq!(f.stations.len(), 5);
    for (a, b) in f.stations.iter().zip(&sim.forward.stations) {
        assert_eq!(a.name, b.name);
        for (p, q) in a.points.iter().zip(&b.points) {
            assert_eq!((p.marker, p.role), (q.marker, q.role));
            assert!((p.p_station - q.p_station).norm() < 1e-6);
        }
    }
    let truth = MarkerMap::load(&dir.path().join("truth.json")).unwrap();
    assert_eq!(truth.markers.len(), 6);
    for (a, b) in truth.markers.iter().zip(&sim.truth.markers) {
        assert!((a.position() - b.position()).norm() < 1e-12);
        assert!(a.t_nav_marker.rotation.angle_to(&b.t_nav_marker.rotation) < 1e-12);
    }
    assert_eq!(
        Layout::load(&dir.path().join("layout.json")).unwrap(),
        sim.layout
    );
    let gsi = dir.path().join("backward.gsi");
    write_gsi(&sim.backward, &gsi).unwrap();
    let g = read_observations(&gsi).unwrap();
    assert_eq!(g.stations.len(), 5);
    for (a, b) in g.stations.iter().zip(&sim.backward.stations) {
        assert_eq!(a.name, b.name);
        for (p, q) in a.points.iter().zip(&b.points) {
            assert!((p.p_station - q.p_station).norm() < 1e-5);
        }
    }
    // Same seed, same bytes.
    let dir2 = tempfile::tempdir().unwrap();
    write_survey_sim(
        &simulate_hallway_survey(7, &InstrumentSpec::ms50()),
        dir2.path(),
    )
    .unwrap();
    for f in ["forward.csv", "backward.csv", "layout.json", "truth.json"] {
        assert_eq!(
            std::fs::read(dir.path().join(f)).unwrap(),
            std::fs::read(dir2.path().join(f)).unwrap()
        );
    }
}

#[test]
fn map_json_round_trip_and_errors() {
    let sim = simulate_hallway_survey(1, &InstrumentSpec::ms50());
    let map = Surveyor::new(MarkerFitter::new(Layout::default()))
        .run(&sim.forward, Some(&sim.backward))
        .unwrap()
        .map;
    let text = map.to_json_string();
    let back = MarkerMap::from_json_str(&text, Path::new("m.json")).unwrap();
    assert_eq!(back.markers.len(), map.markers.len());
    assert_eq!(back.residuals, map.residuals);
    assert_eq!(back.loop_closure, map.loop_closure);
    for (a, b) in back.markers.iter().zip(&map.markers) {
        assert!((a.position() - b.position()).norm() < 1e-12);
    }
    let v2 = text.replacen("\"schema_version\": 1", "\"schema_version\": 2", 1);
    assert_eq!(
        err(MarkerMap::from_json_str(&v2, Path::new("m.json"))),
        "m.json: unsupported schema_version 2 (this program reads 1)"
    );
    let bad = r#"{"schema_version":1,"origin_marker":1,"method":"forward","markers":[{"id":3,"position":[0,0,0],"rotation":{"w":2,"x":0,"y":0,"z":0}}]}"#;
    assert_eq!(
        err(MarkerMap::from_json_str(bad, Path::new("m.json"))),
        "m.json: marker 3: rotation quaternion has norm 2, expected 1"
    );
    let dir = tempfile::tempdir().unwrap();
    let csvp = dir.path().join("m.csv");
    map.save_csv(&csvp).unwrap();
    let text = std::fs::read_to_string(&csvp).unwrap();
    assert_eq!(text.lines().count(), 7);
    assert!(text.starts_with("id,x_m,y_m,z_m,qw,qx,qy,qz,yaw_deg,"));
}

fn station_csv(body: &str) -> Survey {
    csv(&format!("station,marker,role,x_m,y_m,z_m\n{body}")).unwrap()
}

#[test]
fn bad_marker_geometry_is_a_clear_error() {
    let fitter = MarkerFitter::new(Layout::default());
    let fit = |body: &str| err(fitter.fit_survey(&station_csv(body)));
    assert_eq!(
        fit("A,4,origin,0,0,0\nA,4,x1,0.14,0,0\n"),
        "marker 4 at station A: degenerate geometry: nominal points: 2 point(s), at least 3 needed"
    );
    assert_eq!(
        fit("A,4,origin,0,0,0\nA,4,x1,0.14,0,0\nA,4,x2,0.28,0,0\n"),
        "marker 4 at station A: degenerate geometry: nominal points: points are collinear"
    );
    assert_eq!(
        fit("A,4,origin,0,0,0\nA,4,x1,0.14,0,0\nA,4,x1,0.14,0,0\nA,4,y1,0,0.14,0\n"),
        "marker 4 at station A: degenerate geometry: point x1 measured twice"
    );
    assert_eq!(
        fit("A,4,origin,0,0,0\nA,4,x1,0.14,0,0\nA,4,y1,0.14,0,0\n"),
        "marker 4 at station A: degenerate geometry: measured points: points 2 and 3 coincide"
    );
}

#[test]
fn a_point_beyond_tolerance_is_flagged_by_marker_and_role() {
    let mut body = marker_lines("A", 1, 0.0) + &marker_lines("A", 2, 2.0);
    // Move marker 2's x1 point (mid-edge, low leverage) by 8 mm along z.
    body = body.replace("A,2,x1,2.14,0,0", "A,2,x1,2.14,0,0.008");
    let s = station_csv(&body);
    let fitter = MarkerFitter::new(Layout::default());
    let fits = fitter.fit_survey(&s).unwrap();
    let res = fitter.residuals(&fits, "forward");
    let flagged: Vec<_> = res.iter().filter(|r| r.flagged).collect();
    assert_eq!(flagged.len(), 1, "{res:?}");
    assert_eq!((flagged[0].marker, flagged[0].role), (2, Role::X1));
    // The fit absorbs part of the 8 mm (the point's leverage), never all of it.
    assert!(flagged[0].norm_m > 0.003 && flagged[0].norm_m < 0.008);
}

#[test]
fn disconnected_markers_are_a_graph_error() {
    let body = marker_lines("A", 1, 0.0)
        + &marker_lines("A", 2, 2.0)
        + &marker_lines("B", 3, 0.0)
        + &marker_lines("B", 4, 2.0);
    let s = station_csv(&body);
    let fitter = MarkerFitter::new(Layout::default());
    let e = chain::edges(&fitter.fit_survey(&s).unwrap());
    assert_eq!(
        err(chain::compound(&e, 1)),
        "survey graph: markers 3, 4 are not connected to marker 1"
    );
    assert_eq!(
        err(chain::compound(&e, 9)),
        "survey graph: origin marker 9 is not measured together with any other marker"
    );
}

#[test]
fn layout_errors() {
    let e = Layout::from_json_str("{\"default\": {\"origin\": [0,0]}}", Path::new("l.json"))
        .unwrap_err();
    assert_eq!(e.to_string(), "l.json: invalid JSON");
    assert!(std::error::Error::source(&e)
        .unwrap()
        .to_string()
        .contains("line 1 column"));
    let e = read_observations(Path::new("/nonexistent/obs.csv")).unwrap_err();
    assert_eq!(e.to_string(), "/nonexistent/obs.csv");
    assert_eq!(
        std::error::Error::source(&e).unwrap().to_string(),
        "No such file or directory (os error 2)"
    );
    let l = Layout::from_json_str(
        r#"{"default": {"origin": [0,0,0], "x1": [0.1,0,0], "y1": [0,0.1,0]}, "markers": {"7": {"origin": [0,0,0], "x2": [0.5,0,0], "y2": [0,0.5,0]}}}"#,
        Path::new("l.json"),
    )
    .unwrap();
    assert_eq!(l.nominal(7, Role::X2).unwrap().x, 0.5);
    assert!(l.nominal(7, Role::X1).is_none());
    assert_eq!(l.nominal(1, Role::X1).unwrap().x, 0.1);
    let fitter = MarkerFitter::new(l);
    assert_eq!(
        err(fitter.fit_survey(&station_csv(
            "A,7,origin,0,0,0\nA,7,x1,0.1,0,0\nA,7,y2,0,0.5,0\n"
        ))),
        "marker 7 at station A: degenerate geometry: the layout has no nominal point x1"
    );
}
