//! Loading a scene file: read, parse (RON), validate, then build with [`SceneBuilder`].
//!
//! An optional world transform moves the whole scene, camera included, as a change of units: the
//! rendered image does not change (point and spot intensities are scaled by the square of the scale
//! so their irradiance is unchanged; radiance needs no change).

use super::desc::{self, rgb, CameraDesc, MaterialDesc, SceneDesc, ShapeDesc};
use super::mesh::{self, Origin};
use super::normals::NormalsDesc;
use super::transform::{self, Xf};
use super::validate::validate;
use super::{Scene, SceneBuilder, SceneError};
use crate::camera::Camera;
use crate::color::Rgb;
use crate::textures::{build_texture, ImageCache, MaterialTextures, TextureOrigin, TextureSlot};
use glam::{DMat3, DMat4, DVec3, Mat4};
use std::collections::HashMap;
use std::path::Path;

/// Options for [`load_scene_with`].
#[derive(Clone, Copy, Debug)]
pub struct LoadOptions {
    /// Applied after every object's own transform, to shapes, lights and camera alike. Must be
    /// invertible and affine; a similarity (uniform scale) when the scene has spheres.
    pub world_transform: Mat4,
    /// Let mesh paths leave the scene's folder (absolute paths, `..` past it, symbolic links out of
    /// it). False by default: a scene file then cannot make the renderer read arbitrary files.
    pub allow_outside_paths: bool,
    /// Largest OBJ file, in bytes, checked before it is read. Default [`MAX_MESH_BYTES`].
    pub max_mesh_bytes: u64,
    /// Largest number of triangles over all meshes of the scene, counted from the OBJ's face lines
    /// before tobj allocates them. Default [`MAX_TRIANGLES`].
    pub max_triangles: u64,
}

/// Default largest OBJ file: 2 GiB.
pub const MAX_MESH_BYTES: u64 = 2 << 30;
/// Default largest triangle count of a scene: 2^26 (about 67 million; some 10 GiB of triangles, BVH
/// and shading data).
pub const MAX_TRIANGLES: u64 = 1 << 26;

impl Default for LoadOptions {
    fn default() -> Self {
        Self {
            world_transform: Mat4::IDENTITY,
            allow_outside_paths: false,
            max_mesh_bytes: MAX_MESH_BYTES,
            max_triangles: MAX_TRIANGLES,
        }
    }
}

/// Loads, checks and builds the scene at `path`. Meshes are found relative to its folder.
pub fn load_scene(path: &Path) -> Result<Scene, SceneError> {
    load_scene_with(path, &LoadOptions::default())
}

/// [`load_scene`] with options.
pub fn load_scene_with(path: &Path, options: &LoadOptions) -> Result<Scene, SceneError> {
    let name = path.display().to_string();
    let text = std::fs::read_to_string(path).map_err(|source| SceneError::Read { file: name.clone(), source })?;
    let base = path.parent().unwrap_or(Path::new(""));
    load_scene_str_with(&text, base, &name, options)
}

/// Loads a scene from RON text; `base_dir` is where mesh paths start, `name_for_errors` names the
/// text in messages.
pub fn load_scene_str(text: &str, base_dir: &Path, name_for_errors: &str) -> Result<Scene, SceneError> {
    load_scene_str_with(text, base_dir, name_for_errors, &LoadOptions::default())
}

/// [`load_scene_str`] with options.
pub fn load_scene_str_with(
    text: &str,
    base_dir: &Path,
    name_for_errors: &str,
    options: &LoadOptions,
) -> Result<Scene, SceneError> {
    let desc = parse_scene_str(text, name_for_errors)?;
    build_scene(&desc, base_dir, name_for_errors, options)
}

/// Parses and validates RON text without building anything (no files are read).
pub fn parse_scene_str(text: &str, name_for_errors: &str) -> Result<SceneDesc, SceneError> {
    let d = desc::parse(text).map_err(|e| SceneError::syntax(name_for_errors, text, &e))?;
    validate(&d, name_for_errors)?;
    Ok(d)
}

