//! Writes a long IMU CSV by repeating a real trial: for the memory and throughput figures
//! of `footmark ins` in BENCHMARKS.md (the files go under /tmp, not into the repository).
//!
//! `cargo run --release -p footmark-ins --example long_csv -- TRIAL.mat SAMPLES OUT.csv`
//!
//! Time stamps are `k / rate` with the trial's median rate; the samples are the trial's,
//! repeated (each repeat starts and ends at rest, as the trials do).

use std::io::Write;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().collect();
    if args.len() != 4 {
        return Err("usage: long_csv TRIAL.mat SAMPLES OUT.csv".into());
    }
    let log = footmark_io::read_pyshoe_mat(std::path::Path::new(&args[1]))?.log;
    let n: usize = args[2].parse()?;
    let rate = log.rate_hz().round();
    let f = std::fs::File::create(&args[3])?;
    let mut w = std::io::BufWriter::with_capacity(1 << 20, f);
    writeln!(w, "t,ax,ay,az,gx,gy,gz")?;
    for k in 0..n {
        let i = k % log.len();
        let (a, g) = (log.accel()[i], log.gyro()[i]);
        writeln!(
            w,
            "{},{},{},{},{},{},{}",
            k as f64 / rate,
            a.x,
            a.y,
            a.z,
            g.x,
            g.y,
            g.z
        )?;
    }
    w.flush()?;
    Ok(())
}
