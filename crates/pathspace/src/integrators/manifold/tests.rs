//! The solver on chains with solutions known in closed form (a flat mirror, a flat interface, in and
//! out of a glass sphere), the constraint's Jacobian and the generalized geometry term against finite
//! differences, and failures that stay finite.

use super::casters::differential_at;
use super::constraint::{linearize, ChainVertex, Event};
use super::solver::{generalized_geometry, is_physical, light_tangents, NewtonSettings, SolveOutcome};
use super::walk::{Adjacency, Surfaces};
use crate::geometry::{tangent_frame, Geometry, Primitive, Sphere, Triangle, VertexAttributes};
use crate::materials::refract;
use glam::{DVec3, Vec3};

const NEWTON: NewtonSettings = NewtonSettings { max_iterations: 40, tolerance: 1e-12 };

/// A square of half size `h` in the plane y = 0, facing +y, as two triangles.
/// Newton on `g` with the adjacency of all its triangles.
fn newton(g: &Geometry, x0: DVec3, y: DVec3, chain: &mut [ChainVertex], s: &NewtonSettings) -> SolveOutcome {
    let adjacency = Adjacency::all(g);
    super::solver::newton(&Surfaces { geometry: g, adjacency: &adjacency }, x0, y, chain, s)
}

fn plane(h: f32) -> Geometry {
    let p = [Vec3::new(-h, 0.0, -h), Vec3::new(h, 0.0, -h), Vec3::new(h, 0.0, h), Vec3::new(-h, 0.0, h)];
    let tri = |a: usize, b: usize, c: usize| Primitive::Triangle(Triangle::new([p[a], p[b], p[c]], 0));
    // Counter-clockwise seen from +y.
    Geometry::new(vec![tri(0, 2, 1), tri(0, 3, 2)])
}

fn vertex(g: &Geometry, prim: u32, p: DVec3, event: Event, ior: f64) -> ChainVertex {
    ChainVertex { prim, event, ior, diff: differential_at(g, prim, p) }
}

/// The primitive of the plane under `p`.
fn plane_prim(p: DVec3) -> u32 {
    if p.x >= p.z {
        0
    } else {
        1
    }
}

#[test]
fn flat_mirror_solution_and_geometry_term_are_the_mirrored_lights() {
    let g = plane(4.0);
    let x0 = DVec3::new(-0.5, 1.0, 0.0);
    let y = DVec3::new(0.7, 2.0, 0.3);
    let mirrored = DVec3::new(y.x, -y.y, y.z);
    let exact = x0 + (mirrored - x0) / 3.0;
    let seed = DVec3::new(0.3, 0.0, -0.4);
    let mut chain = [vertex(&g, plane_prim(seed), seed, Event::Reflect, 1.0)];
    let out = newton(&g, x0, y, &mut chain, &NEWTON);
    assert!(out.converged, "{out:?}");
    assert!((chain[0].diff.p - exact).length() < 1e-9, "{} vs {exact}", chain[0].diff.p);
    assert!(is_physical(x0, &chain, y));
    // A light facing down at y: its mirror image faces up. G = cos' / r'².
    let n_light = DVec3::new(0.0, -1.0, 0.0);
    let ty = light_tangents(y, Some(n_light), chain[0].diff.p).unwrap();
    let gen = generalized_geometry(x0, &chain, y, ty).unwrap();
    let d = x0 - mirrored;
    let ordinary = (d.normalize().dot(DVec3::Y)).abs() / d.length_squared();
    assert!((gen / ordinary - 1.0).abs() < 1e-9, "generalized {gen} vs mirrored {ordinary}");
}

