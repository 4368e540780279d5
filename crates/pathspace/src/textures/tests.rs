//! Texture lookups against analytic values, the checkerboard, PNG decoding and the parameter syntax.

use super::*;
use crate::scene::desc::parse_part;
use glam::Vec3;
use std::sync::Arc;

fn image(w: usize, h: usize, texels: Vec<Rgb>, wrap: Wrap) -> ImageTexture {
    ImageTexture { width: w, height: h, texels: Arc::from(texels), wrap, map: UvMap::IDENTITY }
}

fn close(a: Rgb, b: Rgb) -> bool {
    (a - b).abs().max_element() < 1e-6
}

/// Texels a b / c d (top row first).
fn two_by_two(wrap: Wrap) -> (ImageTexture, [Rgb; 4]) {
    let t = [Vec3::new(1.0, 0.0, 0.0), Vec3::new(0.0, 1.0, 0.0), Vec3::new(0.0, 0.0, 1.0), Vec3::new(1.0, 1.0, 1.0)];
    (image(2, 2, t.to_vec(), wrap), t)
}

#[test]
fn bilinear_lookup_matches_the_analytic_blend() {
    let (img, [a, b, c, d]) = two_by_two(Wrap::Repeat);
    // Texel centres: a at (1/4, 3/4) (top left), d at (3/4, 1/4).
    assert!(close(img.lookup(Vec2::new(0.25, 0.75)), a));
    assert!(close(img.lookup(Vec2::new(0.75, 0.25)), d));
    assert!(close(img.lookup(Vec2::new(0.5, 0.5)), (a + b + c + d) * 0.25));
    // x = 0.375 * 2 - 0.5 = 0.25 past a's centre towards b.
    assert!(close(img.lookup(Vec2::new(0.375, 0.75)), a * 0.75 + b * 0.25));
    // y = (1 - 0.6) * 2 - 0.5 = 0.3 below the top row's centre.
    let want = (a * 0.75 + b * 0.25) * 0.7 + (c * 0.75 + d * 0.25) * 0.3;
    assert!(close(img.lookup(Vec2::new(0.375, 0.6)), want));
}

#[test]
fn wrap_modes_map_outside_coordinates() {
    let (rep, [a, b, c, d]) = two_by_two(Wrap::Repeat);
    // u = 0 lies halfway between texel -1 (b, repeated) and texel 0 (a).
    assert!(close(rep.lookup(Vec2::new(0.0, 0.75)), (a + b) * 0.5));
    assert!(close(rep.lookup(Vec2::new(1.25, 1.75)), a));
    let (clamp, _) = two_by_two(Wrap::Clamp);
    assert!(close(clamp.lookup(Vec2::new(-3.0, 0.75)), a));
    assert!(close(clamp.lookup(Vec2::new(0.75, -2.0)), d));
    let (mirror, _) = two_by_two(Wrap::Mirror);
    // Texel -1 mirrors to texel 0: at u = 0 only a.
    assert!(close(mirror.lookup(Vec2::new(0.0, 0.75)), a));
    assert!(close(mirror.lookup(Vec2::new(-0.25, 0.25)), c));
    assert_eq!((0..8).map(|i| Wrap::Mirror.index(i - 4, 2)).collect::<Vec<_>>(), [0, 1, 1, 0, 0, 1, 1, 0]);
    assert_eq!(Wrap::Repeat.index(-1, 3), 2);
    assert_eq!(Wrap::Clamp.index(7, 3), 2);
    // A non-finite coordinate reads texel (0, 0)'s neighbourhood without panicking.
    assert!(rep.lookup(Vec2::new(f32::NAN, 0.0)).is_finite());
    // Huge coordinates (a mesh's texcoord of 1e20) look up a texel without overflowing.
    for wrap in [Wrap::Repeat, Wrap::Clamp, Wrap::Mirror] {
        let (t, _) = two_by_two(wrap);
        for u in [1e20, -1e20, f32::MAX, f32::MIN] {
            assert!(t.lookup(Vec2::new(u, u)).is_finite());
        }
    }
}

#[test]
fn uv_scale_and_offset_apply_before_the_lookup() {
    let (mut img, [a, ..]) = two_by_two(Wrap::Repeat);
    img.map = UvMap { scale: Vec2::splat(2.0), offset: Vec2::new(0.5, 0.0) };
    // (0.375 * 2 + 0.5, 0.375 * 2) = (1.25, 0.75): a, repeated.
    assert!(close(img.lookup(Vec2::new(0.375, 0.375)), a));
}

