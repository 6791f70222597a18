//! `footmark points`: what a survey file says, point by point (id, station, reduced
//! coordinates, raw observations, marker and role by the naming scheme, words ignored),
//! to check a file before a survey run. Also the naming-scheme flags shared with
//! `footmark survey`.

use super::common::print_json;
use super::common::NameFile;
use footmark_survey::point_report::PointReport;
use footmark_survey::points::{
    read_point_file, Kind, NamePattern, NameScheme, DEFAULT_ROLE_SPELLINGS,
};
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
    /// Survey file: GSI-8 or GSI-16, LandXML, Sokkia SDR33/SDR2x, Carlson RW5, Nikon RAW,
    /// Topcon GTS-7 text or GTS-2xx raw data, Trimble JobXML, Leica IDEX (each from the
    /// content), or observation CSV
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

pub fn run(a: Args) -> anyhow::Result<()> {
    let scheme = a.naming.scheme()?;
    let pf = read_point_file(&a.file)?;
    let out = a.out.as_ref().map(|p| p.display().to_string());
    let report = PointReport::new(&pf, &scheme, a.file.display().to_string(), out);
    if let Some(out) = &a.out {
        report.write_csv(out).name_file(out)?;
    }
    if a.json {
        return print_json(&serde_json::to_value(&report)?);
    }
    print_text(&report)?;
    Ok(())
}

/// The text report: one line per record, then what `footmark survey` will meet.
fn print_text(r: &PointReport) -> anyhow::Result<()> {
    let unknown: usize = r.unknown_records.iter().map(|u| u.count).sum();
    outln!(
        "{}: {}, {} station(s), {} point(s), {} direction(s), {} unknown record(s)",
        r.file,
        r.file_format,
        r.stations.len(),
        r.points,
        r.directions,
        unknown
    )?;
    for w in &r.warnings {
        outln!("  warning: {w}")?;
    }
    for row in &r.records {
        outln!("{}", record_line(row))?;
    }
    if !r.ignored_words.is_empty() {
        let list: Vec<String> = (r.ignored_words.iter())
            .map(|w| format!("{:02} x{}", w.word, w.count))
            .collect();
        outln!("  ignored words: {}", list.join(", "))?;
    }
    if !r.missing_words.is_empty() {
        let list: Vec<String> = (r.missing_words.iter())
            .map(|w| format!("{:02} x{}", w.word, w.count))
            .collect();
        outln!("  missing values (dashes): {}", list.join(", "))?;
    }
    if !r.unknown_records.is_empty() {
        let list: Vec<String> = (r.unknown_records.iter())
            .map(|u| format!("{} x{}", u.record, u.count))
            .collect();
        outln!("  unknown records: {}", list.join(", "))?;
    }
    if !r.unmatched.is_empty() {
        outln!("  {} point(s) match no naming scheme", r.unmatched.len())?;
    }
    if let Some(p) = &r.survey_problem {
        outln!("  survey problem: {p}")?;
    }
    Ok(())
}

/// One record as a line of the text report.
fn record_line(r: &footmark_survey::point_report::PointRow) -> String {
    let who = match (&r.station, r.marker, &r.role) {
        (Some(st), Some(mk), Some(role)) => format!("{st} marker {mk} {role}"),
        _ if r.kind == Kind::Point => "UNMATCHED".to_string(),
        _ => String::new(),
    };
    match r.enh_m {
        Some(p) => format!(
            "  line {:>4}  {:<16} ({:.4}, {:.4}, {}) m{}{}  {who}",
            r.line,
            r.id,
            p[0],
            p[1],
            if p[2].is_nan() {
                "no height".to_string()
            } else {
                format!("{:.4}", p[2])
            },
            if r.reduced { " reduced" } else { "" },
            if r.face == Some(2) { " face II" } else { "" },
        ),
        None => format!(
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
