//! Triangle meshes: OBJ files through tobj (triangulated, single index), and the built-in Rect and
//! Cuboid. Positions are transformed in f64; shading normals by the inverse transpose. A mirroring
//! transform swaps the winding back so the front side follows the transformed normal. Nothing here
//! panics on bad data: indices are checked, non-finite and zero-area triangles are left for
//! [`super::SceneBuilder::add_triangles`] to drop and count.

use super::error::describe_tobj;
use super::transform::Xf;
use super::SceneError;
use crate::color::Rgb;
use crate::materials::{Diffuse, Glass, Material, Mirror};
use glam::{DVec3, Vec2, Vec3};
use std::cell::RefCell;
use std::collections::HashMap;
use std::path::{Path, PathBuf};

/// One triangle: positions, optional shading normals and optional texture coordinates, as
/// `SceneBuilder::add_mesh_triangles` takes them.
pub type Tri = ([Vec3; 3], Option<[Vec3; 3]>, Option<[Vec2; 3]>);

/// An indexed triangle mesh as flat arrays (tobj's layout): three f32 per position and normal, two
/// per texture coordinate, three indices per triangle. Empty `normals` or `texcoords`: none.
#[derive(Clone, Copy, Debug)]
pub struct Indexed<'a> {
    /// x, y, z per vertex.
    pub positions: &'a [f32],
    /// x, y, z per vertex, or empty.
    pub normals: &'a [f32],
    /// u, v per vertex, or empty.
    pub texcoords: &'a [f32],
    /// Three vertex indices per triangle.
    pub indices: &'a [u32],
}

/// The triangles of one OBJ model (group) and its MTL material, if any.
#[derive(Debug)]
pub struct Part {
    /// Model name in the OBJ.
    pub name: String,
    /// World-space triangles.
    pub triangles: Vec<Tri>,
    /// Index into [`Obj::materials`].
    pub material: Option<usize>,
}

/// A material from an MTL file, mapped to Caustic's materials.
#[derive(Clone, Copy, Debug)]
pub struct MtlMaterial {
    /// The surface.
    pub material: Material,
    /// `Ke`, black when absent.
    pub emission: Rgb,
}

/// A loaded OBJ.
#[derive(Debug)]
pub struct Obj {
    /// Its models.
    pub parts: Vec<Part>,
    /// Its MTL materials (empty when not asked for).
    pub materials: Vec<MtlMaterial>,
    /// The MTL files read (none when the materials were not asked for).
    pub mtl_files: Vec<PathBuf>,
}

/// Where a mesh comes from, for error messages.
#[derive(Clone, Copy, Debug)]
pub struct Origin<'a> {
    /// Scene file name.
    pub file: &'a str,
    /// Field of the shape, e.g. `shapes[0]`.
    pub field: &'a str,
}

impl Origin<'_> {
    fn parse(&self, obj: &Path, reason: String) -> SceneError {
        SceneError::MeshParse { file: self.file.into(), field: format!("{}.path", self.field), obj: obj.into(), reason }
    }

    fn mtl(&self, obj: &Path, reason: String) -> SceneError {
        SceneError::Mtl { file: self.file.into(), field: format!("{}.path", self.field), obj: obj.into(), reason }
    }
}

/// Size limits of the meshes of one scene (see [`super::LoadOptions`]).
#[derive(Clone, Copy, Debug)]
pub struct Budget {
    /// Largest OBJ file in bytes.
    pub max_bytes: u64,
    /// Triangles the scene's remaining meshes may still add.
    pub triangles_left: u64,
    /// The scene's whole triangle allowance, for messages.
    pub max_triangles: u64,
}

impl Budget {
    /// No limits.
    pub const UNLIMITED: Budget = Budget { max_bytes: u64::MAX, triangles_left: u64::MAX, max_triangles: u64::MAX };
}

/// Triangles the face lines of an OBJ text make once triangulated (a face of n vertices makes n - 2).
pub fn count_triangles(bytes: &[u8]) -> u64 {
    bytes
        .split(|&c| c == b'\n')
        .map(|l| l.trim_ascii_start())
        .filter(|l| l.len() > 1 && l[0] == b'f' && l[1].is_ascii_whitespace())
        .map(|l| (l[1..].split(|c| c.is_ascii_whitespace()).filter(|t| !t.is_empty()).count() as u64).saturating_sub(2))
        .sum()
}

