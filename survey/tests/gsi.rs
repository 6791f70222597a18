//! GSI-8 and GSI-16 as instruments write them: unit codes, polar reduction, faces,
//! several blocks per line, stations, naming schemes, repeats, LandXML, malformed files.

use footmark_survey::chain::MarkerFitter;
use footmark_survey::gsi::{angle_rad, write_polar, GsiFormat};
use footmark_survey::instrument::InstrumentSpec;
use footmark_survey::layout::Layout;
use footmark_survey::obs::Survey;
use footmark_survey::pipeline::Surveyor;
use footmark_survey::points::{
    assemble, parse_gsi_points, parse_point_text, AssembleOptions, Kind, NamePattern, NameScheme,
};
use footmark_survey::sim::{polar_setups, simulate_hallway_survey};
use footmark_survey::uncertainty::MonteCarlo;
use footmark_survey::Role;
use std::path::Path;

const P: &str = "j.gsi";

fn pts(text: &str) -> footmark_survey::points::PointFile {
    parse_gsi_points(text, Path::new(P)).unwrap()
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

/// A GSI-16 word.
fn w16(wi: u8, unit: char, v: i64) -> String {
    let sign = if v < 0 { '-' } else { '+' };
    format!("{wi:02}..1{unit}{sign}{:016}", v.unsigned_abs())
}

#[test]
fn polar_reduction_in_gon_and_millimetres_from_a_known_station() {
    // Station E0 100, N0 200, H0 10 m, instrument 1.5 m; reflector 1.2 m.
    // Hz 50 gon (45 deg), V 100 gon (horizontal), SD 10 m:
    // E = 100 + 10 sin45 = 107.0710678, N = 207.0710678, H = 10 + 1.5 + 0 - 1.2 = 10.3.
    let text = format!(
        "*110001+000000000000ST01 {} {} {} {}\n*110002+0000000000001001 {} {} {} {}\n",
        w16(84, '0', 100_000),
        w16(85, '0', 200_000),
        w16(86, '0', 10_000),
        w16(88, '0', 1_500),
        w16(21, '2', 5_000_000),
        w16(22, '2', 10_000_000),
        w16(31, '0', 10_000),
        w16(87, '0', 1_200),
    );
    let f = pts(&text);
    assert_eq!(f.format, "GSI-16");
    assert_eq!(f.setups.len(), 1);
    assert_eq!(f.setups[0].name, "ST01");
    assert!(f.setups[0].known);
    let r = &f.records[0];
    assert_eq!((r.kind, r.reduced, r.face), (Kind::Point, true, Some(1)));
    let h = 10.0 * std::f64::consts::FRAC_1_SQRT_2;
    close(r.enh_m.unwrap(), [100.0 + h, 200.0 + h, 10.3], 1e-9);
}

#[test]
fn every_angle_unit_code_reduces_by_hand() {
    use std::f64::consts::PI;
    // Hz 30 deg, V 60 deg, SD 2 m, no station: E = 2 sin60 sin30 = 0.8660254,
    // N = 2 sin60 cos30 = 1.5, H = 2 cos60 = 1.
    let want = [3f64.sqrt() / 2.0, 1.5, 1.0];
    for (unit, hz, v) in [
        ('2', 3_333_333i64, 6_666_667i64), // gon, 0.00001 gon: 33.33333, 66.66667
        ('3', 3_000_000, 6_000_000),       // decimal degrees: 30.00000, 60.00000
        ('4', 3_000_000, 6_000_000),       // sexagesimal 030 00 00.0, 060 00 00.0
        ('5', 5_333_333, 10_666_667),      // mil, 0.0001 mil: 533.3333, 1066.6667
    ] {
        let text = format!(
            "*110001+0000000000000010 {} {} {}\n",
            w16(21, unit, hz),
            w16(22, unit, v),
            w16(31, '0', 2_000)
        );
        let r = &pts(&text).records[0];
        // The rounding of the data (<= 0.5e-5 gon or 0.5e-4 mil) moves the point < 0.1 mm.
        close(r.enh_m.unwrap(), want, 1e-4);
    }
    // Sexagesimal digits: 12 deg 30' 36.0" = 12.51 deg exactly.
    let a = angle_rad('4', 1_230_360).unwrap().unwrap();
    assert!((a - 12.51f64.to_radians()).abs() < 1e-15);
    // 1600 mil = 90 deg; 100 gon = 90 deg.
    assert!((angle_rad('5', 16_000_000).unwrap().unwrap() - PI / 2.0).abs() < 1e-15);
    assert!((angle_rad('2', 10_000_000).unwrap().unwrap() - PI / 2.0).abs() < 1e-15);
    assert!(angle_rad('0', 1).is_none());
    assert_eq!(
        angle_rad('4', 1_260_000).unwrap().unwrap_err(),
        "sexagesimal angle 12.60000 has minutes or seconds of 60 or more"
    );
}

#[test]
fn every_length_unit_code_reduces_by_hand() {
    // The same 10 ft = 3.048 m slope distance, horizontal (V 100 gon), Hz 100 gon (east):
    // E = 3.048, N = 0, H = 0.
    for (unit, counts) in [
        ('0', 3_048i64), // mm
        ('6', 30_480),   // 1/10 mm
        ('8', 304_800),  // 1/100 mm
        ('1', 10_000),   // 1/1000 ft
        ('7', 100_000),  // 1/10000 ft
    ] {
        let text = format!(
            "*110001+0000000000000010 {} {} {}\n",
            w16(21, '2', 10_000_000),
            w16(22, '2', 10_000_000),
            w16(31, unit, counts)
        );
        close(
            pts(&text).records[0].enh_m.unwrap(),
            [3.048, 0.0, 0.0],
            1e-12,
        );
    }
    // Coordinates 81-83 in feet: 1000 counts of 1/1000 ft = 0.3048 m.
    let text = format!(
        "*110001+0000000000000010 {} {} {}\n",
        w16(81, '1', 1000),
        w16(82, '7', -10_000),
        w16(83, '8', 30_480)
    );
    let r = &pts(&text).records[0];
    assert!(!r.reduced);
    close(r.enh_m.unwrap(), [0.3048, -0.3048, 0.3048], 1e-12);
}

#[test]
fn horizontal_distance_and_height_difference_reduce() {
    // Hz 100 gon (east), HD 5 m, dH 0.5 m, instrument 1.5 m, reflector 1.0 m:
    // E = 5, N = 0, H = 1.5 + 0.5 - 1.0 = 1.0.
    let text = format!(
        "*110001+000000000000000A {}\n*110002+0000000000000010 {} {} {} {}\n",
        w16(88, '0', 1500),
        w16(21, '2', 10_000_000),
        w16(32, '0', 5000),
        w16(33, '0', 500),
        w16(87, '0', 1000)
    );
    close(pts(&text).records[0].enh_m.unwrap(), [5.0, 0.0, 1.0], 1e-12);
}

#[test]
fn face_one_and_face_two_give_the_same_point_and_are_averaged() {
    // Face I: Hz 123.4567 gon, V 98.7654 gon; face II: Hz 323.4567, V 301.2346; SD 12.3456 m.
    let text = format!(
        "*110001+0000000000000010 {} {} {}\n*110002+0000000000000010 {} {} {}\n",
        w16(21, '2', 12_345_670),
        w16(22, '2', 9_876_540),
        w16(31, '6', 123_456),
        w16(21, '2', 32_345_670),
        w16(22, '2', 30_123_460),
        w16(31, '6', 123_456),
    );
    let f = pts(&text);
    assert_eq!(f.records[0].face, Some(1));
    assert_eq!(f.records[1].face, Some(2));
    close(
        f.records[0].enh_m.unwrap(),
        f.records[1].enh_m.unwrap(),
        1e-9,
    );
    let a = assemble(&f, &AssembleOptions::default()).unwrap();
    assert_eq!(a.survey.len(), 1);
    assert_eq!(a.repeats.len(), 1);
    assert_eq!(a.repeats[0].shots, 2);
    assert!(a.repeats[0].spread_m < 1e-9 && !a.repeats[0].flagged);
    let p = a.survey.stations[0].points[0].polar.unwrap();
    assert_eq!(p.shots, 2);
    assert!((p.offset() - a.survey.stations[0].points[0].p_station.coords).norm() < 1e-9);
    // A 5 mm disagreement between the faces is flagged at the 3 mm tolerance.
    let bad = text.replacen("+0000000000123456\n", "+0000000000123536\n", 1);
    let b = assemble(&pts(&bad), &AssembleOptions::default()).unwrap();
    assert!(b.repeats[0].flagged, "{:?}", b.repeats);
    assert!((b.repeats[0].spread_m - 0.004).abs() < 1e-6);
}

#[test]
fn direction_only_shots_are_kept_and_never_points() {
    let text = format!(
        "*110001+000000000000ST01 {}\n*110002+000000000000BS01 {} {}\n*110003+0000000000000010 {} {} {}\n*110004+0000000000000011 {} {} {}\n*110005+0000000000000013 {} {} {}\n*110006+0000000000000020 {} {} {}\n*110007+0000000000000021 {} {} {}\n*110008+0000000000000023 {} {} {}\n",
        w16(88, '0', 1500),
        w16(21, '2', 0), w16(22, '2', 10_000_000),
        w16(21, '2', 0), w16(22, '2', 11_000_000), w16(31, '0', 3000),
        w16(21, '2', 1_000_000), w16(22, '2', 11_000_000), w16(31, '0', 3000),
        w16(21, '2', 2_000_000), w16(22, '2', 11_000_000), w16(31, '0', 3000),
        w16(21, '2', 5_000_000), w16(22, '2', 11_000_000), w16(31, '0', 6000),
        w16(21, '2', 6_000_000), w16(22, '2', 11_000_000), w16(31, '0', 6000),
        w16(21, '2', 7_000_000), w16(22, '2', 11_000_000), w16(31, '0', 0),
    );
    let f = pts(&text);
    let kinds: Vec<Kind> = f.records.iter().map(|r| r.kind).collect();
    assert_eq!(kinds[0], Kind::Direction);
    assert_eq!(kinds[6], Kind::Direction, "a distance of 0 is a direction");
    assert!(kinds[1..6].iter().all(|k| *k == Kind::Point));
    // The backsight's id is not numeric, but directions are not named: no error.
    let a = assemble(&f, &AssembleOptions::default()).unwrap();
    assert_eq!(a.survey.stations.len(), 1);
    assert_eq!(a.survey.stations[0].name, "ST01");
    assert_eq!(a.survey.len(), 5);
    assert!(a.survey.stations[0]
        .points
        .iter()
        .all(|p| p.p_station.coords.norm() > 1.0));
}

#[test]
fn several_blocks_per_line_gsi8_without_star_in_gon() {
    // An old Wild-style file: GSI-8, every block back to back on one line, a code block.
    let line = "110001+00000010 21.102+05000000 22.102+10000000 31..00+00010000 110002+00000011 21.102+10000000 22.102+10000000 31..00+00010000 410003+00000007 42....+0000TREE \r";
    let f = pts(&format!("{line}{line}"));
    assert_eq!(f.format, "GSI-8");
    assert_eq!(f.records.len(), 4);
    assert_eq!(f.records[1].line, 1);
    assert_eq!(f.records[2].line, 2);
    assert_eq!(
        f.records[1].attributes,
        vec![(41, "7".to_string()), (42, "TREE".to_string())]
    );
    let h = 10.0 * std::f64::consts::FRAC_1_SQRT_2;
    close(f.records[0].enh_m.unwrap(), [h, h, 0.0], 1e-9);
    close(f.records[1].enh_m.unwrap(), [10.0, 0.0, 0.0], 1e-9);
    // Unknown words are counted, not fatal.
    let g = pts("110001+00000010 21.102+05000000 22.102+10000000 31..00+00010000 51....+0015+000 12....+00640054\n");
    assert_eq!(g.ignored_words.get(&51), Some(&1));
    assert_eq!(g.ignored_words.get(&12), Some(&1));
}

fn hallway_job(format: GsiFormat, both_faces: bool) -> (Survey, Survey) {
    let sim = simulate_hallway_survey(5, &InstrumentSpec::ms50());
    let dir = tempfile::tempdir().unwrap();
    let read = |pass: &Survey, name: &str| {
        let p = dir.path().join(name);
        write_polar(&polar_setups(&sim, pass, both_faces).unwrap(), format, &p).unwrap();
        footmark_survey::points::read_observations(&p).unwrap()
    };
    (read(&sim.forward, "f.gsi"), read(&sim.backward, "b.gsi"))
}

#[test]
fn gsi8_and_gsi16_of_the_same_job_give_the_same_survey() {
    let (f16, b16) = hallway_job(GsiFormat::Gsi16, false);
    let (f8, b8) = hallway_job(GsiFormat::Gsi8, false);
    assert_eq!(f16, f8);
    assert_eq!(b16, b8);
    assert_eq!(f16.stations.len(), 5);
    assert_eq!(f16.len(), 50);
    // Both faces: averaged, the same survey within the rounding.
    let (f2, _) = hallway_job(GsiFormat::Gsi16, true);
    for (a, b) in f2.stations.iter().zip(&f16.stations) {
        for (p, q) in a.points.iter().zip(&b.points) {
            assert!((p.p_station - q.p_station).norm() < 2e-4);
            assert_eq!(p.polar.unwrap().shots, 2);
        }
    }
}

#[test]
fn simulated_polar_gsi_agrees_with_the_coordinate_csv_within_the_rounding() {
    let sim = simulate_hallway_survey(2, &InstrumentSpec::ms50());
    let (f, b) = {
        let dir = tempfile::tempdir().unwrap();
        footmark_survey::sim::write_survey_gsi(&sim, dir.path()).unwrap();
        (
            footmark_survey::points::read_observations(&dir.path().join("forward.gsi")).unwrap(),
            footmark_survey::points::read_observations(&dir.path().join("backward.gsi")).unwrap(),
        )
    };
    let mut s = Surveyor::new(MarkerFitter::new(Layout::default()));
    let from_gsi = s.run(&f, Some(&b)).unwrap().map;
    // The rounding as a noise: uniform over 0.1 mgon and 0.1 mm, sigma = step / sqrt(12);
    // its effect on the chained map, by Monte Carlo on the CSV survey.
    let step_rad = 1e-4 * std::f64::consts::PI / 200.0;
    s.monte_carlo = Some(MonteCarlo {
        spec: InstrumentSpec {
            sigma_angle_rad: step_rad / 12f64.sqrt(),
            sigma_distance_m: 1e-4 / 12f64.sqrt(),
            sigma_distance_ppm: 0.0,
        },
        samples: 100,
        seed: 3,
        progress: false,
    });
    let from_csv = s.run(&sim.forward, Some(&sim.backward)).unwrap().map;
    for (a, g) in from_csv.markers.iter().zip(&from_gsi.markers) {
        assert_eq!(a.id, g.id);
        let d = (a.position() - g.position()).norm();
        let sigma = a.covariance.trace().sqrt();
        assert!(sigma < 1e-2, "marker {}: rounding sigma {sigma} m", a.id);
        eprintln!(
            "marker {}: GSI - CSV {d:.6} m, rounding sigma {sigma:.6} m",
            a.id
        );
        assert!(
            d <= 4.0 * sigma + 1e-9,
            "marker {}: {d} m against sigma {sigma} m",
            a.id
        );
        if a.id == 1 {
            assert!(d < 1e-9);
        }
    }
}

#[test]
fn monte_carlo_from_raw_observations_handles_set_ups_on_known_points() {
    // The same shots from a station at the origin and on a known point 500 km away: the
    // raw-observation Monte Carlo gives the same covariances; perturbing coordinates about
    // the origin (the old model) would see a 500 km range and a metre-level distance sigma.
    let text = |e0: i64| {
        let mut t = format!(
            "*110001+000000000000ST01 {} {} {} {}\n",
            w16(84, '0', e0),
            w16(85, '0', e0),
            w16(86, '0', 0),
            w16(88, '0', 1500)
        );
        for (k, (hz, sd)) in [
            (9_000_000i64, 5_000i64),
            (9_100_000, 5_140),
            (9_200_000, 5_280),
            (9_000_500, 5_140),
            (9_001_000, 5_280),
        ]
        .iter()
        .enumerate()
        {
            let role = [0, 1, 2, 3, 4][k];
            t.push_str(&format!(
                "*11{:04}+{:016} {} {} {}\n",
                k + 2,
                10 + role,
                w16(21, '2', *hz),
                w16(22, '2', 11_000_000),
                w16(31, '0', *sd)
            ));
        }
        t
    };
    let at = |e0: i64| {
        let f = pts(&text(e0));
        assemble(&f, &AssembleOptions::default()).unwrap().survey
    };
    let near = at(0);
    let far = at(500_000_000);
    let mc = MonteCarlo {
        spec: InstrumentSpec::ms50(),
        samples: 200,
        seed: 1,
        progress: false,
    };
    let first_point = |s: &[Survey]| {
        // A one-marker "map": the mean of the first point, as a stand-in pipeline.
        let p = s[0].stations[0].points[0].p_station;
        Ok(footmark_survey::MarkerMap {
            origin: 1,
            method: footmark_survey::map::MapMethod::Forward,
            markers: vec![footmark_survey::Marker {
                id: 1,
                t_nav_marker: nalgebra::Isometry3::translation(p.x, p.y, p.z),
                covariance: nalgebra::Matrix3::zeros(),
            }],
            loop_closure: None,
            residuals: Vec::new(),
            certificate: None,
        })
    };
    let c_near = mc
        .propagate(std::slice::from_ref(&near), first_point)
        .unwrap()[&1];
    let c_far = mc
        .propagate(std::slice::from_ref(&far), first_point)
        .unwrap()[&1];
    assert!((c_near - c_far).norm() < 1e-12, "{c_near} vs {c_far}");
    // 1 mm + 1.5 ppm at 5 m: about 1 mm along the line of sight (east here).
    assert!(
        c_far[(0, 0)].sqrt() > 0.0007 && c_far[(0, 0)].sqrt() < 0.0013,
        "{c_far}"
    );
    let mut coords_only = far.clone();
    coords_only.stations[0].points[0].polar = None;
    let c_old = mc.propagate(&[coords_only], first_point).unwrap()[&1];
    assert!(c_old.trace().sqrt() > 0.1, "old model: {c_old}");
}

#[test]
fn naming_schemes_pattern_mapping_and_unmatched_points() {
    let pat = NamePattern::new("M{marker}-{role}", "O,X1,X2,Y1,Y2").unwrap();
    assert_eq!(pat.matches("M12-X2"), Some((None, 12, Role::X2)));
    assert_eq!(pat.matches("m7-o"), Some((None, 7, Role::Origin)));
    assert_eq!(pat.matches("M7-X3"), None);
    let st = NamePattern::new("{station}.{marker}{role}", "A,B,C,D,E").unwrap();
    assert_eq!(
        st.matches("ST2.15C"),
        Some((Some("ST2".to_string()), 15, Role::X2))
    );
    assert_eq!(
        NamePattern::new("M{marker}", "O,X1,X2,Y1,Y2").unwrap_err(),
        "pattern 'M{marker}' has no {role} field"
    );
    assert_eq!(
        NamePattern::new("M{marker}-{role}", "O,X1,X2,Y1").unwrap_err(),
        "role spellings 'O,X1,X2,Y1': expected five comma-separated names (origin, x1, x2, y1, y2)"
    );
    let mut text = String::new();
    for (k, name) in [
        "M1-O", "M1-X1", "M1-Y1", "M2-O", "M2-X1", "M2-Y1", "XXXX5415",
    ]
    .iter()
    .enumerate()
    {
        text.push_str(&format!(
            "*11{:04}+{:0>16} {} {} {}\n",
            k + 1,
            name,
            w16(81, '0', 1000 * k as i64),
            w16(82, '0', (k as i64 % 3) * 700),
            w16(83, '0', 0)
        ));
    }
    let f = pts(&text);
    let opt = AssembleOptions {
        scheme: NameScheme::Pattern(pat.clone()),
        allow_unmatched: true,
        ..AssembleOptions::default()
    };
    let a = assemble(&f, &opt).unwrap();
    assert_eq!(a.survey.stations[0].markers(), vec![1, 2]);
    assert_eq!(a.unmatched.len(), 1);
    assert_eq!(
        (a.unmatched[0].line, a.unmatched[0].id.as_str()),
        (7, "XXXX5415")
    );
    let strict = AssembleOptions {
        allow_unmatched: false,
        ..opt
    };
    assert_eq!(
        err(assemble(&f, &strict)),
        "j.gsi:7: word 11 (column 2): point id 'XXXX5415' does not match the pattern 'M{marker}-{role}' (roles O,X1,X2,Y1,Y2)"
    );
    // A mapping CSV (with a byte-order mark).
    let dir = tempfile::tempdir().unwrap();
    let map = dir.path().join("map.csv");
    std::fs::write(
        &map,
        "\u{feff}point_id,marker,role,station\nM1-O,5,origin,A\nM1-X1,5,x1,A\nM1-Y1,5,y1,A\n",
    )
    .unwrap();
    let scheme = NameScheme::load_mapping(&map).unwrap();
    assert_eq!(
        scheme.resolve("m1-x1").unwrap(),
        (Some("A".to_string()), 5, Role::X1)
    );
    assert_eq!(
        scheme.resolve("M2-O").unwrap_err(),
        "point id 'M2-O' is not in the mapping"
    );
}

#[test]
fn landxml_cgpoints_and_instrument_setups() {
    let xml = r#"<?xml version="1.0"?>
<LandXML xmlns="http://www.landxml.org/schema/LandXML-1.2" version="1.2">
  <CgPoints>
    <CgPoint name="STN1">1000.0 2000.0 10.0</CgPoint>
    <CgPoint name="M1-O">1001.000 2001.000 10.000</CgPoint>
    <CgPoint name="M1-X1">1001.000 2001.140 10.000</CgPoint>
    <CgPoint name="M1-Y1" code="tag">1001.140 2001.000 10.000</CgPoint>
  </CgPoints>
  <Survey>
    <InstrumentSetup id="IS1" stationName="STN1" instrumentHeight="1.55">
      <InstrumentPoint pntRef="STN1"/>
      <RawObservation horizAngle="45.0" zenithAngle="95.0" slopeDistance="1.5"><TargetPoint pntRef="M1-O"/></RawObservation>
      <RawObservation><TargetPoint pntRef="M1-X1"/></RawObservation>
    </InstrumentSetup>
  </Survey>
</LandXML>
"#;
    let f = parse_point_text(xml, Path::new("job.xml")).unwrap();
    assert_eq!(f.format, "LandXML");
    assert_eq!(f.setups.len(), 1);
    assert_eq!(f.setups[0].name, "STN1");
    assert!(f.setups[0].known);
    assert_eq!(f.setups[0].enh_m, [2000.0, 1000.0, 10.0]);
    assert_eq!(
        f.records.len(),
        3,
        "the station point is not a record; M1-O is its raw observation"
    );
    // Northing easting elevation -> E, N, H.
    assert_eq!(f.records[0].enh_m, Some([2001.14, 1001.0, 10.0]));
    assert_eq!(f.records[0].line, 6);
    assert_eq!(f.records[0].setup, Some(0), "observed from IS1");
    assert_eq!(f.records[1].setup, None);
    // The raw observation of M1-O, reduced from the station (decimal degrees, metres:
    // no <Units>, so a warning says so).
    let o = &f.records[2];
    assert_eq!((o.id.as_str(), o.line, o.setup), ("M1-O", 12, Some(0)));
    assert!(o.reduced);
    let (hz, v) = (45f64.to_radians(), 95f64.to_radians());
    let want = [
        2000.0 + 1.5 * v.sin() * hz.sin(),
        1000.0 + 1.5 * v.sin() * hz.cos(),
        10.0 + 1.55 + 1.5 * v.cos(),
    ];
    close(o.enh_m.unwrap(), want, 1e-9);
    assert_eq!(
        f.warnings,
        ["no <Units> element: lengths read as metres, angles as decimal degrees"]
    );
    // Points of a set-up on a known point carry the polar observation from the
    // instrument (station + 1.55 m), for the Monte Carlo.
    let opt = AssembleOptions {
        scheme: NameScheme::Pattern(NamePattern::new("M{marker}-{role}", "O,X1,X2,Y1,Y2").unwrap()),
        ..AssembleOptions::default()
    };
    let a = assemble(&f, &opt).unwrap();
    let stn = &a.survey.stations[0];
    assert_eq!(stn.name, "STN1");
    let x1 = stn.points[0];
    let off = x1.polar.unwrap().offset();
    assert!(
        (off - nalgebra::Vector3::new(1.14, 1.0, -1.55)).norm() < 1e-12,
        "{off}"
    );
    let off = stn.points[1].polar.unwrap().offset();
    let raw = nalgebra::Vector3::new(want[0] - 2000.0, want[1] - 1000.0, want[2] - 11.55);
    assert!((off - raw).norm() < 1e-12, "{off}");
    assert!(a.survey.stations[1].points[0].polar.is_none());
    let bad = xml.replace("1001.140 2001.000 10.000", "1001.140 1e308 10.000");
    assert_eq!(
        err(parse_point_text(&bad, Path::new("job.xml"))),
        "job.xml:7: CgPoint 'M1-Y1': easting 1e308 m is beyond +-1e8 m: not a survey coordinate"
    );
}

#[test]
fn malformed_files_name_the_file_line_and_word() {
    let ok = format!(
        "*110001+0000000000000010 {} {} {}\n",
        w16(21, '2', 1_000_000),
        w16(22, '2', 10_000_000),
        w16(31, '0', 2000)
    );
    let e = |t: &str| err(parse_gsi_points(t, Path::new(P)));
    let cases: Vec<(String, &str)> = vec![
        // 1. truncated word (a character lost)
        (format!("{ok}*110002+0000000000000011 21..12+000000000100000\n"),
         "j.gsi:2: word 21 (column 26): 22 characters, a GSI-16 word has 23 (index, 4 information characters, sign, 16 data)"),
        // 2. wrong word length from the start
        ("*110001+00000000010\n".to_string(),
         "j.gsi:1: word '110001+00000000010' (column 2) has 18 characters: neither GSI-8 (15) nor GSI-16 (23)"),
        // 3. a GSI-8 word in a GSI-16 file
        (format!("{ok}110002+00000011\n"),
         "j.gsi:2: word 11 (column 1): 15 characters, a GSI-16 word has 23 (index, 4 information characters, sign, 16 data)"),
        // 4. angle word with a length unit
        (ok.replacen("21..12+", "21..10+", 1),
         "j.gsi:1: word 21 (column 26): unit code '0' is not an angle unit (2 gon, 3 decimal degrees, 4 sexagesimal degrees, 5 mil)"),
        // 5. distance word with an angle unit
        (ok.replacen("31..10+", "31..12+", 1),
         "j.gsi:1: word 31 (column 74): unit code '2' is not a length unit (0, 1, 6, 7, 8)"),
        // 6. sign missing
        (ok.replacen("31..10+", "31..100", 1),
         "j.gsi:1: word 31 (column 74): sign '0' is not + or -"),
        // 7. non-digit data
        (ok.replacen("+0000000000002000", "+00000000000020O0", 1),
         "j.gsi:1: word 31 (column 74): data '00000000000020O0' is not all digits"),
        // 8. a station with no points
        (format!("*110001+000000000000ST01 {}\n*110002+000000000000ST02 {}\n{}", w16(88, '0', 1500), w16(88, '0', 1400), ok.replacen("110001", "110003", 1)),
         "j.gsi:1: station 'ST01' has no measured point (only directions, or nothing, before the next station)"),
        // 9. a point name matching no scheme (numeric convention)
        (ok.replacen("0000000000000010", "00000000XXXX5415", 1),
         "j.gsi:1: word 11 (column 2): point id 'XXXX5415' is not numeric (expected station*100000 + marker*10 + role)"),
        // 10. sexagesimal seconds of 60
        (ok.replacen("21..12+0000000001000000", "21..14+0000000001000600", 1),
         "j.gsi:1: word 21 (column 26): sexagesimal angle 10.00600 has minutes or seconds of 60 or more"),
        // 11. slope distance without a zenith angle
        (format!("*110001+0000000000000010 {} {}\n", w16(21, '2', 1_000_000), w16(31, '0', 2000)),
         "j.gsi:1: block at column 2: slope distance (word 31) needs a horizontal direction (21) and a zenith angle (22)"),
        // 12. station coordinates incomplete
        (format!("*110001+000000000000ST01 {} {}\n{ok}", w16(84, '0', 1), w16(85, '0', 1)),
         "j.gsi:1: block at column 2: station coordinates need words 84, 85 and 86; word 86 is missing"),
        // 13. a word twice in one block
        (format!("*110001+0000000000000010 {} {}\n", w16(21, '2', 1), w16(21, '2', 2)),
         "j.gsi:1: word 21 (column 50): a second word 21 in one block"),
        // 14. a coordinate of 1e308-like size
        (format!("*110001+0000000000000010 {} {} {}\n", w16(81, '0', 9_999_999_999_999_999), w16(82, '0', 0), w16(83, '0', 0)),
         "j.gsi:1: word 81 (column 26): coordinate 1e13 m is beyond +-1e8 m: not a survey coordinate"),
        // 15. not a word index
        ("*AB0001+0000000000000010\n".to_string(),
         "j.gsi:1: word 'AB0001+0000000000000010' (column 2) does not start with a 2-digit word index"),
    ];
    assert!(cases.len() >= 10);
    for (text, want) in &cases {
        let got = match parse_gsi_points(text, Path::new(P)) {
            Err(x) => x.to_string(),
            Ok(f) => err(assemble(&f, &AssembleOptions::default())),
        };
        assert_eq!(&got, want, "for\n{text}");
    }
    assert_eq!(e(""), "j.gsi: empty file: no GSI blocks");
    assert_eq!(e("\u{feff}\n \n"), "j.gsi: empty file: no GSI blocks");
    // A byte-order mark before a valid file is accepted.
    assert_eq!(pts(&format!("\u{feff}{ok}")).records.len(), 1);
}
