//! Survey readers on hostile input (issue 19): byte-order marks, lone markers,
//! inconsistent unit columns, unknown layout keys, absurd coordinates.

use footmark_survey::chain::MarkerFitter;
use footmark_survey::formats::csv::parse_csv;
use footmark_survey::layout::Layout;
use footmark_survey::pipeline::Surveyor;
use footmark_survey::points::read_observations;
use footmark_survey::points::{load_survey, AssembleOptions};
use footmark_survey::{Role, SurveyError};
use std::path::Path;

fn err<T: std::fmt::Debug>(r: Result<T, SurveyError>) -> String {
    match r {
        Ok(v) => panic!("expected an error, got {v:?}"),
        Err(e) => e.to_string(),
    }
}

const H: &str = "station,marker,role,x_m,y_m,z_m\n";

fn marker(station: &str, m: u32, dx: f64) -> String {
    let l = Layout::default();
    Role::ALL
        .iter()
        .map(|r| {
            let p = l.nominal(m, *r).unwrap();
            format!("{station},{m},{r},{},{},{}\n", p.x + dx, p.y, p.z)
        })
        .collect()
}

#[test]
fn a_byte_order_mark_is_accepted_by_csv_gsi_and_layout_readers() {
    let dir = tempfile::tempdir().unwrap();
    let c = dir.path().join("o.csv");
    std::fs::write(&c, format!("\u{feff}{H}A,1,origin,1,2,3\n")).unwrap();
    assert_eq!(read_observations(&c).unwrap().len(), 1);
    let g = dir.path().join("o.gsi");
    std::fs::write(
        &g,
        "\u{feff}*110001+0000000000000010 81..10+0000000000012345 82..10+0000000000012345 83..10+0000000000012345\n",
    )
    .unwrap();
    assert_eq!(read_observations(&g).unwrap().len(), 1);
    let l = dir.path().join("l.json");
    std::fs::write(&l, "\u{feff}{\"default\": {\"origin\": [0,0,0]}}").unwrap();
    assert_eq!(
        Layout::load(&l)
            .unwrap()
            .nominal(1, Role::Origin)
            .unwrap()
            .x,
        0.0
    );
}

#[test]
fn a_marker_alone_at_a_station_is_an_error() {
    let s = parse_csv(
        &format!(
            "{H}{}{}{}",
            marker("A", 1, 0.0),
            marker("A", 2, 2.0),
            marker("B", 2, 0.0)
        ),
        Path::new("o.csv"),
    )
    .unwrap();
    assert_eq!(
        s.check_links().unwrap_err(),
        "station B measured only marker 2: a station must measure at least two markers to link them"
    );
    assert_eq!(
        err(Surveyor::new(MarkerFitter::new(Layout::default())).run(&s, None)),
        "survey graph: forward pass: station B measured only marker 2: a station must measure at least two markers to link them"
    );
}

#[test]
fn inconsistent_metre_and_millimetre_columns_are_an_error() {
    let p = Path::new("o.csv");
    let h = "station,marker,role,x_m,y_m,z_m,x_mm,y_mm,z_mm\n";
    assert_eq!(
        parse_csv(&format!("{h}A,1,origin,1.5,2,3,1500,2000,3000\n"), p)
            .unwrap()
            .len(),
        1
    );
    assert_eq!(
        err(parse_csv(
            &format!("{h}A,1,origin,1.5,2,3,1500,2100,3000\n"),
            p
        )),
        "o.csv:2: y_m 2 and y_mm 2100 disagree (by 0.100000 m): give one set of columns"
    );
}

#[test]
fn unknown_layout_keys_are_an_error() {
    let e = Layout::from_json_str(
        r#"{"default": {"origin": [0,0,0]}, "marker": {}}"#,
        Path::new("l.json"),
    )
    .unwrap_err();
    assert_eq!(e.to_string(), "l.json: invalid JSON");
    let cause = std::error::Error::source(&e).unwrap().to_string();
    assert!(cause.starts_with("unknown field `marker`"), "{cause}");
    assert!(cause.contains("line 1 column"), "{cause}");
}

