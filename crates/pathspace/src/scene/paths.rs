//! Where a scene may read meshes from: inside the scene file's folder only, unless the caller allows
//! otherwise ([`super::LoadOptions::allow_outside_paths`]). A path is outside when it is absolute (or
//! has a drive prefix), when its `..` steps climb past the folder, or when it resolves (through
//! symbolic links) to a file outside the folder's resolved location.

use std::path::{Component, Path};

/// Why `rel` (as written in the scene) leaves `base`, or None when it stays inside.
pub fn escapes(base: &Path, rel: &Path) -> Option<String> {
    let mut depth = 0i64;
    for c in rel.components() {
        match c {
            Component::Prefix(_) | Component::RootDir => return Some("is an absolute path".into()),
            Component::ParentDir => {
                depth -= 1;
                if depth < 0 {
                    return Some("climbs out of the scene's folder with `..`".into());
                }
            }
            Component::Normal(_) => depth += 1,
            Component::CurDir => {}
        }
    }
    // Symbolic links: compare resolved locations when both exist (a missing file is reported later).
    let (Ok(root), Ok(full)) = (
        std::fs::canonicalize(if base.as_os_str().is_empty() { Path::new(".") } else { base }),
        std::fs::canonicalize(base.join(rel)),
    ) else {
        return None;
    };
    (!full.starts_with(&root))
        .then(|| format!("resolves (through a symbolic link) to {}, outside the scene's folder", full.display()))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn inside_and_outside() {
        let base = Path::new("/nonexistent-caustic-base");
        assert!(escapes(base, Path::new("meshes/a.obj")).is_none());
        assert!(escapes(base, Path::new("meshes/../a.obj")).is_none());
        assert!(escapes(base, Path::new("./a.obj")).is_none());
        assert!(escapes(base, Path::new("../a.obj")).unwrap().contains(".."));
        assert!(escapes(base, Path::new("meshes/../../etc/passwd")).unwrap().contains(".."));
        assert!(escapes(base, Path::new("/etc/passwd")).unwrap().contains("absolute"));
    }
}