#[test]
fn flat_interface_solution_is_snells_point() {
    let g = plane(4.0);
    let ior = 1.33;
    // x0 in the water (below, inside), the light above in the air.
    let x0 = DVec3::new(0.0, -1.0, 0.0);
    let q = DVec3::new(0.3, 0.0, 0.2);
    let d = (q - x0).normalize().as_vec3();
    let out = refract(-d, -Vec3::Y, 1.0 / ior as f32).unwrap().as_dvec3();
    // `refract` returns the direction leaving the surface on the far side.
    let y = q + 1.5 * out;
    let seed = DVec3::new(-0.2, 0.0, 0.5);
    let mut chain = [vertex(&g, plane_prim(seed), seed, Event::Refract, ior)];
    let s = newton(&g, x0, y, &mut chain, &NEWTON);
    assert!(s.converged, "{s:?}");
    // The f32 refraction of the construction limits the comparison.
    assert!((chain[0].diff.p - q).length() < 1e-6, "{} vs {q}", chain[0].diff.p);
    assert!(is_physical(x0, &chain, y));
    // Snell's law holds at the solution to the solver's precision.
    let p = chain[0].diff.p;
    let (wo, wi) = ((x0 - p).normalize(), (y - p).normalize());
    let sin = |w: DVec3| (w - DVec3::Y * w.y).length();
    assert!((ior * sin(wo) - sin(wi)).abs() < 1e-10);
}

/// A light path from `x0` into and out of the sphere aimed at `aim`: (entry, exit, a point beyond).
fn through_sphere(s: &Sphere, x0: DVec3, aim: DVec3, ior: f64) -> (DVec3, DVec3, DVec3) {
    let c = s.center.as_dvec3();
    let r = s.radius as f64;
    let hit = |o: DVec3, d: DVec3, far: bool| {
        let oc = o - c;
        let b = oc.dot(d);
        let disc = (b * b - oc.length_squared() + r * r).sqrt();
        o + d * if far { -b + disc } else { -b - disc }
    };
    let d0 = (aim - x0).normalize();
    let a = hit(x0, d0, false);
    let na = (a - c) / r;
    let d1 = refract(-d0.as_vec3(), na.as_vec3(), ior as f32).unwrap().as_dvec3().normalize();
    let b = hit(a, d1, true);
    let nb = (b - c) / r;
    let d2 = refract(-d1.as_vec3(), -nb.as_vec3(), (1.0 / ior) as f32).unwrap().as_dvec3().normalize();
    // Short of the image of x0 (about 3 from the centre), where the chain would be singular.
    (a, b, b + 0.6 * d2)
}

fn sphere_setup() -> (Geometry, Sphere, DVec3, [DVec3; 3]) {
    let s = Sphere { center: Vec3::new(0.0, 1.0, 0.0), radius: 0.5, shape: 0 };
    let g = Geometry::new(vec![Primitive::Sphere(s)]);
    let x0 = DVec3::new(0.2, 0.0, 0.1);
    let (a, b, y) = through_sphere(&s, x0, DVec3::new(0.05, 0.7, 0.0), 1.5);
    (g, s, x0, [a, b, y])
}

#[test]
fn a_chain_in_and_out_of_a_glass_sphere_converges() {
    let (g, s, x0, [a, b, y]) = sphere_setup();
    // Spherical aberration lets marginal chains reach y too; a seed near the constructed one finds it.
    let seed_a = s.project(a + DVec3::new(0.03, 0.0, -0.02));
    let seed_b = s.project(b + DVec3::new(-0.03, 0.0, 0.02));
    let mut chain = [vertex(&g, 0, seed_a, Event::Refract, 1.5), vertex(&g, 0, seed_b, Event::Refract, 1.5)];
    let out = newton(&g, x0, y, &mut chain, &NEWTON);
    assert!(out.converged, "{out:?}");
    // The construction refracted in f32.
    assert!((chain[0].diff.p - a).length() < 1e-5 && (chain[1].diff.p - b).length() < 1e-5);
    assert!(is_physical(x0, &chain, y));
    println!("sphere chain: {} Newton steps", out.iterations);
}

/// Solves the sphere chain for the light at `y`, starting from `start`.
fn solve_sphere(g: &Geometry, x0: DVec3, y: DVec3, start: &[ChainVertex; 2]) -> [ChainVertex; 2] {
    let mut c = *start;
    assert!(newton(g, x0, y, &mut c, &NEWTON).converged);
    c
}

