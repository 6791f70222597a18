//! `footmark survey` and `footmark points` on real instrument formats, as a user runs them.

mod common;
use common::{footmark, run_err, run_json};

#[test]
fn simulated_gsi16_polar_job_gives_the_csv_survey_and_points_lists_it() {
    let d = tempfile::tempdir().unwrap();
    let dir = d.path();
    run_json(
        footmark()
            .args([
                "simulate",
                "--scenario",
                "survey",
                "--seed",
                "4",
                "--json",
                "--out",
            ])
            .arg(dir),
    );
    let index = footmark_study::simulate::read_index(&dir.join("survey.json")).unwrap();
    let footmark_study::simulate::SimIndex::Survey(index) = index else {
        panic!("survey.json is not a survey index: {index:?}")
    };
    assert!(index.files.iter().any(|f| f == "forward.gsi"), "{index:?}");
    let survey = |f: &str, b: &str, out: &str, mc: &[&str]| {
        run_json(
            footmark()
                .arg("survey")
                .arg(dir.join(f))
                .arg("--backward")
                .arg(dir.join(b))
                .args(mc)
                .args(["--json", "--out"])
                .arg(dir.join(out)),
        )
    };
    // The CSV survey with the instrument's rounding as its noise (uniform over 0.1 mgon
    // = 0.324 arc seconds and 0.1 mm: sigma = step / sqrt(12)), to bound its effect.
    let rounding = [
        "--mc-samples",
        "200",
        "--sigma-angle-arcsec",
        "0.0935",
        "--sigma-distance-mm",
        "0.02887",
        "--sigma-ppm",
        "0",
    ];
    let c = survey("forward.csv", "backward.csv", "c.json", &rounding);
    let g = survey(
        "forward.gsi",
        "backward.gsi",
        "g.json",
        &["--mc-samples", "0"],
    );
    let (mc, mg) = (
        c["markers"].as_array().unwrap(),
        g["markers"].as_array().unwrap(),
    );
    assert_eq!(mc.len(), 6);
    assert_eq!(mg.len(), 6);
    for (a, b) in mc.iter().zip(mg) {
        let d = |k: usize| a["position"][k].as_f64().unwrap() - b["position"][k].as_f64().unwrap();
        let dxy = d(0).hypot(d(1));
        let e = &a["sigma_ellipse"];
        let sxy = e["semi_major_m"]
            .as_f64()
            .unwrap()
            .hypot(e["semi_minor_m"].as_f64().unwrap());
        assert!(sxy < 0.01, "marker {}: rounding sigma {sxy} m", a["id"]);
        assert!(
            dxy <= 4.0 * sxy + 1e-9,
            "marker {}: {dxy} m against {sxy} m",
            a["id"]
        );
    }
    assert_eq!(g["repeated_points"].as_array().unwrap().len(), 0);
    assert_eq!(g["unmatched_points"].as_array().unwrap().len(), 0);
    let csv = dir.join("points.csv");
    let p = run_json(
        footmark()
            .arg("points")
            .arg(dir.join("forward.gsi"))
            .arg("--out")
            .arg(&csv)
            .arg("--json"),
    );
    assert_eq!(p["format"], "footmark-points");
    assert_eq!(p["file_format"], "GSI-16");
    assert_eq!(p["stations"].as_array().unwrap().len(), 5);
    assert_eq!(p["points"], 50);
    assert_eq!(p["records"][0]["station"], "S1");
    assert_eq!(p["records"][0]["reduced"], true);
    assert_eq!(p["survey_problem"], serde_json::Value::Null);
    let text = std::fs::read_to_string(&csv).unwrap();
    assert_eq!(text.lines().count(), 51);
    assert!(text.starts_with("line,id,kind,station,marker,role,e_m,n_m,h_m,"));
}

