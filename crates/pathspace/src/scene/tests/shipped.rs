//! The scenes in `scenes/` load and look like what they claim to be.

use super::repo_root;
use crate::geometry::Primitive;
use crate::lights::Light;
use crate::materials::Material;
use crate::scene::{load_scene, Scene};
use glam::Vec2;

fn load(name: &str) -> Scene {
    let path = repo_root().join("scenes").join(name);
    load_scene(&path).unwrap_or_else(|e| panic!("{name} failed to load: {e}"))
}

/// Every area light triangle faces down and sits just below the ceiling (y = 1.99 or 2).
fn assert_ceiling_light(scene: &Scene) {
    let areas: Vec<_> =
        scene.lights.iter().filter_map(|l| if let Light::Area(a) = l { Some(a) } else { None }).collect();
    assert_eq!(areas.len(), 1, "one area light");
    for &p in &areas[0].prims {
        let Primitive::Triangle(t) = scene.geometry.primitives()[p as usize] else { panic!("light is not a mesh") };
        let n = t.geometric_normal();
        assert!(n.y < -0.999, "light must face down, normal {n}");
        let p = t.positions();
        assert!(p.iter().all(|v| v.y > 1.95 && v.y < 1.99), "light just below the ceiling: {p:?}");
    }
    assert!(areas[0].area < 0.2, "small light, area {}", areas[0].area);
}

/// Every border pixel's primary ray hits the box: the camera frames it with nothing escaping.
fn assert_framed(scene: &Scene) {
    let c = &scene.camera;
    assert_eq!((c.width, c.height), (256, 256));
    for i in 0..256 {
        let f = i as f32 + 0.5;
        for r in [Vec2::new(f, 0.5), Vec2::new(f, 255.5), Vec2::new(0.5, f), Vec2::new(255.5, f)] {
            let ray = c.generate_ray(r, Vec2::ZERO);
            assert!(scene.intersect(&ray).is_some(), "pixel {r} sees the void");
        }
    }
}

#[test]
fn scene_cornell_diffuse_loads() {
    let s = load("cornell-diffuse.ron");
    assert_eq!(s.geometry.primitives().len(), 36);
    assert_eq!(s.dropped_triangles, 0);
    assert_ceiling_light(&s);
    assert_framed(&s);
    let Light::Area(a) = &s.lights[0] else { panic!() };
    assert_eq!(a.emission, glam::Vec3::new(17.0, 12.0, 4.0));
    assert!(!a.two_sided);
    assert!(s.materials.iter().all(|m| matches!(m, Material::Diffuse(_))));
    // Red left wall, green right wall.
    let albedo_at = |x: f32| {
        let ray = crate::geometry::Ray::new(glam::Vec3::new(0.0, 1.6, 0.0), glam::Vec3::new(x, 0.0, 0.0));
        let hit = s.intersect(&ray).unwrap();
        let Material::Diffuse(d) = s.material(&hit) else { panic!() };
        d.albedo
    };
    assert!(albedo_at(-1.0).x > 0.5 && albedo_at(-1.0).y < 0.1, "left wall red");
    assert!(albedo_at(1.0).y > 0.4 && albedo_at(1.0).x < 0.2, "right wall green");
    assert_eq!(
        s.settings,
        crate::scene::RenderSettings {
            max_depth: 16,
            spp: 64,
            seed: 0,
            manifold: crate::integrators::manifold::ManifoldMode::Auto
        }
    );
}

#[test]
fn scene_cornell_caustics_loads() {
    let s = load("cornell-caustics.ron");
    assert_ceiling_light(&s);
    assert_framed(&s);
    let spheres: Vec<_> = s
        .geometry
        .primitives()
        .iter()
        .filter_map(|p| if let Primitive::Sphere(sp) = p { Some(*sp) } else { None })
        .collect();
    assert_eq!(spheres.len(), 2);
    let kinds: Vec<_> = spheres.iter().map(|sp| s.materials[s.shapes[sp.shape as usize].material as usize]).collect();
    assert!(kinds.iter().any(|m| matches!(m, Material::Mirror(_))));
    assert!(kinds.iter().any(|m| matches!(m, Material::Glass(g) if g.ior == 1.5)));
    // The spheres rest on the floor inside the box.
    for sp in &spheres {
        assert!((sp.center.y - sp.radius).abs() < 1e-6 && sp.center.x.abs() + sp.radius < 1.0);
    }
}

#[test]
fn scene_readme_example_loads() {
    let readme = std::fs::read_to_string(repo_root().join("scenes/README.md")).unwrap();
    let start = readme.find("## A complete example").expect("example section");
    let body = &readme[start..];
    let code = body.split("```ron\n").nth(1).and_then(|b| b.split("```").next()).expect("ron block");
    let s =
        crate::scene::load_scene_str(code, &repo_root().join("scenes"), "README.md").unwrap_or_else(|e| panic!("{e}"));
    assert_eq!((s.camera.width, s.camera.height), (320, 240));
    assert_eq!(s.settings.spp, 128);
    assert_eq!(s.settings.max_depth, 16);
}

#[test]
fn the_water_tank_is_closed_and_faces_out() {
    let s = load("water-tank.ron");
    assert!(!s.casters.is_empty(), "the water is a caster");
    // From a point inside the water every ray leaves through the water's outer side or meets the floor.
    let inside = glam::Vec3::new(0.1, 0.3, -0.05);
    let mut sampler = crate::sampling::IndependentSampler::new(5);
    for _ in 0..2000 {
        use crate::sampling::Sampler;
        let d = crate::sampling::warp::sample_uniform_sphere(sampler.next_2d());
        let hit = s.intersect(&crate::geometry::Ray::new(inside, d)).expect("closed: every ray hits");
        if s.casters.kind(hit.shape).is_some() {
            assert!(hit.ng.dot(d) > 0.0, "the water's normal faces out ({d}, {})", hit.ng);
        } else {
            assert!(d.y < 0.0 && hit.p.y.abs() < 1e-4, "only the floor closes the water: {d} hit {}", hit.p);
        }
    }
}

#[test]
fn the_files_each_scene_reads_are_its_inputs() {
    let names = |s: &Scene| s.inputs.iter().map(|i| i.name.as_str()).collect::<Vec<_>>().join(" ");
    assert_eq!(names(&load("cornell-diffuse.ron")), "meshes/CornellBox-Original.mtl meshes/CornellBox-Original.obj");
    assert_eq!(names(&load("textured.ron")), "meshes/wall_quad.ply textures/tiles.png");
    assert_eq!(names(&load("env-glass.ron")), "sky.exr textures/floor.png");
    assert_eq!(names(&load("cornell-caustics.ron")), "");
}
