//! Where the smoother's 2D error on the pyshoe-vicon trials comes from
//! (docs/results/smoother.md, "Where the 2D error comes from").
//!
//! Per trial, with the stored `zv_shoe_opt` flags and pyshoe's alignment and ARMSE:
//! - the forward and RTS 2D ARMSE;
//! - the heading error per stride: for consecutive stance midpoints whose true xy
//!   displacement is at least 0.2 m, the signed angle from the estimated to the true
//!   displacement; its least-squares line against time (drift rate \[deg/s\]);
//! - two diagnostic tracks that use the truth (labelled oracle, never a setting): the
//!   estimate rebuilt stride by stride with each stride's heading error removed
//!   ("heading oracle"), and with only the fitted linear heading drift removed
//!   ("linear-drift oracle");
//! - the leading stance (samples, s) and its mean angular rate along gravity \[deg/s\],
//!   what an initial-stand-still gyro bias would remove; the net and total yaw turned
//!   \[deg\]; the error on stance and on swing samples;
//! - oracles (truth used, diagnostics only): the best constant rotation of the aligned
//!   track, the least-squares rotation + scale about the start and scale alone (the
//!   per-trial alignment angle, extra rotation and scale on stderr).
//!
//! `cargo run --release -p footmark-ins --example smoother_diag [-- rts|none]`

use footmark_ins::ekf::{self, EkfConfig, Smoother};
use footmark_ins::eval::{armse, pyshoe_align, to_pyshoe_output_frame, Dims};
use footmark_io::read_pyshoe_mat;
use footmark_testdata::shared_dir;
use nalgebra::{Rotation2, Vector2, Vector3};

/// Midpoints of the runs of zero-velocity samples.
fn stance_mids(zv: &[bool]) -> Vec<usize> {
    let mut out = vec![];
    let mut start = None;
    for (k, &z) in zv.iter().enumerate() {
        match (z, start) {
            (true, None) => start = Some(k),
            (false, Some(s)) => {
                out.push((s + k - 1) / 2);
                start = None;
            }
            _ => {}
        }
    }
    if let Some(s) = start {
        out.push((s + zv.len() - 1) / 2);
    }
    out
}

fn angle(from: Vector2<f64>, to: Vector2<f64>) -> f64 {
    let cross = from.x * to.y - from.y * to.x;
    cross.atan2(from.dot(&to))
}

/// The estimate rebuilt stride by stride: the part from stance midpoint i to i+1 turned
/// by `theta(i)` about midpoint i and joined to the rebuilt track; samples before the first
/// midpoint unchanged, after the last one shifted with it.
fn rebuilt(
    est: &[Vector3<f64>],
    mids: &[usize],
    theta: impl Fn(usize) -> f64,
) -> Vec<Vector3<f64>> {
    let mut out = est.to_vec();
    let mut offset = Vector2::zeros();
    let mut last = mids.first().copied().unwrap_or(est.len());
    for (i, w) in mids.windows(2).enumerate() {
        let (a, b) = (w[0], w[1]);
        let r = Rotation2::new(theta(i));
        let base_e = est[a].xy();
        let base_new = base_e + offset;
        for k in a..b {
            let xy = base_new + r * (est[k].xy() - base_e);
            out[k] = Vector3::new(xy.x, xy.y, est[k].z);
        }
        offset = base_new + r * (est[b].xy() - base_e) - est[b].xy();
        last = b;
    }
    for k in last..est.len() {
        let xy = est[k].xy() + offset;
        out[k] = Vector3::new(xy.x, xy.y, est[k].z);
    }
    out
}