#[test]
fn survey_errors_name_the_file_and_place_once() {
    let d = tempfile::tempdir().unwrap();
    let bad = d.path().join("bad.csv");
    std::fs::write(
        &bad,
        "station,marker,role,x_m,y_m,z_m\nA,1,origin,1e308,0,0\n",
    )
    .unwrap();
    let out = d.path().join("m.json");
    let e = run_err(footmark().arg("survey").arg(&bad).arg("--out").arg(&out));
    let name = bad.display().to_string();
    assert_eq!(
        e,
        format!(
            "footmark: error: {name}:2: x 1e308 m is beyond +-1e8 m: not a survey coordinate\n"
        )
    );
    let missing = d.path().join("missing.gsi");
    let e = run_err(
        footmark()
            .arg("survey")
            .arg(&missing)
            .arg("--out")
            .arg(&out),
    );
    assert_eq!(e.matches(&missing.display().to_string()).count(), 1, "{e}");
    assert!(e.contains("No such file"), "{e}");
    // A marker alone at a station.
    let lone = d.path().join("lone.csv");
    let mut t = "station,marker,role,x_m,y_m,z_m\n".to_string();
    for (st, m, dx) in [("A", 1, 0.0), ("A", 2, 2.0), ("B", 3, 0.0)] {
        for (r, x, y) in [("origin", 0.0, 0.0), ("x1", 0.14, 0.0), ("y1", 0.0, 0.14)] {
            t.push_str(&format!("{st},{m},{r},{},{y},0\n", x + dx));
        }
    }
    std::fs::write(&lone, t).unwrap();
    let e = run_err(footmark().arg("survey").arg(&lone).arg("--out").arg(&out));
    assert_eq!(
        e,
        format!("footmark: error: {}: station B measured only marker 3: a station must measure at least two markers to link them\n", lone.display())
    );
    // An unknown layout key.
    let good = d.path().join("good.csv");
    let t = std::fs::read_to_string(&lone).unwrap();
    std::fs::write(
        &good,
        t.lines()
            .filter(|l| !l.starts_with("B,"))
            .map(|l| format!("{l}\n"))
            .collect::<String>(),
    )
    .unwrap();
    let layout = d.path().join("l.json");
    std::fs::write(&layout, "{\"default\": {\"origin\": [0,0,0]}, \"size\": 1}").unwrap();
    let e = run_err(
        footmark()
            .arg("survey")
            .arg(&good)
            .arg("--layout")
            .arg(&layout)
            .arg("--out")
            .arg(&out),
    );
    assert!(
        e.starts_with(&format!(
            "footmark: error: {}: invalid JSON: unknown field `size`",
            layout.display()
        )),
        "{e}"
    );
    assert_eq!(e.matches("l.json").count(), 1, "{e}");
    assert!(!out.exists());
}

#[test]
fn a_named_gsi8_job_needs_its_naming_scheme() {
    let d = tempfile::tempdir().unwrap();
    let job = d.path().join("job.gsi");
    // Two markers, three points each, GSI-8 coordinates, names M<marker>-<role>.
    let mut t = String::new();
    for (k, (name, x, y)) in [
        ("M1-O", 0, 0),
        ("M1-X1", 140, 0),
        ("M1-Y1", 0, 140),
        ("M2-O", 2000, 0),
        ("M2-X1", 2140, 0),
        ("M2-Y1", 2000, 140),
    ]
    .iter()
    .enumerate()
    {
        t.push_str(&format!(
            "11{:04}+{name:0>8} 81..00+{x:08} 82..00+{y:08} 83..00+00000000 \n",
            k + 1
        ));
    }
    std::fs::write(&job, t).unwrap();
    let out = d.path().join("m.json");
    let e = run_err(footmark().arg("survey").arg(&job).arg("--out").arg(&out));
    assert_eq!(
        e,
        format!("footmark: error: {}:1: word 11 (column 1): point id 'M1-O' is not numeric (expected station*100000 + marker*10 + role)\n", job.display())
    );
    let v = run_json(
        footmark()
            .arg("survey")
            .arg(&job)
            .args([
                "--names",
                "M{marker}-{role}",
                "--mc-samples",
                "20",
                "--json",
                "--out",
            ])
            .arg(&out),
    );
    let m = v["markers"].as_array().unwrap();
    assert_eq!(m.len(), 2);
    assert!((m[1]["position"][0].as_f64().unwrap() - 2.0).abs() < 1e-9);
    let p = run_json(footmark().arg("points").arg(&job).args(["--json"]));
    assert_eq!(p["file_format"], "GSI-8");
    assert_eq!(p["unmatched"].as_array().unwrap().len(), 6);
}

