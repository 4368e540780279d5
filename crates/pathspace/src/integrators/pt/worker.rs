//! One path-traced sample of one pixel.

use super::PtSettings;
use crate::color::Rgb;
use crate::geometry::Ray;
use crate::integrators::manifold::{self, Partition};
use crate::integrators::{is_specular, power_heuristic, PixelEstimator, RayStats, SampleOutput, ShadingPoint};
use crate::materials::TransportMode;
use crate::sampling::{Sampler, Stream};
use crate::scene::Scene;
use glam::Vec2;

/// The path tracer.
#[derive(Clone, Copy, Debug)]
pub struct PathTracer {
    /// Settings.
    pub settings: PtSettings,
}

impl PathTracer {
    /// Radiance arriving along `ray`. Random numbers come from the camera stream in a fixed pattern per
    /// bounce (light choice, light point, BSDF lobe and direction, roulette).
    pub fn radiance(&self, scene: &Scene, mut ray: Ray, sampler: &mut dyn Sampler, rays: &mut RayStats) -> Rgb {
        let mut l = Rgb::ZERO;
        let mut beta = Rgb::ONE;
        let mut eta_scale = 1.0f32;
        let mut specular = true;
        let mut prev_p = ray.origin;
        let mut prev_bsdf_pdf = 0.0f32;
        let mut bounces = 0u32;
        let paths = self.settings.paths;
        // Whether the scattering vertices so far (x1 .. x_bounces) are all specular, and whether
        // all but the last are: the specular prefix of the path that direct lighting at the current
        // hit, and of the path that emission from it, would complete.
        let mut all_specular = true;
        let mut all_but_last_specular = true;
        let mut partition = Partition::new(self.manifold_chain(scene));
        sampler.start_stream(Stream::Camera);
        loop {
            rays.extension += 1;
            let Some(hit) = scene.intersect(&ray) else {
                // Environment light is not rendered by manifold sampling: no partition check.
                if !scene.environment.is_empty()
                    && bounces >= self.settings.min_depth
                    && paths.counts(all_but_last_specular)
                {
                    l += beta * escaped(scene, ray.dir, specular, prev_bsdf_pdf);
                }
                break;
            };
            let wo = -ray.dir.normalize();
            if bounces >= self.settings.min_depth && paths.counts(all_but_last_specular) {
                // A light hit after a short caster chain is the manifold estimate's when it covers
                // this light (`ManifoldSettings::covers`), the tracer's own otherwise.
                let own = |li: u32| !(partition.covered() && self.settings.manifold.covers(scene, li as usize));
                if let Some((li, light)) = scene.area_light(&hit).filter(|&(li, _)| own(li)) {
                    let le = light.le(hit.ng, wo);
                    if le != Rgb::ZERO {
                        if specular {
                            l += beta * le;
                        } else {
                            let pdf_light =
                                scene.light_distribution.pmf(li as usize) * light.pdf_li(prev_p, hit.p, hit.ng).0;
                            l += beta * le * power_heuristic(prev_bsdf_pdf, pdf_light);
                        }
                    }
                }
            }
            if bounces >= self.settings.max_depth {
                break;
            }
            let sp = ShadingPoint::new(hit, wo, scene.material(&hit), TransportMode::Radiance);
            let u_light = sampler.next_1d();
            let u_prim = sampler.next_1d();
            let u_point = sampler.next_2d();
            let u_lobe = sampler.next_1d();
            let u_dir = sampler.next_2d();
            let u_rr = sampler.next_1d();

            if !sp.material.is_delta() && bounces + 1 >= self.settings.min_depth && paths.counts(all_specular) {
                l += beta * self.next_event(scene, &sp, u_light, u_prim, u_point, rays);
            }
            if !sp.material.is_delta() && paths.counts(false) {
                l += beta * self.manifold_events(scene, &sp, bounces, sampler, rays);
            }

            let Some((wi, bs)) = sp.sample(u_lobe, u_dir) else {
                break;
            };
            let cos = bs.wi.z.abs();
            beta *= bs.f * (cos / bs.pdf.0);
            if !crate::color::is_finite(beta) {
                // A material gave a non-finite throughput: the sample is dropped, and counted.
                return Rgb::splat(f32::NAN);
            }
            if beta == Rgb::ZERO {
                break;
            }
            all_but_last_specular = all_specular;
            all_specular &= is_specular(&sp.material);
            partition.scatter(!sp.material.is_delta(), scene.casters.kind(hit.shape).is_some());
            if paths.needs_specular_prefix() && !all_but_last_specular {
                // No path through here has a specular prefix any more.
                break;
            }
            eta_scale *= bs.eta * bs.eta;
            specular = bs.delta;
            prev_bsdf_pdf = bs.pdf.0;
            prev_p = hit.p;
            ray = hit.spawn_ray(wi);
            bounces += 1;

            if bounces > self.settings.rr_depth {
                // Roulette on the throughput with the radiance scaling of refraction removed, so paths
                // inside glass are not ended merely for crossing an interface.
                let rr = (beta * eta_scale).max_element();
                if rr < 1.0 {
                    let q = (1.0 - rr).max(0.0);
                    if u_rr < q {
                        break;
                    }
                    beta /= 1.0 - q;
                }
            }
        }
        l
    }

