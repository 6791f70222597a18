//! Survey files from every instrument: GSI station code blocks and missing values,
//! LandXML raw observations, Sokkia SDR33, Carlson RW5 and Nikon RAW, each reduced as
//! GSI's polar observations are; one simulated job written in every format gives the
//! same marker map as its GSI-16 export.

use footmark_survey::chain::MarkerFitter;
use footmark_survey::gsi::{write_polar, GsiFormat, PolarSetup};
use footmark_survey::instrument::InstrumentSpec;
use footmark_survey::layout::Layout;
use footmark_survey::obs::Survey;
use footmark_survey::pipeline::Surveyor;
use footmark_survey::points::{
    assemble, load_survey, parse_point_text, AssembleOptions, Kind, NamePattern, NameScheme,
    PointFile,
};
use footmark_survey::sim::{polar_setups, simulate_hallway_survey};
use footmark_survey::uncertainty::MonteCarlo;
use footmark_survey::MarkerMap;
use std::f64::consts::PI;
use std::fmt::Write as _;
use std::path::Path;

mod common;
use common::{idex, jobxml, landxml, nikon, rounded, rw5, sdr33, sdr_header, topcon};

fn read(text: &str, name: &str) -> PointFile {
    parse_point_text(text, Path::new(name)).unwrap()
}

fn err<T: std::fmt::Debug>(r: Result<T, footmark_survey::SurveyError>) -> String {
    match r {
        Ok(v) => panic!("expected an error, got {v:?}"),
        Err(e) => e.to_string(),
    }
}

fn close(a: [f64; 3], b: [f64; 3], tol: f64) {
    for k in 0..3 {
        assert!((a[k] - b[k]).abs() <= tol, "{a:?} vs {b:?} (axis {k})");
    }
}

/// A GSI-16 numeric word.
fn w16(wi: u8, unit: char, v: i64) -> String {
    let sign = if v < 0 { '-' } else { '+' };
    format!("{wi:02}..1{unit}{sign}{:016}", v.unsigned_abs())
}

/// A GSI-16 text word (point id, code-block information).
fn t16(wi: u8, info: &str, text: &str) -> String {
    format!("{wi:02}{info}+{text:0>16}")
}

/// A GSI-16 polar shot block: Hz, V in gon, SD in mm.
fn shot16(block: u32, id: &str, hz_gon: f64, v_gon: f64, sd_mm: i64) -> String {
    format!(
        "*{} {} {} {}\n",
        t16(11, &format!("{block:04}"), id),
        w16(21, '2', (hz_gon * 1e5).round() as i64),
        w16(22, '2', (v_gon * 1e5).round() as i64),
        w16(31, '0', sd_mm)
    )
}

#[test]
fn gsi_station_code_blocks_split_polar_shots_into_set_ups() {
    // Set-up ST1 by code 2 (hi 1500 = 1.5 m), a target height of 1.300 m by code 3, one
    // shot; then set-up ST2 by the MS60's code 21 (hi 1.62 m) and the same point.
    let mut text = String::new();
    text += &format!(
        "*{} {} {}\n",
        t16(41, "0001", "2"),
        t16(42, "....", "ST1"),
        t16(43, "....", "1500")
    );
    text += &format!("*{} {}\n", t16(41, "0002", "3"), t16(42, "....", "1.300"));
    text += &shot16(3, "10", 50.0, 100.0, 10_000);
    text += &format!(
        "*{} {} {}\n",
        t16(41, "0004", "21"),
        t16(42, "....", "ST2"),
        t16(43, "....", "1.62")
    );
    text += &shot16(5, "10", 150.0, 90.0, 5_000);
    let f = read(&text, "net.gsi");
    assert_eq!(f.setups.len(), 2);
    assert_eq!(f.setups[0].name, "ST1");
    assert_eq!(f.setups[0].instrument_height_m, 1.5);
    assert_eq!(f.setups[1].name, "ST2");
    assert!((f.setups[1].instrument_height_m - 1.62).abs() < 1e-12);
    assert_eq!(f.records.len(), 2);
    assert_eq!(f.records[0].setup, Some(0));
    assert_eq!(f.records[1].setup, Some(1));
    // ST1: Hz 45 deg, horizontal, 10 m: E = N = 7.0710678, H = 1.5 + 0 - 1.3 = 0.2.
    let h = 10.0 * (PI / 4.0).sin();
    close(f.records[0].enh_m.unwrap(), [h, h, 0.2], 1e-9);
    // ST2: Hz 135 deg, V 81 deg, 5 m; the target height 1.3 m holds on.
    let (hz, v) = (135f64.to_radians(), 81f64.to_radians());
    close(
        f.records[1].enh_m.unwrap(),
        [
            5.0 * v.sin() * hz.sin(),
            5.0 * v.sin() * hz.cos(),
            1.62 + 5.0 * v.cos() - 1.3,
        ],
        1e-9,
    );
    let a = assemble(&f, &AssembleOptions::default()).unwrap();
    let names: Vec<&str> = a.survey.stations.iter().map(|s| s.name.as_str()).collect();
    assert_eq!(names, ["ST1", "ST2"], "one station per set-up");
    assert!(a.repeats.is_empty(), "not one point measured twice");
    // A station block right after the code block completes the same set-up.
    let with_coords = text.replacen(
        "*410002",
        &format!(
            "*{} {} {} {}\n*410002",
            t16(11, "0099", "ST1"),
            w16(84, '0', 100_000),
            w16(85, '0', 200_000),
            w16(86, '0', 10_000)
        ),
        1,
    );
    let g = read(&with_coords, "net.gsi");
    assert_eq!(g.setups.len(), 2);
    assert!(g.setups[0].known);
    assert_eq!(g.setups[0].instrument_height_m, 1.5);
    close(
        g.records[0].enh_m.unwrap(),
        [100.0 + h, 200.0 + h, 10.2],
        1e-9,
    );
    // WildSoft's code 3 (42 the point id, 43 the target height) and code 13 (42 the
    // target height) set the same 1.3 m.
    for block in [
        format!(
            "*{} {} {}\n",
            t16(41, "0002", "3"),
            t16(42, "....", "10"),
            t16(43, "....", "1300")
        ),
        format!("*{} {}\n", t16(41, "0002", "13"), t16(42, "....", "1.3")),
    ] {
        let w = read(
            &text.replacen(
                &format!("*{} {}\n", t16(41, "0002", "3"), t16(42, "....", "1.300")),
                &block,
                1,
            ),
            "net.gsi",
        );
        close(w.records[0].enh_m.unwrap(), [h, h, 0.2], 1e-9);
    }
    // A height that is no number is named with its word and column.
    let bad = text.replacen(&t16(43, "....", "1500"), &t16(43, "....", "1X00"), 1);
    assert_eq!(
        err(parse_point_text(&bad, Path::new("net.gsi"))),
        "net.gsi:1: word 43 (column 50): instrument height '1X00' is not a height (metres with a decimal point, else millimetres)"
    );
}

#[test]
fn polar_shots_of_several_set_ups_are_never_reduced_into_one_frame() {
    // The same point from two instrument positions with no station information: refused.
    let text = shot16(1, "10", 50.0, 100.0, 10_000) + &shot16(2, "10", 250.0, 100.0, 4_000);
    let f = read(&text, "j.gsi");
    assert_eq!(
        err(assemble(&f, &AssembleOptions::default())),
        "j.gsi:2: point '10' was measured at line 1 and again here 14.000 m away, with no station information before either: polar observations from several set-ups are never reduced into one frame (add a station block, words 84-86/88, or a station code block, word 41 code 2, before each set-up's shots)"
    );
    // Two set-ups that a naming scheme puts into one station: refused as well.
    let two = format!(
        "*{} {}\n{}*{} {}\n{}",
        t16(41, "0001", "2"),
        t16(42, "....", "A"),
        shot16(2, "S1.M10", 0.0, 100.0, 3_000),
        t16(41, "0003", "2"),
        t16(42, "....", "B"),
        shot16(4, "S1.M20", 0.0, 100.0, 3_000),
    );
    let opt = AssembleOptions {
        scheme: NameScheme::Pattern(
            NamePattern::new("{station}.M{marker}{role}", "0,1,2,3,4").unwrap(),
        ),
        ..AssembleOptions::default()
    };
    assert_eq!(
        err(assemble(&read(&two, "j.gsi"), &opt)),
        "j.gsi:4: point 'S1.M20' is station 'S1' by the naming scheme, but was measured from set-up 'B' (line 3) while earlier points of 'S1' were measured from set-up 'A' (line 1): every set-up has its own frame, so their points are never reduced into one (give the set-ups distinct names, or name the points without a station)"
    );
}

