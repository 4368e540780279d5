//! Non-finite values planted on purpose are counted and never written: a pixel estimator returning
//! NaN and infinity for some samples and NaN splats for others, through the orchestrator; and a
//! Metropolis target whose f is NaN or infinite for some states, or whose splats are NaN.

use crate::common::{cornell, CornellExtras};
use glam::{Mat4, Vec2};
use metropolis::{render_targets, Bootstrap, ChainSet, Evaluation, MltSettings, MltTarget, Target};
use pathspace::color::{luminance, Rgb};
use pathspace::film::Film;
use pathspace::integrators::pt::{PathTracer, PtSettings};
use pathspace::integrators::{render_pass, PixelEstimator, Progress, SampleOutput};
use pathspace::sampling::Sampler;
use pathspace::scene::Scene;

/// The path tracer, with every sample of some pixels replaced: NaN where (x + y) % 3 == 0, +inf
/// where it is 1, and with a NaN splat added where (x + 2y) % 5 == 0. With `poison` false the same
/// samples are zero and the splats left out: what the film must hold when it drops them.
struct Poisoned {
    inner: PathTracer,
    poison: bool,
}

impl PixelEstimator for Poisoned {
    fn estimate(&self, scene: &Scene, x: u32, y: u32, sampler: &mut dyn Sampler, out: &mut SampleOutput) {
        self.inner.estimate(scene, x, y, sampler, out);
        let bad = match (x + y) % 3 {
            0 => f32::NAN,
            1 => f32::INFINITY,
            _ => return,
        };
        out.value = if self.poison { Rgb::new(0.5, bad, 0.5) } else { Rgb::ZERO };
        if self.poison && matches!((x + 2 * y) % 5, 0) {
            out.splats.push((Vec2::new(x as f32 + 0.5, y as f32 + 0.5), Rgb::splat(f32::NAN)));
        }
    }
}

#[test]
fn extremes_planted_nan_and_infinite_samples_are_counted_not_written() {
    let scene = cornell(Mat4::IDENTITY, CornellExtras::default(), 12, 10);
    let inner = PathTracer { settings: PtSettings { max_depth: 4, ..PtSettings::default() } };
    let spp = 6;
    let render = |poison| {
        let mut film = Film::new(12, 10);
        render_pass(&scene, &Poisoned { inner, poison }, 3, 0, spp, &mut film, &Progress::default()).unwrap();
        film
    };
    let (poisoned, clean) = (render(true), render(false));
    let pixels = (0..10u32).flat_map(|y| (0..12u32).map(move |x| (x, y)));
    let bad_values = pixels.clone().filter(|(x, y)| (x + y) % 3 < 2).count() as u64;
    let bad_splats = pixels.filter(|(x, y)| (x + y) % 3 < 2 && (x + 2 * y) % 5 == 0).count() as u64;
    assert_eq!(poisoned.dropped(), (bad_values + bad_splats) * spp as u64);
    assert_eq!(clean.dropped(), 0);
    // The dropped samples count as zero; nothing else changes.
    assert_eq!(poisoned.sample_sums(), clean.sample_sums());
    assert_eq!(poisoned.splat_sums(), clean.splat_sums());
    assert!(poisoned.image(1.0 / spp as f64, 1.0 / spp as f64).iter().all(|p| p.is_finite()));
}

/// A rendering target whose f is made NaN (or infinite) on the states whose true f is positive
/// with bits ≡ 0 (or 1) mod 7, and whose splats are NaN where the bits are ≡ 2 mod 7 (f kept).
struct PoisonedTarget<T> {
    inner: T,
}

/// What the poison does to a state of true contribution `f`.
#[derive(PartialEq)]
enum Poison {
    None,
    BadF,
    BadSplat,
}

fn poison(f: f32) -> Poison {
    match (f > 0.0, f.to_bits() % 7) {
        (true, 0 | 1) => Poison::BadF,
        (true, 2) => Poison::BadSplat,
        _ => Poison::None,
    }
}

impl<T: Target> Target for PoisonedTarget<T> {
    fn evaluate(&self, sampler: &mut dyn Sampler) -> Evaluation {
        let mut e = self.inner.evaluate(sampler);
        match poison(e.f) {
            Poison::BadF => e.f = if matches!(e.f.to_bits() % 7, 0) { f32::NAN } else { f32::INFINITY },
            Poison::BadSplat => e.splats.iter_mut().for_each(|s| s.1 = Rgb::splat(f32::NAN)),
            Poison::None => {}
        }
        e
    }
}

