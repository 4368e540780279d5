//! `caustic trade summary DIR`: the summary tables and the plots rebuilt from the CSVs a ladder
//! wrote, so that a scene or an integrator rerun on its own (after a new reference or a fix, say)
//! joins the other rows without rerunning them all. Where the folder also holds every integrator's
//! image at the longest budget (`<scene>-<integrator>-<budget>s.exr`, as `trade run` writes them),
//! the error pictures `<scene>-errors.png` are redrawn from them and the scene's reference.

use super::summary::write_summary;
use super::trade::{Row, CSV_HEADER, SUITE};
use super::variant::Variant;
use anyhow::{bail, Context};
use std::path::PathBuf;

/// Options of `caustic trade summary`.
#[derive(clap::Args, Debug, Clone)]
pub struct SummaryArgs {
    /// Folder holding `<scene>.csv` files; `summary.md` is written there.
    #[arg(default_value = "out/trade")]
    pub dir: PathBuf,
    /// Folders searched for the references' records (`<scene>.txt`), for their estimated errors.
    #[arg(long, value_delimiter = ',', default_value = "scenes/refs,out/bench-refs")]
    pub refs: Vec<PathBuf>,
}

/// Rows of a CSV written by [`super::trade::csv`].
pub fn parse_csv(text: &str) -> anyhow::Result<Vec<Row>> {
    let mut lines = text.lines();
    if lines.next() != Some(CSV_HEADER) {
        bail!("not a trade CSV (the header differs)");
    }
    lines
        .enumerate()
        .filter(|(_, l)| !l.trim().is_empty())
        .map(|(i, l)| {
            let f: Vec<&str> = l.split(',').collect();
            if f.len() != 11 {
                bail!("line {}: {} fields, expected 11", i + 2, f.len());
            }
            let num = |k: usize| f[k].parse::<f64>().with_context(|| format!("line {}: field {}", i + 2, k + 1));
            Ok(Row {
                scene: f[0].to_string(),
                integrator: f[1].parse().with_context(|| format!("line {}: integrator", i + 2))?,
                budget: num(2)?,
                seed: f[3].parse().with_context(|| format!("line {}: seed", i + 2))?,
                seconds: num(4)?,
                work_per_pixel: num(5)?,
                rel_mse: num(7)?,
                mean_lum: num(8)?,
                ref_mean_lum: num(9)?,
            })
        })
        .collect()
}

/// Rebuilds `summary.md` in `a.dir` from its CSVs (suite scenes first, in the suite's order).
pub fn run(a: &SummaryArgs) -> anyhow::Result<()> {
    let mut names: Vec<String> = std::fs::read_dir(&a.dir)
        .with_context(|| format!("reading {}", a.dir.display()))?
        .filter_map(|e| e.ok())
        .filter_map(|e| e.file_name().to_str().and_then(|n| n.strip_suffix(".csv")).map(str::to_string))
        .collect();
    let rank = |n: &String| SUITE.iter().position(|s| super::trade::scene_name(std::path::Path::new(s)) == *n);
    names.sort_by_key(|n| (rank(n).unwrap_or(usize::MAX), n.clone()));
    let mut all = Vec::new();
    let mut integrators: Vec<Variant> = Vec::new();
    for name in names {
        let path = a.dir.join(format!("{name}.csv"));
        let rows = parse_csv(&std::fs::read_to_string(&path)?).with_context(|| format!("{}", path.display()))?;
        for r in &rows {
            if !integrators.contains(&r.integrator) {
                integrators.push(r.integrator);
            }
        }
        let floor = a.refs.iter().find_map(|d| super::refs::recorded_error(&d.join(format!("{name}.exr"))));
        all.push((name, floor, rows));
    }
    if all.is_empty() {
        bail!("no <scene>.csv in {}", a.dir.display());
    }
    for (name, _, rows) in &all {
        super::plot::error_vs_time(&a.dir.join(format!("{name}.svg")), name, rows, &integrators)?;
        redraw_errors(a, name, rows, &integrators)?;
    }
    write_summary(&a.dir, &all, &integrators)
}

/// Redraws `<name>-errors.png` when the images of every integrator at the longest budget and the
/// reference are at hand; says which is missing otherwise.
fn redraw_errors(a: &SummaryArgs, name: &str, rows: &[Row], integrators: &[Variant]) -> anyhow::Result<()> {
    let top = rows.iter().map(|r| r.budget).fold(0.0, f64::max);
    let present: Vec<Variant> =
        integrators.iter().copied().filter(|i| rows.iter().any(|r| r.integrator == *i)).collect();
    let paths: Vec<PathBuf> = present.iter().map(|i| a.dir.join(format!("{name}-{i}-{top}s.exr"))).collect();
    let reference = a.refs.iter().map(|d| d.join(format!("{name}.exr"))).find(|p| p.exists());
    let (Some(reference), true) = (reference, paths.iter().all(|p| p.exists())) else {
        println!("{name}: error pictures not redrawn (the reference or an image at {top} s is missing)");
        return Ok(());
    };
    let read = |p: &PathBuf| pathspace::film::read_exr(p).map_err(anyhow::Error::msg);
    let (w, h, reference) = read(&reference)?;
    let mut images = Vec::new();
    for p in &paths {
        let (iw, ih, px) = read(p)?;
        anyhow::ensure!((iw, ih) == (w, h), "{} is {iw}x{ih}, the reference {w}x{h}", p.display());
        images.push(px);
    }
    let views: Vec<&[pathspace::color::Rgb]> = images.iter().map(|v| v.as_slice()).collect();
    let out = a.dir.join(format!("{name}-errors.png"));
    super::errors::write_side_by_side(&out, w, h, &reference, &views)?;
    println!("{name}: redrew {}", out.display());
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::super::trade::csv;
    use super::*;

    #[test]
    fn csv_reads_back_what_it_wrote() {
        let rows = vec![Row {
            scene: "s".into(),
            integrator: crate::integrator::Integrator::Mlt.into(),
            budget: 4.0,
            seed: 1001,
            seconds: 4.25,
            work_per_pixel: 38.0,
            rel_mse: 9.2059e-3,
            mean_lum: 0.155,
            ref_mean_lum: 0.156,
        }];
        let back = parse_csv(&csv(&rows)).unwrap();
        assert_eq!(back.len(), 1);
        let (a, b) = (&rows[0], &back[0]);
        assert_eq!((&a.scene, &a.integrator, a.budget, a.seed), (&b.scene, &b.integrator, b.budget, b.seed));
        assert!((a.rel_mse - b.rel_mse).abs() < 1e-9 && (a.mean_lum - b.mean_lum).abs() < 1e-9);
        assert!(parse_csv("a,b\n").is_err());
        assert!(parse_csv(&format!("{CSV_HEADER}\ns,pt,1\n")).is_err());
    }
}
