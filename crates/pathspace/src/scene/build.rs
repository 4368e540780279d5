//! Assembles a [`Scene`] from shapes, materials and lights.

use super::{RenderSettings, Scene, SceneInput, ShapeInfo};
use crate::camera::Camera;
use crate::color::{is_black, Rgb};
use crate::geometry::{Geometry, Primitive, Sphere, Triangle, VertexAttributes};
use crate::lights::{AreaLight, Light};
use crate::materials::Material;
use crate::sampling::Distribution1d;
use crate::textures::MaterialTextures;
use glam::{Vec2, Vec3};

struct PendingArea {
    shape: u32,
    emission: Rgb,
    two_sided: bool,
}

/// Collects a scene's parts, then builds the BVH and the light distribution.
#[derive(Default)]
pub struct SceneBuilder {
    prims: Vec<Primitive>,
    /// The triangles' shading normals and texture coordinates, out of line.
    attrs: VertexAttributes,
    materials: Vec<Material>,
    textures: Vec<Option<MaterialTextures>>,
    warnings: Vec<String>,
    shapes: Vec<ShapeInfo>,
    /// The primitives of each emissive shape (None for the others: only area lights need the list).
    shape_prims: Vec<Option<Vec<u32>>>,
    areas: Vec<PendingArea>,
    other_lights: Vec<Light>,
    dropped_triangles: usize,
    inputs: Vec<SceneInput>,
}

impl std::fmt::Debug for SceneBuilder {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("SceneBuilder").field("prims", &self.prims.len()).finish()
    }
}

impl SceneBuilder {
    /// An empty scene.
    pub fn new() -> Self {
        Self::default()
    }

    /// Adds a material; returns its index.
    pub fn add_material(&mut self, m: Material) -> u32 {
        self.add_textured_material(m, MaterialTextures::default())
    }

    /// Adds a material whose parameters `textures` feed at each hit; returns its index.
    pub fn add_textured_material(&mut self, m: Material, textures: MaterialTextures) -> u32 {
        self.materials.push(m);
        self.textures.push((!textures.is_empty()).then_some(textures));
        (self.materials.len() - 1) as u32
    }

    /// Records a warning for [`Scene::warnings`].
    pub fn warn(&mut self, message: String) {
        self.warnings.push(message);
    }

    /// Records a file the load read, for [`Scene::inputs`] (named relative to `base_dir`, the scene
    /// file's folder).
    pub fn record_input(&mut self, base_dir: &std::path::Path, path: &std::path::Path) {
        self.inputs.push(SceneInput::new(base_dir, path));
    }

    fn new_shape(&mut self, material: u32, emission: Rgb, two_sided: bool) -> u32 {
        let shape = self.shapes.len() as u32;
        self.shapes.push(ShapeInfo { material, light: None });
        self.shape_prims.push((!is_black(emission)).then(Vec::new));
        if !is_black(emission) {
            self.areas.push(PendingArea { shape, emission, two_sided });
        }
        shape
    }

    fn push_prim(&mut self, shape: u32, p: Primitive) {
        if let Some(list) = &mut self.shape_prims[shape as usize] {
            list.push(self.prims.len() as u32);
        }
        self.prims.push(p);
    }

    /// Adds a triangle mesh shape (positions and optional per-vertex shading normals per triangle).
    /// Degenerate triangles (zero area, non-finite vertices) are dropped and counted. Returns the shape.
    pub fn add_triangles(
        &mut self,
        triangles: impl IntoIterator<Item = ([Vec3; 3], Option<[Vec3; 3]>)>,
        material: u32,
        emission: Rgb,
        two_sided_emission: bool,
    ) -> u32 {
        let tris = triangles.into_iter().map(|(p, n)| (p, n, None));
        self.add_mesh_triangles(tris, material, emission, two_sided_emission)
    }

    /// [`SceneBuilder::add_triangles`] with optional per-vertex texture coordinates (dropped, for
    /// that triangle, when not all finite).
    pub fn add_mesh_triangles(
        &mut self,
        triangles: impl IntoIterator<Item = ([Vec3; 3], Option<[Vec3; 3]>, Option<[Vec2; 3]>)>,
        material: u32,
        emission: Rgb,
        two_sided_emission: bool,
    ) -> u32 {
        let shape = self.new_shape(material, emission, two_sided_emission);
        for (p, n, uv) in triangles {
            let n = n.filter(|n| n.iter().all(|v| v.is_finite() && v.length_squared() > 0.0));
            let uv = uv.filter(|uv| uv.iter().all(|v| v.is_finite()));
            if Triangle::new(p, shape).is_degenerate() {
                self.dropped_triangles += 1;
            } else {
                let tri = self.attrs.triangle(p, shape, n, uv);
                self.push_prim(shape, Primitive::Triangle(tri));
            }
        }
        shape
    }

