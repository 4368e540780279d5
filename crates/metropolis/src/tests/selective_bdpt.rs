//! Selective Metropolisation with the BDPT base: the per-strategy value the base pass cuts is, number
//! for number, the value the chains' multiplexed state of that strategy carries (a coupling of the
//! two samplers: the same camera and light numbers, the chain's first connection number choosing the
//! strategy), so the two have one distribution; and the cut's two parts add up to the value.

use crate::direct::{CHAIN_MIN_DEPTH, CHAIN_PATHS};
use crate::render::selective::{excess, Thresholds};
use crate::render::selective_bdpt::base_part;
use glam::Vec2;
use pathspace::color::{luminance, Rgb};
use pathspace::integrators::bdpt::{evaluate_strategy, strategy_count, Bdpt, BdptSettings, Cut, StrategyValue};
use pathspace::integrators::manifold::ManifoldSettings;
use pathspace::integrators::SampleOutput;
use pathspace::sampling::{IndependentSampler, Sampler, Stream};
use std::sync::Mutex;

/// Replays fixed numbers per stream; past their end, `fill`.
struct Scripted {
    streams: [Vec<f32>; 3],
    at: [usize; 3],
    current: usize,
    fill: f32,
}

impl Scripted {
    fn new(streams: [Vec<f32>; 3], fill: f32) -> Self {
        Self { streams, at: [0; 3], current: 0, fill }
    }
}

impl Sampler for Scripted {
    fn start_stream(&mut self, stream: Stream) {
        self.current = stream as usize;
    }

    fn next_1d(&mut self) -> f32 {
        let (s, i) = (self.current, self.at[self.current]);
        self.at[s] += 1;
        self.streams[s].get(i).copied().unwrap_or(self.fill)
    }
}

/// A 16 x 16 box with a glass and a mirror sphere (power-of-two size: the chain's raster
/// (x + u) / 16 x 16 is exactly BDPT's x + u).
const SCENE: &str = r#"Scene(
    camera: (position: (0, 1, 3.6), look_at: (0, 1, 0), fov: 40, resolution: (16, 16)),
    materials: {
        "white": Diffuse(albedo: (0.7, 0.7, 0.7)),
        "red": Diffuse(albedo: (0.6, 0.1, 0.1)),
        "glass": Glass(ior: 1.5),
        "mirror": Mirror(reflectance: (0.9, 0.9, 0.9)),
    },
    shapes: [
        Rect(transform: [RotateX(-90)], material: "white"),
        Rect(transform: [RotateX(90), Translate((0, 2, 0))], material: "white"),
        Rect(transform: [Translate((0, 1, -1))], material: "white"),
        Rect(transform: [RotateY(90), Translate((-1, 1, 0))], material: "red"),
        Rect(transform: [Scale((0.3, 0.3, 1)), RotateX(90), Translate((0, 1.98, 0))], material: "white",
             emission: (10, 10, 10)),
        Sphere(center: (0.4, 0.35, 0.2), radius: 0.35, material: "glass"),
        Sphere(center: (-0.45, 0.33, -0.35), radius: 0.33, material: "mirror"),
    ],
)"#;

const DEPTH: u32 = 5;
/// Every connection number in the coupled samples (the chain's strategy choice aside).
const CONNECTION: f32 = 0.37;

