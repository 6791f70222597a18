//! `footmark points`: what a survey file says, point by point (id, station, reduced
//! coordinates, raw observations, marker and role by the naming scheme, words ignored),
//! to check a file before a survey run. Also the naming-scheme flags shared with
//! `footmark survey`.

use super::common::print_json;
use super::common::NameFile;
use footmark_survey::atomic::write_atomic;
use footmark_survey::points::{
    read_point_file, AssembleOptions, Kind, NamePattern, NameScheme, DEFAULT_ROLE_SPELLINGS,
};
use serde_json::json;
use std::path::PathBuf;

/// How point ids become station, marker and role (GSI and LandXML files).
#[derive(clap::Args, Debug, Clone)]
pub struct Naming {
    /// Point-name pattern with {station}, {marker}, {role}, e.g. `M{marker}-{role}`
    /// (default: the numeric convention station*100000 + marker*10 + role)
    #[arg(long, value_name = "PATTERN")]
    pub names: Option<String>,
    /// Spellings of the roles origin,x1,x2,y1,y2 in --names
    #[arg(long, default_value = DEFAULT_ROLE_SPELLINGS, value_name = "O,X1,X2,Y1,Y2")]
    pub roles: String,
    /// Mapping CSV `point_id,marker,role[,station]` instead of a pattern
    #[arg(long, value_name = "CSV", conflicts_with = "names")]
    pub name_map: Option<PathBuf>,
}

impl Naming {
    /// The naming scheme of the flags.
    pub fn scheme(&self) -> anyhow::Result<NameScheme> {
        Ok(match (&self.names, &self.name_map) {
            (_, Some(p)) => NameScheme::load_mapping(p)?,
            (Some(pat), None) => NameScheme::Pattern(
                NamePattern::new(pat, &self.roles).map_err(|m| anyhow::anyhow!("--names: {m}"))?,
            ),
            (None, None) => NameScheme::Numeric,
        })
    }
}

#[derive(clap::Args, Debug)]
#[command(
    after_help = "Example:\n  footmark points job.gsi --names 'M{marker}-{role}' --roles O,X1,X2,Y1,Y2 --out points.csv --json"
)]
pub struct Args {
    /// Survey file: GSI-8 or GSI-16 (from the content), LandXML, or observation CSV
    pub file: PathBuf,
    #[command(flatten)]
    pub naming: Naming,
    /// Write one row per point and direction as CSV
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Print one JSON object on stdout
    #[arg(long)]
    pub json: bool,
}

fn opt_num(v: Option<f64>) -> String {
    v.map_or(String::new(), |x| format!("{x:.9}"))
}

