//! The rendering targets: pathspace's path evaluators seen as functions of the primary sample.
//!
//! - [`MltTarget::Multiplexed`] (default): one target per path depth d; each state picks one
//!   bidirectional strategy of that depth from its numbers and contributes it MIS-weighted, times the
//!   number of strategies (Hachisuka et al. 2014; pbrt-v4's MLT).
//! - [`MltTarget::Bdpt`]: one target whose state is a full bidirectional sample, all strategies.
//! - [`MltTarget::Pt`]: one target whose state is a path-traced sample (Kelemen et al. 2002).
//!
//! In every case f is the luminance of the sum of the state's splats, and the splats cover the whole
//! image (the raster position is part of the state).
//!
//! The targets carry paths of [`CHAIN_MIN_DEPTH`] (2) scattering events and more. Shorter paths,
//! emitters seen directly and direct lighting, are the [direct pass](crate::direct)'s: a per-pixel
//! estimator with next-event estimation renders them with far less noise per unit of time than
//! chains would, and keeps them out of the bootstrap's b. The bidirectional targets (multiplexed,
//! full BDPT) also leave it the specular hits ([`crate::direct::CHAIN_PATHS`]); the path tracer's
//! target keeps them ([`crate::direct::PT_CHAIN_PATHS`]), and [`specular_hits`] says which.
//!
//! With manifold sampling on, the targets leave out the paths it renders ([`super::manifold`]);
//! under `manifold_pass: Chains` one more target, [`manifold_class_target`], renders them.
//!
//! Settings come from the command line (`--mlt-target multiplexed|bdpt|pt`, `--max-depth`); a scene
//! needs nothing extra.

use super::selective::{split, Thresholds};
use crate::direct::{CHAIN_MIN_DEPTH, PT_CHAIN_PATHS};
use crate::target::{Evaluation, Target};
use glam::Vec2;
use pathspace::color::Rgb;
use pathspace::integrators::bdpt::{BdptSettings, ManifoldClass, PathContribution};
use pathspace::integrators::manifold::ManifoldSettings;
use pathspace::integrators::pt::{self, PtSettings};
use pathspace::sampling::Sampler;
use pathspace::scene::Scene;
use std::sync::Arc;

/// Which evaluator the chains explore; parsed from and shown as its command-line name.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum MltTarget {
    /// One depth per chain, one strategy per state (the default).
    #[default]
    Multiplexed,
    /// Full bidirectional samples.
    Bdpt,
    /// Unidirectional path tracing.
    Pt,
}

impl MltTarget {
    /// Every target, in the order of their names.
    pub const ALL: [MltTarget; 3] = [MltTarget::Multiplexed, MltTarget::Bdpt, MltTarget::Pt];

    /// The command-line name: `multiplexed`, `bdpt` or `pt`.
    pub fn name(self) -> &'static str {
        match self {
            MltTarget::Multiplexed => "multiplexed",
            MltTarget::Bdpt => "bdpt",
            MltTarget::Pt => "pt",
        }
    }

    /// Number of targets [`render_targets`] makes at `max_depth` for the memory estimate: one per
    /// depth up to `max_depth` for the multiplexed target (an upper bound), else one.
    pub fn target_count(self, max_depth: u32) -> u64 {
        match self {
            MltTarget::Multiplexed => max_depth as u64,
            _ => 1,
        }
    }
}

impl std::fmt::Display for MltTarget {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

impl std::str::FromStr for MltTarget {
    type Err = String;

    fn from_str(s: &str) -> Result<Self, Self::Err> {
        MltTarget::ALL.into_iter().find(|t| t.name() == s).ok_or_else(|| {
            let names: Vec<&str> = MltTarget::ALL.iter().map(|t| t.name()).collect();
            format!("unknown Metropolis target {s:?} (expected one of {})", names.join(", "))
        })
    }
}

#[derive(Clone, Copy, Debug)]
enum Kind {
    Strategy(u32),
    Full(BdptSettings),
    Unidirectional(PtSettings),
    /// The manifold class alone ([`super::manifold`], `manifold_pass: Chains`).
    Class(ManifoldClass),
}

/// One rendering target.
#[derive(Debug)]
pub struct RenderTarget<'a> {
    scene: &'a Scene,
    kind: Kind,
    /// Selective Metropolisation's thresholds: when set, the target is the excess of every splat over
    /// its pixel's threshold ([`super::selective`]).
    threshold: Option<Arc<Thresholds>>,
    /// Manifold sampling: its class is left out when on ([`super::manifold`]).
    manifold: ManifoldSettings,
}

impl RenderTarget<'_> {
    /// The path depth of a multiplexed target.
    pub fn depth(&self) -> Option<u32> {
        match self.kind {
            Kind::Strategy(d) => Some(d),
            _ => None,
        }
    }

    /// True for the target of the manifold class's own chains ([`manifold_class_target`]).
    pub fn is_manifold_class(&self) -> bool {
        matches!(self.kind, Kind::Class(_))
    }

    /// This target restricted to the excess of its splats over `thresholds` ([`super::selective`]).
    pub fn with_threshold(self, thresholds: Arc<Thresholds>) -> Self {
        Self { threshold: Some(thresholds), ..self }
    }

    /// The thresholds the target is cut at, if any.
    pub fn threshold(&self) -> Option<&Thresholds> {
        self.threshold.as_deref()
    }

    /// The whole evaluation, ignoring any threshold (what the selective pilot and base pass see).
    pub fn evaluate_whole(&self, sampler: &mut dyn Sampler) -> Evaluation {
        let c: PathContribution = match self.kind {
            Kind::Strategy(depth) => super::manifold::strategy(self.scene, depth, &self.manifold, sampler),
            Kind::Full(settings) => super::manifold::full(self.scene, &settings, &self.manifold, sampler),
            Kind::Unidirectional(settings) => pt::evaluate(self.scene, &settings, sampler),
            Kind::Class(class) => class.evaluate(self.scene, sampler),
        };
        Evaluation { f: c.contribution, splats: c.splats, manifold: c.rays.manifold }
    }
}

