//! Writers of one simulated job in every survey format the readers take, shared by the
//! format and fuzz tests.
#![allow(dead_code)]

use footmark_survey::gsi::{PolarSetup, PolarShot};
use std::f64::consts::PI;
use std::fmt::Write as _;

/// Writes set-ups as LandXML (decimal degrees, metres) with raw observations.
pub fn landxml(setups: &[PolarSetup], unit: &str, length_m: f64) -> String {
    let mut s = String::from("<?xml version=\"1.0\"?>\n<LandXML version=\"1.2\">\n");
    let au = match unit {
        "grads" => 200.0 / PI,
        "radians" => 1.0,
        _ => 180.0 / PI,
    };
    let linear = if length_m == 1.0 { "meter" } else { "foot" };
    let _ = writeln!(
        s,
        "<Units><Metric linearUnit=\"{linear}\" angularUnit=\"{unit}\"/></Units>"
    );
    s += "<CgPoints>\n";
    for st in setups {
        let _ = writeln!(
            s,
            "<CgPoint name=\"{}\">{:.9} {:.9} {:.9}</CgPoint>",
            st.name,
            st.enh_m[1] / length_m,
            st.enh_m[0] / length_m,
            st.enh_m[2] / length_m
        );
    }
    s += "</CgPoints>\n<Survey>\n";
    for (k, st) in setups.iter().enumerate() {
        let _ = writeln!(
            s,
            "<InstrumentSetup id=\"IS{k}\" stationName=\"{}\" instrumentHeight=\"{:.9}\"><InstrumentPoint pntRef=\"{}\"/>",
            st.name,
            st.instrument_height_m / length_m,
            st.name
        );
        for p in &st.shots {
            let _ = writeln!(
                s,
                "<RawObservation horizAngle=\"{:.12}\" zenithAngle=\"{:.12}\" slopeDistance=\"{:.9}\" targetHeight=\"{:.9}\"><TargetPoint pntRef=\"{}\"/></RawObservation>",
                p.hz_rad * au,
                p.v_rad * au,
                p.sd_m / length_m,
                p.target_height_m / length_m,
                p.id
            );
        }
        s += "</InstrumentSetup>\n";
    }
    s += "</Survey>\n</LandXML>\n";
    s
}

/// GSI's rounding of a shot (0.1 mgon, 0.1 mm), so that every format carries the same
/// values as the GSI-16 export.
pub fn rounded(setups: &[PolarSetup]) -> Vec<PolarSetup> {
    let gon = |a: f64| {
        let g = a.rem_euclid(2.0 * PI) * 200.0 / PI;
        ((g * 1e4).round() % 4e6) / 1e4 * PI / 200.0
    };
    let mm = |d: f64| (d * 1e4).round() / 1e4;
    setups
        .iter()
        .map(|s| PolarSetup {
            name: s.name.clone(),
            enh_m: s.enh_m.map(mm),
            instrument_height_m: mm(s.instrument_height_m),
            shots: s
                .shots
                .iter()
                .map(|p| PolarShot {
                    id: p.id.clone(),
                    hz_rad: gon(p.hz_rad),
                    v_rad: gon(p.v_rad),
                    sd_m: mm(p.sd_m),
                    target_height_m: mm(p.target_height_m),
                })
                .collect(),
        })
        .collect()
}

/// An SDR33 header with the unit digits `units` at columns 41-46.
pub fn sdr_header(units: &str) -> String {
    format!(
        "00NM{:<16}{:4}{:<16}{units}\n",
        "SDR33 V04-01.02", "", "01-Jan-26 00:00"
    )
}