/// Loads `obj` under `xf`, without size limits. See [`load_obj_within`].
pub fn load_obj(obj: &Path, xf: &Xf, with_mtl: bool, at: Origin) -> Result<Obj, SceneError> {
    let mut unlimited = Budget::UNLIMITED;
    load_obj_within(obj, xf, with_mtl, at, &mut unlimited)
}

/// Loads `obj` under `xf`, refusing a file larger than `budget.max_bytes` (checked before reading) or
/// one whose faces would exceed the triangles left (counted before parsing). With `with_mtl`, the MTL must load and every model must name one of its
/// materials; without, the MTL is not even read. The file's normals and texture coordinates are kept
/// when present (see `scene::normals` for the other choices).
pub fn load_obj_within(
    obj: &Path,
    xf: &Xf,
    with_mtl: bool,
    at: Origin,
    budget: &mut Budget,
) -> Result<Obj, SceneError> {
    let read_err = |source| SceneError::MeshRead {
        file: at.file.into(),
        field: format!("{}.path", at.field),
        obj: obj.into(),
        source,
    };
    let too_large = |reason: String| SceneError::MeshTooLarge {
        file: at.file.into(),
        field: format!("{}.path", at.field),
        obj: obj.into(),
        reason,
    };
    let size = std::fs::metadata(obj).map_err(read_err)?.len();
    if size > budget.max_bytes {
        return Err(too_large(format!("the file holds {size} bytes, over the limit of {} bytes", budget.max_bytes)));
    }
    let bytes = std::fs::read(obj).map_err(read_err)?;
    let faces = count_triangles(&bytes);
    if faces > budget.triangles_left {
        let used = budget.max_triangles - budget.triangles_left;
        return Err(too_large(format!(
            "its faces make {faces} triangles, over the scene's limit of {} triangles ({used} already loaded)",
            budget.max_triangles
        )));
    }
    budget.triangles_left -= faces;
    let dir = obj.parent().unwrap_or(Path::new("")).to_path_buf();
    let mtl_files: RefCell<Vec<PathBuf>> = RefCell::new(Vec::new());
    let opts = tobj::LoadOptions { triangulate: true, single_index: true, ..Default::default() };
    let loaded = tobj::load_obj_buf(&mut &bytes[..], &opts, |p| {
        if with_mtl {
            let full = dir.join(p);
            mtl_files.borrow_mut().push(full.clone());
            tobj::load_mtl(full)
        } else {
            tobj::load_mtl_buf(&mut &b""[..])
        }
    });
    let (models, mtl) = loaded.map_err(|e| at.parse(obj, describe_tobj(&e)))?;
    let mtl_files = mtl_files.into_inner();
    let mtl_names = || {
        if mtl_files.is_empty() {
            "no mtllib line".to_owned()
        } else {
            mtl_files.iter().map(|p| p.display().to_string()).collect::<Vec<_>>().join(", ")
        }
    };
    let materials = if with_mtl {
        let mats = mtl.map_err(|e| {
            at.mtl(
                obj,
                format!(
                    "MTL file {} failed to load: {}; give the shape a `material` to do without it",
                    mtl_names(),
                    describe_tobj(&e)
                ),
            )
        })?;
        mats.iter()
            .map(|m| map_mtl(m).map_err(|r| at.mtl(obj, format!("{} (in {})", r, mtl_names()))))
            .collect::<Result<_, _>>()?
    } else {
        Vec::new()
    };
    let mut parts = Vec::with_capacity(models.len());
    for model in &models {
        let m = &model.mesh;
        let material = if with_mtl {
            match m.material_id {
                Some(id) if id < materials.len() => Some(id),
                Some(id) => {
                    return Err(at.mtl(
                        obj,
                        format!(
                            "model \"{}\" uses material #{id}, which the MTL ({}) does not define",
                            model.name,
                            mtl_names()
                        ),
                    ))
                }
                None if m.indices.is_empty() => None,
                None => {
                    let why = if materials.is_empty() {
                        format!("no materials were loaded ({})", mtl_names())
                    } else {
                        "no `usemtl`".into()
                    };
                    return Err(at.mtl(
                        obj,
                        format!("model \"{}\" has no material ({why}); give the shape a `material`", model.name),
                    ));
                }
            }
        } else {
            None
        };
        let ix = Indexed { positions: &m.positions, normals: &m.normals, texcoords: &m.texcoords, indices: &m.indices };
        let triangles =
            indexed_triangles(ix, xf).map_err(|r| at.parse(obj, format!("model \"{}\": {r}", model.name)))?;
        parts.push(Part { name: model.name.clone(), triangles, material });
    }
    Ok(Obj { parts, materials, mtl_files })
}