pub fn run(a: Args) -> anyhow::Result<()> {
    let scheme = a.naming.scheme()?;
    let pf = read_point_file(&a.file)?;
    let opt = AssembleOptions {
        scheme: scheme.clone(),
        allow_unmatched: true,
        ..AssembleOptions::default()
    };
    // Marker and role per record (where the scheme matches).
    let resolved: Vec<Option<(String, u32, String)>> = pf
        .records
        .iter()
        .map(|r| {
            if pf.format == "CSV" {
                let (m, role) = r.id.split_once('.')?;
                return Some((
                    r.setup.map(|k| pf.setups[k].name.clone())?,
                    m.parse().ok()?,
                    role.to_string(),
                ));
            }
            let (st, m, role) = scheme.resolve(&r.id).ok()?;
            let st = footmark_survey::points::station_name(&pf, r, st, &scheme);
            Some((st, m, role.to_string()))
        })
        .collect();
    let unmatched: Vec<_> = pf
        .records
        .iter()
        .zip(&resolved)
        .filter(|(r, m)| m.is_none() && r.kind == Kind::Point)
        .map(|(r, _)| json!({"line": r.line, "id": r.id, "reason": scheme.resolve(&r.id).err()}))
        .collect();
    // Repeats and station checks, as `footmark survey` will see them.
    let assembled = if pf.format == "CSV" {
        None
    } else {
        Some(footmark_survey::points::assemble(&pf, &opt))
    };
    let records: Vec<_> = pf
        .records
        .iter()
        .zip(&resolved)
        .map(|(r, m)| {
            json!({
                "line": r.line, "id": r.id, "kind": r.kind,
                "station": m.as_ref().map(|x| x.0.clone())
                    .or_else(|| r.setup.map(|k| pf.setups[k].name.clone())),
                "marker": m.as_ref().map(|x| x.1), "role": m.as_ref().map(|x| x.2.clone()),
                "enh_m": r.enh_m, "reduced": r.reduced, "face": r.face, "raw": r.raw,
                "attributes": r.attributes.iter().map(|(wi, t)| json!({"word": wi, "text": t})).collect::<Vec<_>>(),
            })
        })
        .collect();
    if let Some(out) = &a.out {
        write_atomic(out, |w| {
            writeln!(w, "line,id,kind,station,marker,role,e_m,n_m,h_m,reduced,face,hz_rad,v_rad,sd_m,hd_m,dh_m,target_height_m")?;
            for (r, m) in pf.records.iter().zip(&resolved) {
                let st = m
                    .as_ref()
                    .map(|x| x.0.clone())
                    .or_else(|| r.setup.map(|k| pf.setups[k].name.clone()))
                    .unwrap_or_default();
                let kind = match r.kind {
                    Kind::Point => "point",
                    Kind::Direction => "direction",
                    Kind::Empty => "empty",
                };
                let e = |k: usize| opt_num(r.enh_m.map(|x| x[k]));
                writeln!(
                    w,
                    "{},{},{kind},{st},{},{},{},{},{},{},{},{},{},{},{},{},{:.9}",
                    r.line,
                    r.id,
                    m.as_ref().map_or(String::new(), |x| x.1.to_string()),
                    m.as_ref().map_or(String::new(), |x| x.2.clone()),
                    e(0),
                    e(1),
                    e(2),
                    r.reduced,
                    r.face.map_or(String::new(), |f| f.to_string()),
                    opt_num(r.raw.hz_rad),
                    opt_num(r.raw.v_rad),
                    opt_num(r.raw.sd_m),
                    opt_num(r.raw.hd_m),
                    opt_num(r.raw.dh_m),
                    r.raw.target_height_m
                )?;
            }
            Ok(())
        })
        .name_file(out)?;
    }
    let points = pf.records.iter().filter(|r| r.kind == Kind::Point).count();
    let directions = pf
        .records
        .iter()
        .filter(|r| r.kind == Kind::Direction)
        .count();
    let (repeats, problem) = match &assembled {
        Some(Ok(x)) => (serde_json::to_value(&x.repeats)?, None),
        Some(Err(e)) => (json!([]), Some(e.to_string())),
        None => (json!([]), None),
    };
    let v = json!({
        "file": a.file.display().to_string(),
        "format": pf.format,
        "stations": pf.setups,
        "points": points,
        "directions": directions,
        "records": records,
        "unmatched": unmatched,
        "repeated_points": repeats,
        "ignored_words": pf.ignored_words.iter().map(|(wi, n)| json!({"word": wi, "count": n})).collect::<Vec<_>>(),
        "survey_problem": problem,
        "out": a.out.as_ref().map(|p| p.display().to_string()),
    });
    if a.json {
        return print_json(&v);
    }
    println!(
        "{}: {}, {} station(s), {points} point(s), {directions} direction(s)",
        a.file.display(),
        pf.format,
        pf.setups.len()
    );
    for (r, m) in pf.records.iter().zip(&resolved) {
        let who = match m {
            Some((st, mk, role)) => format!("{st} marker {mk} {role}"),
            None if r.kind == Kind::Point => "UNMATCHED".to_string(),
            None => String::new(),
        };
        match r.enh_m {
            Some(p) => println!(
                "  line {:>4}  {:<16} ({:.4}, {:.4}, {:.4}) m{}{}  {who}",
                r.line,
                r.id,
                p[0],
                p[1],
                p[2],
                if r.reduced { " reduced" } else { "" },
                if r.face == Some(2) { " face II" } else { "" },
            ),
            None => println!(
                "  line {:>4}  {:<16} {} (kept, not a point)",
                r.line,
                r.id,
                match r.kind {
                    Kind::Direction => "direction only",
                    _ => "no observation",
                }
            ),
        }
    }
    if !pf.ignored_words.is_empty() {
        let list: Vec<String> = pf
            .ignored_words
            .iter()
            .map(|(wi, n)| format!("{wi:02} x{n}"))
            .collect();
        println!("  ignored words: {}", list.join(", "));
    }
    if !unmatched.is_empty() {
        println!("  {} point(s) match no naming scheme", unmatched.len());
    }
    if let Some(p) = problem {
        println!("  survey problem: {p}");
    }
    Ok(())
}