#[test]
fn checkerboard_alternates_by_square() {
    let c = CheckerDesc {
        even: checker::CheckerValue::Grey(0.9),
        odd: checker::CheckerValue::Rgb([0.1, 0.2, 0.3]),
        squares: 2,
        uv_scale: (1.0, 1.0),
        uv_offset: (0.0, 0.0),
    }
    .build();
    let (e, o) = (Rgb::splat(0.9), Vec3::new(0.1, 0.2, 0.3));
    assert_eq!(c.lookup(Vec2::new(0.1, 0.1)), e);
    assert_eq!(c.lookup(Vec2::new(0.6, 0.1)), o);
    assert_eq!(c.lookup(Vec2::new(0.6, 0.6)), e);
    assert_eq!(c.lookup(Vec2::new(0.1, 0.9)), o);
    assert_eq!(c.lookup(Vec2::new(-0.1, 0.1)), o);
    assert_eq!(c.lookup(Vec2::new(-0.1, -0.1)), e);
    // Exactly half the area is even: a fine grid over the unit square.
    let n = 400;
    let even =
        (0..n * n).filter(|k| c.lookup(Vec2::new((k % n) as f32 + 0.5, (k / n) as f32 + 0.5) / n as f32) == e).count();
    assert_eq!(even * 2, n * n);
}

#[test]
fn srgb_decoding_is_the_standard_curve() {
    assert_eq!(srgb_decode(0.0), 0.0);
    assert!((srgb_decode(1.0) - 1.0).abs() < 1e-6);
    assert!((srgb_decode(0.5) - 0.214_041).abs() < 1e-5);
    assert!((srgb_decode(0.04) - 0.04 / 12.92).abs() < 1e-9);
}

fn encode_png(w: u32, h: u32, color: png::ColorType, depth: png::BitDepth, data: &[u8]) -> Vec<u8> {
    let mut out = Vec::new();
    {
        let mut e = png::Encoder::new(&mut out, w, h);
        e.set_color(color);
        e.set_depth(depth);
        let mut wr = e.write_header().unwrap();
        wr.write_image_data(data).unwrap();
    }
    out
}

#[test]
fn png_colour_is_decoded_as_srgb_and_roughness_linearly() {
    let bytes = encode_png(2, 1, png::ColorType::Rgb, png::BitDepth::Eight, &[255, 128, 0, 10, 20, 30]);
    let (w, h, t) = decode_png(&bytes, TexelEncoding::Srgb).unwrap();
    assert_eq!((w, h), (2, 1));
    assert!(close(t[0], Vec3::new(1.0, srgb_decode(128.0 / 255.0), 0.0)));
    let (_, _, lin) = decode_png(&bytes, TexelEncoding::Linear).unwrap();
    assert!(close(lin[1], Vec3::new(10.0, 20.0, 30.0) / 255.0));
    let grey16 = encode_png(1, 1, png::ColorType::Grayscale, png::BitDepth::Sixteen, &[0x80, 0x00]);
    let (_, _, g) = decode_png(&grey16, TexelEncoding::Linear).unwrap();
    assert!(close(g[0], Rgb::splat(32768.0 / 65535.0)));
}

#[test]
fn malformed_png_is_an_error_not_a_panic() {
    let good = encode_png(4, 4, png::ColorType::Rgba, png::BitDepth::Eight, &[7; 64]);
    for cut in [0, 8, 20, 33, good.len() / 2, good.len() - 5] {
        assert!(decode_png(&good[..cut], TexelEncoding::Srgb).is_err(), "cut at {cut}");
    }
    let mut flipped = good.clone();
    flipped[40] ^= 0xff;
    assert!(decode_png(&flipped, TexelEncoding::Srgb).is_err());
    assert!(decode_png(b"not a png at all", TexelEncoding::Srgb).is_err());
}

#[test]
fn parameters_read_as_constants_or_textures() {
    let c: ColorParam = parse_part("(0.5, 0.25, 1)").unwrap();
    assert!(matches!(c, ColorParam::Rgb([0.5, 0.25, 1.0])));
    let t: ColorParam = parse_part("Texture((file: \"a.png\", wrap: Clamp, uv_scale: (2, 3)))").unwrap();
    let ColorParam::Texture(TextureDesc::Texture(d)) = t else { panic!("{t:?}") };
    assert_eq!((d.file.as_str(), d.wrap, d.uv_scale), ("a.png", Wrap::Clamp, (2.0, 3.0)));
    let k: ColorParam = parse_part("Checker((even: 1, odd: (0, 0.5, 0), squares: 3))").unwrap();
    assert!(matches!(k, ColorParam::Texture(TextureDesc::Checker(CheckerDesc { squares: 3, .. }))));
    let r: ScalarParam = parse_part("0.3").unwrap();
    assert!(matches!(r, ScalarParam::Value(v) if v == 0.3));
    let r: ScalarParam = parse_part("Checker((even: 0.1, odd: 0.6))").unwrap();
    assert!(r.texture().is_some());
    let e = parse_part::<ColorParam>("Textur((file: \"a.png\"))").unwrap_err();
    assert!(e.code.to_string().contains("Texture((file"), "{e}");
}

