//! The size budget of image reads ([`super::MAX_TEXELS`]): a PNG or EXR whose header claims more
//! texels is refused by the loader, naming the file, before anything is decoded; malformed and
//! truncated headers are errors, never panics.

use super::image::read_image;
use super::TexelEncoding;
use crate::color::Rgb;
use crate::scene::load_scene_str;
use std::path::{Path, PathBuf};

fn scratch(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("caustic-budget-{}-{name}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// CRC-32 (ISO-HDLC, PNG's chunk checksum).
fn crc32(bytes: &[u8]) -> u32 {
    let mut c = !0u32;
    for &b in bytes {
        c ^= b as u32;
        for _ in 0..8 {
            c = if c & 1 == 1 { (c >> 1) ^ 0xedb8_8320 } else { c >> 1 };
        }
    }
    !c
}

/// A PNG signature and IHDR claiming `w` x `h` 8-bit RGB texels, with a valid checksum, then an
/// IDAT of a few bytes and IEND.
fn png_claiming(w: u32, h: u32) -> Vec<u8> {
    let mut out = b"\x89PNG\r\n\x1a\n".to_vec();
    let chunk = |out: &mut Vec<u8>, kind: &[u8], data: &[u8]| {
        out.extend_from_slice(&(data.len() as u32).to_be_bytes());
        let body = [kind, data].concat();
        out.extend_from_slice(&body);
        out.extend_from_slice(&crc32(&body).to_be_bytes());
    };
    let ihdr = [&w.to_be_bytes()[..], &h.to_be_bytes(), &[8, 2, 0, 0, 0]].concat();
    chunk(&mut out, b"IHDR", &ihdr);
    chunk(&mut out, b"IDAT", &[0x78, 0x9c, 0x03, 0x00, 0x00, 0x00, 0x00, 0x01]);
    chunk(&mut out, b"IEND", &[]);
    out
}

/// A valid 4 x 2 EXR.
fn small_exr(dir: &Path) -> Vec<u8> {
    let p = dir.join("small.exr");
    crate::film::write_exr(&p, 4, 2, &[Rgb::splat(0.5); 8]).unwrap();
    std::fs::read(&p).unwrap()
}

/// `exr` (from [`small_exr`]) with its data window rewritten to claim `w` x `h` texels.
fn exr_claiming(exr: &[u8], w: i32, h: i32) -> Vec<u8> {
    let mut bytes = exr.to_vec();
    let key = b"dataWindow\0box2i\0";
    let at = bytes.windows(key.len()).position(|k| k == key).expect("an EXR header has a data window") + key.len();
    // Attribute size (16), then xMin, yMin, xMax, yMax.
    bytes[at + 12..at + 16].copy_from_slice(&(w - 1).to_le_bytes());
    bytes[at + 16..at + 20].copy_from_slice(&(h - 1).to_le_bytes());
    bytes
}

fn load_error(dir: &Path, extra: &str) -> String {
    let text = format!("Scene(camera: (position: (0, 1, 3), look_at: (0, 1, 0)), {extra})");
    match load_scene_str(&text, dir, "budget.ron") {
        Ok(_) => panic!("accepted:\n{text}"),
        Err(e) => e.to_string(),
    }
}

#[test]
fn images_whose_header_claims_too_many_texels_are_refused_naming_the_file() {
    let dir = scratch("huge");
    std::fs::write(dir.join("huge.png"), png_claiming(100_000, 100_000)).unwrap();
    std::fs::write(dir.join("huge.exr"), exr_claiming(&small_exr(&dir), 100_000, 100_000)).unwrap();
    for (file, field) in [("huge.png", "albedo"), ("huge.exr", "albedo")] {
        let m = format!("materials: {{ \"m\": Diffuse({field}: Texture((file: \"{file}\"))) }}");
        let e = load_error(&dir, &m);
        assert!(e.contains("budget.ron") && e.contains(file) && e.contains("100000 x 100000"), "{e}");
        assert!(e.contains("over the limit of 268435456 (2^28) texels"), "{e}");
    }
    let e = load_error(&dir, "lights: [Environment(file: \"huge.exr\")]");
    assert!(e.contains("lights[0].file") && e.contains("huge.exr") && e.contains("over the limit"), "{e}");
    // Just under the budget the header passes its check (the missing texels are another error).
    std::fs::write(dir.join("wide.png"), png_claiming(1 << 14, 1 << 14)).unwrap();
    let e = read_image(&dir.join("wide.png"), TexelEncoding::Srgb).unwrap_err();
    assert!(!e.contains("over the limit"), "{e}");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn truncated_and_damaged_headers_are_errors_not_panics() {
    let dir = scratch("cut");
    let png = png_claiming(3, 2);
    let exr = small_exr(&dir);
    assert!(read_image(
        &{
            let p = dir.join("whole.exr");
            std::fs::write(&p, &exr).unwrap();
            p
        },
        TexelEncoding::Linear
    )
    .is_ok());
    for (name, bytes) in [("cut.png", &png), ("cut.exr", &exr)] {
        let p = dir.join(name);
        for cut in 0..bytes.len() {
            std::fs::write(&p, &bytes[..cut]).unwrap();
            assert!(read_image(&p, TexelEncoding::Srgb).is_err(), "{name} cut at {cut} was read");
            // Every byte of the header flipped in turn.
            if cut < 120 {
                let mut b = bytes.clone();
                b[cut] ^= 0xa5;
                std::fs::write(&p, &b).unwrap();
                let _ = read_image(&p, TexelEncoding::Srgb);
            }
        }
    }
    // Negative and overflowing data windows.
    for (w, h) in [(0, 2), (-5, 2), (i32::MAX, i32::MAX), (4, i32::MIN)] {
        let p = dir.join("odd.exr");
        std::fs::write(&p, exr_claiming(&exr, w, h)).unwrap();
        assert!(read_image(&p, TexelEncoding::Linear).is_err(), "{w} x {h}");
    }
    let _ = std::fs::remove_dir_all(&dir);
}
