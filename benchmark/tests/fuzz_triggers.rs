//! Stable-Rust fuzzing of the trigger-file reader (issue 19, run by `make test`): seeded
//! random byte mutations of a valid trigger file, for a bounded time. The reader must never
//! panic; what it accepts must be finite, strictly increasing press times; what it rejects
//! must be an error that leads with the file, once, on one line.

use footmark_benchmark::triggers::parse_triggers;
use rand::{Rng, SeedableRng};
use std::path::Path;
use std::time::{Duration, Instant};

fn budget() -> Duration {
    let s: f64 = std::env::var("FOOTMARK_FUZZ_SECONDS")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(1.0);
    Duration::from_secs_f64(s)
}

#[test]
fn mutated_trigger_files_never_panic_nor_give_bad_presses() {
    let mut seed = String::from("# presses\nt\n");
    for k in 0..40 {
        seed.push_str(&format!("{:.3},press {k}\n", 3.0 + 2.5 * k as f64));
    }
    let seeds = [seed.clone(), seed.replace('\n', "\r\n")];
    let alphabet = b"0123456789+-.eE, \n\r#tNaninf\xef\xbb\xbf\xff";
    let path = Path::new("trig.csv");
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(19);
    let start = Instant::now();
    let (mut runs, mut accepted) = (0usize, 0usize);
    for s in &seeds {
        assert_eq!(parse_triggers(s, path).unwrap().len(), 40);
    }
    while start.elapsed() < budget() || runs < 200 {
        let mut bytes = seeds[runs % seeds.len()].clone().into_bytes();
        for _ in 0..rng.gen_range(1..6) {
            let at = rng.gen_range(0..bytes.len().max(1));
            match rng.gen_range(0..4) {
                0 if at < bytes.len() => bytes[at] = alphabet[rng.gen_range(0..alphabet.len())],
                1 if at < bytes.len() => {
                    bytes.remove(at);
                }
                2 => bytes.truncate(at),
                _ => bytes.insert(
                    at.min(bytes.len()),
                    alphabet[rng.gen_range(0..alphabet.len())],
                ),
            }
        }
        let text = String::from_utf8_lossy(&bytes);
        match std::panic::catch_unwind(|| parse_triggers(&text, path)) {
            Ok(Ok(p)) => {
                accepted += 1;
                assert!(!p.is_empty(), "{text:?}");
                assert!(p.iter().all(|t| t.is_finite()), "{text:?}: {p:?}");
                assert!(p.windows(2).all(|w| w[1] > w[0]), "{text:?}: {p:?}");
            }
            Ok(Err(e)) => {
                let msg = e.to_string();
                assert!(msg.starts_with("trig.csv: "), "{msg}");
                assert_eq!(msg.matches("trig.csv").count(), 1, "{msg}");
                assert_eq!(msg.lines().count(), 1, "{msg}");
            }
            Err(_) => panic!("parse_triggers panicked on {text:?}"),
        }
        runs += 1;
    }
    eprintln!("fuzz triggers: {runs} inputs, {accepted} accepted");
    assert!(accepted > 0 && accepted < runs, "{accepted} of {runs}");
}
