//! Stable-Rust fuzzing of the survey readers (run by `make test` through `cargo test`),
//! as io/tests/fuzz_readers.rs does for the IMU readers: seeded random mutations of a
//! simulated job written in every survey format (GSI-8, GSI-16 with station code blocks
//! and dashed values, LandXML, SDR33, RW5, Nikon RAW, Topcon GTS-7, Topcon GTS-2xx, Leica IDEX, JobXML, observation CSV), each reader for a
//! bounded time (`FOOTMARK_FUZZ_SECONDS`, default 3 s per format). A reader must never
//! panic; what it accepts must be finite and plausible, and assembling it into a survey
//! must not panic either.

use footmark_survey::gsi::{write_polar, GsiFormat};
use footmark_survey::instrument::InstrumentSpec;
use footmark_survey::points::{assemble, parse_point_text, AssembleOptions, MAX_COORDINATE_M};
use footmark_survey::sim::{polar_setups, simulate_hallway_survey};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::fmt::Write as _;
use std::panic::AssertUnwindSafe;
use std::path::Path;
use std::time::{Duration, Instant};

mod common;

fn budget() -> Duration {
    let s: f64 = std::env::var("FOOTMARK_FUZZ_SECONDS")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(3.0);
    Duration::from_secs_f64(s)
}

/// Tokens that survey readers could get wrong: huge, non-finite and dashed numbers,
/// separators, line ends, record heads of every format.
const TOKENS: &[&[u8]] = &[
    b"1e308",
    b"-1e308",
    b"NaN",
    b"inf",
    b"-0",
    b"0",
    b"",
    b"\r",
    b"\r\n",
    b"\n",
    b"\xef\xbb\xbf",
    b",",
    b"-----",
    b"+",
    b"*41",
    b"41....+00000002",
    b"83..10+00000000000-----",
    b"00NM",
    b"09F2",
    b"OC,OP",
    b"SS,",
    b"STN     ",
    b"END POINTS\n",
    b"DATABASE\n",
    b"\tEND SETUP\n",
    b"SLOPE(TgtNo, Hz, Vz)\n",
    b"STN_NO\t",
    b"_+",
    b"_'",
    b"_ ?+",
    b"_*",
    b"\nSD      ",
    b"UNITS   F,G\n",
    b"CO,Nikon RAW data format V2.00\n",
    b"<RawObservation horizAngle=\"1\">",
    b"59.6060",
    b"99999999999999999999",
    b"\xc3\xa9",
];

/// One random mutation of `seed`.
fn mutate(rng: &mut ChaCha8Rng, seed: &[u8]) -> Vec<u8> {
    let mut b = seed.to_vec();
    for _ in 0..rng.gen_range(1..=4) {
        if b.is_empty() {
            b.push(rng.gen());
            continue;
        }
        let at = rng.gen_range(0..b.len());
        match rng.gen_range(0..6) {
            0 => b[at] ^= 1 << rng.gen_range(0..8),
            1 => b[at] = rng.gen(),
            2 => {
                let end = (at + rng.gen_range(1..64)).min(b.len());
                b.drain(at..end);
            }
            3 => {
                let t = TOKENS[rng.gen_range(0..TOKENS.len())];
                b.splice(at..at, t.iter().copied());
            }
            4 => {
                let end = (at + rng.gen_range(1..32)).min(b.len());
                let copy = b[at..end].to_vec();
                let to = rng.gen_range(0..b.len());
                b.splice(to..to, copy);
            }
            _ => b.truncate(at),
        }
    }
    b
}

/// Reads mutated inputs for the budget; a panic saves the input and fails.
fn fuzz(name: &str, file: &str, seed: &[u8]) {
    let path = Path::new(file);
    let read = |bytes: &[u8]| -> bool {
        let Ok(text) = std::str::from_utf8(bytes) else {
            return false;
        };
        let Ok(pf) = parse_point_text(text, path) else {
            return false;
        };
        for r in &pf.records {
            if let Some(p) = r.enh_m {
                assert!(
                    p[0].is_finite() && p[1].is_finite(),
                    "{name}: non-finite plan position accepted: {r:?}"
                );
                assert!(
                    p.iter()
                        .all(|v| v.is_nan() || v.abs() <= MAX_COORDINATE_M * 2.0),
                    "{name}: implausible coordinate accepted: {r:?}"
                );
            }
        }
        let _ = assemble(&pf, &AssembleOptions::default());
        true
    };
    assert!(read(seed), "{name}: the unmutated seed was rejected");
    let mut rng = ChaCha8Rng::seed_from_u64(0x27);
    let start = Instant::now();
    let (mut runs, mut accepted) = (0usize, 0usize);
    while start.elapsed() < budget() || runs < 50 {
        let input = mutate(&mut rng, seed);
        match std::panic::catch_unwind(AssertUnwindSafe(|| read(&input))) {
            Ok(ok) => accepted += usize::from(ok),
            Err(_) => {
                let dump = std::env::temp_dir().join(format!("footmark-fuzz-survey-{name}.bin"));
                let _ = std::fs::write(&dump, &input);
                panic!(
                    "{name}: reader panicked on input saved to {}",
                    dump.display()
                );
            }
        }
        runs += 1;
    }
    eprintln!("fuzz {name}: {runs} inputs, {accepted} accepted");
    assert!(accepted > 0, "{name}: no mutated input was accepted");
}

