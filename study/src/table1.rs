//! The Table I sweep on simulated motion-capture sessions (the demo's tuning step): per
//! subject and motion (walk, run), the SHOE statistic against the simulated foot-speed
//! truth, the F-beta curve over the paper's log grid (Fig. 5c, 5d) and its optimum
//! (Table I); for subject 1 walking, also the foot speed (Fig. 5b) and the INS against
//! the truth (Fig. 5a).

use crate::{Result, StudyError};
use footmark_ins::detect::{decide, Detector, Threshold};
use footmark_ins::tune::{LogGrid, MocapDetector, MocapTruth, Motion as TuneMotion, Sweep};
use footmark_reports::fscore::ThresholdSweep;
use footmark_reports::mocap::MocapFigure;
use footmark_reports::speed::SpeedFigure;
use footmark_reports::tables::SubjectGamma;
use footmark_reports::{InsVariant, Motion};
use footmark_sim::{mocap_options, mocap_session, MotionType, SimTrial, Subject};

/// The sweep's settings.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Table1Config {
    /// Simulated subjects 1..=subjects (seeded).
    pub subjects: usize,
    /// Seed of the sessions.
    pub seed: u64,
    /// The detector (the paper's sliding SHOE).
    pub detector: Detector,
    /// Thresholds searched (the paper's log grid).
    pub grid: LogGrid,
}

impl Table1Config {
    /// The paper's detector and grid for `subjects` subjects.
    pub fn paper(subjects: usize, seed: u64) -> Self {
        Self {
            subjects,
            seed,
            detector: Detector::paper(),
            grid: LogGrid::paper(),
        }
    }
}

/// Table I, the F-beta sweeps and Fig. 5a, 5b of the simulated sessions.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Table1Study {
    /// One row per subject.
    pub table1: Vec<SubjectGamma>,
    /// One sweep per subject and motion.
    pub sweeps: Vec<ThresholdSweep>,
    /// Fig. 5b: the first 8 s of subject 1's walking foot speed.
    pub speed: Option<SpeedFigure>,
    /// Fig. 5a: the INS on subject 1's walk with its optimal gamma, against the truth.
    pub mocap: Option<MocapFigure>,
}

/// Runs the sweep.
pub fn table1_sweep(c: &Table1Config) -> Result<Table1Study> {
    let mut out = Table1Study::default();
    let options = mocap_options();
    for id in 1..=c.subjects {
        let subject = Subject::seeded(id, c.seed);
        let mut gammas = SubjectGamma {
            subject: id.to_string(),
            walk: None,
            run: None,
        };
        for (motion, tm, mt) in [
            (Motion::Walking, TuneMotion::Walking, MotionType::Walking),
            (Motion::Running, TuneMotion::Running, MotionType::Running),
        ] {
            let session = mocap_session(&subject, mt, c.seed);
            let sim =
                (session.simulate(&options)).map_err(StudyError::simulating(session.name()))?;
            let what = session.name();
            let (sweep, truth, stat, gamma) = session_sweep(c, &sim, id, motion, tm, &what)?;
            if motion == Motion::Running {
                gammas.run = Some(gamma);
            } else {
                gammas.walk = Some(gamma);
            }
            out.sweeps.push(sweep);
            if id == 1 && motion == Motion::Walking {
                let d = footmark_ins::tune::defaults(tm)?;
                out.speed = Some(speed_figure(&sim, &truth, d.speed_threshold_mps, id));
                out.mocap = Some(mocap_figure(&sim, &stat, gamma, id)?);
            }
        }
        out.table1.push(gammas);
    }
    Ok(out)
}

/// One session's sweep, its truth, statistic and optimal gamma.
fn session_sweep(
    c: &Table1Config,
    sim: &SimTrial,
    id: usize,
    motion: Motion,
    tm: TuneMotion,
    what: &str,
) -> Result<(ThresholdSweep, MocapTruth, Vec<f64>, f64)> {
    let d = footmark_ins::tune::defaults(tm)?;
    let truth = MocapDetector::new(d.speed_threshold_mps)?
        .truth(&sim.log)
        .map_err(StudyError::mocap_truth(what))?;
    let stat = (c.detector.statistic(&sim.log)).map_err(|source| StudyError::SessionStatistic {
        what: what.to_string(),
        source,
    })?;
    let sweep = Sweep::new(&stat, &truth.zv, d.beta2)?;
    let pts = sweep.grid(&c.grid)?;
    let best = sweep.grid_optimum(&c.grid)?;
    let s = ThresholdSweep {
        subject: id.to_string(),
        motion,
        beta2: d.beta2,
        gamma: pts.iter().map(|p| p.gamma).collect(),
        precision: pts.iter().map(|p| p.precision).collect(),
        recall: pts.iter().map(|p| p.recall).collect(),
        f_beta: pts.iter().map(|p| p.f_beta).collect(),
    };
    Ok((s, truth, stat, best.gamma))
}

fn speed_figure(sim: &SimTrial, truth: &MocapTruth, threshold: f64, id: usize) -> SpeedFigure {
    let t = sim.log.t();
    let t0 = t.first().copied().unwrap_or(0.0);
    let n = t.iter().take_while(|x| **x - t0 <= 8.0).count();
    SpeedFigure {
        trial: format!("simulated subject {id}, walk"),
        t: t[..n].to_vec(),
        speed_mps: truth.speed_mps[..n].to_vec(),
        speed_threshold_mps: threshold,
    }
}

fn mocap_figure(sim: &SimTrial, stat: &[f64], gamma: f64, id: usize) -> Result<MocapFigure> {
    let zv = decide(stat, &Threshold::Fixed(gamma))?;
    let traj = footmark_ins::ekf::run(&sim.log, &zv, &footmark_ins::ekf::EkfConfig::paper())
        .map_err(|source| StudyError::MocapIns { source })?;
    let est: Vec<_> = traj.states.iter().map(|s| s.p).collect();
    let truth_p = sim.log.truth().map(|p| p.to_vec()).unwrap_or_default();
    let al = footmark_ins::eval::pyshoe_align(&est, &truth_p)?;
    Ok(MocapFigure {
        trial: format!("simulated subject {id}, walk"),
        truth: al.truth,
        estimate: al.estimate,
        variant: InsVariant::Walk,
    })
}
