//! Image textures: PNG (the `png` crate) and OpenEXR (the `exr` crate), looked up bilinearly.
//!
//! Texel (i, j), column i from the left and row j from the top of the image, has its centre at
//! u = (i + 1/2) / width, v = 1 - (j + 1/2) / height: v grows upwards, as OBJ and PLY texture
//! coordinates do, so (0, 0) is the image's bottom-left corner. A lookup at (u, v) blends the four
//! texels around x = u width - 1/2, y = (1 - v) height - 1/2 with weights (1 - fx)(1 - fy),
//! fx (1 - fy), (1 - fx) fy, fx fy, indices outside the image mapped by the texture's [`Wrap`].
//! A non-finite coordinate looks up texel (0, 0).
//!
//! PNG colour is sRGB-encoded ([`TexelEncoding::Srgb`], decoded by the exact sRGB curve); a
//! roughness reads the stored values linearly ([`TexelEncoding::Linear`]). Palette, grey and
//! low-bit-depth PNGs are expanded; alpha is ignored. EXR texels are linear as stored.
//!
//! Size budget: an image (texture or environment map) may hold at most [`MAX_TEXELS`] = 2^28
//! texels (16384 x 16384; some 3 GiB as linear RGB, twice that with an environment map's sampling
//! tables). Its dimensions are read from the PNG or EXR header first, and an image over the budget
//! is refused, naming the file, before any texel is decoded; a malformed header is an error too.
//!
//! ```ron materials
//! "wood": Diffuse(albedo: Texture((file: "textures/wood.png", wrap: Mirror, uv_scale: (2, 2)))),
//! "hdr_floor": Diffuse(albedo: Texture((file: "textures/floor.exr", wrap: Clamp))),
//! ```

use super::{UvMap, Wrap};
use crate::color::Rgb;
use glam::Vec2;
use std::path::Path;
use std::sync::Arc;

/// How stored texel values map to the linear values a lookup returns.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum TexelEncoding {
    /// 8- and 16-bit values are sRGB-encoded (colour parameters).
    Srgb,
    /// Values are linear, k / (2^bits - 1) (roughness).
    Linear,
}

/// An image ready for lookups.
#[derive(Clone, Debug)]
pub struct ImageTexture {
    /// Width in texels.
    pub width: usize,
    /// Height in texels.
    pub height: usize,
    /// Texels, row by row from the top.
    pub texels: Arc<[Rgb]>,
    /// Wrap mode.
    pub wrap: Wrap,
    /// The uv map applied first.
    pub map: UvMap,
}

impl ImageTexture {
    /// The bilinear value at `uv`.
    pub fn lookup(&self, uv: Vec2) -> Rgb {
        let t = self.map.apply(uv);
        let t = if t.is_finite() { t } else { Vec2::ZERO };
        let x = t.x as f64 * self.width as f64 - 0.5;
        let y = (1.0 - t.y as f64) * self.height as f64 - 0.5;
        let (x0, y0) = (x.floor(), y.floor());
        let (fx, fy) = ((x - x0) as f32, (y - y0) as f32);
        // Bounded before the conversion so that x0 + 1 cannot overflow for huge coordinates (where
        // an f32 uv has no fractional texel left anyway).
        let limit = (1u64 << 52) as f64;
        let bound = |v: f64| v.clamp(-limit, limit) as i64;
        let (x0, y0) = (bound(x0), bound(y0));
        let texel = |i: i64, j: i64| {
            let (i, j) = (self.wrap.index(i, self.width), self.wrap.index(j, self.height));
            self.texels[j * self.width + i]
        };
        (texel(x0, y0) * (1.0 - fx) + texel(x0 + 1, y0) * fx) * (1.0 - fy)
            + (texel(x0, y0 + 1) * (1.0 - fx) + texel(x0 + 1, y0 + 1) * fx) * fy
    }
}

/// The sRGB transfer function's inverse.
pub fn srgb_decode(c: f32) -> f32 {
    if c <= 0.040_45 {
        c / 12.92
    } else {
        ((c + 0.055) / 1.055).powf(2.4)
    }
}

/// Largest number of texels an image a scene reads may hold: 2^28.
pub const MAX_TEXELS: u64 = 1 << 28;