#[test]
fn dashed_gsi_words_are_missing_values() {
    // A coordinate block whose height is dashes: a point in plan.
    let text = format!(
        "*{} {} {} 83..10+00000000000-----\n*{} {} {} {}\n*{} 81..10+----------------  {} {}\n",
        t16(11, "0001", "10"),
        w16(81, '0', 1_000),
        w16(82, '0', 2_000),
        t16(11, "0002", "11"),
        w16(81, '0', 1_100),
        w16(82, '0', 2_000),
        w16(83, '0', 0),
        t16(11, "0003", "12"),
        w16(82, '0', 2_000),
        w16(83, '0', 0),
    );
    let f = read(&text, "s.gsi");
    assert_eq!(f.records[0].kind, Kind::Point);
    let p = f.records[0].enh_m.unwrap();
    assert_eq!((p[0], p[1]), (1.0, 2.0));
    assert!(p[2].is_nan(), "a missing height is carried as missing");
    assert_eq!(f.records[2].kind, Kind::Empty, "no easting: not a point");
    assert_eq!(f.missing_words.get(&83), Some(&1));
    assert_eq!(f.missing_words.get(&81), Some(&1));
    // JSON carries it as null.
    let json = serde_json::to_string(&f.records[0]).unwrap();
    assert!(json.contains("\"enh_m\":[1.0,2.0,null]"), "{json}");
    // A marker frame needs the height: the survey says so.
    assert_eq!(
        err(assemble(&f, &AssembleOptions::default())),
        "s.gsi:1: point '10' (station S0, marker 1, role origin) has no height: the file has no value for it (dashes, e.g. after a smart-station conversion), and a marker frame needs the height of each of its points"
    );
    // A missing reflector height makes the reduced height missing, not the plan.
    let g = read(
        &(format!("*{} 87..10+----------------\n", t16(11, "0001", "ST"))
            + &shot16(2, "10", 100.0, 100.0, 2_000)),
        "t.gsi",
    );
    let q = g.records[1].enh_m.unwrap();
    assert!((q[0] - 2.0).abs() < 1e-12 && q[1].abs() < 1e-9 && q[2].is_nan());
}

#[test]
fn landxml_raw_observations_are_reduced_as_gsi_shots() {
    // Station at E 100, N 200, H 10 (a CgPoint), hi 1.5; Hz 50 gon, V 100 gon, 10 m, ht 1.2;
    // the same point in face II (250 gon, 300 gon); a direction-only backsight.
    let one = PolarSetup {
        name: "STN".to_string(),
        enh_m: [100.0, 200.0, 10.0],
        instrument_height_m: 1.5,
        shots: vec![
            footmark_survey::gsi::PolarShot {
                id: "P1".into(),
                hz_rad: 50.0 * PI / 200.0,
                v_rad: PI / 2.0,
                sd_m: 10.0,
                target_height_m: 1.2,
            },
            footmark_survey::gsi::PolarShot {
                id: "P1".into(),
                hz_rad: 250.0 * PI / 200.0,
                v_rad: 300.0 * PI / 200.0,
                sd_m: 10.0,
                target_height_m: 1.2,
            },
        ],
    };
    let h = 10.0 * (PI / 4.0).sin();
    for (unit, length) in [
        ("grads", 1.0),
        ("decimal degrees", 0.3048),
        ("radians", 1.0),
    ] {
        let xml = landxml(std::slice::from_ref(&one), unit, length);
        let xml = xml.replace(
            "</InstrumentSetup>",
            "<RawObservation horizAngle=\"0\" purpose=\"backsight\"><TargetPoint pntRef=\"BS\"/></RawObservation></InstrumentSetup>",
        );
        let f = read(&xml, "job.xml");
        assert!(f.warnings.is_empty(), "{:?}", f.warnings);
        assert_eq!(f.setups.len(), 1);
        assert!(f.setups[0].known);
        assert_eq!(f.records.len(), 3, "{unit}: {:?}", f.records);
        for r in &f.records[..2] {
            assert!(r.reduced);
            close(r.enh_m.unwrap(), [100.0 + h, 200.0 + h, 10.3], 1e-7);
        }
        assert_eq!(f.records[0].face, Some(1));
        assert_eq!(f.records[1].face, Some(2));
        assert_eq!(f.records[2].kind, Kind::Direction);
    }
    // No <Units>: metres and decimal degrees, with a warning.
    let bare = landxml(std::slice::from_ref(&one), "decimal degrees", 1.0).replace(
        "<Units><Metric linearUnit=\"meter\" angularUnit=\"decimal degrees\"/></Units>\n",
        "",
    );
    assert_eq!(
        read(&bare, "job.xml").warnings,
        ["no <Units> element: lengths read as metres, angles as decimal degrees"]
    );
    let bad = bare.replacen("slopeDistance=\"10.000000000\"", "slopeDistance=\"ten\"", 1);
    assert_eq!(
        err(parse_point_text(&bad, Path::new("job.xml"))),
        "job.xml:8: RawObservation slopeDistance: 'ten' is not a number"
    );
    let unit = landxml(std::slice::from_ref(&one), "gradians", 1.0);
    assert_eq!(
        err(parse_point_text(&unit, Path::new("job.xml"))),
        "job.xml:3: Metric angularUnit 'gradians': not radians, grads, decimal degrees or decimal dd.mm.ss"
    );
}

fn run(forward: &Survey, backward: &Survey) -> MarkerMap {
    Surveyor::new(MarkerFitter::new(Layout::default()))
        .run(forward, Some(backward))
        .unwrap()
        .map
}

/// The map with a Monte Carlo of the MS50's specification (20 samples, seed 5): the raw
/// observations of the file are perturbed.
fn run_mc(forward: &Survey, backward: &Survey) -> MarkerMap {
    let mut s = Surveyor::new(MarkerFitter::new(Layout::default()));
    s.monte_carlo = Some(MonteCarlo {
        spec: InstrumentSpec::ms50(),
        samples: 20,
        seed: 5,
        progress: false,
    });
    s.run(forward, Some(backward)).unwrap().map
}