/// Sokkia SDR33 in decimal degrees and metres (16-character fields).
pub fn sdr33(setups: &[PolarSetup]) -> String {
    let mut s = sdr_header("111111");
    let _ = writeln!(
        s,
        "01KI1{:<16}{:<6}{:<16}{:<6}11",
        "SET3X", "123456", "SET3X", "123456"
    );
    for st in setups {
        let _ = writeln!(
            s,
            "02TP{:<16}{:>16.6}{:>16.6}{:>16.6}{:>16.6}",
            st.name, st.enh_m[1], st.enh_m[0], st.enh_m[2], st.instrument_height_m
        );
        let mut ht = f64::NAN;
        for p in &st.shots {
            if p.target_height_m != ht {
                ht = p.target_height_m;
                let _ = writeln!(s, "03NM{ht:>16.6}");
            }
            let face = if p.v_rad > PI { "F2" } else { "F1" };
            let _ = writeln!(
                s,
                "09{face}{:<16}{:<16}{:>16.6}{:>16.10}{:>16.10}",
                st.name,
                p.id,
                p.sd_m,
                p.v_rad.to_degrees(),
                p.hz_rad.to_degrees()
            );
        }
    }
    s
}

/// An angle as ddd.mmss with six further digits of the second.
pub fn dms(a: f64) -> String {
    let micro = (a.to_degrees() * 3600.0 * 1e6).round() as u64;
    let (d, rest) = (micro / 3_600_000_000, micro % 3_600_000_000);
    let (m, us) = (rest / 60_000_000, rest % 60_000_000);
    format!("{d}.{m:02}{:02}{:06}", us / 1_000_000, us % 1_000_000)
}

/// Carlson RW5 in metres and ddd.mmss, faces as FD/FR angle-set records.
pub fn rw5(setups: &[PolarSetup]) -> String {
    let mut s =
        String::from("JB,NMSIM,DT01-01-2026,TM00:00:00\nMO,AD0,UN1,SF1.00000000,EC0,EO0.0,AU0\n");
    for st in setups {
        let _ = writeln!(
            s,
            "OC,OP{},N {:.6},E {:.6},EL{:.6},--station",
            st.name, st.enh_m[1], st.enh_m[0], st.enh_m[2]
        );
        let _ = writeln!(s, "BK,OP{},BP0,BS0.0000,BC0.0000", st.name);
        let mut ht = f64::NAN;
        for (k, p) in st.shots.iter().enumerate() {
            if k == 0 || p.target_height_m != ht {
                ht = p.target_height_m;
                if k == 0 {
                    let _ = writeln!(s, "LS,HI{:.6},HR{ht:.6}", st.instrument_height_m);
                } else {
                    let _ = writeln!(s, "LS,HR{ht:.6}");
                }
            }
            let kind = if p.v_rad > PI { "FR" } else { "FD" };
            let _ = writeln!(
                s,
                "{kind},OP{},FP{},AR{},ZE{},SD{:.6},--tag",
                st.name,
                p.id,
                dms(p.hz_rad),
                dms(p.v_rad),
                p.sd_m
            );
        }
    }
    s
}

/// Nikon RAW v2.00 in feet and gon.
pub fn nikon(setups: &[PolarSetup]) -> String {
    let ft = 0.3048;
    let mut s = String::from(
        "CO,Nikon RAW data format V2.00\nCO,SIM\nCO,Dist Units: Feet, Angle Units: Gons\n",
    );
    for st in setups {
        let _ = writeln!(
            s,
            "ST,{},,BS,,{:.9},0.0000,0.0000",
            st.name,
            st.instrument_height_m / ft
        );
        for p in &st.shots {
            let _ = writeln!(
                s,
                "SS,{},{:.9},{:.9},{:.10},{:.10},00:00:00,TAG",
                p.id,
                p.target_height_m / ft,
                p.sd_m / ft,
                p.hz_rad * 200.0 / PI,
                p.v_rad * 200.0 / PI
            );
        }
    }
    s
}