/// The GSI-16 polar job of `footmark simulate --scenario survey` rewritten as Carlson RW5
/// (gon, metres): a station block becomes OC + LS, a shot an SS record.
fn gsi_to_rw5(gsi: &str) -> String {
    let mut out = String::from("JB,NMSIM\nMO,AD0,UN1,SF1.0,EC0,EO0.0,AU1\n");
    let mut station = String::new();
    for line in gsi.lines() {
        let words: Vec<&str> = line.trim_start_matches('*').split_whitespace().collect();
        let get = |wi: &str| words.iter().find(|w| w.starts_with(wi)).copied();
        let val = |w: &str| {
            let v: f64 = w[7..].parse().unwrap();
            if &w[6..7] == "-" {
                -v
            } else {
                v
            }
        };
        let id = get("11").unwrap()[7..].trim_start_matches('0').to_string();
        if let Some(hi) = get("88") {
            station = id;
            out += &format!(
                "OC,OP{station},N 0.0,E 0.0,EL0.0\nLS,HI{:.4},HR0.0\n",
                val(hi) * 1e-4
            );
        } else {
            out += &format!(
                "SS,OP{station},FP{id},AR{:.5},ZE{:.5},SD{:.4},--tag\n",
                val(get("21").unwrap()) * 1e-5,
                val(get("22").unwrap()) * 1e-5,
                val(get("31").unwrap()) * 1e-4
            );
        }
    }
    out
}

/// The simulated GSI (gon, 1e-5 gon and 0.1 mm units) as Topcon GTS-7 text in metres and
/// gon: `STN` per station block, `SS` + `SD` per shot.
fn gsi_to_topcon(gsi: &str) -> String {
    let rw5 = gsi_to_rw5(gsi);
    let mut out = String::from("GTS-700 v1.0\nJOB     SIM\nUNITS   M,G\n");
    for line in rw5.lines() {
        let f: Vec<&str> = line.split(',').collect();
        let get = |p: &str| f.iter().find_map(|x| x.strip_prefix(p)).unwrap();
        match f[0] {
            "OC" => out += &format!("STN     {}", get("OP")),
            "LS" => out += &format!(",{}\n", get("HI")),
            "SS" => {
                out += &format!(
                    "SS      {},0.0,tag\nSD      {},{},{}\n",
                    get("FP"),
                    get("AR"),
                    get("ZE"),
                    get("SD")
                )
            }
            _ => {}
        }
    }
    out
}

/// An angle in gon as IDEX `DMS` (ddd.mmss with six further digits of the second).
fn gon_to_dms(gon: f64) -> String {
    let micro = (gon * 0.9 * 3600.0 * 1e6).round() as u64;
    let (d, rest) = (micro / 3_600_000_000, micro % 3_600_000_000);
    let (m, us) = (rest / 60_000_000, rest % 60_000_000);
    format!("{d}.{m:02}{:02}{:06}", us / 1_000_000, us % 1_000_000)
}

/// The simulated GSI as a Leica IDEX export (metres, DMS): an empty `POINTS` table, then
/// per station block a `SETUP` (station name, instrument height; no coordinates: the
/// origin of its own frame) and a `SLOPE` table of its shots.
fn gsi_to_idex(gsi: &str) -> String {
    let rw5 = gsi_to_rw5(gsi);
    let mut out = String::from("HEADER\n UNITS\n  ANGULAR DMS\n  LINEAR METRE\n END UNITS\nEND HEADER\nDATABASE\n POINTS(PointNo, PointID, East, North, Elevation, Code)\n END POINTS\nEND DATABASE\nTHEODOLITE\n");
    let mut open = false;
    for line in rw5.lines() {
        let f: Vec<&str> = line.split(',').collect();
        let get = |p: &str| f.iter().find_map(|x| x.strip_prefix(p)).unwrap();
        match f[0] {
            "OC" => {
                if open {
                    out += " END SLOPE\n";
                }
                out += &format!(" SETUP\n  STN_ID \"{}\"\n", get("OP"));
            }
            "LS" => {
                out += &format!(
                    "  INST_HT {};\n END SETUP\n SLOPE(TgtID, Hz, Vz, SDist, RefHt)\n",
                    get("HI")
                );
                open = true;
            }
            "SS" => {
                out += &format!(
                    "  \"{}\", {}, {}, {}, 0.0;\n",
                    get("FP"),
                    gon_to_dms(get("AR").parse().unwrap()),
                    gon_to_dms(get("ZE").parse().unwrap()),
                    get("SD")
                )
            }
            _ => {}
        }
    }
    out + " END SLOPE\nEND THEODOLITE\n"
}