#[test]
fn one_job_in_every_format_gives_the_gsi16_marker_map() {
    let sim = simulate_hallway_survey(11, &InstrumentSpec::ms50());
    let dir = tempfile::tempdir().unwrap();
    let mut passes = Vec::new();
    for (pass, name) in [(&sim.forward, "forward"), (&sim.backward, "backward")] {
        let setups = rounded(&polar_setups(&sim, pass, true).unwrap());
        let gsi = dir.path().join(format!("{name}.gsi"));
        write_polar(&setups, GsiFormat::Gsi16, &gsi).unwrap();
        let mut files = vec![("GSI-16", gsi)];
        let writers: [(&str, &str, String); 10] = [
            ("SDR33", "sdr", sdr33(&setups)),
            ("RW5", "rw5", rw5(&setups)),
            ("Nikon RAW", "raw", nikon(&setups)),
            ("LandXML", "xml", landxml(&setups, "grads", 1.0)),
            (
                "LandXML",
                "ft.xml",
                landxml(&setups, "decimal degrees", 0.3048),
            ),
            ("JobXML", "jxl", jobxml(&setups)),
            ("Topcon GTS-7", "gt7", topcon(&setups, false)),
            ("Topcon GTS-7", "ft.gt7", topcon(&setups, true)),
            ("Leica IDEX", "idx", idex(&setups, false)),
            ("Leica IDEX", "ft.idx", idex(&setups, true)),
        ];
        for (format, ext, text) in writers {
            let p = dir.path().join(format!("{name}.{ext}"));
            std::fs::write(&p, text).unwrap();
            let pf = footmark_survey::points::read_point_file(&p).unwrap();
            assert_eq!(pf.format, format);
            assert!(pf.warnings.is_empty(), "{format}: {:?}", pf.warnings);
            assert_eq!(pf.setups.len(), 5, "{format}");
            assert_eq!(pf.records.len(), 100, "{format}: 50 points in two faces");
            assert_eq!(
                pf.records.iter().filter(|r| r.face == Some(2)).count(),
                50,
                "{format}"
            );
            files.push((format, p));
        }
        passes.push(files);
    }
    for (fw, bw) in passes[0].iter().zip(&passes[1]).skip(1) {
        same_map_as_gsi16(fw.0, (&passes[0][0].1, &passes[1][0].1), (&fw.1, &bw.1));
    }
    // Topcon GTS-2xx records carry millimetres and 1e-4 gon or whole arc seconds: the job
    // at that resolution, exported as GSI-16 and as GTS-2xx, gives the same map.
    for gon in [true, false] {
        let mut files = Vec::new();
        for (pass, name) in [(&sim.forward, "forward"), (&sim.backward, "backward")] {
            let setups =
                common::gts2xx_rounded(&rounded(&polar_setups(&sim, pass, true).unwrap()), gon);
            let gsi = dir.path().join(format!("{name}-{gon}.gsi"));
            if gon {
                write_polar(&setups, GsiFormat::Gsi16, &gsi).unwrap();
            } else {
                // The arc-second job in GSI-16's sexagesimal unit (code 4, 0.1"): exact.
                std::fs::write(&gsi, gsi16_dms(&setups)).unwrap();
            }
            let p = dir.path().join(format!("{name}-{gon}.210"));
            std::fs::write(&p, common::gts2xx(&setups, gon)).unwrap();
            let pf = footmark_survey::points::read_point_file(&p).unwrap();
            assert_eq!(pf.format, "Topcon GTS-2xx");
            assert!(pf.warnings.is_empty(), "{:?}", pf.warnings);
            assert_eq!(pf.setups.len(), 5);
            assert_eq!(pf.records.len(), 100);
            assert_eq!(pf.records.iter().filter(|r| r.face == Some(2)).count(), 50);
            files.push((gsi, p));
        }
        same_map_as_gsi16(
            if gon {
                "Topcon GTS-2xx (gon)"
            } else {
                "Topcon GTS-2xx (dddmmss)"
            },
            (&files[0].0, &files[1].0),
            (&files[0].1, &files[1].1),
        );
    }
}

/// Set-ups as GSI-16 with sexagesimal angles (unit code 4, ddd mm ss and tenths of a
/// second) and lengths in 0.1 mm (unit code 6).
fn gsi16_dms(setups: &[PolarSetup]) -> String {
    let dms = |a: f64| {
        let t = (a.to_degrees() * 36_000.0).round() as i64;
        (t / 36_000) * 100_000 + (t % 36_000 / 600) * 1000 + t % 600
    };
    let mm = |v: f64| (v * 1e4).round() as i64;
    let mut text = String::new();
    let mut block = 1;
    for st in setups {
        let _ = writeln!(
            text,
            "*{} {} {} {} {}",
            t16(11, &format!("{block:04}"), &st.name),
            w16(84, '6', mm(st.enh_m[0])),
            w16(85, '6', mm(st.enh_m[1])),
            w16(86, '6', mm(st.enh_m[2])),
            w16(88, '6', mm(st.instrument_height_m))
        );
        block += 1;
        for p in &st.shots {
            let _ = writeln!(
                text,
                "*{} {} {} {} {}",
                t16(11, &format!("{block:04}"), &p.id),
                w16(21, '4', dms(p.hz_rad)),
                w16(22, '4', dms(p.v_rad)),
                w16(31, '6', mm(p.sd_m)),
                w16(87, '6', mm(p.target_height_m))
            );
            block += 1;
        }
    }
    text
}

/// Asserts that the forward/backward pair `this` (format `name`) gives the marker map of
/// the GSI-16 pair `gsi` to 0.1 mm (markers and loop closure) and the same MS50 Monte
/// Carlo sigmas.
fn same_map_as_gsi16(name: &str, gsi: (&Path, &Path), this: (&Path, &Path)) {
    let load = |p: &Path| load_survey(p, &AssembleOptions::default()).unwrap().survey;
    let (g0, g1) = (load(gsi.0), load(gsi.1));
    let reference = run(&g0, &g1);
    let reference_mc = run_mc(&g0, &g1);
    let (f, b) = (load(this.0), load(this.1));
    assert_eq!(f.stations.len(), 5, "{name}");
    assert_eq!(f.len(), 50, "{name}: two faces averaged");
    assert!(f.stations[0]
        .points
        .iter()
        .all(|p| p.polar.unwrap().shots == 2));
    let map = run(&f, &b);
    assert_eq!(map.markers.len(), reference.markers.len());
    for (m, r) in map.markers.iter().zip(&reference.markers) {
        let d = (m.position() - r.position()).norm();
        assert!(
            d < 1e-4,
            "{name}: marker {} differs from GSI-16 by {d} m",
            m.id
        );
    }
    let lc = map.loop_closure.unwrap().translation_m;
    let lr = reference.loop_closure.unwrap().translation_m;
    assert!((lc - lr).abs() < 1e-4, "{name}");
    // The Monte Carlo perturbs this format's raw observations as it does GSI's: the
    // same draws give the same covariances.
    let mc = run_mc(&f, &b);
    for (m, r) in mc.markers.iter().zip(&reference_mc.markers) {
        let (s, t) = (m.covariance.trace().sqrt(), r.covariance.trace().sqrt());
        assert!(
            (s - t).abs() <= 1e-6 + 1e-3 * t && (m.id == 1 || s > 1e-5),
            "{name}: marker {} sigma {s} m, GSI-16 {t} m",
            m.id
        );
    }
}

#[test]
fn multi_station_gsi_network_with_code_block_set_ups_reduces_each_in_its_own_frame() {
    // The simulated forward pass written with station code blocks (41 code 2, 42 name,
    // 43 hi in metres) instead of station blocks, point ids without station digits.
    let sim = simulate_hallway_survey(4, &InstrumentSpec::ms50());
    let setups = rounded(&polar_setups(&sim, &sim.forward, false).unwrap());
    let mut text = String::new();
    let mut block = 1;
    for st in &setups {
        let _ = writeln!(
            text,
            "*{} {} {}",
            t16(41, &format!("{block:04}"), "2"),
            t16(42, "....", &st.name),
            t16(43, "....", &format!("{:.4}", st.instrument_height_m))
        );
        block += 1;
        for p in &st.shots {
            let id = (p.id.parse::<u64>().unwrap() % 100_000).to_string();
            let _ = writeln!(
                text,
                "*{} {} {} {}",
                t16(11, &format!("{block:04}"), &id),
                w16(21, '2', (p.hz_rad * 200.0 / PI * 1e5).round() as i64),
                w16(22, '2', (p.v_rad * 200.0 / PI * 1e5).round() as i64),
                w16(31, '6', (p.sd_m * 1e4).round() as i64)
            );
            block += 1;
        }
    }
    let f = read(&text, "net.gsi");
    assert_eq!(f.setups.len(), 5);
    let a = assemble(&f, &AssembleOptions::default()).unwrap();
    let names: Vec<&str> = a.survey.stations.iter().map(|s| s.name.as_str()).collect();
    assert_eq!(names, ["S1", "S2", "S3", "S4", "S5"]);
    assert!(a.repeats.is_empty());
    // Each station's points agree with the simulated station-frame points (instrument
    // height below the instrument: the points are relative to the station point).
    for (st, sim_st) in a.survey.stations.iter().zip(&sim.forward.stations) {
        let hi = setups
            .iter()
            .find(|s| s.name == st.name)
            .unwrap()
            .instrument_height_m;
        for (p, q) in st.points.iter().zip(&sim_st.points) {
            let want = q.p_station.coords + nalgebra::Vector3::new(0.0, 0.0, hi);
            assert!((p.p_station.coords - want).norm() < 2e-4, "{}", st.name);
        }
    }
    // Without its code blocks the same file is refused, not reduced into one frame.
    let stripped: String = text
        .lines()
        .filter(|l| !l.starts_with("*41"))
        .map(|l| format!("{l}\n"))
        .collect();
    let e = err(assemble(
        &read(&stripped, "net.gsi"),
        &AssembleOptions::default(),
    ));
    assert!(
        e.contains("polar observations from several set-ups are never reduced into one frame"),
        "{e}"
    );
}

