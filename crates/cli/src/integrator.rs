//! The integrator kinds, one type for every command (`render --integrator`, `trade run
//! --integrators`, `trade refs --integrator`, the trade CSVs, plots and summaries, `bench`): parsed
//! once, named, coloured and turned into a pixel estimator here. Metropolis's target is its own
//! option (`--mlt-target`).

use pathspace::integrators::bdpt::{Bdpt, BdptSettings, ManifoldBdpt};
use pathspace::integrators::manifold::{ManifoldMode, ManifoldSettings};
use pathspace::integrators::pt::{PathTracer, PtSettings};
use pathspace::integrators::{render_passes, PassOutcome, PassPlan, PixelEstimator, Progress};
use pathspace::scene::Scene;

/// Which integrator renders.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, clap::ValueEnum)]
pub enum Integrator {
    /// Unidirectional path tracing with next-event estimation and MIS: the unbiased baseline.
    Pt,
    /// Bidirectional path tracing: every connection strategy, MIS-weighted.
    Bdpt,
    /// Primary-sample-space Metropolis over bidirectional paths, calibrated to the path tracer.
    Mlt,
}

impl Integrator {
    /// Every kind, in the order of the tables.
    pub const ALL: [Integrator; 3] = [Integrator::Pt, Integrator::Bdpt, Integrator::Mlt];

    /// The name on the command line and in CSVs, file names and tables.
    pub fn name(self) -> &'static str {
        match self {
            Integrator::Pt => "pt",
            Integrator::Bdpt => "bdpt",
            Integrator::Mlt => "mlt",
        }
    }

    /// What its work per pixel counts, as the trade CSV's `work_unit` column says it.
    pub fn work_unit(self) -> &'static str {
        match self {
            Integrator::Mlt => "mutations",
            Integrator::Pt | Integrator::Bdpt => "spp",
        }
    }

    /// Its line's colour in the error-versus-time plots (red, blue, green), as RGB.
    pub fn plot_color(self) -> (u8, u8, u8) {
        match self {
            Integrator::Pt => (200, 60, 40),
            Integrator::Bdpt => (40, 100, 200),
            Integrator::Mlt => (30, 150, 60),
        }
    }

    /// Manifold sampling for this integrator under `mode`, for every command (`render`, `trade`). The path tracer and BDPT resolve Auto for the
    /// scene ([`ManifoldSettings::resolve`]). For `mlt` Auto takes the small area lights Auto picks but
    /// leaves point and spot lights to the chains: measured at equal work (single thread, about 20-30 s
    /// per render, seeds 0 and 1, relative MSE against `scenes/refs`), on point-caustic the chains
    /// alone gave 0.0042/0.0008 against 0.014/0.015 with the class in chains of its own and 6.2/1.0
    /// with it in the direct pass, while on pool the direct pass gave 0.023/0.022 against 0.077/0.047
    /// without the class (and 0.10/0.12 in chains), and on water-tank it avoids the chains' rare
    /// unconnectable paths (relative MSE 1.07 at one seed without it); see
    /// `metropolis::render::manifold` for every figure. Those point-caustic figures were measured
    /// against a reference that lacked the same paths (the caustic seen through the sphere, which
    /// no strategy connects from a point light): against the corrected one
    /// (`scenes/refs/point-caustic.exr`, BDPT with manifold sampling) the chains alone give
    /// 3.0e-3 to 3.8e-3 at 200 mutations per pixel (7 s), most of it those absent paths, and the
    /// direct pass 9.5e-3 to 0.12 (24 s, heavy-tailed), so the default still leaves them out and
    /// `caustic render` says so.
    pub fn manifold_settings(self, mode: ManifoldMode, scene: &Scene) -> ManifoldSettings {
        match (self, mode) {
            (Integrator::Mlt, ManifoldMode::Auto) => {
                let s = ManifoldSettings { delta_lights: false, ..ManifoldSettings::auto() };
                if (0..scene.lights.len()).any(|i| s.covers(scene, i)) {
                    s
                } else {
                    ManifoldSettings::off()
                }
            }
            _ => ManifoldSettings::resolve(mode, scene),
        }
    }

    /// The pixel estimator of `pt` or `bdpt` with paths of at most `max_depth` bounces, without
    /// manifold sampling; None for `mlt`, which renders through its chains.
    pub fn pixel_estimator(self, max_depth: u32) -> Option<Box<dyn PixelEstimator>> {
        self.pixel_estimator_with(max_depth, ManifoldSettings::off())
    }

    /// [`Integrator::pixel_estimator`], the path tracer or BDPT with specular manifold sampling as
    /// `manifold` says (resolved for the scene by [`ManifoldSettings::resolve`] from its
    /// `render.manifold` and the command line's override).
    pub fn pixel_estimator_with(self, max_depth: u32, manifold: ManifoldSettings) -> Option<Box<dyn PixelEstimator>> {
        match self {
            Integrator::Pt => {
                Some(Box::new(PathTracer { settings: PtSettings { max_depth, manifold, ..PtSettings::default() } }))
            }
            Integrator::Bdpt if manifold.enabled => {
                Some(Box::new(ManifoldBdpt { bdpt: Bdpt { settings: BdptSettings { max_depth } }, manifold }))
            }
            Integrator::Bdpt => Some(Box::new(Bdpt { settings: BdptSettings { max_depth } })),
            Integrator::Mlt => None,
        }
    }

    /// Renders `scene` with the pixel estimator of `pt` or `bdpt` (paths as long as the scene's
    /// `max_depth`, manifold sampling as its `render.manifold` says) as `plan` says, on rayon's
    /// current pool, with nothing watching: the benchmarks' renders. Fails for `mlt`.
    pub fn render_pixels(self, scene: &Scene, plan: PassPlan) -> anyhow::Result<PassOutcome> {
        let manifold = ManifoldSettings::resolve(scene.settings.manifold, scene);
        let estimator = self
            .pixel_estimator_with(scene.settings.max_depth, manifold)
            .ok_or_else(|| anyhow::anyhow!("{self} does not render by pixel passes"))?;
        Ok(render_passes(scene, estimator.as_ref(), plan, &Progress::default(), &mut |_| {})?)
    }

    /// A comma-separated list (`pt, BDPT,mlt`: spaces and case ignored), in the order given; at least
    /// one.
    pub fn parse_list(text: &str) -> anyhow::Result<Vec<Integrator>> {
        let v = text
            .split(',')
            .map(str::trim)
            .filter(|s| !s.is_empty())
            .map(str::parse)
            .collect::<anyhow::Result<Vec<Integrator>>>()?;
        anyhow::ensure!(!v.is_empty(), "no integrators in {text:?}");
        Ok(v)
    }
}

