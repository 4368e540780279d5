//! What building a light from its description needs beyond the description: the world transform,
//! the scene file (for messages and for the files a light reads, such as an environment map), and
//! whether such files may lie outside the scene's folder.

use crate::scene::transform::Xf;
use crate::scene::SceneError;
use std::path::{Path, PathBuf};

/// The context of one light's build.
#[derive(Clone, Copy, Debug)]
pub struct LightBuild<'a> {
    /// The world transform.
    pub world: &'a Xf,
    /// The square of the world's scale (point and spot intensities are multiplied by it).
    pub s2: f32,
    /// The scene file's folder, where relative file names start.
    pub base_dir: &'a Path,
    /// The scene file, named in messages.
    pub file: &'a str,
    /// The light's field, e.g. `lights[2]`.
    pub field: &'a str,
    /// Whether files may lie outside the scene's folder.
    pub allow_outside_paths: bool,
    /// The files lights have read, for [`crate::scene::Scene::inputs`]: [`LightBuild::file_path`]
    /// adds each path it gives.
    pub reads: &'a std::cell::RefCell<Vec<PathBuf>>,
}

impl LightBuild<'_> {
    /// The path of a file the light's `sub` field names, refused when it leaves the scene's folder
    /// (unless allowed); the path is recorded as read.
    pub fn file_path(&self, name: &str, sub: &str) -> Result<PathBuf, SceneError> {
        if !self.allow_outside_paths {
            if let Some(reason) = crate::scene::paths::escapes(self.base_dir, Path::new(name)) {
                let m = format!(
                    "path \"{name}\" {reason}; files must lie inside the scene's folder (caustic render \
                     --allow-outside-paths lifts this)"
                );
                return Err(SceneError::invalid(self.file, format!("{}.{sub}", self.field), m));
            }
        }
        let path = self.base_dir.join(name);
        self.reads.borrow_mut().push(path.clone());
        Ok(path)
    }
}
