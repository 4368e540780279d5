//! Transforms: step order, matrix form, normals, Rect and Cuboid, and the global world transform.

use super::{minimal, repo_root};
use crate::geometry::{Primitive, Ray};
use crate::scene::desc::{parse, Step};
use crate::scene::transform::{compose, Xf};
use crate::scene::{load_scene, load_scene_str, load_scene_with, LoadOptions, Scene};
use glam::{DMat4, DVec3, Mat4, Vec2, Vec3};

fn steps(text: &str) -> Vec<Step> {
    let d = parse(&minimal(&format!("shapes: [Rect(material: \"m\", transform: {text})]"))).expect("parses");
    match &d.shapes[0] {
        crate::scene::desc::ShapeDesc::Rect { transform, .. } => transform.clone(),
        _ => unreachable!(),
    }
}

fn close(a: DMat4, b: DMat4) -> bool {
    a.abs_diff_eq(b, 1e-12)
}

#[test]
fn scene_transform_order_and_matrix_agree() {
    // Scale first, then rotate, then translate: (1, 0, 0) -> (2, 0, 0) -> (0, 2, 0) -> (1, 2, 0).
    let m = compose(&steps("[Scale(2), RotateZ(90), Translate((1, 0, 0))]"));
    assert!(m.transform_point3(DVec3::X).abs_diff_eq(DVec3::new(1.0, 2.0, 0.0), 1e-12), "{m}");
    // The other order gives something else.
    let r = compose(&steps("[Translate((1, 0, 0)), RotateZ(90), Scale(2)]"));
    assert!(r.transform_point3(DVec3::X).abs_diff_eq(DVec3::new(0.0, 4.0, 0.0), 1e-12), "{r}");
    // Row-major matrix form, general Rotate, and per-axis Scale all agree.
    let rows = compose(&steps("[Matrix(((0, -2, 0, 1), (2, 0, 0, 0), (0, 0, 2, 0), (0, 0, 0, 1)))]"));
    let general = compose(&steps("[Scale((2, 2, 2)), Rotate(axis: (0, 0, 5), degrees: 90), Translate((1, 0, 0))]"));
    assert!(close(m, rows), "{m} vs {rows}");
    assert!(close(m, general), "{m} vs {general}");
    // RotateX / RotateY match the general form.
    assert!(close(compose(&steps("[RotateX(30)]")), compose(&steps("[Rotate(axis: (1, 0, 0), degrees: 30)]"))));
    assert!(close(compose(&steps("[RotateY(-70)]")), compose(&steps("[Rotate(axis: (0, 2, 0), degrees: -70)]"))));
}

#[test]
fn scene_normals_use_the_inverse_transpose() {
    let xf = Xf::new(DMat4::from_scale(DVec3::new(1.0, 2.0, 1.0)));
    // The plane x + y = 0 (normal (1, 1, 0)) becomes x + y/2 = 0, normal ∝ (1, 0.5, 0).
    let n = xf.normal(DVec3::new(1.0, 1.0, 0.0).normalize());
    assert!(n.abs_diff_eq(DVec3::new(1.0, 0.5, 0.0).normalize(), 1e-12), "{n}");
}

fn mesh_scene(shape: &str) -> Scene {
    let text = minimal(&format!("materials: {{ \"m\": Diffuse(albedo: (0.5, 0.5, 0.5)) }}, shapes: [{shape}]"));
    load_scene_str(&text, std::path::Path::new("."), "t.ron").unwrap()
}

fn triangles(s: &Scene) -> Vec<crate::geometry::Triangle> {
    s.geometry
        .primitives()
        .iter()
        .filter_map(|p| if let Primitive::Triangle(t) = p { Some(*t) } else { None })
        .collect()
}

