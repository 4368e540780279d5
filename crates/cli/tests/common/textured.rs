//! A scene that reads files besides its RON (a texture and an environment map), for the tests of
//! what a render's checkpoint and shard records fingerprint. Included by the tests that use it
//! (a module of `common`).

use crate::common::{scratch, SCENE};
use std::path::{Path, PathBuf};

/// A fresh scratch folder holding [`SCENE`] as `box.ron` with its floor textured by `textures/wood.exr`
/// and an environment map `sky.exr` around it (both 4x2 EXRs of `value`).
pub fn textured_scratch(name: &str, value: f32) -> PathBuf {
    let d = scratch(name);
    let ron = SCENE
        .replace(
            r#""glass": Glass"#,
            r#""wood": Diffuse(albedo: Texture((file: "textures/wood.exr"))), "glass": Glass"#,
        )
        .replace(
            r#"Rect(transform: [RotateX(-90)], material: "white")"#,
            r#"Rect(transform: [RotateX(-90)], material: "wood")"#,
        )
        .replace("    render:", "    lights: [Environment(file: \"sky.exr\", scale: 0.5)],\n    render:");
    assert!(ron.contains("wood.exr") && ron.contains("sky.exr") && ron.contains(r#"material: "wood""#));
    std::fs::write(d.join("box.ron"), ron).unwrap();
    std::fs::create_dir_all(d.join("textures")).unwrap();
    write_image(&d.join("textures/wood.exr"), value);
    write_image(&d.join("sky.exr"), value);
    d
}

/// Writes a 4x2 EXR whose texels are all `value`.
pub fn write_image(path: &Path, value: f32) {
    let px = vec![pathspace::color::Rgb::splat(value); 8];
    pathspace::film::write_exr(path, 4, 2, &px).unwrap();
}