fn main() {
    let smoother = match std::env::args().nth(1).as_deref() {
        Some("none") => Smoother::None,
        _ => Smoother::Rts,
    };
    let dir = shared_dir().join("data/pyshoe-vicon");
    let mut files: Vec<_> = std::fs::read_dir(&dir)
        .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|x| x == "mat"))
        .collect();
    files.sort();
    let cfg = EkfConfig::footmark();
    let mut sums = [0.0f64; 11];
    println!(
        "{:<22} {:>5} {:>6} {:>7} {:>7} {:>8} {:>8} {:>8} {:>6} {:>9} {:>9} {:>8} {:>8} {:>8} {:>7} {:>7}",
        "trial", "half", "dur_s", "fwd2d", "est2d", "hdg_orc", "lin_orc", "drift", "rms_hd", "lead_s", "lead_wz", "net_yaw", "tot_yaw", "hd_err", "stance", "swing" 
    );
    for (pos, f) in files.iter().enumerate() {
        let t = read_pyshoe_mat(f).unwrap_or_else(|e| panic!("{}: {e}", f.display()));
        let zv = &t.zv["zv_shoe_opt"];
        let truth = t.log.truth().expect("truth");
        let fwd = ekf::run(&t.log, zv, &cfg).expect("forward");
        let est = ekf::smoother::run_with(&t.log, zv, &cfg, smoother).expect("smoother");
        let score = |p: &[Vector3<f64>]| {
            let a = pyshoe_align(&to_pyshoe_output_frame(p), truth).expect("align");
            (armse(&a.estimate, &a.truth, Dims::Two).expect("armse"), a)
        };
        let (f2, _) = score(&fwd.positions());
        let (e2, al) = score(&est.positions());
        let mids: Vec<usize> = stance_mids(zv)
            .into_iter()
            .filter(|&k| truth[k].iter().all(|x| x.is_finite()))
            .collect();
        let time = t.log.t();
        let mut strides = vec![];
        for w in mids.windows(2) {
            let de = al.estimate[w[1]].xy() - al.estimate[w[0]].xy();
            let dt = al.truth[w[1]].xy() - al.truth[w[0]].xy();
            if dt.norm() >= 0.2 && de.norm() > 0.0 {
                strides.push(Some((0.5 * (time[w[0]] + time[w[1]]), angle(de, dt))));
            } else {
                strides.push(None);
            }
        }
        let pts: Vec<(f64, f64)> = strides.iter().flatten().copied().collect();
        let (slope, icpt) = if pts.len() >= 2 {
            let n = pts.len() as f64;
            let mt = pts.iter().map(|p| p.0).sum::<f64>() / n;
            let ma = pts.iter().map(|p| p.1).sum::<f64>() / n;
            let sxx = pts.iter().map(|p| (p.0 - mt).powi(2)).sum::<f64>();
            let sxy = pts.iter().map(|p| (p.0 - mt) * (p.1 - ma)).sum::<f64>();
            let s = if sxx > 0.0 { sxy / sxx } else { 0.0 };
            (s, ma - s * mt)
        } else {
            (0.0, 0.0)
        };
        let rms_hd = if pts.is_empty() {
            0.0
        } else {
            (pts.iter().map(|p| p.1 * p.1).sum::<f64>() / pts.len() as f64).sqrt()
        };
        let orc = rebuilt(&al.estimate, &mids, |i| strides[i].map_or(0.0, |s| s.1));
        let lin = rebuilt(&al.estimate, &mids, |i| {
            let tm = 0.5 * (time[mids[i]] + time[mids[i + 1]]);
            icpt + slope * tm
        });
        let mean_angle = if pts.is_empty() {
            0.0
        } else {
            pts.iter().map(|p| p.1).sum::<f64>() / pts.len() as f64
        };
        let cst = rebuilt(&al.estimate, &mids, |_| mean_angle);
        sums[8] += armse(&cst, &al.truth, Dims::Two).expect("armse");
        // least-squares complex factor c (rotation and scale about the origin) and the
        // real one (scale only) taking the aligned estimate's xy onto the truth's
        let (mut num_re, mut num_im, mut den) = (0.0, 0.0, 0.0);
        for (e, t) in al.estimate.iter().zip(&al.truth) {
            if t.iter().all(|x| x.is_finite()) {
                num_re += e.x * t.x + e.y * t.y;
                num_im += e.x * t.y - e.y * t.x;
                den += e.x * e.x + e.y * e.y;
            }
        }
        let apply = |re: f64, im: f64| -> Vec<Vector3<f64>> {
            al.estimate
                .iter()
                .map(|e| Vector3::new(re * e.x - im * e.y, im * e.x + re * e.y, e.z))
                .collect()
        };
        let (cre, cim) = (num_re / den, num_im / den);
        sums[9] += armse(&apply(cre, cim), &al.truth, Dims::Two).expect("armse");
        sums[10] += armse(&apply(cre, 0.0), &al.truth, Dims::Two).expect("armse");
        eprintln!(
            "{} alignment sample {} ({}), angle {:.2} deg, best extra rotation {:.2} deg, scale {:.4}",
            f.display(),
            al.align_index,
            if zv[al.align_index] { "stance" } else { "swing" },
            al.angle_rad.to_degrees(),
            cim.atan2(cre).to_degrees(),
            (cre * cre + cim * cim).sqrt()
        );
        let o2 = armse(&orc, &al.truth, Dims::Two).expect("armse");
        let l2 = armse(&lin, &al.truth, Dims::Two).expect("armse");
        // leading stance and its rate along gravity
        let lead = zv.iter().take_while(|&&z| z).count().max(1);
        let g = t.log.accel()[..lead]
            .iter()
            .fold(Vector3::zeros(), |s, a| s + a);
        let w = t.log.gyro()[..lead]
            .iter()
            .fold(Vector3::zeros(), |s, a| s + a)
            / lead as f64;
        let wz = w.dot(&g.normalize());
        // net and total yaw turned by the estimate [deg] (navigation-frame rate about z)
        let (mut net, mut total) = (0.0f64, 0.0f64);
        for k in 1..est.states.len() {
            let dq = est.states[k - 1].q.inverse() * est.states[k].q;
            let w_nav = est.states[k - 1].q * dq.scaled_axis();
            net += w_nav.z;
            total += w_nav.z.abs();
        }
        // error on stance and on swing samples
        let err2 = |k: usize, d: isize| -> Option<f64> {
            let j = k as isize + d;
            if j < 0 || j as usize >= al.truth.len() {
                return None;
            }
            let tr = al.truth[j as usize];
            tr.iter()
                .all(|x| x.is_finite())
                .then(|| ((al.estimate[k] - tr).xy().norm_squared() / 2.0).sqrt())
        };
        let mean_of = |it: &mut dyn Iterator<Item = f64>| {
            let (s, n) = it.fold((0.0, 0usize), |(s, n), x| (s + x, n + 1));
            s / n.max(1) as f64
        };
        let st2 = mean_of(&mut (0..zv.len()).filter(|&k| zv[k]).filter_map(|k| err2(k, 0)));
        let sw2 = mean_of(&mut (0..zv.len()).filter(|&k| !zv[k]).filter_map(|k| err2(k, 0)));
        sums[4] += st2;
        sums[5] += sw2;
        let half = if pos % 2 == 0 { "A" } else { "B" };
        let name = f
            .file_stem()
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or_default();
        println!(
            "{name:<22} {half:>5} {:>6.1} {f2:>7.4} {e2:>7.4} {o2:>8.4} {l2:>8.4} {:>8.4} {:>6.2} {:>9.2} {:>9.4} {:>8.0} {:>8.0} {:>8.2} {st2:>7.4} {sw2:>7.4}",
            t.log.duration_s(),
            slope.to_degrees(),
            rms_hd.to_degrees(),
            lead as f64 / 200.0,
            wz.to_degrees(),
            net.to_degrees(),
            total.to_degrees(),
            (slope * t.log.duration_s()).to_degrees()
        );
        sums[0] += f2;
        sums[1] += e2;
        sums[2] += o2;
        sums[3] += l2;
    }
    let n = files.len() as f64;
    println!(
        "mean: forward {:.4}  {smoother:?} {:.4}  heading oracle {:.4}  linear-drift oracle {:.4}  stance {:.4} swing {:.4}  constant-rotation oracle {:.4}  rotation+scale oracle {:.4}  scale oracle {:.4}",
        sums[0] / n,
        sums[1] / n,
        sums[2] / n,
        sums[3] / n,
        sums[4] / n,
        sums[5] / n,
        sums[8] / n,
        sums[9] / n,
        sums[10] / n
    );
}
