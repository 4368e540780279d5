//! PLY against OBJ, the `normals` modes, the file-normal warnings, and malformed PLY and PNG files.

use super::minimal;
use crate::geometry::{Primitive, Triangle};
use crate::scene::ply::parse_ply;
use crate::scene::{load_scene_str, Scene, SceneError};
use glam::{Vec2, Vec3};
use std::path::{Path, PathBuf};

fn dir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("caustic-meshes-{}-{name}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn load(dir: &Path, shape: &str) -> Result<Scene, SceneError> {
    // The textured material only where a shape uses it (its image is read when the scene loads).
    let t = if shape.contains("\"t\"") { ", \"t\": Diffuse(albedo: Texture((file: \"t.png\")))" } else { "" };
    let text = minimal(&format!("materials: {{ \"m\": Diffuse(albedo: (0.5, 0.5, 0.5)){t} }}, shapes: [{shape}]"));
    load_scene_str(&text, dir, "t.ron")
}

/// A triangle of a loaded scene with its shading data looked up.
struct Tri {
    p: [Vec3; 3],
    n: Option<[Vec3; 3]>,
    uv: Option<[Vec2; 3]>,
    t: Triangle,
}

impl Tri {
    fn geometric_normal(&self) -> Vec3 {
        self.t.geometric_normal()
    }
}

fn triangles(s: &Scene) -> Vec<Tri> {
    let g = &s.geometry;
    g.primitives()
        .iter()
        .filter_map(|p| if let Primitive::Triangle(t) = p { Some(*t) } else { None })
        .map(|t| Tri { p: *t.positions(), n: g.normals(&t).copied(), uv: g.attributes().uvs(&t).copied(), t })
        .collect()
}

/// Bit patterns of every triangle's positions, normals and uv.
fn bits(s: &Scene) -> Vec<u32> {
    let mut out = Vec::new();
    for t in triangles(s) {
        out.extend(t.p.iter().flat_map(|v| v.to_array()).map(f32::to_bits));
        out.extend(t.n.iter().flatten().flat_map(|v| v.to_array()).map(f32::to_bits));
        out.extend(t.uv.iter().flatten().flat_map(|v| v.to_array()).map(f32::to_bits));
    }
    out
}

/// A tetrahedron-ish mesh with a quad, normals and uv: (positions, normals, uv, faces).
type MeshData = (Vec<[f32; 3]>, Vec<[f32; 3]>, Vec<[f32; 2]>, Vec<Vec<u32>>);

fn sample_mesh() -> MeshData {
    let p = vec![[0.0, 0.0, 0.0], [1.0, 0.0, 0.1], [1.0, 1.0, 0.0], [0.0, 1.0, 0.2], [0.5, 0.5, 1.3]];
    let n = vec![[0.0, 0.0, -1.0], [0.3, 0.0, -0.9], [0.0, 0.1, -1.0], [0.2, 0.2, -1.0], [0.0, 0.0, 1.0]];
    let uv = vec![[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0], [0.5, 0.7]];
    (p, n, uv, vec![vec![0, 3, 2, 1], vec![0, 1, 4], vec![1, 2, 4], vec![2, 3, 4], vec![3, 0, 4]])
}

fn obj_text((p, n, uv, f): &MeshData) -> String {
    let mut s = String::new();
    p.iter().for_each(|v| s += &format!("v {} {} {}\n", v[0], v[1], v[2]));
    n.iter().for_each(|v| s += &format!("vn {} {} {}\n", v[0], v[1], v[2]));
    uv.iter().for_each(|v| s += &format!("vt {} {}\n", v[0], v[1]));
    for face in f {
        s += "f";
        face.iter().for_each(|i| s += &format!(" {0}/{0}/{0}", i + 1));
        s += "\n";
    }
    s
}