/// Builds a validated description (see [`parse_scene_str`]).
pub fn build_scene(d: &SceneDesc, base_dir: &Path, file: &str, options: &LoadOptions) -> Result<Scene, SceneError> {
    let world = transform::from_mat4(&options.world_transform);
    if let Some(p) = transform::problem(&world) {
        return Err(SceneError::invalid(file, "LoadOptions.world_transform", p));
    }
    let has_spheres = d.shapes.iter().any(|s| matches!(s, ShapeDesc::Sphere { .. }));
    let scale = transform::uniform_scale(&world);
    if has_spheres && scale.is_none() {
        return Err(SceneError::invalid(
            file,
            "LoadOptions.world_transform",
            "must be a similarity (uniform scale) for a scene with spheres",
        ));
    }
    let scale = scale.unwrap_or_else(|| transform::linear(&world).determinant().abs().cbrt());
    let wx = Xf::new(world);

    let mut b = SceneBuilder::new();
    let mut budget = mesh::Budget {
        max_bytes: options.max_mesh_bytes,
        triangles_left: options.max_triangles,
        max_triangles: options.max_triangles,
    };
    let tex_at = TextureOrigin { file, base_dir, allow_outside_paths: options.allow_outside_paths };
    let mut cache = ImageCache::new();
    let mut ids: HashMap<&str, u32> = HashMap::new();
    for (name, m) in &d.materials {
        let textures = material_textures(m, name, tex_at, &mut cache)?;
        ids.insert(name.as_str(), b.add_textured_material(m.build(), textures));
    }
    for (path, _) in cache.keys() {
        b.record_input(base_dir, path);
    }
    let id = |name: &str| ids.get(name).copied().unwrap_or(0); // names were validated

    for (i, s) in d.shapes.iter().enumerate() {
        let field = format!("shapes[{i}]");
        match s {
            ShapeDesc::Mesh { .. } => {
                let cx = MeshContext { world: &world, base_dir, file, options, ids: &ids };
                add_mesh(&mut b, s, &field, &cx, &mut budget)?;
            }
            ShapeDesc::Sphere { center, radius, material, emission, two_sided_emission } => {
                let c = wx.point(DVec3::from(*center)).as_vec3();
                b.add_sphere(c, (radius * scale) as f32, id(material), rgb(*emission), *two_sided_emission);
            }
            ShapeDesc::Rect { transform: steps, material, emission, two_sided_emission }
            | ShapeDesc::Cuboid { transform: steps, material, emission, two_sided_emission } => {
                let xf = Xf::new(world * transform::compose(steps));
                let local = if matches!(s, ShapeDesc::Rect { .. }) { mesh::rect() } else { mesh::cuboid() };
                let tris = mesh::transform_triangles(&local, &xf);
                b.add_mesh_triangles(tris, id(material), rgb(*emission), *two_sided_emission);
            }
        }
    }

    let s2 = (scale * scale) as f32;
    let light_files = std::cell::RefCell::new(Vec::new());
    for (i, l) in d.lights.iter().enumerate() {
        let field = format!("lights[{i}]");
        let at = crate::lights::LightBuild {
            world: &wx,
            s2,
            base_dir,
            file,
            field: &field,
            allow_outside_paths: options.allow_outside_paths,
            reads: &light_files,
        };
        b.add_light(l.build(&at)?);
    }
    for path in light_files.into_inner() {
        b.record_input(base_dir, &path);
    }
    let camera = camera(&d.camera, &world).map_err(|m| SceneError::invalid(file, "camera", m))?;
    Ok(b.build(camera, d.render.into()))
}

/// What loading a mesh shape needs from the scene around it.
struct MeshContext<'a> {
    world: &'a DMat4,
    base_dir: &'a Path,
    file: &'a str,
    options: &'a LoadOptions,
    ids: &'a HashMap<&'a str, u32>,
}

/// Loads the OBJ or PLY of the mesh shape `s` (at `field`) into `b`, with its normals as asked, and
/// records what is suspicious about its file normals as a warning.
fn add_mesh(
    b: &mut SceneBuilder,
    s: &ShapeDesc,
    field: &str,
    cx: &MeshContext,
    budget: &mut mesh::Budget,
) -> Result<(), SceneError> {
    let ShapeDesc::Mesh { path, transform: steps, material, emission, two_sided_emission, smooth_normals, normals } = s
    else {
        return Ok(());
    };
    let file = cx.file;
    let xf = Xf::new(*cx.world * transform::compose(steps));
    if !cx.options.allow_outside_paths {
        if let Some(reason) = super::paths::escapes(cx.base_dir, Path::new(path)) {
            let field = format!("{field}.path");
            return Err(SceneError::MeshOutside { file: file.into(), field, path: path.clone(), reason });
        }
    }
    let obj = cx.base_dir.join(path);
    let at = Origin { file, field };
    let is_ply = Path::new(path).extension().is_some_and(|e| e.eq_ignore_ascii_case("ply"));
    let mode = normals.unwrap_or_default();
    b.record_input(cx.base_dir, &obj);
    let mut parts: Vec<(Vec<mesh::Tri>, u32, Rgb)> = Vec::new();
    let em = emission.map(rgb);
    let id = |name: &str| cx.ids.get(name).copied().unwrap_or(0); // names were validated
    if is_ply {
        let tris = super::ply::load_ply_within(&obj, &xf, at, budget)?;
        let m = material.as_deref().ok_or_else(|| {
            SceneError::invalid(file, format!("{field}.material"), "is required for a PLY mesh (PLY has no materials)")
        })?;
        parts.push((tris, id(m), em.unwrap_or(Rgb::ZERO)));
    } else {
        let loaded = mesh::load_obj_within(&obj, &xf, material.is_none(), at, budget)?;
        for mtl in &loaded.mtl_files {
            b.record_input(cx.base_dir, mtl);
        }
        match material {
            Some(m) => {
                // One shape, each model's normals smoothed on its own.
                let (mid, emission) = (id(m), em.unwrap_or(Rgb::ZERO));
                parts.extend(loaded.parts.into_iter().map(|p| (p.triangles, mid, emission)));
            }
            None => {
                let mut mtl_ids: HashMap<usize, u32> = HashMap::new();
                for part in loaded.parts {
                    let Some(k) = part.material else { continue };
                    let mm = loaded.materials[k];
                    let mid = *mtl_ids.entry(k).or_insert_with(|| b.add_material(mm.material));
                    parts.push((part.triangles, mid, em.unwrap_or(mm.emission)));
                }
            }
        }
    }
    if mode == NormalsDesc::File && !smooth_normals {
        let all: Vec<mesh::Tri> = parts.iter().flat_map(|p| p.0.iter().copied()).collect();
        if let Some(problem) = super::normals::file_normal_problem(&all) {
            b.warn(format!("{file}: {field}: mesh {}: {problem}", obj.display()));
        }
    }
    for (tris, _, _) in parts.iter_mut() {
        super::normals::apply(mode, *smooth_normals, tris);
    }
    if let Some(m) = material {
        let (mid, emission) = (id(m), em.unwrap_or(Rgb::ZERO));
        let all = parts.into_iter().flat_map(|p| p.0);
        b.add_mesh_triangles(all, mid, emission, *two_sided_emission);
    } else {
        for (tris, mid, emission) in parts {
            b.add_mesh_triangles(tris, mid, emission, *two_sided_emission);
        }
    }
    Ok(())
}