#[test]
fn absurd_coordinates_name_the_place_not_collinear_points() {
    let p = Path::new("o.csv");
    assert_eq!(
        err(parse_csv(&format!("{H}A,1,origin,1e308,2,3\n"), p)),
        "o.csv:2: x 1e308 m is beyond +-1e8 m: not a survey coordinate"
    );
    assert_eq!(
        err(parse_csv(&format!("{H}A,1,origin,1,inf,3\n"), p)),
        "o.csv:2: y 'inf' is not finite"
    );
    assert_eq!(
        err(Layout::from_json_str(
            r#"{"default": {"origin": [0,0,0], "x1": [1e308,0,0]}}"#,
            Path::new("l.json")
        )),
        "l.json: default x1 1e308 m is beyond +-1e8 m: not a survey coordinate"
    );
}

#[test]
fn repeated_csv_rows_are_averaged_with_their_spread() {
    let dir = tempfile::tempdir().unwrap();
    let c = dir.path().join("o.csv");
    let body = marker("A", 1, 0.0) + &marker("A", 2, 2.0) + "A,2,x1,2.14,0,0.002\n";
    std::fs::write(&c, format!("{H}{body}")).unwrap();
    let a = load_survey(&c, &AssembleOptions::default()).unwrap();
    assert_eq!(a.survey.len(), 10);
    assert_eq!(a.repeats.len(), 1);
    assert!((a.repeats[0].spread_m - 0.001).abs() < 1e-12);
    assert!(!a.repeats[0].flagged);
    let x1 = a.survey.stations[0].points_of(2)[1];
    assert_eq!(x1.role, Role::X1);
    assert!((x1.p_station.z - 0.001).abs() < 1e-12);
}

#[test]
fn mutated_gsi_and_landxml_files_never_panic_nor_give_non_finite_points() {
    use footmark_survey::instrument::InstrumentSpec;
    use footmark_survey::points::{assemble, parse_point_text};
    use footmark_survey::sim::{polar_setups, simulate_hallway_survey};
    use rand::{Rng, SeedableRng};
    let sim = simulate_hallway_survey(1, &InstrumentSpec::ms50());
    let dir = tempfile::tempdir().unwrap();
    let mut seeds = Vec::new();
    for (k, format) in [
        footmark_survey::gsi::GsiFormat::Gsi16,
        footmark_survey::gsi::GsiFormat::Gsi8,
    ]
    .into_iter()
    .enumerate()
    {
        let p = dir.path().join(format!("{k}.gsi"));
        footmark_survey::gsi::write_polar(
            &polar_setups(&sim, &sim.forward, true).unwrap(),
            format,
            &p,
        )
        .unwrap();
        seeds.push(std::fs::read(&p).unwrap());
    }
    seeds.push(
        br#"<?xml version="1.0"?><LandXML><CgPoints><CgPoint name="M1-O">1 1 0</CgPoint><CgPoint name="M1-X1">1 1.14 0</CgPoint></CgPoints><Survey><InstrumentSetup id="a" stationName="S"><InstrumentPoint pntRef="S"/><RawObservation><TargetPoint pntRef="M1-O"/></RawObservation></InstrumentSetup></Survey></LandXML>"#
            .to_vec(),
    );
    let alphabet = b"0123456789+-*. \n\r<>/=\"'abcXYZ\xff\xfe\xc3";
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(19);
    let mut oks = 0;
    for round in 0..1500 {
        let mut bytes = seeds[round % seeds.len()].clone();
        for _ in 0..rng.gen_range(1..6) {
            let at = rng.gen_range(0..bytes.len());
            match rng.gen_range(0..3) {
                0 => bytes[at] = alphabet[rng.gen_range(0..alphabet.len())],
                1 => {
                    bytes.remove(at);
                }
                _ => bytes.insert(at, alphabet[rng.gen_range(0..alphabet.len())]),
            }
        }
        let text = String::from_utf8_lossy(&bytes);
        if let Ok(pf) = parse_point_text(&text, Path::new("m.gsi")) {
            for r in &pf.records {
                if let Some(p) = r.enh_m {
                    assert!(p.iter().all(|v| v.is_finite()), "round {round}: {p:?}");
                }
            }
            if let Ok(a) = assemble(&pf, &AssembleOptions::default()) {
                oks += 1;
                for s in &a.survey.stations {
                    assert!(s
                        .points
                        .iter()
                        .all(|p| p.p_station.iter().all(|v| v.is_finite())));
                }
            }
        }
    }
    // Some mutations hit only ignored places and still read.
    assert!(oks > 0);
}

