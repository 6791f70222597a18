//! `footmark tags`: printable tag36h11 sheets (SVG and PDF at true size).

use crate::json_out::print_json;
use anyhow::Context;
use footmark_tags::family::parse_id_list;
use footmark_tags::SheetSpec;
use serde_json::json;
use std::path::PathBuf;

#[derive(clap::Args, Debug)]
#[command(
    after_help = "Example:\n  footmark tags --ids 0-5 --size 0.28 --out sheets/\n\nWrites tag36h11-<id>.svg and tag36h11-<id>.pdf per id: the tag at true size (SIZE = edge of the\nblack square), the survey points (origin corner O, edge points X1 X2 Y1 Y2), the marker axes,\nthe id and a scale bar. Print at 100 % and check the scale bar with a ruler."
)]
pub struct Args {
    /// Tag ids: a list of numbers and ranges, e.g. `0-5` or `0-2,7`
    #[arg(long, default_value = "0")]
    pub ids: String,
    /// Edge of the tag's black square \[m\]
    #[arg(long, default_value_t = 0.28)]
    pub size: f64,
    /// Output folder (created if needed)
    #[arg(long)]
    pub out: PathBuf,
    /// Print one JSON object on stdout
    #[arg(long)]
    pub json: bool,
}

pub fn run(a: Args) -> anyhow::Result<()> {
    let ids = parse_id_list(&a.ids).context("--ids")?;
    let spec = SheetSpec::with_size(a.size);
    let files = spec
        .write(&ids, &a.out)
        .with_context(|| format!("writing sheets into {}", a.out.display()))?;
    let (w, h) = spec.page_mm();
    if a.json {
        print_json(&json!({
            "out": a.out.display().to_string(),
            "size_m": a.size,
            "page_mm": [w, h],
            "sheets": files,
        }))
    } else {
        for f in &files {
            outln!("tag {:>3}: {}  {}", f.id, f.svg.display(), f.pdf.display())?;
        }
        outln!(
            "page {w:.1} x {h:.1} mm, black square {:.1} mm",
            a.size * 1000.0
        )?;
        Ok(())
    }
}