    /// Adds an analytic sphere shape. Returns the shape.
    pub fn add_sphere(
        &mut self,
        center: Vec3,
        radius: f32,
        material: u32,
        emission: Rgb,
        two_sided_emission: bool,
    ) -> u32 {
        let shape = self.new_shape(material, emission, two_sided_emission);
        self.push_prim(shape, Primitive::Sphere(Sphere { center, radius, shape }));
        shape
    }

    /// Adds a point or spot light.
    pub fn add_light(&mut self, light: Light) {
        self.other_lights.push(light);
    }

    /// Degenerate triangles dropped so far.
    pub fn dropped_triangles(&self) -> usize {
        self.dropped_triangles
    }

    /// Builds the BVH and lights.
    pub fn build(mut self, camera: Camera, settings: RenderSettings) -> Scene {
        self.inputs.sort();
        self.inputs.dedup();
        let geometry = Geometry::with_attributes(std::mem::take(&mut self.prims), std::mem::take(&mut self.attrs));
        let mut lights = Vec::new();
        for a in &self.areas {
            let prims = self.shape_prims[a.shape as usize].take().unwrap_or_default();
            if prims.is_empty() {
                continue;
            }
            self.shapes[a.shape as usize].light = Some(lights.len() as u32);
            lights.push(Light::Area(AreaLight::new(a.shape, a.emission, a.two_sided, prims, &geometry)));
        }
        lights.extend(self.other_lights);
        let sphere = crate::lights::SceneSphere::around(geometry.bounds());
        for l in &mut lights {
            l.set_scene_sphere(sphere);
        }
        let environment = (0..lights.len() as u32).filter(|&i| is_environment(&lights[i as usize])).collect();
        let powers: Vec<f32> = lights.iter().map(|l| l.power(&geometry)).collect();
        let mut casters = crate::integrators::manifold::Casters::new(&geometry, &self.materials, &self.shapes);
        casters.pick_lights(&lights, &geometry);
        Scene {
            camera,
            casters,
            geometry,
            materials: self.materials,
            textures: self.textures,
            warnings: self.warnings,
            shapes: self.shapes,
            light_distribution: Distribution1d::new(&powers),
            lights,
            settings,
            dropped_triangles: self.dropped_triangles,
            sphere,
            environment,
            inputs: self.inputs,
        }
    }
}

/// Lights at infinity that a ray can see (all but the directional light's delta direction).
fn is_environment(l: &Light) -> bool {
    l.is_infinite() && !l.is_delta()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::lights::PointLight;
    use glam::Mat3;

    #[test]
    fn lights_are_chosen_in_proportion_to_power() {
        let mut b = SceneBuilder::new();
        let m = b.add_material(Material::Diffuse(crate::materials::Diffuse { albedo: Rgb::splat(0.5) }));
        // A 1 x 1 square emitting 2: power pi * 1 * 2 = 2 pi; a point light of intensity 1: 4 pi.
        let sq = [Vec3::ZERO, Vec3::X, Vec3::new(1.0, 1.0, 0.0), Vec3::Y];
        b.add_triangles([([sq[0], sq[1], sq[2]], None), ([sq[0], sq[2], sq[3]], None)], m, Rgb::splat(2.0), false);
        b.add_triangles([([sq[0], sq[1], sq[1]], None)], m, Rgb::ZERO, false);
        b.add_light(Light::Point(PointLight { position: Vec3::Z, intensity: Rgb::ONE }));
        let cam = Camera {
            position: Vec3::Z,
            rotation: Mat3::IDENTITY,
            tan_half_fov: 1.0,
            width: 1,
            height: 1,
            lens_radius: 0.0,
            focus_distance: 1.0,
            filter: Default::default(),
        };
        let scene = b.build(cam, RenderSettings::default());
        assert_eq!(scene.dropped_triangles, 1);
        assert_eq!(scene.lights.len(), 2);
        assert!((scene.light_distribution.pmf(0) - 1.0 / 3.0).abs() < 1e-6);
        assert!((scene.light_distribution.pmf(1) - 2.0 / 3.0).abs() < 1e-6);
    }
}