fn ply_bytes((p, n, uv, f): &MeshData, format: &str) -> Vec<u8> {
    let mut out = format!(
        "ply\nformat {format} 1.0\ncomment test\nelement vertex {}\nproperty float x\nproperty float y\nproperty float z\n\
         property float nx\nproperty float ny\nproperty float nz\nproperty float s\nproperty float t\n\
         element face {}\nproperty list uchar uint vertex_indices\nelement extra 1\nproperty short q\nend_header\n",
        p.len(),
        f.len()
    )
    .into_bytes();
    let big = format.contains("big");
    let mut put = |x: f32| {
        if format == "ascii" {
            out.extend(format!("{x} ").bytes());
        } else {
            out.extend(if big { x.to_be_bytes() } else { x.to_le_bytes() });
        }
    };
    for k in 0..p.len() {
        p[k].iter().chain(&n[k]).chain(&uv[k]).for_each(|&x| put(x));
    }
    let mut body = Vec::new();
    for face in f {
        if format == "ascii" {
            body.extend(format!("\n{}", face.len()).bytes());
            face.iter().for_each(|i| body.extend(format!(" {i}").bytes()));
        } else {
            body.push(face.len() as u8);
            face.iter().for_each(|i| body.extend(if big { i.to_be_bytes() } else { i.to_le_bytes() }));
        }
    }
    out.extend(body);
    if format == "ascii" {
        out.extend(b"\n-7\n");
    } else {
        out.extend(if big { (-7i16).to_be_bytes() } else { (-7i16).to_le_bytes() });
    }
    out
}

#[test]
fn ply_ascii_and_binary_load_the_same_triangles_as_the_obj() {
    let d = dir("ply");
    let mesh = sample_mesh();
    std::fs::write(d.join("m.obj"), obj_text(&mesh)).unwrap();
    let shape = |file: &str| format!("Mesh(path: \"{file}\", material: \"m\", transform: [RotateY(20), Scale(1.5)])");
    let obj = load(&d, &shape("m.obj")).unwrap();
    assert_eq!(triangles(&obj).len(), 6);
    assert!(triangles(&obj).iter().all(|t| t.n.is_some() && t.uv.is_some()));
    for format in ["ascii", "binary_little_endian", "binary_big_endian"] {
        std::fs::write(d.join("m.ply"), ply_bytes(&mesh, format)).unwrap();
        let ply = load(&d, &shape("m.ply")).unwrap();
        assert_eq!(bits(&ply), bits(&obj), "{format}");
    }
}

#[test]
fn malformed_ply_is_a_clear_error_naming_the_file() {
    let d = dir("badply");
    let good = ply_bytes(&sample_mesh(), "binary_little_endian");
    let header_end = good.windows(11).position(|w| w == b"end_header\n").unwrap() + 11;
    let mut bad_index = ply_bytes(&sample_mesh(), "ascii");
    let text = String::from_utf8(bad_index.clone()).unwrap().replace("\n3 0 1 4", "\n3 0 1 9");
    bad_index = text.into_bytes();
    let cases: Vec<(Vec<u8>, &str)> = vec![
        (b"plx\nformat ascii 1.0\nend_header\n".to_vec(), "not `ply`"),
        (b"ply\nformat ascii 1.0\nelement vertex 1\n".to_vec(), "end_header"),
        (b"ply\nformat zip 1.0\nend_header\n".to_vec(), "unknown format"),
        (b"ply\nformat ascii 1.0\nelement vertex 1\nproperty quad x\nend_header\n".to_vec(), "unknown type"),
        (good[..header_end + 30].to_vec(), "ends early"),
        ([&good[..], &[0u8; 3][..]].concat(), "follow the last element"),
        (bad_index, "out of range"),
        (
            String::from_utf8(ply_bytes(&sample_mesh(), "ascii")).unwrap().replacen("0.5 0.7", "0.5 x", 1).into_bytes(),
            "line",
        ),
        (
            b"ply\nformat ascii 1.0\nelement vertex 4000000000\nproperty float x\nend_header\n1\n".to_vec(),
            "remaining bytes",
        ),
    ];
    for (bytes, want) in cases {
        assert!(parse_ply(&bytes).is_err());
        std::fs::write(d.join("bad.ply"), &bytes).unwrap();
        let e = load(&d, "Mesh(path: \"bad.ply\", material: \"m\")").unwrap_err().to_string();
        assert!(e.contains("bad.ply") && e.contains("shapes[0]") && e.contains(want), "{e}");
    }
    // A PLY has no materials: the shape must name one.
    std::fs::write(d.join("ok.ply"), &good).unwrap();
    let e = load(&d, "Mesh(path: \"ok.ply\")").unwrap_err().to_string();
    assert!(e.contains("shapes[0].material") && e.contains("PLY"), "{e}");
}