#[test]
fn the_generalized_geometry_term_matches_finite_differences() {
    let (g, s, x0, [a, b, _]) = sphere_setup();
    let start = [vertex(&g, 0, a, Event::Refract, 1.5), vertex(&g, 0, b, Event::Refract, 1.5)];
    let (_, _, y) = through_sphere(&s, x0, DVec3::new(0.05, 0.7, 0.0), 1.5);
    let sol = solve_sphere(&g, x0, y, &start);
    for normal in [Some(DVec3::new(0.3, -1.0, 0.2).normalize()), None] {
        let ty = light_tangents(y, normal, sol[1].diff.p).unwrap();
        let gen = generalized_geometry(x0, &sol, y, ty).unwrap();
        let h = 1e-5;
        let w = |dy: DVec3| (solve_sphere(&g, x0, y + dy, &sol)[0].diff.p - x0).normalize();
        let da = (w(h * ty.0) - w(-h * ty.0)) / (2.0 * h);
        let db = (w(h * ty.1) - w(-h * ty.1)) / (2.0 * h);
        let fd = da.cross(db).length();
        println!("sphere chain G: analytic {gen:.6e}, finite differences {fd:.6e}");
        assert!((gen / fd - 1.0).abs() < 1e-5, "{gen} vs {fd}");
    }
}

#[test]
fn the_jacobian_matches_finite_differences_at_a_solution() {
    let (g, _, x0, [a, b, y]) = sphere_setup();
    let start = [vertex(&g, 0, a, Event::Refract, 1.5), vertex(&g, 0, b, Event::Refract, 1.5)];
    let sol = solve_sphere(&g, x0, y, &start);
    let lin = linearize(x0, &sol, y).unwrap();
    let h = 1e-6;
    for var in 0..4 {
        let moved = |sign: f64| {
            let mut c = sol;
            let v = &mut c[var / 2];
            let d = if var % 2 == 0 { v.diff.dp_du } else { v.diff.dp_dv };
            v.diff = differential_at(&g, 0, v.diff.p + sign * h * d);
            linearize(x0, &c, y).unwrap().c
        };
        let (p, m) = (moved(1.0), moved(-1.0));
        for row in 0..4 {
            let fd = (p[row] - m[row]) / (2.0 * h);
            assert!((fd - lin.j[row][var]).abs() < 1e-6, "J[{row}][{var}]: {fd} vs {}", lin.j[row][var]);
        }
    }
}

#[test]
fn a_curved_triangle_mirror_reflects_about_its_interpolated_normal() {
    let n = [Vec3::new(0.3, 1.0, 0.0).normalize(), Vec3::new(-0.2, 1.0, 0.1).normalize(), Vec3::new(0.0, 1.0, -0.3)];
    let mut attrs = VertexAttributes::default();
    let p = [Vec3::new(-2.0, 0.0, -2.0), Vec3::new(0.0, 0.0, 2.5), Vec3::new(2.0, 0.0, -2.0)];
    let t = attrs.triangle(p, 0, Some([n[0], n[1], n[2].normalize()]), None);
    let g = Geometry::with_attributes(vec![Primitive::Triangle(t)], attrs);
    let x0 = DVec3::new(-0.4, 1.2, 0.1);
    let y = DVec3::new(0.5, 1.5, -0.2);
    let mut chain = [vertex(&g, 0, DVec3::new(0.0, 0.0, 0.0), Event::Reflect, 1.0)];
    let out = newton(&g, x0, y, &mut chain, &NEWTON);
    assert!(out.converged, "{out:?}");
    let v = &chain[0].diff;
    let (wo, wi) = ((x0 - v.p).normalize(), (y - v.p).normalize());
    let reflected = 2.0 * wo.dot(v.n) * v.n - wo;
    assert!((reflected - wi).length() < 1e-10);
    assert!(v.n.dot(DVec3::Y) < 0.9999, "the normal is not the flat one");
}

#[test]
fn a_chain_with_no_solution_fails_and_stays_finite() {
    let g = plane(1.0);
    // Endpoints on opposite sides of the mirror: no reflection joins them.
    let x0 = DVec3::new(-0.5, 1.0, 0.0);
    let y = DVec3::new(0.6, -1.0, 0.2);
    let mut chain = [vertex(&g, 0, DVec3::new(0.5, 0.0, -0.5), Event::Reflect, 1.0)];
    let out = newton(&g, x0, y, &mut chain, &NEWTON);
    assert!(!out.converged || !is_physical(x0, &chain, y));
    assert!(chain[0].diff.p.is_finite() && chain[0].diff.n.is_finite());
    // A frame at the pole stays finite too.
    let (s, t) = tangent_frame(DVec3::new(0.0, 0.0, -1.0));
    assert!(s.is_finite() && t.is_finite());
}