/// The targets of `kind` for `scene` with paths of [`CHAIN_MIN_DEPTH`] to `max_depth` scattering
/// events: one per depth for the multiplexed target, else one. Empty when `max_depth` is below
/// [`CHAIN_MIN_DEPTH`].
pub fn render_targets(scene: &Scene, kind: MltTarget, max_depth: u32) -> Vec<RenderTarget<'_>> {
    render_targets_outside(scene, kind, max_depth, &ManifoldSettings::off())
}

/// [`render_targets`] without the paths manifold sampling renders under `manifold`
/// ([`super::manifold`]; the `pt` target keeps them and is refused by the session when it is on).
pub fn render_targets_outside<'a>(
    scene: &'a Scene,
    kind: MltTarget,
    max_depth: u32,
    manifold: &ManifoldSettings,
) -> Vec<RenderTarget<'a>> {
    let manifold = *manifold;
    let make = |kind| RenderTarget { scene, kind, threshold: None, manifold };
    if max_depth < CHAIN_MIN_DEPTH {
        return Vec::new();
    }
    match kind {
        MltTarget::Multiplexed => (CHAIN_MIN_DEPTH..=max_depth).map(|d| make(Kind::Strategy(d))).collect(),
        MltTarget::Bdpt => vec![make(Kind::Full(BdptSettings { max_depth }))],
        MltTarget::Pt => vec![make(Kind::Unidirectional(PtSettings {
            max_depth,
            min_depth: CHAIN_MIN_DEPTH,
            paths: PT_CHAIN_PATHS,
            ..PtSettings::default()
        }))],
    }
}

/// Whether the direct pass renders the specular hits for targets of `kind` in `scene`, and outside
/// which manifold class: Some(`manifold`) for the bidirectional targets, whose chains leave them out;
/// None for the path tracer's, and for scenes without a specular material (a textured material
/// counts as possibly specular) or without a light a ray can hit (only point, spot and directional
/// lights), where there are none, so those pay nothing for the pass.
pub fn specular_hits(scene: &Scene, kind: MltTarget, manifold: &ManifoldSettings) -> Option<ManifoldSettings> {
    let specular = scene.materials.iter().zip(&scene.textures).any(|(m, t)| m.is_delta() || t.is_some());
    let hittable = scene.lights.iter().any(|l| !l.is_delta());
    (kind != MltTarget::Pt && specular && hittable).then_some(*manifold)
}

/// The target of the manifold class's own chains (`manifold_pass: Chains`, [`super::manifold`]):
/// the class's estimate at every camera vertex of paths up to `max_depth` scattering events, as a
/// function of its primary sample. None when manifold sampling renders nothing in `scene` (off, or
/// no caster).
pub fn manifold_class_target<'a>(
    scene: &'a Scene,
    max_depth: u32,
    manifold: &ManifoldSettings,
) -> Option<RenderTarget<'a>> {
    let class = super::manifold::class(scene, max_depth, manifold)?;
    Some(RenderTarget { scene, kind: Kind::Class(class), threshold: None, manifold: *manifold })
}

impl Target for RenderTarget<'_> {
    fn evaluate(&self, sampler: &mut dyn Sampler) -> Evaluation {
        let whole = self.evaluate_whole(sampler);
        let e = match &self.threshold {
            None => whole,
            Some(t) => split(whole, t).1,
        };
        Evaluation { f: e.f, splats: self.film_splats(e.splats), manifold: e.manifold }
    }
}

impl RenderTarget<'_> {
    /// The film's splats for unfiltered `splats` (see [`through_filter`]).
    pub fn film_splats(&self, splats: Vec<(Vec2, Rgb)>) -> Vec<(Vec2, Rgb)> {
        through_filter(self.scene, splats)
    }
}

/// The splats of a state as the film takes them: each finite splat at raster position p becomes one
/// splat at the centre of every pixel the camera's filter reaches from p, weighted by the normalised
/// filter (signed for negative lobes), so the chains estimate the filtered image the pixel passes
/// estimate. The pixel box leaves the splats as they are; the target f stays the luminance of the
/// unfiltered splats.
fn through_filter(scene: &Scene, splats: Vec<(Vec2, Rgb)>) -> Vec<(Vec2, Rgb)> {
    let filter = &scene.camera.filter;
    if filter.is_pixel_box() {
        return splats;
    }
    let (w, h) = (scene.camera.width, scene.camera.height);
    let centre = |i: usize| Vec2::new((i % w as usize) as f32 + 0.5, (i / w as usize) as f32 + 0.5);
    let mut out = Vec::with_capacity(splats.len() * 4);
    for (p, v) in splats {
        if !pathspace::color::is_finite(v) {
            out.push((p, v));
            continue;
        }
        filter.footprint(p, w, h, |i, weight| out.push((centre(i), v * weight)));
    }
    out
}