/// Trimble JobXML: station points as grid PointRecords, StationRecords, TargetRecords and
/// shots with a Circle (decimal degrees, metres).
pub fn jobxml(setups: &[PolarSetup]) -> String {
    let mut s = String::from(
        "<?xml version=\"1.0\"?>\n<JOBFile jobName=\"SIM\" version=\"5.6\">\n<FieldBook>\n",
    );
    let mut id = 1;
    for st in setups {
        let _ = writeln!(
            s,
            "<PointRecord ID=\"{id:08}\"><Name>{}</Name><Grid><North>{:.9}</North><East>{:.9}</East><Elevation>{:.9}</Elevation></Grid></PointRecord>",
            st.name, st.enh_m[1], st.enh_m[0], st.enh_m[2]
        );
        id += 1;
        let station = id;
        let _ = writeln!(
            s,
            "<StationRecord ID=\"{station:08}\"><StationName>{}</StationName><TheodoliteHeight>{:.9}</TheodoliteHeight><StationType>StationSetup</StationType></StationRecord>",
            st.name, st.instrument_height_m
        );
        id += 1;
        let mut target = 0;
        let mut ht = f64::NAN;
        for p in &st.shots {
            if p.target_height_m != ht {
                ht = p.target_height_m;
                target = id;
                let _ = writeln!(
                    s,
                    "<TargetRecord ID=\"{target:08}\"><TargetHeight>{ht:.9}</TargetHeight></TargetRecord>"
                );
                id += 1;
            }
            let face = if p.v_rad > PI { "Face2" } else { "Face1" };
            let _ = writeln!(
                s,
                "<PointRecord ID=\"{id:08}\"><Name>{}</Name><Code>tag</Code><StationID>{station:08}</StationID><TargetID>{target:08}</TargetID><Circle><HorizontalCircle>{:.12}</HorizontalCircle><VerticalCircle>{:.12}</VerticalCircle><EDMDistance>{:.9}</EDMDistance><Face>{face}</Face></Circle></PointRecord>",
                p.id,
                p.hz_rad.to_degrees(),
                p.v_rad.to_degrees(),
                p.sd_m
            );
            id += 1;
        }
    }
    s += "</FieldBook>\n</JOBFile>\n";
    s
}

/// Topcon GTS-7 text: `UNITS F,D` (feet, degrees ddd.mmss) when `feet`, else `UNITS M,G`
/// (metres, gon); stations with `XYZ`, a `BKB`, shots as `SS` + `SD`.
pub fn topcon(setups: &[PolarSetup], feet: bool) -> String {
    let l = if feet { 0.3048 } else { 1.0 };
    let a = |x: f64| {
        if feet {
            dms(x)
        } else {
            format!("{:.10}", x * 200.0 / PI)
        }
    };
    let mut s = format!(
        "GTS-700 v1.0\nJOB     SIM,simulated hallway\nINST    GTS-7\nUNITS   {}\n",
        if feet { "F,D" } else { "M,G" }
    );
    for st in setups {
        let _ = writeln!(
            s,
            "STN     {},{:.9},station\nXYZ     {:.9},{:.9},{:.9}\nBKB     BS,0.0000,0.0000",
            st.name,
            st.instrument_height_m / l,
            st.enh_m[0] / l,
            st.enh_m[1] / l,
            st.enh_m[2] / l
        );
        for p in &st.shots {
            let _ = writeln!(
                s,
                "SS      {},{:.9},TAG\nSD      {},{},{:.9}",
                p.id,
                p.target_height_m / l,
                a(p.hz_rad),
                a(p.v_rad),
                p.sd_m / l
            );
        }
    }
    s
}