#[test]
fn sdr_rw5_and_nikon_reduce_by_hand_and_name_malformed_fields() {
    // One station (hi 1.5 m), target 1.2 m, a shot Hz 45 deg, V 90 deg, 10 m:
    // E = N = 7.0710678, H = 1.5 - 1.2 = 0.3 (station at the origin).
    let h = 10.0 * (PI / 4.0).sin();
    let body = |va: &str, hz: &str| {
        format!(
            "02TP{:<16}{:>16}{:>16}{:>16}{:>16}\n03NM{:>16}\n09F1{:<16}{:<16}{:>16}{:>16}{:>16}\n10NMJOB1\n",
            "ST1", "0.000", "0.000", "0.000", "1.500", "1.200", "ST1", "P1", "10.000", va, hz
        )
    };
    let sdr = &(sdr_header("111111") + &body("90.000", "45.000"));
    let f = read(sdr, "j.sdr");
    assert_eq!(f.format, "SDR33");
    close(f.records[0].enh_m.unwrap(), [h, h, 0.3], 1e-9);
    assert_eq!(f.unknown_records.get("10"), Some(&1));
    // Gon and feet from the header.
    let g = read(
        &(sdr_header("221111") + &body("100.000", "50.000")),
        "j.sdr",
    );
    close(
        g.records[0].enh_m.unwrap(),
        [h * 0.3048, h * 0.3048, 0.3 * 0.3048],
        1e-9,
    );
    assert_eq!(
        err(parse_point_text(
            &sdr.replace("45.000", "45.0x0"),
            Path::new("j.sdr")
        )),
        "j.sdr:4: 09F1 record, horizontal angle (columns 69-84): '45.0x0' is not a number"
    );
    assert_eq!(
        err(parse_point_text(
            &sdr.replace("111111", "311111"),
            Path::new("j.sdr")
        )),
        "j.sdr:1: 00 header, angle unit (column 41): '3' is not 1 (degrees), 2 (gon) or 4 (mil)"
    );
    assert_eq!(
        err(parse_point_text(
            &sdr.replace("09F1ST1 ", "09F1ST9 "),
            Path::new("j.sdr")
        )),
        "j.sdr:4: 09F1 record, from station (columns 5-20): 'ST9' is not the current station 'ST1'"
    );

    let rw = "JB,NMJOB\nMO,AD0,UN1,SF1.0,EC0,EO0.0,AU0\nOC,OPST1,N 0.0,E 0.0,EL0.0\nLS,HI1.500,HR1.200\nBK,OPST1,BP9,BS0.0000,BC0.0000\nSS,OPST1,FP1,AR45.0000,ZE90.0000,SD10.0000,--tag\nGPS,PN5\n";
    let f = read(rw, "j.rw5");
    assert_eq!(f.format, "RW5");
    assert!(f.setups[0].known);
    close(f.records[0].enh_m.unwrap(), [h, h, 0.3], 1e-9);
    assert_eq!(f.records[0].attributes, vec![(71, "tag".to_string())]);
    assert_eq!(f.unknown_records.get("GPS"), Some(&1));
    // A back circle of 30 deg turns the circle readings: AR 15 deg is Hz 45 deg.
    let turned = read(
        &rw.replace("BC0.0000", "BC30.0000")
            .replace("AR45.0000", "AR15.0000"),
        "j.rw5",
    );
    close(turned.records[0].enh_m.unwrap(), [h, h, 0.3], 1e-9);
    // 45 deg 30' 36" in ddd.mmss.
    let dms = read(&rw.replace("AR45.0000", "AR45.3036"), "j.rw5");
    let hz = (45.0f64 + 30.0 / 60.0 + 36.0 / 3600.0).to_radians();
    close(
        dms.records[0].enh_m.unwrap(),
        [10.0 * hz.sin(), 10.0 * hz.cos(), 0.3],
        1e-9,
    );
    assert_eq!(
        err(parse_point_text(
            &rw.replace("AR45.0000", "AR45.6000"),
            Path::new("j.rw5")
        )),
        "j.rw5:6: SS record, field AR: '45.6000' (ddd.mmss) has minutes or seconds of 60 or more"
    );
    assert_eq!(
        err(parse_point_text(
            &rw.replace("SD10.0000", "SD1e999"),
            Path::new("j.rw5")
        )),
        "j.rw5:6: SS record, field SD: '1e999' is not a number"
    );
    assert_eq!(
        read(&rw.replace("MO,AD0,UN1,SF1.0,EC0,EO0.0,AU0\n", ""), "j.rw5").warnings,
        ["no MO record: distances read as metres, angles as degrees ddd.mmss"]
    );

    let nk = "CO,Nikon RAW data format V2.00\nCO,Dist Units: Metres, Angle Units: DDDMMSS\nST,ST1,,BS1,,1.500,0.0000,0.0000\nSS,P1,1.200,10.000,45.0000,90.0000,10:00:00,TAG\nSS,P2,1.200,,45.0000,90.0000,10:00:05,BS\nXX,1\n";
    let f = read(nk, "j.raw");
    assert_eq!(f.format, "Nikon RAW");
    close(f.records[0].enh_m.unwrap(), [h, h, 0.3], 1e-9);
    assert_eq!(f.records[1].kind, Kind::Direction);
    assert_eq!(f.unknown_records.get("XX"), Some(&1));
    assert!(f.warnings.is_empty());
    assert_eq!(
        read(
            &nk.replace("CO,Dist Units: Metres, Angle Units: DDDMMSS\n", ""),
            "j.raw"
        )
        .warnings,
        [
            "no comment names the distance unit: distances read as metres",
            "no comment names the angle unit: angles read as degrees ddd.mmss"
        ]
    );
    assert_eq!(
        err(parse_point_text(
            &nk.replace("1.200,10.000", "1.200,-10.0"),
            Path::new("j.raw")
        )),
        "j.raw:4: slope distance -10 m is negative"
    );
    assert_eq!(
        err(parse_point_text(
            &nk.replace(",90.0000,10:00:00", ",9O.0000,10:00:00"),
            Path::new("j.raw")
        )),
        "j.raw:4: SS record, field 6 (vertical angle): '9O.0000' is not an angle ddd.mmss"
    );
}