#[test]
fn extremes_planted_nan_contributions_in_metropolis_are_counted_not_written() {
    let scene = cornell(Mat4::IDENTITY, CornellExtras { light_half_size: 0.5, ..CornellExtras::default() }, 8, 8);
    let settings =
        MltSettings { mutations_per_pixel: 64, chains: 64, bootstrap: 5000, seed: 2, ..MltSettings::default() };
    let clean = render_targets(&scene, MltTarget::Multiplexed, 3);
    let poisoned: Vec<_> =
        render_targets(&scene, MltTarget::Multiplexed, 3).into_iter().map(|inner| PoisonedTarget { inner }).collect();
    let (a, b) = (Bootstrap::new(&clean, &settings).unwrap(), Bootstrap::new(&poisoned, &settings).unwrap());
    // The bootstrap counts exactly the states made invalid and takes them as zero.
    let (mut bad, mut kept) = (0u64, 0.0f64);
    for i in 0..settings.bootstrap {
        for d in 0..clean.len() {
            let f = a.value(i, d);
            if poison(f) == Poison::BadF {
                bad += 1;
                assert_eq!(b.value(i, d), 0.0);
            } else {
                kept += f as f64;
                assert_eq!(b.value(i, d), f);
            }
        }
    }
    assert!(bad > 0, "the poison must hit some bootstrap states");
    assert_eq!((a.invalid, b.invalid), (0, bad));
    let want = kept / settings.bootstrap as f64;
    assert!((b.b.mean - want).abs() <= 1e-9 * want, "b {} vs {want}", b.b.mean);
    // Chains reject the invalid proposals and drop the NaN splats; the image stays finite.
    let mut set = ChainSet::start(&poisoned, &b, &settings, 0..settings.chains).unwrap();
    let total = settings.total_mutations(64);
    let r = set.run(&poisoned, &settings, total, 8, 8);
    let stats = r.total_stats();
    println!("{} invalid proposals, {} dropped splats", stats.invalid, r.sums.dropped());
    assert!(stats.invalid > 0 && r.sums.dropped() > 0, "{stats:?}, dropped {}", r.sums.dropped());
    let prior = metropolis::Prior::of(&b, &settings);
    let img = r.image(&prior);
    assert!(img.iter().all(|p| p.is_finite()));
    let mean = img.iter().map(|p| luminance(*p) as f64).sum::<f64>() / 64.0;
    let pooled = metropolis::Normalisation::new(&prior, &r.sums).b().mean;
    assert!(mean.is_finite() && mean > 0.0 && mean <= pooled * (1.0 + 1e-4), "image mean {mean}, b {pooled}");
}

/// The Cornell box with a mirror sphere whose reflectance is NaN: every path that scatters off it
/// gets a non-finite throughput, and, the mirror being a delta surface, no light sample there could
/// show it.
fn box_with_a_nan_sphere() -> Scene {
    let nan =
        pathspace::materials::Material::Mirror(pathspace::materials::Mirror { reflectance: Rgb::splat(f32::NAN) });
    cornell(Mat4::IDENTITY, CornellExtras { sphere: Some(nan), ..CornellExtras::default() }, 12, 10)
}

#[test]
fn extremes_a_material_returning_nan_is_counted_by_every_integrator() {
    use pathspace::integrators::bdpt::{Bdpt, BdptSettings};
    let scene = box_with_a_nan_sphere();
    let pt = PathTracer { settings: PtSettings { max_depth: 4, ..PtSettings::default() } };
    let bdpt = Bdpt { settings: BdptSettings { max_depth: 4 } };
    for (name, est) in [("pt", &pt as &dyn PixelEstimator), ("bdpt", &bdpt)] {
        let mut film = Film::new(12, 10);
        render_pass(&scene, est, 5, 0, 8, &mut film, &Progress::default()).unwrap();
        assert!(film.dropped() > 0, "{name}: the NaN material's samples must be counted");
        assert!(film.image(1.0 / 8.0, 1.0 / 8.0).iter().all(|p| p.is_finite()), "{name}: NaN written");
    }
    let settings =
        MltSettings { bootstrap: 4000, chains: 16, mutations_per_pixel: 4, seed: 2, ..MltSettings::default() };
    for kind in [MltTarget::Multiplexed, MltTarget::Bdpt, MltTarget::Pt] {
        let targets = render_targets(&scene, kind, 4);
        let boot = Bootstrap::new(&targets, &settings).unwrap();
        assert!(boot.invalid > 0, "{kind:?}: the NaN material's states must be counted invalid");
        assert!(boot.b.mean.is_finite(), "{kind:?}");
        let mut set = ChainSet::start(&targets, &boot, &settings, 0..settings.chains).unwrap();
        let r = set.run(&targets, &settings, 12 * 10 * 4, 12, 10);
        assert!(r.total_stats().invalid > 0, "{kind:?}: invalid proposals must be counted");
        assert!(r.image(&metropolis::Prior::of(&boot, &settings)).iter().all(|p| p.is_finite()), "{kind:?}");
    }
}
