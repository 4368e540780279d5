//! Image files: linear HDR EXR and tone-mapped sRGB PNG, each written atomically (to a temporary file
//! beside the target, then renamed over it) so an interrupted write never leaves a broken image.

use crate::color::Rgb;
use std::io::Write;
use std::path::{Path, PathBuf};

/// A failed image write.
#[derive(Debug, thiserror::Error)]
pub enum OutputError {
    /// The file or its temporary could not be written.
    #[error("cannot write {path}: {source}")]
    Io {
        /// Target path.
        path: PathBuf,
        /// Cause.
        source: std::io::Error,
    },
    /// The encoder failed.
    #[error("cannot encode {path}: {message}")]
    Encode {
        /// Target path.
        path: PathBuf,
        /// What the encoder said.
        message: String,
    },
}

fn temp_path(path: &Path) -> PathBuf {
    let mut name = path.file_name().map(|n| n.to_os_string()).unwrap_or_default();
    name.push(format!(".partial-{}", std::process::id()));
    path.with_file_name(name)
}

/// Writes `bytes` to `path` atomically.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<(), OutputError> {
    let tmp = temp_path(path);
    let io = |source| OutputError::Io { path: path.to_path_buf(), source };
    let result = (|| {
        let mut f = std::fs::File::create(&tmp)?;
        f.write_all(bytes)?;
        f.sync_all()?;
        std::fs::rename(&tmp, path)
    })();
    if result.is_err() {
        let _ = std::fs::remove_file(&tmp);
    }
    result.map_err(io)
}

/// Writes a linear RGB f32 EXR.
pub fn write_exr(path: &Path, width: u32, height: u32, pixels: &[Rgb]) -> Result<(), OutputError> {
    use exr::prelude::*;
    let w = width as usize;
    let channels = SpecificChannels::rgb(|pos: Vec2<usize>| {
        let p = pixels[pos.y() * w + pos.x()];
        (p.x, p.y, p.z)
    });
    let image = Image::from_channels((width as usize, height as usize), channels);
    let mut buf = std::io::Cursor::new(Vec::new());
    // One thread writes the chunks in increasing line order, so an image's file is a function of its
    // pixels alone and two renders of one image can be compared with `cmp`.
    image
        .write()
        .non_parallel()
        .to_buffered(&mut buf)
        .map_err(|e| OutputError::Encode { path: path.to_path_buf(), message: e.to_string() })?;
    write_atomic(path, buf.get_ref())
}

/// Reads an RGB EXR (as written by [`write_exr`]) into (width, height, pixels).
pub fn read_exr(path: &Path) -> Result<(u32, u32, Vec<Rgb>), String> {
    use exr::prelude::*;
    let image = read_first_rgba_layer_from_file(
        path,
        |res, _| (res.width(), vec![Rgb::ZERO; res.width() * res.height()]),
        |(w, px), pos, (r, g, b, _a): (f32, f32, f32, f32)| {
            px[pos.y() * *w + pos.x()] = Rgb::new(r, g, b);
        },
    )
    .map_err(|e| format!("{}: {e}", path.display()))?;
    let size = image.layer_data.size;
    let (_, px) = image.layer_data.channel_data.pixels;
    Ok((size.width() as u32, size.height() as u32, px))
}

/// Linear to sRGB transfer function.
fn srgb_encode(v: f32) -> f32 {
    if v <= 0.003_130_8 {
        12.92 * v
    } else {
        1.055 * v.powf(1.0 / 2.4) - 0.055
    }
}

/// Filmic tone curve (Narkowicz's fit of the ACES reference transform), applied per channel.
fn tone_map(v: f32) -> f32 {
    let (a, b, c, d, e) = (2.51, 0.03, 2.43, 0.59, 0.14);
    ((v * (a * v + b)) / (v * (c * v + d) + e)).clamp(0.0, 1.0)
}

/// Writes an 8-bit sRGB PNG preview: linear values times 2^exposure, tone mapped, sRGB encoded.
pub fn write_png(path: &Path, width: u32, height: u32, pixels: &[Rgb], exposure: f32) -> Result<(), OutputError> {
    let scale = exposure.exp2();
    let mut data = Vec::with_capacity(pixels.len() * 3);
    for p in pixels {
        for c in [p.x, p.y, p.z] {
            let v = if c.is_finite() { c.max(0.0) * scale } else { 0.0 };
            data.push((srgb_encode(tone_map(v)) * 255.0 + 0.5) as u8);
        }
    }
    let mut buf = Vec::new();
    {
        let mut enc = png::Encoder::new(&mut buf, width, height);
        enc.set_color(png::ColorType::Rgb);
        enc.set_depth(png::BitDepth::Eight);
        let encode = |e: png::EncodingError| OutputError::Encode { path: path.to_path_buf(), message: e.to_string() };
        let mut writer = enc.write_header().map_err(encode)?;
        writer.write_image_data(&data).map_err(encode)?;
    }
    write_atomic(path, &buf)
}