#[test]
fn jobxml_shots_from_a_known_station_reduce_by_hand() {
    // Station point S (E 100, N 200, H 10), hi 1.5, target 1.2, Hz 45 deg, V 90 deg,
    // 10 m: E = 100 + 7.0710678, N = 200 + 7.0710678, H = 10 + 1.5 - 1.2 = 10.3.
    let xml = r#"<?xml version="1.0"?>
<JOBFile jobName="J" version="5.6">
<FieldBook>
<PointRecord ID="1"><Name>S</Name><Grid><North>200</North><East>100</East><Elevation>10</Elevation></Grid></PointRecord>
<StationRecord ID="2"><StationName>S</StationName><TheodoliteHeight>1.5</TheodoliteHeight></StationRecord>
<TargetRecord ID="3"><TargetHeight>1.2</TargetHeight></TargetRecord>
<PointRecord ID="4"><Name>P1</Name><StationID>2</StationID><TargetID>3</TargetID><Circle><HorizontalCircle>45</HorizontalCircle><VerticalCircle>90</VerticalCircle><EDMDistance>10</EDMDistance><Face>Face1</Face></Circle></PointRecord>
<PointRecord ID="5"><Name>P1</Name><Deleted>true</Deleted><StationID>2</StationID><Circle><HorizontalCircle>0</HorizontalCircle></Circle></PointRecord>
<PointRecord ID="6"><Name>BS</Name><StationID>2</StationID><Circle><HorizontalCircle>10</HorizontalCircle><VerticalCircle>90</VerticalCircle></Circle></PointRecord>
<PointRecord ID="7"><Name>C1</Name><Grid><North>201</North><East>101</East></Grid></PointRecord>
<NoteRecord ID="8"><Notes>x</Notes></NoteRecord>
</FieldBook>
</JOBFile>
"#;
    let f = read(xml, "j.jxl");
    assert_eq!(f.format, "JobXML");
    assert_eq!(f.setups.len(), 1);
    assert!(f.setups[0].known);
    assert_eq!(f.setups[0].enh_m, [100.0, 200.0, 10.0]);
    assert_eq!(
        f.records.len(),
        3,
        "deleted record and station point skipped"
    );
    let h = 10.0 * (PI / 4.0).sin();
    close(
        f.records[0].enh_m.unwrap(),
        [100.0 + h, 200.0 + h, 10.3],
        1e-9,
    );
    assert_eq!(f.records[0].line, 7);
    assert_eq!(f.records[1].kind, Kind::Direction);
    let c = f.records[2].enh_m.unwrap();
    assert_eq!((c[0], c[1]), (101.0, 201.0));
    assert!(c[2].is_nan(), "no elevation: a point in plan");
    assert_eq!(f.unknown_records.get("NoteRecord"), Some(&1));
    assert_eq!(
        err(parse_point_text(
            &xml.replace(
                "<StationID>2</StationID><TargetID>",
                "<StationID>9</StationID><TargetID>"
            ),
            Path::new("j.jxl")
        )),
        "j.jxl:7: PointRecord 'P1' StationID: '9' names no StationRecord before it"
    );
    assert_eq!(
        err(parse_point_text(
            &xml.replace("<EDMDistance>10<", "<EDMDistance>1O<"),
            Path::new("j.jxl")
        )),
        "j.jxl:7: PointRecord 'P1' EDMDistance: '1O' is not a number"
    );
}

#[test]
fn sdr2x_has_four_character_names_and_ten_character_numbers() {
    // SDR2x: station 0001 (hi 1.5), target 1.2, a face-II shot of point 0010:
    // Hz 225 deg, V 270 deg, 10 m is the face-I Hz 45 deg, V 90 deg: E = N = 7.0710678.
    let text = format!(
        "00NM{:<16}{:4}{:<16}111111\n02TP{:<4}{:>10}{:>10}{:>10}{:>10}\n03NM{:>10}\n09F2{:<4}{:<4}{:>10}{:>10}{:>10}\n",
        "SDR20V03-05", "", "01-Jan-26 00:00", "0001", "0.0", "0.0", "0.0", "1.5", "1.2", "0001",
        "0010", "10.0", "270.0", "225.0"
    );
    let f = read(&text, "j.sdr");
    assert_eq!(f.format, "SDR2x");
    assert_eq!(f.setups[0].name, "0001");
    assert_eq!(f.records[0].id, "0010");
    assert_eq!(f.records[0].face, Some(2));
    let h = 10.0 * (PI / 4.0).sin();
    close(f.records[0].enh_m.unwrap(), [h, h, 0.3], 1e-9);
    assert_eq!(
        err(parse_point_text(
            &text.replace("     270.0", "     27x.0"),
            Path::new("j.sdr")
        )),
        "j.sdr:4: 09F2 record, vertical angle (columns 23-32): '27x.0' is not a number"
    );
}

#[test]
fn landxml_horizontal_distances_and_observation_groups() {
    // A set-up at the origin (no station point), hi 1.6; an ObservationGroup naming it;
    // Hz 100 grads, HD 4 m, dH 0.5 m, ht 1.1: E = 4, N = 0, H = 1.6 + 0.5 - 1.1 = 1.0.
    let xml = r#"<LandXML version="1.2">
<Units><Metric linearUnit="meter" angularUnit="grads"/></Units>
<Survey>
<InstrumentSetup id="A" stationName="ST" instrumentHeight="1.6"/>
<ObservationGroup id="G" setupID="A">
<RawObservation horizAngle="100" horizDistance="4" vertDistance="0.5" targetHeight="1.1"><TargetPoint pntRef="P"/></RawObservation>
</ObservationGroup>
</Survey>
</LandXML>
"#;
    let f = read(xml, "j.xml");
    assert_eq!(f.setups[0].name, "ST");
    assert!(!f.setups[0].known);
    assert_eq!(f.records.len(), 1);
    assert_eq!(f.records[0].setup, Some(0));
    close(f.records[0].enh_m.unwrap(), [4.0, 0.0, 1.0], 1e-12);
    assert_eq!(
        err(parse_point_text(
            &xml.replace(" vertDistance=\"0.5\"", ""),
            Path::new("j.xml")
        )),
        "j.xml:6: RawObservation: a horizDistance needs a horizAngle and a vertDistance"
    );
    assert_eq!(
        err(parse_point_text(
            &xml.replace(
                "<RawObservation horizAngle",
                "<RawObservation setupID=\"B\" horizAngle"
            ),
            Path::new("j.xml")
        )),
        "j.xml:6: RawObservation setupID 'B': no InstrumentSetup with that id before it"
    );
}