/// The textures of the material `name`, read through `cache`.
fn material_textures(
    m: &MaterialDesc,
    name: &str,
    at: TextureOrigin,
    cache: &mut ImageCache,
) -> Result<MaterialTextures, SceneError> {
    let mut t = MaterialTextures::default();
    for (param, slot, desc) in m.texture_params() {
        let field = format!("materials[\"{name}\"].{param}");
        let tex = build_texture(desc, slot, &field, at, cache)?;
        match slot {
            TextureSlot::Color => t.color = Some(tex),
            TextureSlot::Roughness => t.roughness = Some(tex),
        }
    }
    Ok(t)
}

/// Right-handed frame (right, up, back) looking along `forward`; None when degenerate.
fn frame(forward: DVec3, up: DVec3) -> Option<DMat3> {
    let back = (-forward).normalize_or_zero();
    let right = up.cross(back).normalize_or_zero();
    if back == DVec3::ZERO || right == DVec3::ZERO {
        return None;
    }
    Some(DMat3::from_cols(right, back.cross(right), back))
}

/// The camera under `world`. Focus distance and lens radius are measured after the transform.
fn camera(c: &CameraDesc, world: &DMat4) -> Result<Camera, String> {
    // Local frame: position, forward, up, and the focus distance before the world transform.
    let (pos, fwd, up, focus) = match (c.to_world, c.position, c.look_at) {
        (Some(rows), _, _) => {
            let m = transform::from_rows(&rows);
            let fwd = -m.z_axis.truncate();
            (m.w_axis.truncate(), fwd.normalize_or_zero(), m.y_axis.truncate(), c.focus_distance.unwrap_or(1.0))
        }
        (None, Some(p), Some(l)) => {
            let v = DVec3::from(l) - DVec3::from(p);
            (
                DVec3::from(p),
                v.normalize(),
                DVec3::from(c.up.unwrap_or([0.0, 1.0, 0.0])),
                c.focus_distance.unwrap_or(v.length()),
            )
        }
        _ => return Err("needs position and look_at, or to_world".into()),
    };
    let local = frame(fwd, up).ok_or("orientation is degenerate (up parallel to the view direction)")?;
    let wp = world.transform_point3(pos);
    let wfwd = world.transform_vector3(fwd);
    let rot = frame(wfwd, world.transform_vector3(local.y_axis))
        .ok_or("orientation is degenerate after the world transform")?;
    let focus_distance = (world.transform_point3(pos + fwd * focus) - wp).length();
    let lens_radius = world.transform_vector3(local.x_axis * c.aperture_radius).length();
    let tan_half_fov = c.fov_axis.tan_half_vertical(c.fov, c.resolution.0, c.resolution.1);
    let cam = Camera {
        position: wp.as_vec3(),
        rotation: rot.as_mat3(),
        tan_half_fov: tan_half_fov as f32,
        width: c.resolution.0,
        height: c.resolution.1,
        lens_radius: lens_radius as f32,
        focus_distance: focus_distance as f32,
        filter: c.filter.build(),
    };
    let ok = cam.position.is_finite()
        && cam.rotation.is_finite()
        && cam.focus_distance.is_finite()
        && cam.focus_distance > 0.0
        && cam.lens_radius.is_finite();
    if !ok {
        return Err("is not finite after the world transform".into());
    }
    Ok(cam)
}
