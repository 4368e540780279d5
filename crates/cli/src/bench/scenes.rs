//! Deterministically generated benchmark geometry: a Cornell box with a finely tessellated sphere
//! (about 20k triangles), a displaced sphere of about a million triangles, and a small renderable
//! Cornell box scene with analytic spheres for the path-tracer measurement.

use glam::Vec3;

/// Triangle vertices.
pub type Tri = [Vec3; 3];

fn quad(o: Vec3, u: Vec3, v: Vec3) -> [Tri; 2] {
    [[o, o + u, o + u + v], [o, o + u + v, o + v]]
}

/// The five walls of a unit Cornell box ([0, 1]³, open towards +z), a tall block and a short block.
fn cornell_walls() -> Vec<Tri> {
    let mut t = Vec::new();
    t.extend(quad(Vec3::ZERO, Vec3::Z, Vec3::X)); // floor
    t.extend(quad(Vec3::Y, Vec3::X, Vec3::Z)); // ceiling
    t.extend(quad(Vec3::ZERO, Vec3::X, Vec3::Y)); // back
    t.extend(quad(Vec3::ZERO, Vec3::Y, Vec3::Z)); // left
    t.extend(quad(Vec3::X, Vec3::Z, Vec3::Y)); // right
    for (lo, size) in [
        (Vec3::new(0.15, 0.0, 0.25), Vec3::new(0.3, 0.6, 0.3)),
        (Vec3::new(0.6, 0.0, 0.55), Vec3::new(0.25, 0.3, 0.25)),
    ] {
        let (x, y, z) = (Vec3::X * size.x, Vec3::Y * size.y, Vec3::Z * size.z);
        for (o, u, v) in [(lo, x, z), (lo + y, z, x), (lo, y, x), (lo + z, x, y), (lo, z, y), (lo + x, y, z)] {
            t.extend(quad(o, u, v));
        }
    }
    t
}

/// A UV sphere, radially displaced by `bump(direction)` (relative to the radius).
fn uv_sphere(center: Vec3, radius: f32, rings: u32, segments: u32, bump: impl Fn(Vec3) -> f32) -> Vec<Tri> {
    let at = |i: u32, j: u32| {
        let theta = std::f32::consts::PI * i as f32 / rings as f32;
        let phi = std::f32::consts::TAU * (j % segments) as f32 / segments as f32;
        let d = Vec3::new(theta.sin() * phi.cos(), theta.cos(), theta.sin() * phi.sin());
        center + radius * (1.0 + bump(d)) * d
    };
    let mut t = Vec::with_capacity((2 * rings * segments) as usize);
    for i in 0..rings {
        for j in 0..segments {
            let (a, b, c, d) = (at(i, j), at(i + 1, j), at(i + 1, j + 1), at(i, j + 1));
            if i > 0 {
                t.push([a, b, d]);
            }
            if i + 1 < rings {
                t.push([b, c, d]);
            }
        }
    }
    t
}

/// A Cornell box with a tessellated sphere: 19,834 triangles.
pub fn cornell_20k() -> Vec<Tri> {
    let mut t = cornell_walls();
    t.extend(uv_sphere(Vec3::new(0.7, 0.55, 0.3), 0.2, 100, 100, |_| 0.0));
    t
}

/// A sphere of radius 1 with sum-of-sines displacement, 4 rings² - 4 rings triangles
/// (rings = 500: 998,000 triangles).
pub fn displaced_sphere(rings: u32) -> Vec<Tri> {
    let bump = |d: Vec3| {
        0.08 * ((9.0 * d.x).sin() * (7.0 * d.y).sin() * (11.0 * d.z).sin()) + 0.02 * (40.0 * d.x + 33.0 * d.y).sin()
    };
    uv_sphere(Vec3::ZERO, 1.0, rings, 2 * rings, bump)
}

/// Noisy terrain over the unit square: an `n` × `n` vertex heightfield (sums of sines plus hashed
/// value noise), 2 (n - 1)² triangles (n = 708: 999,698 triangles).
pub fn terrain(n: u32) -> Vec<Tri> {
    let hash = |i: u32, j: u32| {
        let h = (i.wrapping_mul(0x8da6_b343) ^ j.wrapping_mul(0xd816_3841)).wrapping_mul(0x9e37_79b9);
        (h >> 8) as f32 / (1u32 << 24) as f32 - 0.5
    };
    let at = |i: u32, j: u32| {
        let (x, z) = (i as f32 / (n - 1) as f32, j as f32 / (n - 1) as f32);
        let y = 0.08 * (7.0 * x).sin() * (5.0 * z).cos() + 0.03 * (23.0 * x + 17.0 * z).sin() + 0.004 * hash(i, j);
        Vec3::new(x, y, z)
    };
    let mut t = Vec::with_capacity(2 * ((n - 1) * (n - 1)) as usize);
    for i in 0..n - 1 {
        for j in 0..n - 1 {
            let (a, b, c, d) = (at(i, j), at(i + 1, j), at(i + 1, j + 1), at(i, j + 1));
            t.push([a, b, c]);
            t.push([a, c, d]);
        }
    }
    t
}
