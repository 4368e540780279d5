//! Degenerate geometry in an OBJ: zero-area, underflowing and repeated-vertex triangles are dropped
//! at load and counted; needles, inverted and zero-length normals and coincident surfaces are kept
//! and render without a non-finite value, for the path tracer, BDPT and MLT.

use metropolis::{MltSettings, MltTarget};
use pathspace::film::Film;
use pathspace::integrators::bdpt::{Bdpt, BdptSettings};
use pathspace::integrators::pt::{PathTracer, PtSettings};
use pathspace::integrators::{render_pass, PixelEstimator, Progress};
use pathspace::scene::{load_scene, Scene};

/// An OBJ whose every vertex has its own normal (`f a//a`), so the shading normals are kept.
/// Returns the text and the number of triangles that must be dropped.
pub fn degenerate_obj() -> (String, usize) {
    let mut v = Vec::new();
    let mut n = Vec::new();
    let mut faces = Vec::new();
    let mut tri = |p: [[f64; 3]; 3], normal: [f64; 3]| {
        let base = v.len() + 1;
        for q in p {
            v.push(q);
            n.push(normal);
        }
        faces.push([base, base + 1, base + 2]);
    };
    let up = [0.0, 1.0, 0.0];
    // Kept: a floor of two triangles, and the same floor again (coincident surfaces).
    for _ in 0..2 {
        tri([[-2.0, 0.0, -2.0], [-2.0, 0.0, 2.0], [2.0, 0.0, 2.0]], up);
        tri([[-2.0, 0.0, -2.0], [2.0, 0.0, 2.0], [2.0, 0.0, -2.0]], up);
    }
    // Kept: a needle 2 long and 1e-6 wide standing over the floor.
    tri([[-1.0, 0.3, 0.0], [1.0, 0.3, 0.0], [0.0, 0.300001, 0.0]], [0.0, 0.0, 1.0]);
    // Kept: a wall whose shading normals point against its geometric normal (inverted).
    tri([[-1.0, 0.0, -1.0], [1.0, 0.0, -1.0], [1.0, 1.5, -1.0]], [0.0, 0.0, -1.0]);
    // Kept: a wall with zero-length normals (ignored: the geometric normal shades).
    tri([[-1.0, 0.0, -1.0], [1.0, 1.5, -1.0], [-1.0, 1.5, -1.0]], [0.0, 0.0, 0.0]);
    // Dropped: collinear points, one point three times (duplicate vertices), and a triangle whose
    // area underflows (sides of 1e-20 at the origin: the cross product squared is below f32's range).
    tri([[0.0, 0.5, 0.0], [0.5, 0.5, 0.0], [1.0, 0.5, 0.0]], up);
    tri([[0.2, 0.4, 0.1], [0.2, 0.4, 0.1], [0.2, 0.4, 0.1]], up);
    tri([[0.0, 0.0, 0.0], [1e-20, 0.0, 0.0], [0.0, 1e-20, 0.0]], up);
    let mut text = String::new();
    for q in &v {
        text += &format!("v {:e} {:e} {:e}\n", q[0], q[1], q[2]);
    }
    for q in &n {
        text += &format!("vn {} {} {}\n", q[0], q[1], q[2]);
    }
    for f in &faces {
        text += &format!("f {0}//{0} {1}//{1} {2}//{2}\n", f[0], f[1], f[2]);
    }
    // Dropped: a face naming the same vertex index twice.
    text += "f 1//1 1//1 2//2\n";
    (text, 4)
}

/// A scene around [`degenerate_obj`] with a small light, written to a fresh folder.
pub fn degenerate_scene_file(tag: &str) -> (std::path::PathBuf, usize) {
    let dir = std::env::temp_dir().join(format!("caustic-degenerate-{tag}-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let (obj, dropped) = degenerate_obj();
    std::fs::write(dir.join("degenerate.obj"), obj).unwrap();
    let scene = r#"Scene(
    camera: (position: (0.3, 1.2, 3), look_at: (0, 0.4, 0), fov: 45, resolution: (16, 16)),
    materials: { "white": Diffuse(albedo: (0.7, 0.7, 0.7)), "metal": RoughConductor(roughness: 0.1) },
    shapes: [
        Mesh(path: "degenerate.obj", material: "white"),
        Mesh(path: "degenerate.obj", material: "metal", smooth_normals: true),
        Rect(transform: [Scale(0.3), RotateX(90), Translate((0, 1.9, 0.5))], material: "white", emission: (20, 20, 20)),
    ],
    render: (max_depth: 6, spp: 4, seed: 0),
)"#;
    let path = dir.join("degenerate.ron");
    std::fs::write(&path, scene).unwrap();
    (path, 2 * dropped)
}

fn load() -> (Scene, usize) {
    let (path, dropped) = degenerate_scene_file("suite");
    (load_scene(&path).unwrap(), dropped)
}

#[test]
fn extremes_degenerate_triangles_are_dropped_and_counted_at_load() {
    let (scene, dropped) = load();
    assert_eq!(scene.dropped_triangles, dropped);
    // 4 + 4 kept triangles per mesh (floor twice, needle, two walls), twice, plus the light's two.
    assert_eq!(scene.geometry.primitives().len(), 2 * 7 + 2);
}

#[test]
fn extremes_degenerate_geometry_renders_finite_with_every_integrator() {
    let (scene, _) = load();
    let estimators: [(&str, Box<dyn PixelEstimator>); 2] = [
        ("pt", Box::new(PathTracer { settings: PtSettings { max_depth: 6, ..PtSettings::default() } })),
        ("bdpt", Box::new(Bdpt { settings: BdptSettings { max_depth: 6 } })),
    ];
    for (name, est) in estimators {
        let mut film = Film::new(16, 16);
        render_pass(&scene, est.as_ref(), 1, 0, 16, &mut film, &Progress::default()).unwrap();
        assert_eq!(film.dropped(), 0, "{name}: non-finite samples");
        let img = film.image(1.0 / 16.0, 1.0 / 16.0);
        assert!(img.iter().all(|p| p.is_finite()) && img.iter().any(|p| p.max_element() > 0.0), "{name}");
    }
    let settings = MltSettings { mutations_per_pixel: 16, chains: 32, bootstrap: 2000, ..MltSettings::default() };
    // The chains' image is finite, with no dropped splat and no invalid proposal.
    let (_, boot) = crate::common::mlt_chains_image(&scene, MltTarget::Multiplexed, 6, &settings);
    assert_eq!(boot.invalid, 0);
}
