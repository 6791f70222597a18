//! `footmark points`: what a survey file says, point by point (id, station, reduced
//! coordinates, raw observations, marker and role by the naming scheme, words ignored),
//! to check a file before a survey run. Also the naming-scheme flags shared with
//! `footmark survey`.

use super::common::print_json;
use super::common::NameFile;
use footmark_survey::point_report::PointReport;
use footmark_survey::points::{read_point_file, NamePattern, NameScheme, DEFAULT_ROLE_SPELLINGS};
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
    outln!("{}", report.text())
}