    /// Longest chain manifold sampling solves in `scene` (0 when it is off or there is no caster).
    fn manifold_chain(&self, scene: &Scene) -> u32 {
        if scene.casters.is_empty() {
            0
        } else {
            self.settings.manifold.longest_chain()
        }
    }

    /// Manifold next-event estimates at the non-specular vertex `sp` (the path's `bounces + 1`-th
    /// scattering vertex), one per chain length whose whole path respects the depth limits.
    fn manifold_events(
        &self,
        scene: &Scene,
        sp: &ShadingPoint,
        bounces: u32,
        sampler: &mut dyn Sampler,
        rays: &mut RayStats,
    ) -> Rgb {
        let mut l = Rgb::ZERO;
        for k in 1..=self.manifold_chain(scene) {
            let depth = bounces + 1 + k;
            if depth >= self.settings.min_depth && depth <= self.settings.max_depth {
                l += manifold::next_event(scene, &self.settings.manifold, sp, k as usize, sampler, rays);
            }
        }
        l
    }

    fn next_event(
        &self,
        scene: &Scene,
        sp: &ShadingPoint,
        u_light: f32,
        u_prim: f32,
        u_point: Vec2,
        rays: &mut RayStats,
    ) -> Rgb {
        let Some((li, p_light, _)) = scene.light_distribution.sample(u_light) else {
            return Rgb::ZERO;
        };
        let light = &scene.lights[li];
        let Some(ls) = light.sample_li(&scene.geometry, sp.hit.p, u_prim, u_point) else {
            return Rgb::ZERO;
        };
        if ls.li == Rgb::ZERO {
            return Rgb::ZERO;
        }
        let (f, pdf_bsdf) = sp.eval(ls.wi);
        if f == Rgb::ZERO {
            return Rgb::ZERO;
        }
        rays.shadow += 1;
        let shadow = sp.hit.spawn_ray_to(ls.p, ls.p_error, ls.n);
        if scene.occluded(&shadow) {
            return Rgb::ZERO;
        }
        let pdf_light = p_light * ls.pdf.0;
        // An escaped ray weighs itself against every environment light's density: so does this.
        let pdf_mis = if light.is_infinite() { scene.pdf_escaped(ls.wi) } else { pdf_light };
        let w = if ls.delta || light.is_delta() { 1.0 } else { power_heuristic(pdf_mis, pdf_bsdf.0) };
        f * ls.li * (w / pdf_light)
    }
}

/// Radiance of the environment seen by a ray that left the scene along `dir`, MIS-weighted against
/// next-event estimation unless the last bounce was specular (or there was none).
fn escaped(scene: &Scene, dir: glam::Vec3, specular: bool, prev_bsdf_pdf: f32) -> Rgb {
    let wi = dir.normalize();
    let le = scene.escaped(wi);
    if specular || le == Rgb::ZERO {
        return le;
    }
    le * power_heuristic(prev_bsdf_pdf, scene.pdf_escaped(wi))
}

impl PixelEstimator for PathTracer {
    fn estimate(&self, scene: &Scene, x: u32, y: u32, sampler: &mut dyn Sampler, out: &mut SampleOutput) {
        sampler.start_stream(Stream::Camera);
        let (raster, weight) = scene.camera.filter.sample_raster(x, y, sampler.next_2d());
        let lens = sampler.next_2d();
        let ray = scene.camera.generate_ray(raster, lens);
        out.value = self.radiance(scene, ray, sampler, &mut out.rays) * weight;
    }
}

/// Unidirectional evaluation of one state (Kelemen's original primary-sample-space target): a raster
/// position uniform over the camera's window (the image, widened by the filter's margin), then the
/// path traced from it. The image estimate of a pixel is (pixel count) x the mean of the splats
/// reaching it through the filter.
pub fn evaluate(
    scene: &Scene,
    settings: &PtSettings,
    sampler: &mut dyn Sampler,
) -> crate::integrators::bdpt::PathContribution {
    sampler.start_stream(Stream::Camera);
    let (raster, window) = scene.camera.sample_window(sampler.next_2d());
    let lens = sampler.next_2d();
    let ray = scene.camera.generate_ray(raster, lens);
    let mut rays = RayStats::default();
    let l = PathTracer { settings: *settings }.radiance(scene, ray, sampler, &mut rays) * window;
    crate::integrators::bdpt::PathContribution {
        splats: vec![(raster, l)],
        contribution: crate::color::luminance(l),
        rays,
    }
}