/// The simulated GSI as Topcon GTS-2xx raw data (gon, unit letter `g`; the format's
/// resolution: 1e-4 gon and millimetres): `_'` per station block, `_+ ... ?` per shot.
fn gsi_to_gts2xx(gsi: &str) -> String {
    let rw5 = gsi_to_rw5(gsi);
    let mut out = String::new();
    let mut station = String::new();
    for line in rw5.lines() {
        let f: Vec<&str> = line.split(',').collect();
        let get = |p: &str| f.iter().find_map(|x| x.strip_prefix(p)).unwrap();
        let num = |p: &str| get(p).parse::<f64>().unwrap();
        match f[0] {
            "OC" => station = get("OP").to_string(),
            "LS" => out += &format!("_'{station}_(STN_){:.3}\n", num("HI")),
            "SS" => {
                let sd = num("SD");
                out += &format!(
                    "_+{}_ ?+{:08}m{:07}+{:07}g+{:08}t60+00+00100_*tag_,0.000\n",
                    get("FP"),
                    (sd * 1e3).round() as u64,
                    (num("ZE") * 1e4).round() as u64,
                    (num("AR") * 1e4).round() as u64,
                    (sd * 1e3).round() as u64
                )
            }
            _ => {}
        }
    }
    out
}

#[test]
fn an_rw5_export_of_the_job_gives_the_gsi_map_points_and_monte_carlo() {
    let d = tempfile::tempdir().unwrap();
    let dir = d.path();
    run_json(
        footmark()
            .args([
                "simulate",
                "--scenario",
                "survey",
                "--seed",
                "6",
                "--json",
                "--out",
            ])
            .arg(dir),
    );
    for pass in ["forward", "backward"] {
        let gsi = std::fs::read_to_string(dir.join(format!("{pass}.gsi"))).unwrap();
        std::fs::write(dir.join(format!("{pass}.rw5")), gsi_to_rw5(&gsi)).unwrap();
        std::fs::write(dir.join(format!("{pass}.gt7")), gsi_to_topcon(&gsi)).unwrap();
        std::fs::write(dir.join(format!("{pass}.idx")), gsi_to_idex(&gsi)).unwrap();
        std::fs::write(dir.join(format!("{pass}.210")), gsi_to_gts2xx(&gsi)).unwrap();
    }
    let t2 = run_json(
        footmark()
            .arg("points")
            .arg(dir.join("forward.210"))
            .arg("--json"),
    );
    assert_eq!(t2["file_format"], "Topcon GTS-2xx");
    assert_eq!(t2["stations"].as_array().unwrap().len(), 5);
    assert_eq!(t2["points"], 50);
    assert_eq!(t2["unknown_records"].as_array().unwrap().len(), 0);
    assert_eq!(t2["warnings"].as_array().unwrap().len(), 0);
    let x = run_json(
        footmark()
            .arg("points")
            .arg(dir.join("forward.idx"))
            .arg("--json"),
    );
    assert_eq!(x["file_format"], "Leica IDEX");
    assert_eq!(x["stations"].as_array().unwrap().len(), 5);
    assert_eq!(x["points"], 50);
    assert_eq!(x["unknown_records"].as_array().unwrap().len(), 0);
    assert_eq!(x["warnings"].as_array().unwrap().len(), 0);
    let t = run_json(
        footmark()
            .arg("points")
            .arg(dir.join("forward.gt7"))
            .arg("--json"),
    );
    assert_eq!(t["file_format"], "Topcon GTS-7");
    assert_eq!(t["stations"].as_array().unwrap().len(), 5);
    assert_eq!(t["points"], 50);
    assert_eq!(t["unknown_records"].as_array().unwrap().len(), 0);
    assert_eq!(t["warnings"].as_array().unwrap().len(), 0);
    let p = run_json(
        footmark()
            .arg("points")
            .arg(dir.join("forward.rw5"))
            .arg("--json"),
    );
    assert_eq!(p["file_format"], "RW5");
    assert_eq!(p["stations"].as_array().unwrap().len(), 5);
    assert_eq!(p["points"], 50);
    assert_eq!(p["unknown_records"][0]["record"], "JB");
    assert_eq!(p["warnings"].as_array().unwrap().len(), 0);
    let survey = |ext: &str| {
        run_json(
            footmark()
                .arg("survey")
                .arg(dir.join(format!("forward.{ext}")))
                .arg("--backward")
                .arg(dir.join(format!("backward.{ext}")))
                .args(["--mc-samples", "20", "--json", "--out"])
                .arg(dir.join(format!("map-{ext}.json"))),
        )
    };
    let (g, r, tg) = (survey("gsi"), survey("rw5"), survey("gt7"));
    assert_eq!(r["markers"], tg["markers"], "Topcon GTS-7 gives RW5's map");
    // Topcon GTS-2xx carries 1e-4 gon and millimetres (RW5 here 1e-5 gon and 0.1 mm).
    // Millimetre rounding on the 28 cm tags tilts each marker frame, and the chain
    // carries that along: on this job the markers move 14-29 mm, inside their 1-sigma
    // ellipses (35-171 mm); a wrong unit or angle would move them by metres.
    let tx = survey("210");
    for (a, b) in r["markers"]
        .as_array()
        .unwrap()
        .iter()
        .zip(tx["markers"].as_array().unwrap())
    {
        let d: f64 = (0..3)
            .map(|k| a["position"][k].as_f64().unwrap() - b["position"][k].as_f64().unwrap())
            .map(|x| x * x)
            .sum::<f64>()
            .sqrt();
        let sigma = a["sigma_ellipse"]["semi_major_m"].as_f64().unwrap();
        eprintln!(
            "GTS-2xx marker {}: {d:.6} m from RW5, 1-sigma {sigma:.6} m",
            a["id"]
        );
        assert!(
            d <= sigma && (a["id"] != 1 || d < 1e-9),
            "GTS-2xx marker {}: {d} m from RW5, 1-sigma {sigma} m",
            a["id"]
        );
    }
    // Leica IDEX (angles rewritten as ddd.mmss to 1e-6 arc seconds) gives RW5's map.
    let ix = survey("idx");
    for (a, b) in r["markers"]
        .as_array()
        .unwrap()
        .iter()
        .zip(ix["markers"].as_array().unwrap())
    {
        for k in 0..3 {
            let (x, y) = (
                a["position"][k].as_f64().unwrap(),
                b["position"][k].as_f64().unwrap(),
            );
            assert!((x - y).abs() < 1e-6, "IDEX marker {}: {x} vs {y}", a["id"]);
        }
        let (sa, sb) = (
            a["sigma_ellipse"]["semi_major_m"].as_f64().unwrap(),
            b["sigma_ellipse"]["semi_major_m"].as_f64().unwrap(),
        );
        assert!(
            (sa - sb).abs() <= 1e-6 + 1e-3 * sa,
            "IDEX marker {}: {sa} vs {sb}",
            a["id"]
        );
    }
    let (gm, rm) = (
        g["markers"].as_array().unwrap(),
        r["markers"].as_array().unwrap(),
    );
    assert_eq!(gm.len(), 6);
    for (a, b) in gm.iter().zip(rm) {
        for k in 0..3 {
            let (x, y) = (
                a["position"][k].as_f64().unwrap(),
                b["position"][k].as_f64().unwrap(),
            );
            assert!((x - y).abs() < 1e-6, "marker {}: {x} vs {y}", a["id"]);
        }
        let sa = a["sigma_ellipse"]["semi_major_m"].as_f64().unwrap();
        let sb = b["sigma_ellipse"]["semi_major_m"].as_f64().unwrap();
        assert!(
            (sa - sb).abs() <= 1e-6 + 1e-3 * sa,
            "marker {}: {sa} vs {sb}",
            a["id"]
        );
    }
}