/// The cube [-1, 1]^3 with 8 shared vertices and outward faces, as OBJ text.
fn cube_obj() -> String {
    let mut s = String::new();
    for k in 0..8 {
        s += &format!("v {} {} {}\n", 2 * (k & 1) - 1, 2 * ((k >> 1) & 1) - 1, 2 * ((k >> 2) & 1) - 1);
    }
    // Quads counter-clockwise seen from outside (1-based).
    for q in ["1 3 4 2", "5 6 8 7", "1 2 6 5", "3 7 8 4", "1 5 7 3", "2 4 8 6"] {
        s += &format!("f {q}\n");
    }
    s
}

/// A latitude-longitude sphere of radius 1 with shared vertices, as OBJ text.
fn sphere_obj(n: usize) -> String {
    let mut s = String::new();
    for i in 0..=n {
        for j in 0..2 * n {
            let (th, ph) = (std::f64::consts::PI * i as f64 / n as f64, std::f64::consts::PI * j as f64 / n as f64);
            s += &format!("v {} {} {}\n", th.sin() * ph.cos(), th.cos(), -th.sin() * ph.sin());
        }
    }
    let id = |i: usize, j: usize| i * 2 * n + j % (2 * n) + 1;
    for i in 0..n {
        for j in 0..2 * n {
            let (a, b, c, d) = (id(i, j), id(i + 1, j), id(i + 1, j + 1), id(i, j + 1));
            if i > 0 {
                s += &format!("f {a} {b} {d}\n");
            }
            if i + 1 < n {
                s += &format!("f {b} {c} {d}\n");
            }
        }
    }
    s
}

#[test]
fn crease_angle_keeps_cube_faces_flat_and_smooths_a_sphere() {
    let d = dir("crease");
    std::fs::write(d.join("cube.obj"), cube_obj()).unwrap();
    std::fs::write(d.join("sphere.obj"), sphere_obj(16)).unwrap();
    let cube = load(&d, "Mesh(path: \"cube.obj\", material: \"m\", normals: Smooth(30))").unwrap();
    assert_eq!(triangles(&cube).len(), 12);
    for t in triangles(&cube) {
        let n = t.n.expect("smoothed normals");
        assert!(n.iter().all(|v| (*v - t.geometric_normal()).length() < 1e-6), "{n:?}");
    }
    // Across every edge (180 degrees) each corner averages the three faces there: a normal pointing
    // into the corner's octant (strictly inside it), away from every face normal.
    let round = load(&d, "Mesh(path: \"cube.obj\", material: \"m\", normals: Smooth(180))").unwrap();
    for t in triangles(&round) {
        for (v, p) in t.n.unwrap().iter().zip(t.p) {
            assert!((*v * p).min_element() > 0.1 && v.dot(t.geometric_normal()) < 0.99, "normal {v} at {p}");
        }
    }
    let sphere = load(&d, "Mesh(path: \"sphere.obj\", material: \"m\", normals: Smooth(30))").unwrap();
    for t in triangles(&sphere) {
        let n = t.n.expect("smoothed normals");
        for (v, p) in n.iter().zip(t.p) {
            assert!(v.dot(p.normalize()) > 0.995, "normal {v} at {p}");
        }
    }
    let faces = load(&d, "Mesh(path: \"sphere.obj\", material: \"m\", normals: Face)").unwrap();
    assert!(triangles(&faces).iter().all(|t| t.n.is_none()));
    for bad in ["normals: Smooth(200)", "normals: Smooth(30), smooth_normals: true"] {
        let e = load(&d, &format!("Mesh(path: \"cube.obj\", material: \"m\", {bad})")).unwrap_err().to_string();
        assert!(e.contains("shapes[0].normals"), "{e}");
    }
}