#[test]
fn scene_rect_and_cuboid() {
    let rect = triangles(&mesh_scene("Rect(material: \"m\")"));
    assert_eq!(rect.len(), 2);
    let area: f32 = rect.iter().map(|t| t.area()).sum();
    assert!((area - 4.0).abs() < 1e-6, "area {area}");
    assert!(rect.iter().all(|t| t.geometric_normal() == Vec3::Z));
    assert!(rect.iter().flat_map(|t| *t.positions()).all(|p| p.z == 0.0 && p.x.abs() == 1.0 && p.y.abs() == 1.0));
    // A mirroring transform keeps the front side on the transformed normal's side.
    let flipped = triangles(&mesh_scene("Rect(material: \"m\", transform: [Scale((1, 1, -1))])"));
    assert!(flipped.iter().all(|t| t.geometric_normal() == -Vec3::Z));
    let cube = triangles(&mesh_scene("Cuboid(material: \"m\", transform: [Scale(0.5), Translate((3, 0, 0))])"));
    assert_eq!(cube.len(), 12);
    let area: f32 = cube.iter().map(|t| t.area()).sum();
    assert!((area - 6.0).abs() < 1e-5, "area {area}");
    for t in &cube {
        let [p0, p1, p2] = *t.positions();
        let c = (p0 + p1 + p2) / 3.0 - Vec3::new(3.0, 0.0, 0.0);
        assert!(c.dot(t.geometric_normal()) > 0.0, "cuboid face must face outward");
    }
}

#[test]
fn scene_world_transform_scales_everything() {
    let path = repo_root().join("scenes/cornell-caustics.ron");
    let base = load_scene(&path).unwrap();
    for (scale, shift) in
        [(1e-4, Vec3::ZERO), (1e5, Vec3::ZERO), (1.0, Vec3::splat(1e5)), (3.0, Vec3::new(-7.0, 2.0, 5.0))]
    {
        let world = Mat4::from_translation(shift) * Mat4::from_scale(Vec3::splat(scale));
        let s = load_scene_with(&path, &LoadOptions { world_transform: world, ..LoadOptions::default() }).unwrap();
        let tol = |x: f32| 1e-5 * x.abs().max(scale) + 1e-5 * shift.abs().max_element();
        for (a, b) in base.geometry.primitives().iter().zip(s.geometry.primitives()) {
            match (a, b) {
                (Primitive::Sphere(a), Primitive::Sphere(b)) => {
                    assert!(
                        (b.radius - a.radius * scale).abs() <= 1e-5 * b.radius,
                        "radius {} vs {}",
                        b.radius,
                        a.radius
                    );
                    assert!((b.center - (a.center * scale + shift)).abs().max_element() <= tol(b.center.length()));
                }
                (Primitive::Triangle(a), Primitive::Triangle(b)) => {
                    for k in 0..3 {
                        let (pa, pb) = (a.positions()[k], b.positions()[k]);
                        assert!((pb - (pa * scale + shift)).abs().max_element() <= tol(pb.length()));
                    }
                }
                _ => panic!("primitive kinds differ"),
            }
        }
        let (c0, c1) = (&base.camera, &s.camera);
        assert!((c1.position - (c0.position * scale + shift)).abs().max_element() <= tol(c1.position.length()));
        assert!(c1.rotation.abs_diff_eq(c0.rotation, 1e-6));
        assert!((c1.focus_distance - c0.focus_distance * scale).abs() <= 1e-5 * c1.focus_distance);
        assert_eq!(c1.tan_half_fov, c0.tan_half_fov);
        // The same pixels see the same shapes. Rays through (x + 0.5, y + 0.5) with x = y run exactly
        // along the box's corner edges, where either wall is a correct first hit; the samples sit off
        // that diagonal.
        let mut same = 0;
        for y in (0..256).step_by(8) {
            for x in (0..256).step_by(8) {
                let r = Vec2::new(x as f32 + 0.5, y as f32 + 0.3);
                let h0 = base.intersect(&base.camera.generate_ray(r, Vec2::ZERO)).map(|h| h.shape);
                let h1 = s.intersect(&s.camera.generate_ray(r, Vec2::ZERO)).map(|h| h.shape);
                same += (h0 == h1) as u32;
            }
        }
        assert_eq!(same, 1024, "scale {scale} shift {shift}: only {same} of 1024 pixels see the same shape");
    }
}