/// Leica IDEX (as LGO and the TPS1200 export it): `UNITS` `ANGULAR DMS` and `LINEAR FEET`
/// when `feet`, else `METRE`; the station points as `FIX` rows of `POINTS` (each target's
/// row without coordinates, as the instruments write a measured point before LGO
/// computes it), then per set-up a `SETUP` block and a `SLOPE` table.
pub fn idex(setups: &[PolarSetup], feet: bool) -> String {
    let l = if feet { 0.3048 } else { 1.0 };
    let mut s = format!(
        "HEADER\n\tVERSION 1.20\n\tUNITS\n\t\tANGULAR DMS\n\t\tLINEAR  {}\n\tEND UNITS\nEND HEADER\nDATABASE\n\tPOINTS(PointNo, PointID, East, North, Elevation, Code, CLASS)\n",
        if feet { "FEET" } else { "METRE" }
    );
    let mut no = 1000;
    let mut numbers = Vec::new();
    for st in setups {
        no += 1;
        let station = no;
        let _ = writeln!(
            s,
            "\t\t{station},\t\"{}\",\t{:.9},\t{:.9},\t{:.9},\t\"\",\tFIX;",
            st.name,
            st.enh_m[0] / l,
            st.enh_m[1] / l,
            st.enh_m[2] / l
        );
        let mut targets = Vec::new();
        for p in &st.shots {
            no += 1;
            let _ = writeln!(s, "\t\t{no},\t\"{}\", , , ,\"tag\",\tMEAS;", p.id);
            targets.push(no);
        }
        numbers.push((station, targets));
    }
    s += "\tEND POINTS\nEND DATABASE\nTHEODOLITE\n\tINSTRUMENTS(Name, TheoNo, EDMNo, V_TYPE)\n\t\t\"MS50\",\t1,\t0,\tZENITH;\n\tEND INSTRUMENTS\n";
    for (st, (station, targets)) in setups.iter().zip(&numbers) {
        let _ = write!(
            s,
            "\tSETUP\n\t\tSTN_NO\t{station}\n\t\tSTN_ID\t\"{}\"\n\t\tINST_HT\t{:.9};\n\tEND SETUP\n\tSLOPE(TgtNo, TgtID, CfgNo, Hz, Vz, SDist, RefHt, Date, Ppm, ApplType, Flags)\n",
            st.name,
            st.instrument_height_m / l
        );
        for (p, no) in st.shots.iter().zip(targets) {
            let _ = writeln!(
                s,
                "\t\t{no},\t\"{}\",\t1,\t{},\t{},\t{:.9},\t{:.9},\t01-01-2026/00:00:00.0,\t0.000000,\t107,\t0000110{};",
                p.id,
                dms(p.hz_rad),
                dms(p.v_rad),
                p.sd_m / l,
                p.target_height_m / l,
                u8::from(p.v_rad > PI)
            );
        }
        s += "\tEND SLOPE\n";
    }
    s += "END THEODOLITE\n";
    s
}

/// The set-ups at the resolution of a Topcon GTS-2xx record: lengths to the millimetre,
/// angles to 1e-4 gon (`gon`) or to the arc second.
pub fn gts2xx_rounded(setups: &[PolarSetup], gon: bool) -> Vec<PolarSetup> {
    let step = if gon {
        1e-4 * PI / 200.0
    } else {
        PI / 648_000.0
    };
    let a = |x: f64| (x / step).round() * step;
    let mm = |d: f64| (d * 1e3).round() / 1e3;
    setups
        .iter()
        .map(|s| PolarSetup {
            name: s.name.clone(),
            enh_m: s.enh_m,
            instrument_height_m: mm(s.instrument_height_m),
            shots: s
                .shots
                .iter()
                .map(|p| PolarShot {
                    id: p.id.clone(),
                    hz_rad: a(p.hz_rad),
                    v_rad: a(p.v_rad),
                    sd_m: mm(p.sd_m),
                    target_height_m: mm(p.target_height_m),
                })
                .collect(),
        })
        .collect()
}

/// Topcon GTS-2xx raw data (one record a line): `_'` station records, `_+ ... ?` slope
/// distance records with the angles in 1e-4 gon (`gon`, unit letter `g`) or dddmmss
/// (`d`); values as [`gts2xx_rounded`] leaves them.
pub fn gts2xx(setups: &[PolarSetup], gon: bool) -> String {
    let angle = |x: f64| {
        if gon {
            format!("{:07}", (x * 200.0 / PI * 1e4).round() as u64)
        } else {
            let s = (x.to_degrees() * 3600.0).round() as u64;
            format!("{:03}{:02}{:02}", s / 3600, s % 3600 / 60, s % 60)
        }
    };
    let mut s = String::new();
    for st in setups {
        let _ = writeln!(s, "_'{}_(STN_){:.3}", st.name, st.instrument_height_m);
        for p in &st.shots {
            let _ = writeln!(
                s,
                "_+{}_ ?+{:08}m{}+{}{}+{:08}t60+00+00100_*TAG_,{:.3}",
                p.id,
                (p.sd_m * 1e3).round() as u64,
                angle(p.v_rad),
                angle(p.hz_rad),
                if gon { 'g' } else { 'd' },
                (p.sd_m * p.v_rad.sin().abs() * 1e3).round() as u64,
                p.target_height_m
            );
        }
    }
    s
}