#[test]
fn topcon_gts7_reduces_by_hand_and_names_malformed_fields() {
    let text = "GTS-700 v1.0\nUNITS   M,D\nSTN     ST1,1.500,pier\nBKB     B1,0.0000,0.0000\nSS      P1,1.200,tag\nSD      30.0000,80.0000,10.000\nFS      P2,1.300\nHV      120.3000,95.0000\nSS      P3,1.200\nHD      30.0000,5.000,0.500\nSTN     ST2,1.600\nXYZ     100.000,200.000,10.000\nSS      P1,1.200,tag\nSD      210.0000,280.0000,10.000\nNOTE    free text\nFOO     x\n";
    let f = read(text, "j.gt7");
    assert_eq!(f.format, "Topcon GTS-7");
    assert!(f.warnings.is_empty(), "{:?}", f.warnings);
    assert_eq!(f.setups.len(), 2);
    assert!(!f.setups[0].known);
    assert_eq!(f.setups[0].instrument_height_m, 1.5);
    assert!(f.setups[1].known);
    assert_eq!(f.setups[1].enh_m, [100.0, 200.0, 10.0]);
    assert_eq!(f.unknown_records.get("FOO"), Some(&1));
    assert_eq!(f.unknown_records.len(), 1, "{:?}", f.unknown_records);
    assert_eq!(f.records.len(), 4);
    // SD Hz 30 deg, zenith 80 deg, 10 m, hi 1.5, ht 1.2:
    // E = 10 sin 80 sin 30 = 4.92403877, N = 10 sin 80 cos 30 = 8.52868532,
    // H = 1.5 + 10 cos 80 - 1.2 = 2.03648178.
    let (e, n, h) = (4.924_038_765, 8.528_685_320, 2.036_481_776);
    close(f.records[0].enh_m.unwrap(), [e, n, h], 1e-8);
    assert_eq!(f.records[0].face, Some(1));
    assert_eq!(f.records[0].attributes, vec![(71, "tag".to_string())]);
    // HV: a direction with its own target height; Hz 120 deg 30'.
    assert_eq!(f.records[1].kind, Kind::Direction);
    assert_eq!(f.records[1].raw.target_height_m, 1.3);
    assert!((f.records[1].raw.hz_rad.unwrap() - 120.5f64.to_radians()).abs() < 1e-12);
    // HD: E = 5 sin 30, N = 5 cos 30, H = 1.5 + 0.5 - 1.2.
    close(f.records[2].enh_m.unwrap(), [2.5, 4.330_127_019, 0.8], 1e-8);
    // Face II from the known station ST2 (100, 200, 10), hi 1.6: Hz 210, zenith 280.
    close(
        f.records[3].enh_m.unwrap(),
        [
            100.0 + e,
            200.0 + n,
            10.0 + 1.6 + 10.0 * 80f64.to_radians().cos() - 1.2,
        ],
        1e-8,
    );
    assert_eq!(f.records[3].face, Some(2));
    assert_eq!(f.records[3].setup, Some(1));

    // Gon and feet from UNITS: Hz 50 gon, zenith 100 gon, 10 ft.
    let g = read(
        "JOB     J\nUNITS   F,G\nSTN     1,1.500\nSS      2,1.200\nSD      50.0000,100.0000,10.000\n",
        "j.gt7",
    );
    let q = 10.0 * (PI / 4.0).sin() * 0.3048;
    close(g.records[0].enh_m.unwrap(), [q, q, 0.3 * 0.3048], 1e-9);
    // No UNITS record: metres and ddd.mmss, with a warning.
    let w = read(
        "JOB     J\nSTN     1,1.500\nSS      2,1.200\nSD      45.0000,90.0000,10.000\n",
        "j.gt7",
    );
    assert_eq!(
        w.warnings,
        vec!["no UNITS record before the first station or observation: distances read as metres, angles as degrees ddd.mmss".to_string()]
    );
    let h2 = 10.0 * (PI / 4.0).sin();
    close(w.records[0].enh_m.unwrap(), [h2, h2, 0.3], 1e-9);

    let bad = |from: &str, to: &str| {
        err(parse_point_text(
            &text.replace(from, to),
            Path::new("j.gt7"),
        ))
    };
    assert_eq!(
        bad("30.0000,80", "30.0x00,80"),
        "j.gt7:6: SD record, field 1 (horizontal angle): '30.0x00' is not an angle ddd.mmss"
    );
    assert_eq!(
        bad("80.0000,10.000", "80.6000,10.000"),
        "j.gt7:6: SD record, field 2 (vertical angle): '80.6000' (ddd.mmss) has minutes or seconds of 60 or more"
    );
    assert_eq!(
        bad("80.0000,10.000", "80.0000,"),
        "j.gt7:6: SD record, field 3 (slope distance): missing"
    );
    assert_eq!(
        bad("80.0000,10.000", "80.0000,1O"),
        "j.gt7:6: SD record, field 3 (slope distance): '1O' is not a number"
    );
    assert_eq!(
        bad("M,D", "X,D"),
        "j.gt7:2: UNITS record, field 1 (distance unit): 'X' is not M (metres) or F (feet)"
    );
    assert_eq!(
        bad("M,D", "M,R"),
        "j.gt7:2: UNITS record, field 2 (angle unit): 'R' is not D (degrees) or G (gon)"
    );
    assert_eq!(
        bad("ST1,1.500,pier", "ST1,1.5x,pier"),
        "j.gt7:3: STN record, field 2 (instrument height): '1.5x' is not a number"
    );
    assert_eq!(
        bad(
            "SS      P1,1.200,tag\nSD",
            "SS      P1,1.200,tag\nHV      1,2\nSD"
        ),
        "j.gt7:7: SD record: a second observation for the SS record of point 'P1' at line 5"
    );
    assert_eq!(
        bad("FS      P2,1.300\n", ""),
        "j.gt7:7: HV record: a second observation for the SS record of point 'P1' at line 5"
    );
    assert_eq!(
        bad(
            "XYZ     100.000,200.000,10.000",
            "XYZ     100.000,2x0,10.000"
        ),
        "j.gt7:12: XYZ record, field 2 (northing): '2x0' is not a number"
    );
    assert_eq!(
        err(parse_point_text(
            "UNITS   M,D\nSTN     1,1.5\nHV      1,2\n",
            Path::new("j.gt7")
        )),
        "j.gt7:3: HV record without a BS, FS or SS record before it"
    );
    assert_eq!(
        err(parse_point_text(
            "UNITS   M,D\nXYZ     1,2,3\nSTN     1,1.5\n",
            Path::new("j.gt7")
        )),
        "j.gt7:2: XYZ record without a STN record or an observed point before it"
    );
    // A header without its observation is skipped with a warning.
    let s = read(&text.replace("HV      120.3000,95.0000\n", ""), "j.gt7");
    assert_eq!(s.records.len(), 3);
    assert_eq!(
        s.warnings,
        vec![
            "1 BS/FS/SS record(s) without an HV, SD or HD observation after them: skipped"
                .to_string()
        ]
    );
}

/// A Leica IDEX export in feet, coordinates only: three POINTS rows (one without height,
/// one without coordinates) and an empty THEMINFO table inside the POINTS block.
const IDEX: &str = "HEADER\n  VERSION 1.20\n  UNITS\n    ANGULAR DMS\n    LINEAR  FEET\n  END UNITS\nEND HEADER\nDATABASE\n  POINTS(PointNo, PointID, East, North, Elevation, Code, CLASS)\n    1, \"ST1\", 10.0, 20.0, 1.5, \"pier\", MEAS;\n    2, \"A,1\", 11.0, 21.0, , \"\", MEAS;\n    3, \"OR1\", , , , \"\", MEAS;\n    THEMINFO(PointNo, PointID, Attribute, Value)\n    END THEMINFO\n  END POINTS\nEND DATABASE\n";

#[test]
fn leica_idex_coordinates_are_read_by_their_column_names() {
    let f = read(IDEX, "j.idx");
    assert_eq!(f.format, "Leica IDEX");
    assert_eq!(f.records.len(), 2);
    assert_eq!(f.records[0].id, "ST1");
    close(f.records[0].enh_m.unwrap(), [3.048, 6.096, 0.4572], 1e-12);
    assert_eq!(f.records[0].attributes, vec![(71, "pier".to_string())]);
    assert_eq!(f.records[1].id, "A,1");
    let p = f.records[1].enh_m.unwrap();
    assert!((p[0] - 11.0 * 0.3048).abs() < 1e-12 && p[2].is_nan());
    assert!(f.setups.is_empty());
    assert_eq!(
        f.warnings,
        vec!["1 POINTS row(s) without East and North: skipped".to_string()]
    );
    // Columns found by name, not position.
    let swapped = IDEX
        .replace("PointID, East, North", "PointID, North, East")
        .replace("\"ST1\", 10.0, 20.0", "\"ST1\", 20.0, 10.0");
    close(
        read(&swapped, "j.idx").records[0].enh_m.unwrap(),
        [3.048, 6.096, 0.4572],
        1e-12,
    );
    // No UNITS LINEAR: metres, with a warning.
    let m = read(&IDEX.replace("    LINEAR  FEET\n", ""), "j.idx");
    close(m.records[0].enh_m.unwrap(), [10.0, 20.0, 1.5], 1e-12);
    assert!(m.warnings.contains(
        &"no UNITS LINEAR in the HEADER: coordinates and distances read as metres".to_string()
    ));

    let bad = |from: &str, to: &str| {
        err(parse_point_text(
            &IDEX.replace(from, to),
            Path::new("j.idx"),
        ))
    };
    assert_eq!(
        bad("10.0, 20.0", "10.0x, 20.0"),
        "j.idx:10: POINTS row, column 3 (East): '10.0x' is not a number"
    );
    assert_eq!(
        bad("LINEAR  FEET", "LINEAR  FURLONG"),
        "j.idx:5: UNITS LINEAR: 'FURLONG' is not METRE or FEET"
    );
    assert_eq!(
        bad("  END POINTS\n", ""),
        "j.idx:15: 'END DATABASE' closes no open block (open: POINTS)"
    );
    assert_eq!(
        bad("East, North,", "East, Nord,"),
        "j.idx:9: POINTS table: no column North (columns: PointNo, PointID, East, Nord, Elevation, Code, CLASS)"
    );
    assert_eq!(
        bad("END DATABASE\n", ""),
        "j.idx:15: the DATABASE block is not closed (END DATABASE missing)"
    );
}

