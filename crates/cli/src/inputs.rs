//! The files a scene's load read besides the scene file (meshes and their MTL files, image textures,
//! environment maps: [`pathspace::scene::Scene::inputs`]), hashed, so that a checkpoint and the shard
//! records of a render refuse to be resumed or merged once one of them has changed, naming the file.
//!
//! Each file is named relative to the scene file's folder (the same on every machine holding that
//! folder) and hashed with FNV-1a 64 over its bytes, like the scene file. A checkpoint stores one
//! fingerprint entry per file (`contents of textures/tiles.png (FNV-1a)`); a shard record lists
//! them as (name, hash) pairs in `inputs`.

use anyhow::{Context, Result};
use pathspace::scene::Scene;

/// (name, FNV-1a 64 of the bytes) of every file the scene's load read, sorted by name.
pub fn hashes(scene: &Scene) -> Result<Vec<(String, u64)>> {
    scene
        .inputs
        .iter()
        .map(|i| {
            let bytes = std::fs::read(&i.path).with_context(|| format!("cannot read {}", i.path.display()))?;
            Ok((i.name.clone(), crate::mlt::shard::fnv1a(&bytes)))
        })
        .collect()
}

/// The fingerprint entry name of the file `name`.
pub fn entry_name(name: &str) -> String {
    format!("contents of {name} (FNV-1a)")
}

/// What differs between two records' files, naming the first file concerned; None when they agree.
pub fn difference(a: &[(String, u64)], b: &[(String, u64)]) -> Option<String> {
    for (name, h) in a {
        match b.iter().find(|(n, _)| n == name) {
            Some((_, g)) if g == h => {}
            Some(_) => return Some(format!("contents of {name}")),
            None => return Some(format!("the files read ({name} is in one record only)")),
        }
    }
    let only = b.iter().find(|(n, _)| !a.iter().any(|(m, _)| m == n))?;
    Some(format!("the files read ({} is in one record only)", only.0))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn differences_name_the_file() {
        let a = vec![("sky.exr".to_string(), 1), ("tiles.png".to_string(), 2)];
        assert_eq!(difference(&a, &a), None);
        let mut b = a.clone();
        b[1].1 = 3;
        assert_eq!(difference(&a, &b).as_deref(), Some("contents of tiles.png"));
        assert!(difference(&a, &a[..1]).unwrap().contains("tiles.png is in one record only"));
        assert!(difference(&a[..1], &a).unwrap().contains("tiles.png is in one record only"));
    }
}