/// The triangles of an indexed mesh under `xf`, with its normals and texture coordinates when it
/// has one per vertex. Fails on an index out of range.
pub fn indexed_triangles(m: Indexed, xf: &Xf) -> Result<Vec<Tri>, String> {
    let nverts = m.positions.len() / 3;
    let vertex = |buf: &[f32], i: u32| -> Option<DVec3> {
        let i = i as usize;
        let s = buf.get(3 * i..3 * i + 3)?;
        Some(DVec3::new(s[0] as f64, s[1] as f64, s[2] as f64))
    };
    let has_normals = !m.normals.is_empty() && m.normals.len() == m.positions.len();
    let has_uv = !m.texcoords.is_empty() && m.texcoords.len() / 2 == nverts;
    let mut tris = Vec::with_capacity(m.indices.len() / 3);
    for f in m.indices.chunks_exact(3) {
        let mut idx = [f[0], f[1], f[2]];
        if xf.flips {
            idx.swap(1, 2);
        }
        let mut p = [Vec3::ZERO; 3];
        for (k, &i) in idx.iter().enumerate() {
            let v =
                vertex(m.positions, i).ok_or_else(|| format!("face index {i} is out of range ({nverts} vertices)"))?;
            p[k] = xf.point(v).as_vec3();
        }
        let n = if has_normals {
            let mut n = [Vec3::ZERO; 3];
            for (k, &i) in idx.iter().enumerate() {
                n[k] = vertex(m.normals, i).map_or(Vec3::ZERO, |v| xf.normal(v).as_vec3());
            }
            Some(n)
        } else {
            None
        };
        let uv = has_uv.then(|| {
            idx.map(|i| {
                let i = i as usize;
                Vec2::new(m.texcoords[2 * i], m.texcoords[2 * i + 1])
            })
        });
        tris.push((p, n, uv));
    }
    Ok(tris)
}

/// Replaces the shading normals by area-weighted averages of the face normals around each position
/// (vertices at bit-identical world positions are shared). Triangles touching a vertex with no usable
/// average get none.
pub fn smooth_normals(tris: &mut [Tri]) {
    let key = |v: Vec3| [v.x.to_bits(), v.y.to_bits(), v.z.to_bits()];
    let mut sum: HashMap<[u32; 3], DVec3> = HashMap::new();
    for (p, _, _) in tris.iter() {
        // Cross product length is twice the area: area weighting for free.
        let c = (p[1] - p[0]).as_dvec3().cross((p[2] - p[0]).as_dvec3());
        if !c.is_finite() || c.length_squared() == 0.0 {
            continue;
        }
        for v in p {
            *sum.entry(key(*v)).or_insert(DVec3::ZERO) += c;
        }
    }
    for (p, n, _) in tris.iter_mut() {
        let ns = p.map(|v| sum.get(&key(v)).map_or(Vec3::ZERO, |s| s.normalize_or_zero().as_vec3()));
        *n = ns.iter().all(|v| *v != Vec3::ZERO).then_some(ns);
    }
}

/// An object-space triangle with its texture coordinates.
pub type LocalTri = ([DVec3; 3], [Vec2; 3]);