/// Seeded byte mutations of a valid observation CSV and a layout JSON (issue 19's stable
/// fuzz harness for the survey's own readers; GSI and LandXML are above): never a panic,
/// accepted points finite, rejections one line that leads with the file, once.
#[test]
fn mutated_observation_csv_and_layout_files_never_panic_nor_give_non_finite_points() {
    use rand::{Rng, SeedableRng};
    let csv = format!("{H}{}{}", marker("A", 1, 0.0), marker("A", 2, 1.5));
    let layout = r#"{"default": {"origin": [0,0,0], "x1": [0.1,0,0], "y1": [0,0.1,0]}, "markers": {"5": {"origin": [0,0,0.01]}}}"#;
    assert!(parse_csv(&csv, Path::new("o.csv")).is_ok());
    assert!(Layout::from_json_str(layout, Path::new("l.json")).is_ok());
    let alphabet = b"0123456789+-.eE,{}[]:\" \n\r#abxyz\xef\xbb\xbf\xff";
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(19);
    let (mut ok_csv, mut ok_layout, mut rounds) = (0, 0, 0);
    let start = std::time::Instant::now();
    while rounds < 400 || start.elapsed().as_secs_f64() < 1.0 {
        let is_csv = rounds % 2 == 0;
        let mut bytes = if is_csv {
            csv.clone()
        } else {
            layout.to_string()
        }
        .into_bytes();
        for _ in 0..rng.gen_range(1..6) {
            let at = rng.gen_range(0..bytes.len().max(1));
            match rng.gen_range(0..3) {
                0 if at < bytes.len() => bytes[at] = alphabet[rng.gen_range(0..alphabet.len())],
                1 if at < bytes.len() => {
                    bytes.remove(at);
                }
                _ => bytes.insert(
                    at.min(bytes.len()),
                    alphabet[rng.gen_range(0..alphabet.len())],
                ),
            }
        }
        let text = String::from_utf8_lossy(&bytes);
        let (name, r) = if is_csv {
            let r = std::panic::catch_unwind(|| {
                parse_csv(&text, Path::new("o.csv")).map(|s| {
                    s.stations
                        .iter()
                        .flat_map(|st| st.points.iter().map(|p| p.p_station))
                        .collect::<Vec<_>>()
                })
            });
            ("o.csv", r)
        } else {
            let r = std::panic::catch_unwind(|| {
                Layout::from_json_str(&text, Path::new("l.json")).map(|l| {
                    let mut v = Vec::new();
                    for m in [1, 5] {
                        v.extend(Role::ALL.iter().filter_map(|&r| l.nominal(m, r)));
                    }
                    v
                })
            });
            ("l.json", r)
        };
        match r {
            Ok(Ok(points)) => {
                *if is_csv { &mut ok_csv } else { &mut ok_layout } += 1;
                assert!(
                    points.iter().all(|p| p.iter().all(|v| v.is_finite())),
                    "{text:?}"
                );
            }
            Ok(Err(e)) => {
                let msg = e.to_string();
                // `o.csv: cause` or `o.csv:LINE: cause`
                assert!(msg.starts_with(&format!("{name}:")), "{msg}");
                assert_eq!(msg.matches(name).count(), 1, "{msg}");
                assert_eq!(msg.lines().count(), 1, "{msg}");
            }
            Err(_) => panic!("{name} reader panicked on {text:?}"),
        }
        rounds += 1;
    }
    assert!(
        ok_csv > 0 && ok_layout > 0,
        "{ok_csv} {ok_layout} of {rounds}"
    );
}