impl std::fmt::Display for Integrator {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.pad(self.name())
    }
}

impl std::str::FromStr for Integrator {
    type Err = anyhow::Error;

    /// A name, in any case and with spaces around it ignored.
    fn from_str(s: &str) -> anyhow::Result<Self> {
        let name = s.trim().to_lowercase();
        Integrator::ALL
            .into_iter()
            .find(|i| i.name() == name)
            .ok_or_else(|| anyhow::anyhow!("unknown integrator {name:?} (pt, bdpt, mlt)"))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use clap::ValueEnum;

    #[test]
    fn names_parse_back_and_match_the_command_line() {
        for i in Integrator::ALL {
            assert_eq!(i.to_string().parse::<Integrator>().unwrap(), i);
            assert_eq!(i.to_possible_value().unwrap().get_name(), i.name());
        }
        assert_eq!(" BDPT ".parse::<Integrator>().unwrap(), Integrator::Bdpt);
        assert!("vcm".parse::<Integrator>().is_err());
        assert_eq!(Integrator::parse_list("PT, mlt").unwrap(), vec![Integrator::Pt, Integrator::Mlt]);
        assert!(Integrator::parse_list("pt,vcm").is_err());
        assert!(Integrator::parse_list(" , ").is_err());
        assert!(Integrator::Mlt.pixel_estimator(4).is_none() && Integrator::Pt.pixel_estimator(4).is_some());
    }
}
