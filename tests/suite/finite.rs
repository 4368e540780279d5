//! Nothing non-finite is ever produced, even where the geometry makes densities vanish or explode:
//! grazing connections, coincident surfaces and vertices, lights of almost no area, a camera inside
//! glass. The film would drop and count such values; here the count must stay zero.

use pathspace::film::Film;
use pathspace::integrators::bdpt::{Bdpt, BdptSettings};
use pathspace::integrators::pt::{PathTracer, PtSettings};
use pathspace::integrators::{render_pass, PixelEstimator, Progress};
use pathspace::scene::load_scene_str;
use std::path::Path;

fn scene(camera: &str, extra_shapes: &str) -> String {
    format!(
        r#"Scene(
    camera: ({camera}, resolution: (24, 24)),
    materials: {{
        "white": Diffuse(albedo: (0.8, 0.8, 0.8)),
        "glass": Glass(ior: 1.5),
        "rough": RoughGlass(roughness: 0.05, ior: 1.5),
        "metal": RoughConductor(roughness: 0.02, reflectance: (0.9, 0.9, 0.9)),
        "mirror": Mirror(),
    }},
    shapes: [
        Rect(transform: [RotateX(-90)], material: "white"),
        Rect(transform: [Translate((0, 1, -1))], material: "white"),
        // A second floor exactly on the first: coincident surfaces.
        Rect(transform: [Scale(0.5), RotateX(-90)], material: "metal"),
        Sphere(center: (0.4, 0.3, 0), radius: 0.3, material: "glass"),
        Sphere(center: (-0.4, 0.3, 0), radius: 0.3, material: "rough"),
        {extra_shapes}
    ],
    lights: [ Point(position: (0, 1.5, 0.5), intensity: (3, 3, 3)) ],
)"#
    )
}

fn check(name: &str, text: &str) {
    let scene = load_scene_str(text, Path::new("."), name).unwrap_or_else(|e| panic!("{name}: {e}"));
    let estimators: [(&str, Box<dyn PixelEstimator>); 2] = [
        ("pt", Box::new(PathTracer { settings: PtSettings { max_depth: 12, ..PtSettings::default() } })),
        ("bdpt", Box::new(Bdpt { settings: BdptSettings { max_depth: 12 } })),
    ];
    for (kind, est) in estimators {
        let mut film = Film::new(scene.camera.width, scene.camera.height);
        render_pass(&scene, est.as_ref(), 5, 0, 16, &mut film, &Progress::default()).unwrap();
        assert_eq!(film.dropped(), 0, "{name} with {kind}: non-finite samples were produced");
        assert!(film.image(1.0, 1.0).iter().all(|p| p.is_finite()));
    }
}

#[test]
fn a_light_of_almost_no_area_touching_a_wall() {
    // Area 4e-12, lying against the back wall: connections graze the wall and nearly coincide.
    check(
        "tiny-light.ron",
        &scene(
            "position: (0, 1, 3), look_at: (0, 0.5, 0)",
            r#"Rect(transform: [Scale(1e-6), Translate((0, 1, -1))], material: "white", emission: (1e10, 1e10, 1e10), two_sided_emission: true),"#,
        ),
    );
    check(
        "tiny-sphere-light.ron",
        &scene(
            "position: (0, 1, 3), look_at: (0, 0.5, 0)",
            r#"Sphere(center: (0, 1e-7, 0.5), radius: 1e-7, material: "white", emission: (1e12, 1e12, 1e12)),"#,
        ),
    );
}

#[test]
fn grazing_light_and_camera() {
    // A light standing perpendicular on the floor, and a camera whose view skims along the floor.
    check(
        "grazing.ron",
        &scene(
            "position: (0, 1e-4, 3), look_at: (0, 1e-4, 0)",
            r#"Rect(transform: [Scale(0.3), Translate((0, 0.3, 0.5))], material: "white", emission: (5, 5, 5), two_sided_emission: true),"#,
        ),
    );
}

#[test]
fn camera_inside_glass() {
    check(
        "inside-glass.ron",
        &scene(
            "position: (0.4, 0.3, 0), look_at: (0, 0.3, -1)",
            r#"Rect(transform: [Scale(0.3), RotateX(90), Translate((0, 1.9, 0))], material: "white", emission: (5, 5, 5)),"#,
        ),
    );
    check(
        "inside-rough-glass.ron",
        &scene(
            "position: (-0.4, 0.3, 0), look_at: (0, 0.3, -1)",
            r#"Rect(transform: [Scale(0.3), RotateX(90), Translate((0, 1.9, 0))], material: "white", emission: (5, 5, 5)),"#,
        ),
    );
}

#[test]
fn facing_mirrors() {
    check(
        "mirrors.ron",
        &scene(
            "position: (0, 0.5, 0.8), look_at: (0, 0.5, -1)",
            r#"Rect(transform: [Translate((0, 1, 0.9)), RotateY(180)], material: "mirror"), Rect(transform: [Scale(0.2), RotateX(90), Translate((0, 1.5, 0))], material: "white", emission: (5, 5, 5)),"#,
        ),
    );
}