#[test]
fn each_bdpt_strategy_is_the_chains_state_of_that_strategy_number_for_number() {
    let scene = pathspace::scene::load_scene_str(SCENE, std::path::Path::new("."), "test").unwrap();
    let bdpt = Bdpt { settings: BdptSettings { max_depth: DEPTH } };
    let mut rng = IndependentSampler::new(0x5e1b);
    let (mut compared, mut lit) = (0, 0);
    for sample in 0..400u32 {
        let (x, y) = (sample % 16, (sample / 16) % 16);
        let offset = Vec2::new(0.25, 0.75);
        let camera: Vec<f32> = (0..64).map(|_| rng.next_1d()).collect();
        let light: Vec<f32> = (0..64).map(|_| rng.next_1d()).collect();
        // BDPT: the pixel offset, then the camera numbers; the light numbers; every connection number.
        let seen = Mutex::new(Vec::new());
        let keep = |v: StrategyValue| {
            seen.lock().unwrap().push(v);
            v.value
        };
        let cut =
            Cut { min_depth: CHAIN_MIN_DEPTH, paths: CHAIN_PATHS, manifold: ManifoldSettings::off(), keep: &keep };
        let streams = [[&[offset.x, offset.y][..], &camera].concat(), light.clone(), Vec::new()];
        let mut out = SampleOutput::default();
        bdpt.estimate_cut(&scene, (x, y), &mut Scripted::new(streams, CONNECTION), &mut out, cut);
        let seen = seen.into_inner().unwrap();
        for depth in CHAIN_MIN_DEPTH..=DEPTH {
            let n = strategy_count(depth);
            for s in 0..n as usize {
                let t = depth as usize + 2 - s;
                // The chain: the window position of the same raster point, the same numbers after.
                let raster = Vec2::new(x as f32 + offset.x, y as f32 + offset.y);
                let camera = [&[raster.x / 16.0, raster.y / 16.0][..], &camera].concat();
                let choose = (s as f32 + 0.5) / n as f32;
                let streams = [camera, light.clone(), vec![choose]];
                let mut sampler = Scripted::new(streams, CONNECTION);
                let chain = evaluate_strategy(&scene, depth, None, CHAIN_PATHS, &mut sampler);
                let found = seen.iter().find(|v| v.s == s && v.t == t);
                match (found, chain.splats.first()) {
                    (None, None) => {}
                    (Some(v), None) => assert!(v.value == Rgb::ZERO, "({s},{t}): BDPT {v:?}, chain nothing"),
                    (None, Some(c)) => assert!(c.1 == Rgb::ZERO, "({s},{t}): chain {c:?}, BDPT nothing"),
                    (Some(v), Some((p, c))) => {
                        assert_eq!(*p, v.raster, "({s},{t}) lands elsewhere");
                        let want = v.value * n as f32;
                        let err = (*c - want).abs().max_element();
                        assert!(err <= 1e-5 * want.abs().max_element(), "({s},{t}): chain {c:?}, n x BDPT {want:?}");
                        compared += 1;
                        lit += usize::from(luminance(v.value) > 0.0);
                    }
                }
            }
        }
    }
    eprintln!("{compared} strategies compared, {lit} carrying light");
    assert!(lit > 200, "too few lit strategies ({lit}) to test anything");
}

#[test]
fn the_cut_parts_add_up_to_the_value_at_every_scale() {
    let thresholds = Thresholds::uniform(4, 4, 0.5);
    let mut rng = IndependentSampler::new(3);
    for _ in 0..1000 {
        let value = Rgb::new(rng.next_1d(), rng.next_1d(), rng.next_1d()) * 2.0;
        let raster = Vec2::new(rng.next_1d() * 4.0, rng.next_1d() * 4.0);
        let (t, n, w) = (1 + (rng.next_1d() * 3.0) as usize, 4.0, 1.5);
        let v = StrategyValue { s: 2, t, raster, value };
        let base = base_part(&thresholds, w, &v);
        // The chains' state carries n c (t = 1) or n w c (t >= 2), cut at n w tau.
        let k = if t == 1 { n } else { n * w };
        let chain = excess(value * k, thresholds.scaled(n * w).at(raster)) / k;
        let err = (base + chain - value).abs().max_element();
        assert!(err <= 1e-6 * value.max_element(), "{v:?}: base {base:?} + chain {chain:?}");
        assert!(luminance(base) <= 0.5 * if t == 1 { w } else { 1.0 } * (1.0 + 1e-6));
    }
}