/// The object-space unit square [-1, 1]² at z = 0, counter-clockwise seen from +z; the point
/// center + a u + b v has texture coordinates ((a + 1) / 2, (b + 1) / 2).
fn square(center: DVec3, u: DVec3, v: DVec3) -> [LocalTri; 2] {
    let c = |a: f64, b: f64| (center + a * u + b * v, Vec2::new(((a + 1.0) / 2.0) as f32, ((b + 1.0) / 2.0) as f32));
    let tri = |k: [(f64, f64); 3]| {
        let v = k.map(|(a, b)| c(a, b));
        ([v[0].0, v[1].0, v[2].0], [v[0].1, v[1].1, v[2].1])
    };
    [tri([(-1.0, -1.0), (1.0, -1.0), (1.0, 1.0)]), tri([(-1.0, -1.0), (1.0, 1.0), (-1.0, 1.0)])]
}

/// Two triangles of the Rect shape: uv = ((x + 1) / 2, (y + 1) / 2) in object space.
pub fn rect() -> Vec<LocalTri> {
    square(DVec3::ZERO, DVec3::X, DVec3::Y).to_vec()
}

/// Twelve triangles of the Cuboid shape, fronts facing outward; each face carries the whole unit uv
/// square (u along the next axis after the face's, v along the one after that, cyclically, on the
/// positive faces; swapped on the negative ones).
pub fn cuboid() -> Vec<LocalTri> {
    let axes = [DVec3::X, DVec3::Y, DVec3::Z];
    let mut out = Vec::with_capacity(12);
    for k in 0..3 {
        let (a, b) = (axes[(k + 1) % 3], axes[(k + 2) % 3]);
        out.extend(square(axes[k], a, b)); // a × b = +axis
        out.extend(square(-axes[k], b, a)); // b × a = -axis
    }
    out
}

/// Object-space triangles under `xf`, winding fixed for mirroring transforms, no shading normals.
pub fn transform_triangles(tris: &[LocalTri], xf: &Xf) -> Vec<Tri> {
    tris.iter()
        .map(|(t, uv)| {
            let mut p = t.map(|v| xf.point(v).as_vec3());
            let mut uv = *uv;
            if xf.flips {
                p.swap(1, 2);
                uv.swap(1, 2);
            }
            (p, None, Some(uv))
        })
        .collect()
}

/// Maps an MTL material: illum 3/5 → Mirror (Ks); illum 4/6/7, or Ni with d < 1 or Tr > 0 → Glass
/// (Ni, default 1.5); otherwise Diffuse (Kd, default black). `Ke` is the emission.
pub fn map_mtl(m: &tobj::Material) -> Result<MtlMaterial, String> {
    let rgb = |key: &str, v: Option<[f32; 3]>, default: f32, max: f32| -> Result<Rgb, String> {
        let c = Vec3::from(v.unwrap_or([default; 3]));
        if c.is_finite() && c.min_element() >= 0.0 && c.max_element() <= max {
            Ok(c)
        } else {
            let range = if max.is_finite() { "[0, 1]" } else { ">= 0" };
            Err(format!("material \"{}\": {key} must be {range} and finite, got ({}, {}, {})", m.name, c.x, c.y, c.z))
        }
    };
    let emission = rgb("Ke", m.emissive, 0.0, f32::INFINITY)?;
    let tr = m.unknown_param.get("Tr").and_then(|s| s.trim().parse::<f32>().ok());
    let opacity = m.dissolve.or(tr.map(|t| 1.0 - t)).unwrap_or(1.0);
    let illum = m.illumination_model.unwrap_or(2);
    let material = match illum {
        3 | 5 => Material::Mirror(Mirror { reflectance: rgb("Ks", m.specular, 1.0, 1.0)? }),
        _ if matches!(illum, 4 | 6 | 7) || (m.optical_density.is_some() && opacity < 1.0) => {
            let ior = m.optical_density.unwrap_or(1.5);
            if !(ior.is_finite() && ior > 0.0) {
                return Err(format!("material \"{}\": Ni (index of refraction) must be > 0, got {ior}", m.name));
            }
            Material::Glass(Glass { ior, tint: Vec3::ONE })
        }
        _ => Material::Diffuse(Diffuse { albedo: rgb("Kd", m.diffuse, 0.0, 1.0)? }),
    };
    Ok(MtlMaterial { material, emission })
}
