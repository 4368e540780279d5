//! What `caustic merge` is given, turned into shard parts: files and folders (a folder stands for
//! the files in it, not those in its sub-folders), each file mapped to the part it belongs to
//! (`part.exr`, or its `part.mlt.ron`, `part.passes.ron` or `part.sums`), and a part recognised by
//! the record beside it, not by its name. Everything else is skipped, and each skip says why.

use crate::mlt::shard as mlt_shard;
use crate::render::shard as pass_shard;
use anyhow::{bail, Context, Result};
use std::path::{Path, PathBuf};

/// A shard part: its image path and the record read from beside it.
pub enum Part {
    /// A Metropolis shard.
    Mlt(PathBuf, Box<mlt_shard::ShardRecord>),
    /// A `pt` or `bdpt` shard.
    Passes(PathBuf, pass_shard::PassShardRecord),
}

impl Part {
    /// The part's image.
    pub fn path(&self) -> &Path {
        match self {
            Part::Mlt(p, _) | Part::Passes(p, _) => p,
        }
    }
}

/// The parts found, and the files skipped with the reason.
pub struct Found {
    /// The parts, in the order given (a folder's in name order), each once.
    pub parts: Vec<Part>,
    /// (file, why it is not a part).
    pub skipped: Vec<(PathBuf, String)>,
}

/// The image a file belongs to, when its name says it can belong to a part.
fn part_image(path: &Path) -> Option<PathBuf> {
    let name = path.file_name()?.to_str()?;
    for suffix in [".mlt.ron", ".passes.ron", ".sums"] {
        if let Some(stem) = name.strip_suffix(suffix) {
            return Some(path.with_file_name(format!("{stem}.exr")));
        }
    }
    name.ends_with(".exr").then(|| path.to_path_buf())
}

/// Why a file that is not a part was skipped.
fn skip_reason(path: &Path) -> String {
    let name = path.file_name().and_then(|n| n.to_str()).unwrap_or("");
    let why = if path.is_dir() {
        "a folder (the parts of a folder given are its own files, not its sub-folders')"
    } else if name.ends_with(".png") {
        "a PNG preview"
    } else if name.ends_with(".ckpt") {
        "a checkpoint: its shard is unfinished (complete it with --resume)"
    } else if name.ends_with(".report.txt") {
        "a report"
    } else {
        "not a shard part's image, record or sums"
    };
    why.to_string()
}

/// The files `inputs` stand for: files as given, a folder's files in name order.
fn files(inputs: &[PathBuf]) -> Result<Vec<PathBuf>> {
    let mut out = Vec::new();
    for input in inputs {
        if input.is_dir() {
            let mut entries: Vec<PathBuf> = std::fs::read_dir(input)
                .with_context(|| format!("cannot read folder {}", input.display()))?
                .map(|e| e.map(|e| e.path()))
                .collect::<std::io::Result<_>>()
                .with_context(|| format!("cannot read folder {}", input.display()))?;
            entries.sort();
            out.extend(entries);
        } else if input.exists() {
            out.push(input.clone());
        } else {
            bail!("{} does not exist", input.display());
        }
    }
    Ok(out)
}

/// Reads the record beside `image`: None when there is none.
fn read_part(image: &Path) -> Result<Option<Part>> {
    let mlt_record = mlt_shard::paths(image).0;
    if mlt_record.exists() {
        return Ok(Some(Part::Mlt(image.to_path_buf(), Box::new(mlt_shard::read_record(image)?))));
    }
    match pass_shard::read_record(image) {
        Some(rec) => Ok(Some(Part::Passes(image.to_path_buf(), rec?))),
        None => Ok(None),
    }
}

/// The parts among `inputs`, and the files skipped.
pub fn find(inputs: &[PathBuf]) -> Result<Found> {
    let mut found = Found { parts: Vec::new(), skipped: Vec::new() };
    let mut images: Vec<PathBuf> = Vec::new();
    for file in files(inputs)? {
        match part_image(&file).filter(|_| file.is_file()) {
            Some(image) if images.contains(&image) => {}
            Some(image) => match read_part(&image)? {
                Some(part) => {
                    images.push(image);
                    found.parts.push(part);
                }
                None => found.skipped.push((
                    file,
                    format!(
                        "no shard record ({} or {}) beside it: not a shard part",
                        mlt_shard::paths(&image).0.display(),
                        pass_shard::record_path(&image).display()
                    ),
                )),
            },
            None => {
                let why = skip_reason(&file);
                found.skipped.push((file, why));
            }
        }
    }
    Ok(found)
}