#[test]
fn points_lists_leica_idex_setups_observations_and_coordinates() {
    let d = tempfile::tempdir().unwrap();
    let p = d.path().join("job.idx");
    std::fs::write(
        &p,
        "HEADER\n UNITS\n  ANGULAR DMS\n  LINEAR METRE\n END UNITS\nEND HEADER\nDATABASE\n POINTS(PointNo, PointID, East, North, Elevation, Code)\n  1, \"ST1\", 10.5, 20.25, 1.5, \"pier\";\n  2, \"OR1\", , , , \"\";\n  3, \"CP\", 1.0, 2.0, 3.0, \"\";\n  4, \"LOST\", , , , \"\";\n END POINTS\nEND DATABASE\nTHEODOLITE\n SETUP\n  STN_NO 1\n  STN_ID \"ST1\"\n  INST_HT 1.6;\n END SETUP\n SLOPE(TgtNo, TgtID, Hz, Vz, SDist, RefHt)\n  2, \"OR1\", 0.0000, 90.0000, 0.0, 0.0;\n  5, \"P1\", 90.0000, 90.0000, 4.0, 1.6;\n END SLOPE\nEND THEODOLITE\n",
    )
    .unwrap();
    let j = run_json(footmark().arg("points").arg(&p).arg("--json"));
    assert_eq!(j["file_format"], "Leica IDEX");
    // CP (given) and P1 (reduced: E 10.5 + 4, N 20.25, H 1.5 + 1.6 - 1.6); OR1 a direction.
    assert_eq!(j["points"], 2);
    assert_eq!(j["directions"], 1);
    assert_eq!(j["stations"].as_array().unwrap().len(), 1);
    assert_eq!(
        j["warnings"],
        serde_json::json!(["1 POINTS row(s) without East and North: skipped"])
    );
}