/// Refuses dimensions over [`MAX_TEXELS`] or empty ones.
fn check_size(width: u64, height: u64) -> Result<(), String> {
    if width == 0 || height == 0 {
        return Err(format!("the image is empty ({width} x {height} texels)"));
    }
    let texels = width.saturating_mul(height);
    if texels > MAX_TEXELS {
        return Err(format!(
            "its header gives {width} x {height} = {texels} texels, over the limit of {MAX_TEXELS} (2^28) texels an image may hold"
        ));
    }
    Ok(())
}

/// Decodes a PNG held in `bytes`: (width, height, texels from the top row). Its size is checked
/// against [`MAX_TEXELS`] from the header, before decoding.
pub fn decode_png(bytes: &[u8], encoding: TexelEncoding) -> Result<(usize, usize, Vec<Rgb>), String> {
    // The decoder's own allocation limit: at most 8 bytes (RGBA, 16 bits) per texel of the budget.
    let limits = png::Limits { bytes: (MAX_TEXELS * 8) as usize };
    let mut decoder = png::Decoder::new_with_limits(bytes, limits);
    decoder.set_transformations(png::Transformations::EXPAND);
    let mut reader = decoder.read_info().map_err(|e| format!("not a readable PNG: {e}"))?;
    check_size(reader.info().width as u64, reader.info().height as u64)?;
    let mut buf = vec![0; reader.output_buffer_size()];
    let info = reader.next_frame(&mut buf).map_err(|e| format!("not a readable PNG: {e}"))?;
    let (w, h) = (info.width as usize, info.height as usize);
    let channels = info.color_type.samples();
    let wide = info.bit_depth == png::BitDepth::Sixteen;
    let max = if wide { 65535.0 } else { 255.0 };
    let table: Vec<f32> = match (wide, encoding) {
        (false, TexelEncoding::Srgb) => (0..256).map(|k| srgb_decode(k as f32 / 255.0)).collect(),
        _ => Vec::new(),
    };
    let value = |k: u16| -> f32 {
        match encoding {
            TexelEncoding::Srgb if !wide => table[k as usize],
            TexelEncoding::Srgb => srgb_decode((k as f64 / max) as f32),
            TexelEncoding::Linear => (k as f64 / max) as f32,
        }
    };
    let bytes_per = if wide { 2 } else { 1 };
    let sample = |px: &[u8], c: usize| -> f32 {
        let k = if wide { u16::from_be_bytes([px[2 * c], px[2 * c + 1]]) } else { px[c] as u16 };
        value(k)
    };
    let stride = channels * bytes_per;
    let mut texels = Vec::with_capacity(w * h);
    for px in buf[..info.buffer_size()].chunks_exact(stride) {
        texels.push(match channels {
            1 | 2 => Rgb::splat(sample(px, 0)),
            _ => Rgb::new(sample(px, 0), sample(px, 1), sample(px, 2)),
        });
    }
    if w == 0 || h == 0 || texels.len() != w * h {
        return Err(format!("holds {} texels for a {w} x {h} image", texels.len()));
    }
    Ok((w, h, texels))
}

/// Reads a PNG or EXR file (by its extension) into (width, height, texels).
pub fn read_image(path: &Path, encoding: TexelEncoding) -> Result<(usize, usize, Vec<Rgb>), String> {
    let ext = path.extension().and_then(|e| e.to_str()).map(str::to_ascii_lowercase);
    match ext.as_deref() {
        Some("png") => {
            let bytes = std::fs::read(path).map_err(|e| format!("cannot read: {e}"))?;
            decode_png(&bytes, encoding)
        }
        Some("exr") => read_exr_image(path),
        _ => Err("must end in .png or .exr".into()),
    }
}

/// Reads the EXR at `path` into (width, height, texels), after checking every layer's size in its
/// header against [`MAX_TEXELS`].
pub fn read_exr_image(path: &Path) -> Result<(usize, usize, Vec<Rgb>), String> {
    if !path.is_file() {
        return Err("cannot read: no such file".into());
    }
    let meta = exr::meta::MetaData::read_from_file(path, false).map_err(|e| format!("not a readable EXR: {e}"))?;
    for h in &meta.headers {
        check_size(h.layer_size.width() as u64, h.layer_size.height() as u64)?;
    }
    let (w, h, px) = crate::film::read_exr(path).map_err(|e| {
        // The file is named by the caller.
        let prefix = format!("{}: ", path.display());
        format!("not a readable EXR: {}", e.strip_prefix(&prefix).unwrap_or(&e))
    })?;
    check_size(w as u64, h as u64)?;
    Ok((w as usize, h as usize, px))
}