/// A Leica IDEX export with raw observations (metres, DMS): set-up ST1 on the known point
/// 1 (E 100, N 200, H 10) with the instrument 1.5 m above it, P1 shot in both faces
/// (POINTS row 2 holds the coordinates the instrument computed; the reduction replaces
/// it), OR1 as a direction (SDist 0); set-up ST2 on a point without coordinates (the
/// origin of its own frame) shooting P2; CP9 a point given only by coordinates.
const IDEX_OBS: &str = "HEADER\n\tUNITS\n\t\tANGULAR DMS\n\t\tLINEAR  METRE\n\tEND UNITS\nEND HEADER\nDATABASE\n\tPOINTS(PointNo, PointID, East, North, Elevation, Code, Date, CLASS)\n\t\t1,\t\"ST1\",\t100.0,\t200.0,\t10.0,\t\"\",\t01-01-2026/08:00:00.0,\tFIX;\n\t\t2,\t\"P1\",\t104.924039,\t208.528685,\t12.036482,\t\"wall\",\t01-01-2026/08:01:00.0,\tMEAS;\n\t\t3,\t\"OR1\", , , ,\"\",\t01-01-2026/08:02:00.0,\tMEAS;\n\t\t9,\t\"CP9\",\t50.0,\t60.0,\t70.0,\t\"\",\t01-01-2026/08:03:00.0,\tFIX;\n\t\t10,\t\"ST2\", , , ,\"\",\t01-01-2026/09:00:00.0,\tFIX;\n\tEND POINTS\nEND DATABASE\nTHEODOLITE\n\tINSTRUMENTS(Name, TheoNo, EDMNo, V_TYPE)\n\t\t\"TS16\",\t1,\t0,\tZENITH;\n\tEND INSTRUMENTS\n\tSETUP\n\t\tSTN_NO\t1\n\t\tSTN_ID\t\"ST1\"\n\t\tINST_HT\t1.500000;\n\tEND SETUP\n\tSLOPE(TgtNo, TgtID, CfgNo, Hz, Vz, SDist, RefHt, Date, Ppm, ApplType, Flags)\n\t\t2,\t\"P1\",\t1,\t30.000000,\t80.000000,\t10.000000,\t1.200000,\t01-01-2026/08:01:00.0,\t0.0,\t107,\t00001100;\n\t\t2,\t\"P1\",\t1,\t210.000000,\t280.000000,\t10.000000,\t1.200000,\t01-01-2026/08:01:30.0,\t0.0,\t107,\t00001101;\n\t\t3,\t\"OR1\",\t1,\t90.301500,\t91.000000,\t0.000000,\t0.000000,\t01-01-2026/08:02:00.0,\t0.0,\t107,\t00001100;\n\tEND SLOPE\n\tSETUP\n\t\tSTN_NO\t10\n\t\tINST_HT\t0.000000;\n\tEND SETUP\n\tSLOPE(TgtNo, TgtID, CfgNo, Hz, Vz, SDist, RefHt, Date, Ppm, ApplType, Flags)\n\t\t11,\t\"P2\",\t1,\t0.000000,\t90.000000,\t5.000000,\t0.000000,\t01-01-2026/09:01:00.0,\t0.0,\t107,\t00001100;\n\tEND SLOPE\nEND THEODOLITE\n";

#[test]
fn leica_idex_setups_and_slope_observations_reduce_by_hand() {
    let f = read(IDEX_OBS, "j.idx");
    assert_eq!(f.format, "Leica IDEX");
    assert!(f.warnings.is_empty(), "{:?}", f.warnings);
    assert_eq!(f.setups.len(), 2);
    let (s1, s2) = (&f.setups[0], &f.setups[1]);
    assert_eq!((s1.name.as_str(), s1.known), ("ST1", true));
    close(s1.enh_m, [100.0, 200.0, 10.0], 1e-12);
    assert_eq!(s1.instrument_height_m, 1.5);
    assert_eq!((s2.name.as_str(), s2.known), ("ST2", false));
    assert_eq!(s2.instrument_height_m, 0.0);
    let ids: Vec<&str> = f.records.iter().map(|r| r.id.as_str()).collect();
    assert_eq!(ids, ["CP9", "P1", "P1", "OR1", "P2"]);
    // CP9: given coordinates, in no set-up's frame.
    let cp = &f.records[0];
    assert!(!cp.reduced && cp.setup.is_none());
    close(cp.enh_m.unwrap(), [50.0, 60.0, 70.0], 1e-12);
    // P1 by hand: Hz 30°, zenith 80°, 10 m, hi 1.5, ht 1.2:
    // E = 100 + 10 sin80 sin30 = 104.92403877, N = 200 + 10 sin80 cos30 = 208.52868532,
    // H = 10 + 1.5 + 10 cos80 - 1.2 = 12.03648178; face II (210°, 280°) the same.
    for (r, face) in [(&f.records[1], 1), (&f.records[2], 2)] {
        assert!(r.reduced && r.kind == Kind::Point);
        assert_eq!((r.setup, r.face), (Some(0), Some(face)));
        close(
            r.enh_m.unwrap(),
            [104.92403877, 208.52868532, 12.03648178],
            1e-8,
        );
        assert_eq!(r.raw.target_height_m, 1.2);
        assert_eq!(r.attributes, vec![(71, "wall".to_string())]);
    }
    // OR1: a direction (slope distance 0), Hz 90°30'15".
    let or1 = &f.records[3];
    assert_eq!(or1.kind, Kind::Direction);
    let want = (90.0 + 30.0 / 60.0 + 15.0 / 3600.0_f64).to_radians();
    assert!((or1.raw.hz_rad.unwrap() - want).abs() < 1e-12);
    // P2 from ST2, the origin of its own frame: Hz 0, zenith 90°, 5 m.
    let p2 = &f.records[4];
    assert_eq!(p2.setup, Some(1));
    close(p2.enh_m.unwrap(), [0.0, 5.0, 0.0], 1e-12);

    // Feet: every length scaled by 0.3048 m.
    let ft = read(&IDEX_OBS.replace("LINEAR  METRE", "LINEAR  FEET"), "j.idx");
    close(ft.setups[0].enh_m, [30.48, 60.96, 3.048], 1e-9);
    assert!((ft.setups[0].instrument_height_m - 1.5 * 0.3048).abs() < 1e-12);
    let e = 0.3048 * (100.0 + 10.0 * 80f64.to_radians().sin() * 0.5);
    assert!((ft.records[1].enh_m.unwrap()[0] - e).abs() < 1e-9);
    // Decimal degrees and gon.
    let deg = read(&IDEX_OBS.replace("ANGULAR DMS", "ANGULAR DEG"), "j.idx");
    assert!((deg.records[3].raw.hz_rad.unwrap() - 90.3015f64.to_radians()).abs() < 1e-12);
    let gon = read(&IDEX_OBS.replace("ANGULAR DMS", "ANGULAR GON"), "j.idx");
    assert!((gon.records[1].raw.hz_rad.unwrap() - 30.0 * PI / 200.0).abs() < 1e-12);
    // No ANGULAR: ddd.mmss with a warning.
    let none = read(&IDEX_OBS.replace("\t\tANGULAR DMS\n", ""), "j.idx");
    assert!((none.records[3].raw.hz_rad.unwrap() - want).abs() < 1e-12);
    assert_eq!(
        none.warnings,
        vec!["no UNITS ANGULAR in the HEADER: angles read as degrees ddd.mmss (DMS)".to_string()]
    );
    let bad = |from: &str, to: &str| {
        err(parse_point_text(
            &IDEX_OBS.replacen(from, to, 1),
            Path::new("j.idx"),
        ))
    };
    assert_eq!(
        bad("30.000000", "30.0x0000"),
        "j.idx:26: SLOPE row, column 4 (Hz): '30.0x0000' is not an angle ddd.mmss"
    );
    assert_eq!(
        bad("80.000000", "80.600000"),
        "j.idx:26: SLOPE row, column 5 (Vz): '80.600000' (ddd.mmss) has minutes or seconds of 60 or more"
    );
    assert_eq!(
        bad("\t80.000000,", "\t,"),
        "j.idx:26: SLOPE row, column 5 (Vz): missing"
    );
    assert_eq!(
        bad("10.000000", "ten"),
        "j.idx:26: SLOPE row, column 6 (SDist): 'ten' is not a number"
    );
    assert_eq!(
        bad("10.000000", "-10.000000"),
        "j.idx:26: slope distance -10 m is negative"
    );
    assert_eq!(
        bad("1.200000", "1.2m"),
        "j.idx:26: SLOPE row, column 7 (RefHt): '1.2m' is not a number"
    );
    assert_eq!(
        bad("INST_HT\t1.500000", "INST_HT\t1.5x"),
        "j.idx:23: SETUP INST_HT: '1.5x' is not a number"
    );
    assert_eq!(
        bad("CfgNo, Hz, Vz,", "CfgNo, Hz, V,"),
        "j.idx:25: SLOPE table: no column Vz (columns: TgtNo, TgtID, CfgNo, Hz, V, SDist, RefHt, Date, Ppm, ApplType, Flags)"
    );
    assert_eq!(
        bad("ANGULAR DMS", "ANGULAR MIL"),
        "j.idx:3: UNITS ANGULAR: 'MIL' is not DMS, GON or DEG"
    );
    assert_eq!(
        bad("ZENITH", "HORIZON"),
        "j.idx:18: INSTRUMENTS row, column 4 (V_TYPE): 'HORIZON': only ZENITH vertical angles are read"
    );
    assert_eq!(
        bad("200.0,\t10.0,", "200.0,\t,"),
        "j.idx:9: POINTS row of station 'ST1': no Elevation (a set-up's station point needs it)"
    );
    assert_eq!(
        bad(
            "\tSETUP\n\t\tSTN_NO\t1\n\t\tSTN_ID\t\"ST1\"\n\t\tINST_HT\t1.500000;\n\tEND SETUP\n",
            ""
        ),
        "j.idx:20: SLOPE table before any SETUP block (its observations have no station)"
    );
    assert_eq!(
        bad("\tEND SLOPE\n", ""),
        "j.idx:32: 'END SETUP' closes no open block (open: SLOPE)"
    );
}