#[test]
fn suspicious_file_normals_are_warned_about_by_name() {
    let d = dir("warn");
    let quad = "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0 0 1\n";
    // Faces along +z and one along -y, every normal (0, 1, 0): the broken export of the issue.
    std::fs::write(
        d.join("same.obj"),
        format!("{quad}vn 0 1 0\nf 1//1 2//1 3//1\nf 1//1 3//1 4//1\nf 1//1 5//1 2//1\n"),
    )
    .unwrap();
    // Normals against their face.
    std::fs::write(d.join("flip.obj"), format!("{quad}vn 0 0 -1\nf 1//1 2//1 3//1\nf 1//1 3//1 4//1\n")).unwrap();
    std::fs::write(d.join("good.obj"), format!("{quad}vn 0 0 1\nf 1//1 2//1 3//1\nf 1//1 3//1 4//1\n")).unwrap();
    let shape = |f: &str, extra: &str| format!("Mesh(path: \"{f}\", material: \"m\"{extra})");
    let w = load(&d, &shape("same.obj", "")).unwrap().warnings;
    assert_eq!(w.len(), 1, "{w:?}");
    assert!(
        w[0].contains("shapes[0]") && w[0].contains("same.obj") && w[0].contains("all its file normals are (0, 1, 0)"),
        "{w:?}"
    );
    let w = load(&d, &shape("flip.obj", "")).unwrap().warnings;
    assert!(
        w.len() == 1
            && w[0].contains("flip.obj")
            && w[0].contains("6 of its 6 file normals point more than 90 degrees"),
        "{w:?}"
    );
    assert!(load(&d, &shape("good.obj", "")).unwrap().warnings.is_empty());
    assert!(load(&d, &shape("flip.obj", ", normals: Face")).unwrap().warnings.is_empty());
}

#[test]
fn malformed_png_texture_is_a_clear_error_naming_the_file() {
    let d = dir("badpng");
    std::fs::write(d.join("t.png"), b"\x89PNG\r\n\x1a\nbroken").unwrap();
    let e = load(&d, "Rect(material: \"t\")").unwrap_err().to_string();
    assert!(e.contains("t.png") && e.contains("materials[\"t\"].albedo") && e.contains("PNG"), "{e}");
    std::fs::remove_file(d.join("t.png")).unwrap();
    let e = load(&d, "Rect(material: \"t\")").unwrap_err().to_string();
    assert!(e.contains("t.png") && e.contains("cannot read"), "{e}");
    let text = minimal("materials: { \"x\": Diffuse(albedo: Texture((file: \"../up.png\"))) }");
    let e = load_scene_str(&text, &d, "t.ron").unwrap_err().to_string();
    assert!(e.contains("up.png") && e.contains("inside the scene's folder"), "{e}");
}

#[test]
fn exr_textures_are_linear_and_range_checked() {
    use crate::color::Rgb;
    use crate::geometry::SurfaceHit;
    let d = dir("exr");
    // 2 x 1: left texel (0.2, 0.4, 0.6), right (1, 0, 0.5), linear as stored.
    let px = [Rgb::new(0.2, 0.4, 0.6), Rgb::new(1.0, 0.0, 0.5)];
    crate::film::write_exr(&d.join("t.exr"), 2, 1, &px).unwrap();
    let text = minimal(
        "materials: { \"e\": Diffuse(albedo: Texture((file: \"t.exr\", wrap: Clamp))) }, shapes: [Rect(material: \"e\")]",
    );
    let s = load_scene_str(&text, &d, "t.ron").unwrap();
    let base = s.intersect(&crate::geometry::Ray::new(glam::Vec3::Z, -glam::Vec3::Z)).expect("the rect is hit");
    let hit = |u: f32| SurfaceHit { uv: glam::Vec2::new(u, 0.5), ..base };
    for (u, want) in [(0.1, px[0]), (0.9, px[1]), (0.5, (px[0] + px[1]) * 0.5)] {
        let crate::materials::Material::Diffuse(m) = s.material(&hit(u)) else { panic!("diffuse") };
        assert!((m.albedo - want).abs().max_element() < 1e-6, "u {u}: {} vs {want}", m.albedo);
    }
    crate::film::write_exr(&d.join("t.exr"), 2, 1, &[px[0], Rgb::new(1.5, 0.0, 0.0)]).unwrap();
    let e = load_scene_str(&text, &d, "t.ron").unwrap_err().to_string();
    assert!(e.contains("t.exr") && e.contains("texel (1, 0)") && e.contains("[0, 1]"), "{e}");
}
