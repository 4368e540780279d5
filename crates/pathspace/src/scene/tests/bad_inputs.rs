//! Every kind of bad input gets its own error variant and a message naming the file (and, for RON,
//! the line and column) before anything is rendered.

use super::minimal;
use crate::scene::{load_scene, load_scene_str, SceneError};
use std::path::{Path, PathBuf};

const FILE: &str = "bad.ron";

/// A scratch folder for this test process.
fn scratch(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("caustic-scene-{}-{name}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn err(text: &str, base: &Path) -> SceneError {
    match load_scene_str(text, base, FILE) {
        Ok(_) => panic!("accepted bad input:\n{text}"),
        Err(e) => e,
    }
}

fn with_material(m: &str, extra: &str) -> String {
    minimal(&format!("materials: {{ \"m\": {m} }}, {extra}"))
}

#[derive(Debug)]
enum Want {
    Syntax(usize),
    Invalid(&'static str),
    Unknown(&'static str),
}

#[test]
fn scene_bad_inputs_table() {
    let base = Path::new(".");
    let cases: Vec<(&str, String, Want, &str)> = vec![
        (
            "malformed RON (missing comma) on line 3",
            "Scene(camera: (position: (0, 1, 3), look_at: (0, 1, 0)),\n  materials: { \"m\": Diffuse(albedo: (0.5, 0.5, 0.5)) },\n  shapes: [Sphere(center: (0, 0, 0) radius: 1, material: \"m\")],\n)".into(),
            Want::Syntax(3),
            "",
        ),
        ("unclosed parenthesis", "Scene(camera: (position: (0, 1, 3), look_at: (0, 1, 0))".into(), Want::Syntax(1), ""),
        (
            "unknown field (typo in albedo) on line 2",
            "Scene(camera: (position: (0, 1, 3), look_at: (0, 1, 0)),\n  materials: { \"m\": Diffuse(albdeo: (0.5, 0.5, 0.5)) })".into(),
            Want::Syntax(2),
            "albdeo",
        ),
        ("unknown top-level field", minimal("shape: []"), Want::Syntax(1), "shape"),
        (
            "bad token at the start of line 5 (ron places it at the end of line 4)",
            "Scene(\n  camera: (position: (0, 1, 3), look_at: (0, 1, 0)),\n  materials: {\n    \"m\": Mirror(  // a comment\n      4),\n  },\n)".into(),
            Want::Syntax(5),
            "5:7: ",
        ),
        ("unknown material kind", with_material("Velvet(albedo: (1, 1, 1))", ""), Want::Syntax(1), "Velvet"),
        ("wrong type", minimal("render: (spp: \"many\")"), Want::Syntax(1), ""),
        ("negative resolution", "Scene(camera: (position: (0, 1, 3), look_at: (0, 1, 0), resolution: (-1, 2)))".into(), Want::Syntax(1), ""),
        (
            "unknown material referenced",
            with_material("Diffuse(albedo: (0.5, 0.5, 0.5))", "shapes: [Sphere(center: (0, 0, 0), radius: 1, material: \"nope\")]"),
            Want::Unknown("shapes[0].material"),
            "\"nope\"",
        ),
        ("negative albedo", with_material("Diffuse(albedo: (-0.1, 0.5, 0.5))", ""), Want::Invalid("materials[\"m\"].albedo"), "-0.1"),
        ("albedo > 1", with_material("Diffuse(albedo: (0.5, 1.5, 0.5))", ""), Want::Invalid("materials[\"m\"].albedo"), "1.5"),
        ("ior < 0", with_material("Glass(ior: -1.0)", ""), Want::Invalid("materials[\"m\"].ior"), "must be > 0, got -1.0"),
        ("ior = 0", with_material("RoughGlass(roughness: 0.1, ior: 0)", ""), Want::Invalid("materials[\"m\"].ior"), "got 0.0"),
        ("ior infinite", with_material("Glass(ior: inf)", ""), Want::Invalid("materials[\"m\"].ior"), "finite"),
        ("reflectance > 1", with_material("Mirror(reflectance: (1.1, 1, 1))", ""), Want::Invalid("materials[\"m\"].reflectance"), "1.1"),
        ("roughness > 1", with_material("RoughConductor(roughness: 1.5)", ""), Want::Invalid("materials[\"m\"].roughness"), "1.5"),
        ("fov 0", "Scene(camera: (position: (0, 1, 3), look_at: (0, 1, 0), fov: 0))".into(), Want::Invalid("camera.fov"), "got 0.0"),
        ("fov 180", "Scene(camera: (position: (0, 1, 3), look_at: (0, 1, 0), fov: 180))".into(), Want::Invalid("camera.fov"), "got 180.0"),
        ("zero resolution", "Scene(camera: (position: (0, 1, 3), look_at: (0, 1, 0), resolution: (0, 256)))".into(), Want::Invalid("camera.resolution"), "(0, 256)"),
        ("absurd resolution", "Scene(camera: (position: (0, 1, 3), look_at: (0, 1, 0), resolution: (100000, 10)))".into(), Want::Invalid("camera.resolution"), "16384"),
        ("too many pixels", "Scene(camera: (position: (0, 1, 3), look_at: (0, 1, 0), resolution: (16384, 16384)))".into(), Want::Invalid("camera.resolution"), "67108864"),
        ("position == look_at", "Scene(camera: (position: (0, 1, 3), look_at: (0, 1, 3)))".into(), Want::Invalid("camera.look_at"), "differ"),
        ("up parallel to view", "Scene(camera: (position: (0, 1, 3), look_at: (0, 1, 0), up: (0, 0, -2)))".into(), Want::Invalid("camera.up"), "parallel"),
        ("NaN in the camera", "Scene(camera: (position: (0, NaN, 3), look_at: (0, 1, 0)))".into(), Want::Invalid("camera.position"), "NaN"),
        ("NaN albedo", with_material("Diffuse(albedo: (NaN, 0.5, 0.5))", ""), Want::Invalid("materials[\"m\"].albedo"), "NaN"),
        (
            "NaN radius",
            with_material("Diffuse(albedo: (0.5, 0.5, 0.5))", "shapes: [Sphere(center: (0, 0, 0), radius: NaN, material: \"m\")]"),
            Want::Invalid("shapes[0].radius"),
            "NaN",
        ),
        (
            "radius 0",
            with_material("Diffuse(albedo: (0.5, 0.5, 0.5))", "shapes: [Sphere(center: (0, 0, 0), radius: 0, material: \"m\")]"),
            Want::Invalid("shapes[0].radius"),
            "> 0",
        ),
        (
            "f32 overflow",
            with_material("Diffuse(albedo: (0.5, 0.5, 0.5))", "shapes: [Sphere(center: (1e300, 0, 0), radius: 1, material: \"m\")]"),
            Want::Invalid("shapes[0].center"),
            "finite",
        ),
        (
            "negative emission",
            with_material("Diffuse(albedo: (0.5, 0.5, 0.5))", "shapes: [Rect(material: \"m\", emission: (1, -2, 1))]"),
            Want::Invalid("shapes[0].emission"),
            "-2.0",
        ),
        (
            "singular transform",
            with_material("Diffuse(albedo: (0.5, 0.5, 0.5))", "shapes: [Cuboid(material: \"m\", transform: [RotateY(30), Scale((1, 1, 0))])]"),
            Want::Invalid("shapes[0].transform[1]"),
            "zero",
        ),
        (
            "singular matrix",
            with_material(
                "Diffuse(albedo: (0.5, 0.5, 0.5))",
                "shapes: [Rect(material: \"m\", transform: [Matrix(((1, 0, 0, 0), (1, 0, 0, 0), (0, 0, 1, 0), (0, 0, 0, 1)))])]",
            ),
            Want::Invalid("shapes[0].transform[0]"),
            "singular",
        ),
        (
            "projective matrix",
            with_material(
                "Diffuse(albedo: (0.5, 0.5, 0.5))",
                "shapes: [Rect(material: \"m\", transform: [Matrix(((1, 0, 0, 0), (0, 1, 0, 0), (0, 0, 1, 0), (0, 0, 1, 1)))])]",
            ),
            Want::Invalid("shapes[0].transform[0]"),
            "affine",
        ),
        ("zero rotation axis", with_material("Diffuse(albedo: (0.5, 0.5, 0.5))", "shapes: [Rect(material: \"m\", transform: [Rotate(axis: (0, 0, 0), degrees: 10)])]"), Want::Invalid("shapes[0].transform[0].axis"), "zero"),
        ("cone angle out of range", minimal("lights: [Spot(position: (0, 1, 0), cone_angle: 200, intensity: (1, 1, 1))]"), Want::Invalid("lights[0].cone_angle"), "200.0"),
        ("falloff past cone", minimal("lights: [Spot(position: (0, 1, 0), cone_angle: 20, falloff_start: 25, intensity: (1, 1, 1))]"), Want::Invalid("lights[0].falloff_start"), "25.0"),
        ("negative intensity", minimal("lights: [Point(position: (0, 1, 0), intensity: (1, 1, -1))]"), Want::Invalid("lights[0].intensity"), "-1.0"),
        ("spot direction and look_at", minimal("lights: [Spot(position: (0, 1, 0), direction: (0, -1, 0), look_at: (0, 0, 0), intensity: (1, 1, 1))]"), Want::Invalid("lights[0].look_at"), "one or the other"),
        ("spp 0", minimal("render: (spp: 0)"), Want::Invalid("render.spp"), ">= 1"),
        ("max_depth 0", minimal("render: (max_depth: 0)"), Want::Invalid("render.max_depth"), ">= 1"),
        ("to_world and position", "Scene(camera: (position: (0, 1, 3), look_at: (0, 1, 0), to_world: ((1, 0, 0, 0), (0, 1, 0, 0), (0, 0, 1, 0), (0, 0, 0, 1))))".into(), Want::Invalid("camera.to_world"), "one or the other"),
        ("no camera position", "Scene(camera: (fov: 30))".into(), Want::Invalid("camera.position"), "required"),
    ];
    for (what, text, want, needle) in &cases {
        let e = err(text, base);
        let msg = e.to_string();
        println!("{what}: {msg}");
        assert!(msg.starts_with(FILE), "{what}: message must name the file: {msg}");
        assert!(msg.contains(needle), "{what}: message must contain {needle:?}: {msg}");
        match (want, &e) {
            (Want::Syntax(line), SceneError::Syntax { line: l, column, .. }) => {
                assert_eq!(l, line, "{what}: line, in {msg}");
                assert!(*column >= 1);
                assert!(msg.starts_with(&format!("{FILE}:{l}:{column}: ")), "{what}: {msg}");
            }
            (Want::Invalid(field), SceneError::Invalid { field: f, .. }) => assert_eq!(f, field, "{what}: {msg}"),
            (Want::Unknown(field), SceneError::UnknownMaterial { field: f, .. }) => {
                assert_eq!(f, field, "{what}: {msg}")
            }
            _ => panic!("{what}: wanted {want:?}, got {e:?}"),
        }
    }
}

#[test]
fn scene_syntax_error_column() {
    let text = "Scene(\n    camera: (position: (0, 1, 3), look_at: (0, 1, 0)),\n    render: (spp: 4, sed: 1),\n)";
    let SceneError::Syntax { line, column, message, .. } = err(text, Path::new(".")) else {
        panic!("not a syntax error")
    };
    assert_eq!((line, column), (3, 22), "{message}");
}

#[test]
fn scene_missing_and_unreadable_files() {
    let dir = scratch("files");
    let scene = |path: &str| {
        with_material("Diffuse(albedo: (0.5, 0.5, 0.5))", &format!("shapes: [Mesh(path: {path:?}, material: \"m\")]"))
    };
    // Missing OBJ.
    let e = err(&scene("missing.obj"), &dir);
    let SceneError::MeshRead { ref obj, ref source, .. } = e else { panic!("missing OBJ: {e:?}") };
    assert_eq!(source.kind(), std::io::ErrorKind::NotFound);
    assert!(
        obj.ends_with("missing.obj") && e.to_string().contains("missing.obj") && e.to_string().starts_with(FILE),
        "{e}"
    );
    // Unreadable OBJ: a directory.
    std::fs::create_dir_all(dir.join("folder.obj")).unwrap();
    let e = err(&scene("folder.obj"), &dir);
    assert!(matches!(e, SceneError::MeshRead { .. }) && e.to_string().contains("folder.obj"), "{e:?}");
    // Not text.
    std::fs::write(dir.join("binary.obj"), [0xff, 0xfe, b'v', 0, b' ', 0, 0x80, 0x81]).unwrap();
    let e = err(&scene("binary.obj"), &dir);
    assert!(
        matches!(e, SceneError::MeshParse { .. })
            && e.to_string().contains("binary.obj")
            && e.to_string().contains("UTF-8"),
        "{e}"
    );
    // A missing scene file.
    let e = load_scene(&dir.join("nothing.ron")).unwrap_err();
    assert!(matches!(e, SceneError::Read { .. }) && e.to_string().contains("nothing.ron"), "{e}");
}

#[test]
fn scene_missing_mtl_is_an_error_only_when_needed() {
    let dir = scratch("mtl");
    std::fs::write(dir.join("tri.obj"), "mtllib gone.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl red\nf 1 2 3\n").unwrap();
    let own = with_material("Diffuse(albedo: (0.5, 0.5, 0.5))", "shapes: [Mesh(path: \"tri.obj\", material: \"m\")]");
    let s = load_scene_str(&own, &dir, FILE).expect("own material: the MTL is not needed");
    assert_eq!(s.geometry.primitives().len(), 1);
    let e = err(&minimal("shapes: [Mesh(path: \"tri.obj\")]"), &dir);
    let msg = e.to_string();
    assert!(matches!(e, SceneError::Mtl { .. }), "{e:?}");
    assert!(msg.contains("tri.obj") && msg.contains("gone.mtl") && msg.contains("material"), "{msg}");
    // No mtllib and no usemtl: the shape must name a material.
    std::fs::write(dir.join("bare.obj"), "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n").unwrap();
    let e = err(&minimal("shapes: [Mesh(path: \"bare.obj\")]"), &dir);
    assert!(
        matches!(e, SceneError::Mtl { .. })
            && e.to_string().contains("has no material")
            && e.to_string().contains("bare.obj"),
        "{e}"
    );
    // MTL values out of range.
    std::fs::write(dir.join("hot.obj"), "mtllib hot.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl a\nf 1 2 3\n").unwrap();
    std::fs::write(dir.join("hot.mtl"), "newmtl a\nKd 2 0 0\n").unwrap();
    let e = err(&minimal("shapes: [Mesh(path: \"hot.obj\")]"), &dir);
    assert!(
        matches!(e, SceneError::Mtl { .. }) && e.to_string().contains("Kd") && e.to_string().contains("hot.mtl"),
        "{e}"
    );
}

#[test]
fn scene_mtl_mapping() {
    let dir = scratch("map");
    std::fs::write(
        dir.join("four.obj"),
        "mtllib four.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl wall\nf 1 2 3\nusemtl chrome\nf 1 2 3\nusemtl glass\nf 1 2 3\nusemtl lamp\nf 1 2 3\nusemtl window\nf 1 2 3\n",
    )
    .unwrap();
    std::fs::write(
        dir.join("four.mtl"),
        "newmtl wall\nKd 0.5 0.25 0.125\nNi 1.5\nillum 2\nnewmtl chrome\nKs 0.9 0.9 0.9\nillum 5\nnewmtl glass\nNi 1.33\nillum 7\nnewmtl lamp\nKd 0.1 0.1 0.1\nKe 3 2 1\nnewmtl window\nNi 1.2\nd 0.5\n",
    )
    .unwrap();
    let s = load_scene_str(&minimal("shapes: [Mesh(path: \"four.obj\")]"), &dir, FILE).unwrap();
    use crate::materials::Material as M;
    let kinds: Vec<String> = s.materials.iter().map(|m| format!("{m:?}")).collect();
    assert!(matches!(s.materials[0], M::Diffuse(d) if d.albedo == glam::Vec3::new(0.5, 0.25, 0.125)), "{kinds:?}");
    assert!(matches!(s.materials[1], M::Mirror(m) if m.reflectance == glam::Vec3::splat(0.9)), "{kinds:?}");
    assert!(matches!(s.materials[2], M::Glass(g) if g.ior == 1.33), "{kinds:?}");
    assert!(matches!(s.materials[3], M::Diffuse(_)), "{kinds:?}");
    assert!(matches!(s.materials[4], M::Glass(g) if g.ior == 1.2), "{kinds:?}");
    assert_eq!(s.lights.len(), 1, "only the lamp emits");
    let crate::lights::Light::Area(a) = &s.lights[0] else { panic!() };
    assert_eq!(a.emission, glam::Vec3::new(3.0, 2.0, 1.0));
}
