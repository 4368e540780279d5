//! The scene: what a RON file describes, checked and loaded into geometry, materials, lights and a
//! camera ready to render.

mod build;
pub mod check;
pub mod desc;
mod error;
mod fov_axis;
mod load;
pub mod mesh;
pub mod normals;
pub(crate) mod paths;
pub mod ply;
#[cfg(test)]
mod tests;
pub mod transform;
pub mod validate;
pub mod variants;

pub use build::SceneBuilder;
pub use desc::SceneDesc;
pub use error::SceneError;
pub use load::{
    build_scene, load_scene, load_scene_str, load_scene_str_with, load_scene_with, parse_scene_str, LoadOptions,
};
pub(crate) use paths::escapes as path_escapes;

use crate::camera::Camera;
use crate::color::Rgb;
use crate::geometry::{Geometry, Ray, SurfaceHit};
use crate::lights::Light;
use crate::materials::Material;
use crate::sampling::Distribution1d;

/// What each shape of the scene is made of.
#[derive(Clone, Copy, Debug)]
pub struct ShapeInfo {
    /// Index into [`Scene::materials`].
    pub material: u32,
    /// Index into [`Scene::lights`] when the shape emits.
    pub light: Option<u32>,
}

/// Render settings a scene file may carry; the command line overrides them.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RenderSettings {
    /// Longest path, in bounces (1 = direct lighting only). Default 16.
    pub max_depth: u32,
    /// Samples per pixel. Default 64.
    pub spp: u32,
    /// Seed of every random number. Default 0.
    pub seed: u64,
    /// Where the path tracer and BDPT use specular manifold sampling: Auto (the default: point and
    /// spot lights, and area lights small seen from the casters), On or Off. Resolved for a scene by
    /// [`ManifoldSettings::resolve`](crate::integrators::manifold::ManifoldSettings::resolve).
    pub manifold: crate::integrators::manifold::ManifoldMode,
}

impl Default for RenderSettings {
    fn default() -> Self {
        Self { max_depth: 16, spp: 64, seed: 0, manifold: crate::integrators::manifold::ManifoldMode::Auto }
    }
}

/// A scene ready to render.
#[derive(Debug)]
pub struct Scene {
    /// The camera.
    pub camera: Camera,
    /// All primitives and their BVH.
    pub geometry: Geometry,
    /// Materials, indexed by [`ShapeInfo::material`] (textured parameters hold placeholders: use
    /// [`Scene::material`] at a hit).
    pub materials: Vec<Material>,
    /// The textures of each material, indexed alike (None: untextured).
    pub textures: Vec<Option<crate::textures::MaterialTextures>>,
    /// Problems found while loading that do not stop a render (suspicious file normals, ...), each
    /// naming the shape and file; `caustic render` prints them before rendering.
    pub warnings: Vec<String>,
    /// Shapes, indexed by [`SurfaceHit::shape`].
    pub shapes: Vec<ShapeInfo>,
    /// Lights (area lights first, one per emissive shape, then point and spot lights).
    pub lights: Vec<Light>,
    /// Light choice in proportion to power.
    pub light_distribution: Distribution1d,
    /// Settings from the scene file.
    pub settings: RenderSettings,
    /// Degenerate triangles dropped while loading.
    pub dropped_triangles: usize,
    /// The specular shapes that manifold sampling solves chains on.
    pub casters: crate::integrators::manifold::Casters,
    /// The sphere around the geometry that lights at infinity emit through.
    pub sphere: crate::lights::SceneSphere,
    /// Indices of the environment lights (environment map, constant), which escaped rays see.
    pub environment: Vec<u32>,
    /// Every file the load read besides the scene file (meshes, their MTL files, image textures,
    /// environment maps), each once, sorted by name: what a render's checkpoint and shard records
    /// must find unchanged.
    pub inputs: Vec<SceneInput>,
}

/// A file a scene's load read besides the scene file itself.
#[derive(Clone, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub struct SceneInput {
    /// Its path relative to the scene file's folder (the same on every machine that holds the
    /// scene's folder), or the path read when the file lies outside that folder.
    pub name: String,
    /// The path it was read from.
    pub path: std::path::PathBuf,
}

impl SceneInput {
    /// The input read from `path`, named relative to the scene's folder `base_dir`.
    pub fn new(base_dir: &std::path::Path, path: &std::path::Path) -> Self {
        let rel = path.strip_prefix(base_dir).unwrap_or(path);
        let name = rel.components().map(|c| c.as_os_str().to_string_lossy().into_owned()).collect::<Vec<_>>();
        Self { name: name.join("/"), path: path.to_path_buf() }
    }
}

impl Scene {
    /// Closest hit along the ray.
    #[inline]
    pub fn intersect(&self, ray: &Ray) -> Option<SurfaceHit> {
        self.geometry.intersect(ray)
    }

    /// True when something blocks the ray before its t_max.
    #[inline]
    pub fn occluded(&self, ray: &Ray) -> bool {
        self.geometry.occluded(ray)
    }

    /// The material at a hit: its shape's material with any textured parameters looked up at the
    /// hit's uv (see [`crate::textures::MaterialTextures`]).
    #[inline]
    pub fn material(&self, hit: &SurfaceHit) -> Material {
        let i = self.shapes[hit.shape as usize].material as usize;
        let m = self.materials[i];
        match self.textures.get(i) {
            Some(Some(t)) => t.apply(m, hit.uv),
            _ => m,
        }
    }

    /// `f` of the material at a hit, without copying the material when it has no textures (for the
    /// questions a path asks of every vertex again and again, such as whether it is a delta lobe).
    #[inline]
    pub fn with_material<R>(&self, hit: &SurfaceHit, f: impl FnOnce(&Material) -> R) -> R {
        let i = self.shapes[hit.shape as usize].material as usize;
        match self.textures.get(i) {
            Some(Some(t)) => f(&t.apply(self.materials[i], hit.uv)),
            _ => f(&self.materials[i]),
        }
    }

    /// The area light of a hit's shape, with its index, if the shape emits.
    #[inline]
    pub fn area_light(&self, hit: &SurfaceHit) -> Option<(u32, &crate::lights::AreaLight)> {
        let i = self.shapes[hit.shape as usize].light?;
        match &self.lights[i as usize] {
            Light::Area(a) => Some((i, a)),
            _ => None,
        }
    }

    /// Radiance arriving from infinity along unit direction `wi` (a ray that escaped the scene
    /// travelling along `wi`): the sum over the environment lights.
    pub fn escaped(&self, wi: glam::Vec3) -> Rgb {
        self.environment.iter().fold(Rgb::ZERO, |a, &i| a + self.lights[i as usize].radiance_from(wi))
    }

    /// Density per solid angle, summed over the environment lights and weighted by their choice
    /// probabilities, of next-event estimation choosing the direction `wi`: the light density that
    /// MIS weighs an escaped ray against.
    pub fn pdf_escaped(&self, wi: glam::Vec3) -> f32 {
        self.environment
            .iter()
            .map(|&i| self.light_distribution.pmf(i as usize) * self.lights[i as usize].pdf_direction(wi).0)
            .sum()
    }

    /// Radiance emitted by the hit surface towards `w` (unit, pointing away from the surface).
    #[inline]
    pub fn emitted(&self, hit: &SurfaceHit, w: glam::Vec3) -> Rgb {
        self.area_light(hit).map_or(Rgb::ZERO, |(_, l)| l.le(hit.ng, w))
    }
}