#[test]
fn textured_albedo_keeps_energy() {
    use crate::materials::{Diffuse, Material, RoughPlasticDesc, TransportMode};
    use rand::{Rng, SeedableRng};
    let checker = |even: f64, odd: [f64; 3]| {
        Texture::Checker(
            CheckerDesc {
                even: checker::CheckerValue::Grey(even),
                odd: checker::CheckerValue::Rgb(odd),
                squares: 4,
                uv_scale: (1.0, 1.0),
                uv_offset: (0.0, 0.0),
            }
            .build(),
        )
    };
    let tex = MaterialTextures { color: Some(checker(1.0, [0.3, 0.6, 0.9])), roughness: None };
    let diffuse = Material::Diffuse(Diffuse { albedo: Rgb::splat(0.5) });
    let plastic: RoughPlasticDesc =
        parse_part("(albedo: Checker((even: 1, odd: (0.3, 0.6, 0.9), squares: 4)), roughness: 0.3)").unwrap();
    let plastic = plastic.build();
    let mut rng = rand_pcg::Pcg32::seed_from_u64(5);
    for _ in 0..64 {
        let uv = Vec2::new(rng.random(), rng.random());
        let want = tex.color.as_ref().unwrap().rgb(uv);
        let cos: f32 = rng.random_range(0.05..1.0);
        let wo = Vec3::new((1.0 - cos * cos).sqrt(), 0.0, cos);
        // Diffuse: every sample's weight f cos / pdf is the looked-up albedo, at most 1.
        let m = tex.apply(diffuse, uv);
        for _ in 0..16 {
            let s = m.sample(wo, rng.random(), Vec2::new(rng.random(), rng.random()), TransportMode::Radiance).unwrap();
            let w = s.f * s.wi.z.abs() / s.pdf.0;
            assert!(close(w, want) && w.max_element() <= 1.0 + 1e-6, "{w} vs {want}");
        }
        // Rough plastic with the textured base: the directional albedo (mean weight) stays <= 1.
        let m = tex.apply(plastic, uv);
        let n = 4000;
        let (mut s1, mut s2) = (0.0f64, 0.0f64);
        for _ in 0..n {
            let w = m
                .sample(wo, rng.random(), Vec2::new(rng.random(), rng.random()), TransportMode::Radiance)
                .filter(|s| !s.delta)
                .map_or(0.0, |s| (s.f.max_element() * s.wi.z.abs() / s.pdf.0) as f64);
            s1 += w;
            s2 += w * w;
        }
        let mean = s1 / n as f64;
        let se = ((s2 / n as f64 - mean * mean).max(0.0) / n as f64).sqrt();
        // One-sided z-test at 1e-4 (z = 3.72) against energy conservation.
        assert!(mean <= 1.0 + 3.72 * se, "directional albedo {mean} +- {se} at uv {uv}, cos {cos}");
    }
}

#[test]
fn a_typo_inside_a_texture_is_named_at_its_line_and_column() {
    let scene = |albedo: &str| {
        format!(
            "Scene(\n    camera: (position: (0, 1, 3), look_at: (0, 1, 0)),\n    materials: {{\n        \"m\": Diffuse(albedo: {albedo}),\n    }},\n)"
        )
    };
    let err = |albedo: &str| match crate::scene::load_scene_str(&scene(albedo), std::path::Path::new("."), "t.ron") {
        Ok(_) => panic!("accepted {albedo}"),
        Err(e) => e.to_string(),
    };
    let e = err("Texture((fiel: \"x.png\"))");
    assert!(e.starts_with("t.ron:4:"), "{e}");
    assert!(e.contains("field named `fiel`, expected one of `file`, `wrap`, `uv_scale`, or `uv_offset`"), "{e}");
    assert!(!e.contains("did not match"), "{e}");
    let e = err("Checker((even: 0.1, od: 0.9))");
    assert!(e.starts_with("t.ron:4:") && e.contains("field named `od`") && e.contains("`odd`"), "{e}");
    let e = err("Textur((file: \"x.png\"))");
    assert!(e.contains("variant named `Textur`, expected either `Texture` or `Checker`"), "{e}");
    let e = err("Texture((wrap: Clamp))");
    assert!(e.contains("`file`") && !e.contains("did not match"), "{e}");
    // A constant of the wrong shape still gets the general message.
    let e = err("\"red\"");
    assert!(e.starts_with("t.ron:4:") && e.contains("expected an RGB triple (r, g, b), Texture("), "{e}");
    let rough = |r: &str| {
        let text = scene("(0.5, 0.5, 0.5)")
            .replace("Diffuse(albedo: (0.5, 0.5, 0.5))", &format!("RoughConductor(roughness: {r})"));
        crate::scene::load_scene_str(&text, std::path::Path::new("."), "t.ron").unwrap_err().to_string()
    };
    let e = rough("Checker((even: 0.1, odd: 0.2, squres: 3))");
    assert!(e.starts_with("t.ron:4:") && e.contains("field named `squres`"), "{e}");
}