#[test]
fn scene_world_transform_keeps_point_light_irradiance() {
    let text = minimal("lights: [Point(position: (0, 2, 0), intensity: (1, 2, 3)), Spot(position: (0, 2, 0), look_at: (1, 0, 0), intensity: (1, 1, 1))]");
    let s = crate::scene::load_scene_str_with(
        &text,
        std::path::Path::new("."),
        "t.ron",
        &LoadOptions { world_transform: Mat4::from_scale(Vec3::splat(10.0)), ..LoadOptions::default() },
    )
    .unwrap();
    let crate::lights::Light::Point(p) = &s.lights[0] else { panic!() };
    assert_eq!(p.position, Vec3::new(0.0, 20.0, 0.0));
    assert!((p.intensity - Vec3::new(100.0, 200.0, 300.0)).abs().max_element() < 1e-3);
    let crate::lights::Light::Spot(sp) = &s.lights[1] else { panic!() };
    assert!((sp.direction - Vec3::new(1.0, -2.0, 0.0).normalize()).length() < 1e-6);
    assert!(
        (sp.cos_end - 30f32.to_radians().cos()).abs() < 1e-6 && (sp.cos_start - 25f32.to_radians().cos()).abs() < 1e-6
    );
    // Non-uniform world scaling is refused when the scene has spheres.
    let spheres = repo_root().join("scenes/cornell-caustics.ron");
    let e = load_scene_with(
        &spheres,
        &LoadOptions { world_transform: Mat4::from_scale(Vec3::new(1.0, 2.0, 1.0)), ..LoadOptions::default() },
    )
    .unwrap_err();
    assert!(e.to_string().contains("world_transform"), "{e}");
    // A primary ray check that the camera convention holds: the image centre looks at look_at.
    let c = s.camera.generate_ray(Vec2::new(128.0, 128.0), Vec2::ZERO);
    let _: Ray = c;
    assert!((c.dir - Vec3::new(0.0, 0.0, -1.0)).length() < 1e-5);
}

#[test]
fn scene_to_world_camera_matches_look_at() {
    let a = mesh_scene("Rect(material: \"m\")");
    // position (0, 1, 3) looking at (0, 1, 0): identity rotation, translation (0, 1, 3).
    let text = "Scene(camera: (to_world: ((1, 0, 0, 0), (0, 1, 0, 1), (0, 0, 1, 3), (0, 0, 0, 1))))";
    let b = load_scene_str(text, std::path::Path::new("."), "t.ron").unwrap();
    assert_eq!(a.camera.position, b.camera.position);
    assert!(a.camera.rotation.abs_diff_eq(b.camera.rotation, 1e-6));
    assert_eq!(b.camera.focus_distance, 1.0);
}

#[test]
fn scene_smooth_normals() {
    let dir = std::env::temp_dir().join(format!("caustic-scene-{}-smooth", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    // Two triangles folded along the y axis at 90 degrees: the shared vertices average to 45 degrees.
    std::fs::write(dir.join("fold.obj"), "v 0 0 0\nv 0 1 0\nv 1 0 0\nv 0 0 1\nf 1 3 2\nf 1 2 4\n").unwrap();
    let text = minimal("materials: { \"m\": Diffuse(albedo: (0.5, 0.5, 0.5)) }, shapes: [Mesh(path: \"fold.obj\", material: \"m\", smooth_normals: true)]");
    let s = load_scene_str(&text, &dir, "t.ron").unwrap();
    let tris = triangles(&s);
    let n = *s.geometry.normals(&tris[0]).expect("smooth normals");
    let shared = Vec3::new(1.0, 0.0, 1.0).normalize();
    assert!((n[0] - shared).length() < 1e-6 && (n[2] - shared).length() < 1e-6, "{n:?}");
    assert!((n[1] - Vec3::Z).length() < 1e-6, "unshared vertex keeps its face normal: {n:?}");
}