/// One simulated set-up sequence (two stations, both faces), GSI-rounded.
fn job() -> Vec<footmark_survey::gsi::PolarSetup> {
    let sim = simulate_hallway_survey(7, &InstrumentSpec::ms50());
    let mut setups = common::rounded(&polar_setups(&sim, &sim.forward, true).unwrap());
    setups.truncate(2);
    setups
}

fn gsi(format: GsiFormat) -> Vec<u8> {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("j.gsi");
    write_polar(&job(), format, &p).unwrap();
    std::fs::read(p).unwrap()
}

#[test]
fn fuzz_gsi_readers() {
    fuzz("gsi8", "j.gsi", &gsi(GsiFormat::Gsi8));
    // GSI-16 with a station code block, a target-height code block and dashed words.
    let mut text = String::from_utf8(gsi(GsiFormat::Gsi16)).unwrap();
    text.insert_str(
        0,
        "*410001+0000000000000002 42....+000000000000CODE 43....+0000000000001500\n*410002+0000000000000003 42....+000000000000.000\n*110003+0000000000000099 81..10+0000000000001000 82..10+0000000000001000 83..10+00000000000-----\n",
    );
    fuzz("gsi16", "j.gsi", text.as_bytes());
}

#[test]
fn fuzz_landxml_reader() {
    fuzz(
        "landxml",
        "j.xml",
        common::landxml(&job(), "grads", 1.0).as_bytes(),
    );
}

#[test]
fn fuzz_sdr_reader() {
    fuzz("sdr33", "j.sdr", common::sdr33(&job()).as_bytes());
}

#[test]
fn fuzz_rw5_reader() {
    fuzz("rw5", "j.rw5", common::rw5(&job()).as_bytes());
}

#[test]
fn fuzz_nikon_reader() {
    fuzz("nikon", "j.raw", common::nikon(&job()).as_bytes());
}

#[test]
fn fuzz_jobxml_reader() {
    fuzz("jobxml", "j.jxl", common::jobxml(&job()).as_bytes());
}

#[test]
fn fuzz_csv_reader() {
    let mut csv = String::from("station,marker,role,x_m,y_m,z_m\n");
    for (k, role) in ["origin", "x1", "x2", "y1", "y2"].iter().enumerate() {
        csv += &format!(
            "S1,1,{role},{}.5,2.25,-1.0\nS1,2,{role},{}.5,5.25,-1.0\n",
            k, k
        );
    }
    fuzz("csv", "j.csv", csv.as_bytes());
}

#[test]
fn fuzz_topcon_reader() {
    fuzz("topcon", "j.gt7", common::topcon(&job(), false).as_bytes());
    fuzz(
        "topcon-ft",
        "j.gt7",
        common::topcon(&job(), true).as_bytes(),
    );
}

#[test]
fn fuzz_idex_reader() {
    // Set-ups and SLOPE observations (metres; feet), and a coordinates-only export.
    fuzz("idex", "j.idx", common::idex(&job(), false).as_bytes());
    fuzz("idex-ft", "j.idx", common::idex(&job(), true).as_bytes());
    let mut s = String::from("HEADER\n UNITS\n  LINEAR METRE\n END UNITS\nEND HEADER\nDATABASE\n POINTS(PointNo, PointID, East, North, Elevation, Code)\n");
    for (k, st) in job().iter().enumerate() {
        let _ = writeln!(
            s,
            "  {k}, \"{}\", {:.6}, {:.6}, {:.6}, \"stn\";",
            st.name, st.enh_m[0], st.enh_m[1], st.enh_m[2]
        );
    }
    s += " END POINTS\nEND DATABASE\n";
    fuzz("idex-points", "j.idx", s.as_bytes());
}

#[test]
fn fuzz_gts2xx_reader() {
    for gon in [true, false] {
        let text = common::gts2xx(&common::gts2xx_rounded(&job(), gon), gon);
        fuzz(
            if gon { "gts2xx-gon" } else { "gts2xx-dms" },
            "j.210",
            text.as_bytes(),
        );
    }
}