/// A Topcon GTS-2xx stream: set-up ST1 (instrument 1.5 m above it) shooting P1 in both
/// faces (dddmmss angles), an angles-only record, set-up ST2 shooting P2.
const GTS2XX: &str = "_'ST1_(PIER_)1.500\n_+P1_ ?+00010000m0800000+0300000d+00009848t60+00+00100_*WALL_,1.200\n_+P1_ ?+00010000m2800000+2100000d+00009848t60+00+00100_*WALL_,1.200\n_+OR_ <0900000+0000000+0000000d0000000_*_,0.000\n_'ST2_(_)0.000\n_+P2_ ?+00005000m0900000+0000000d+00005000t60+00+00100_*_,0.000\n";

#[test]
fn topcon_gts2xx_reduces_by_hand_and_names_malformed_fields() {
    let f = read(GTS2XX, "j.210");
    assert_eq!(f.format, "Topcon GTS-2xx");
    assert_eq!(f.setups.len(), 2);
    assert_eq!(
        (
            f.setups[0].name.as_str(),
            f.setups[0].known,
            f.setups[0].instrument_height_m
        ),
        ("ST1", false, 1.5)
    );
    assert_eq!(f.setups[1].name, "ST2");
    let ids: Vec<&str> = f.records.iter().map(|r| r.id.as_str()).collect();
    assert_eq!(ids, ["P1", "P1", "P2"]);
    // P1 by hand: Hz 30°, zenith 80°, 10 m, hi 1.5, ht 1.2 from the station at the origin:
    // E = 10 sin80 sin30 = 4.92403877, N = 10 sin80 cos30 = 8.52868532,
    // H = 1.5 + 10 cos80 - 1.2 = 2.03648178; face II (210°, 280°) the same.
    for (r, face) in [(&f.records[0], 1), (&f.records[1], 2)] {
        assert_eq!(
            (r.setup, r.face, r.kind),
            (Some(0), Some(face), Kind::Point)
        );
        close(r.enh_m.unwrap(), [4.92403877, 8.52868532, 2.03648178], 1e-8);
        assert_eq!(r.raw.target_height_m, 1.2);
        assert_eq!(r.attributes, vec![(71, "WALL".to_string())]);
    }
    assert_eq!(f.records[2].setup, Some(1));
    close(f.records[2].enh_m.unwrap(), [0.0, 5.0, 0.0], 1e-12);
    assert_eq!(f.unknown_records.get("target '<'"), Some(&1));
    assert_eq!(
        f.warnings,
        vec!["1 target record(s) without a slope distance record ('<' angles only, 'W' with coordinates, coordinate records) not read".to_string()]
    );
    // Gon (unit letter g): Hz 100 gon, zenith 100 gon, 2 m: E 2, N 0, H 0.
    let g = read(
        "_'S_(_)0\n_+Q_ ?+00002000m1000000+1000000g+00002000t60+00+00100_*_,0\n",
        "j.210",
    );
    close(g.records[0].enh_m.unwrap(), [2.0, 0.0, 0.0], 1e-12);
    // Line breaks carry no meaning: two records on one line.
    let joined = GTS2XX.replacen("1.500\n", "1.500", 1);
    assert_eq!(read(&joined, "j.210").records.len(), 3);

    let bad = |text: &str| err(parse_point_text(text, Path::new("j.210")));
    let one = |from: &str, to: &str| bad(&GTS2XX.replacen(from, to, 1));
    assert_eq!(
        one("0800000", "08000x0"),
        "j.210:2: column 1: target record 'P1', zenith angle: '08000x0' is not 7 digits"
    );
    assert_eq!(
        one("0300000d", "0306000d"),
        "j.210:2: column 1: target record 'P1', horizontal angle: '30.6000' (ddd.mmss) has minutes or seconds of 60 or more"
    );
    assert_eq!(
        one("d+00009848", "x+00009848"),
        "j.210:2: column 1: target record 'P1', angle unit: 'x' is not d (dddmmss) or g (gon)"
    );
    assert_eq!(
        one("00010000m", "00010000f"),
        "j.210:2: column 1: target record 'P1', slope distance: unit 'f' is not m (metres)"
    );
    assert_eq!(
        one("1.200", "1.2x"),
        "j.210:2: column 1: target record 'P1', reflector height: '1.2x' is not a number"
    );
    assert_eq!(
        one("_*WALL_,1.200", ""),
        "j.210:2: column 1: target record 'P1', code and reflector height: missing (expected '_*code_,height' at the end of the record)"
    );
    assert_eq!(
        one("1.500", "1.5x"),
        "j.210:1: column 1: station record 'ST1', instrument height: '1.5x' is not a number"
    );
    assert_eq!(
        bad(&joined.replacen("0800000", "08000x0", 1)),
        "j.210:1: column 19: target record 'P1', zenith angle: '08000x0' is not 7 digits"
    );
    assert_eq!(
        bad(&GTS2XX.replacen("_'ST1_(PIER_)1.500\n", "", 1)),
        "j.210:1: column 1: target record 'P1' before any station record (_')"
    );
    let framed = GTS2XX.replacen("1.200\n", "1.200\u{3}\n", 1);
    assert_eq!(
        bad(&framed),
        "j.210:2: column 68: control character '\\u{3}': serial framing (STX/ETX records with checksums) is not read; save the download as plain text"
    );
}

#[test]
fn topcon_offsets_warn_and_an_undocumented_leica_ascii_layout_is_refused() {
    let f = read(
        "UNITS   M,D\nSTN     1,1.5\nSS      2,1.2\nSD      45.0000,90.0000,10.000\nOFFSET  0.5,0,0\n",
        "j.gt7",
    );
    assert_eq!(
        f.warnings,
        vec![
            "line 5: OFFSET record not applied (the shot before it is reduced without it)"
                .to_string()
        ]
    );
    // A TCR 705-style user-defined line "Pt, Hz, V, SD, hr" is no format footmark reads.
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("tcr705.txt");
    std::fs::write(&p, "1001, 123.4520, 89.5930, 12.345, 1.500\n").unwrap();
    let e = err(load_survey(&p, &AssembleOptions::default()));
    assert_eq!(
        e,
        format!(
            "{}:1: header has no column 'station' (expected station,marker,role,x_m,y_m,z_m)",
            p.display()
        )
    );
}
