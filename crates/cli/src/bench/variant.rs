//! What `caustic trade run --integrators` compares: an integrator kind (pt, bdpt, mlt) with the
//! specular manifold sampling switch it runs under. `pt`, `bdpt` and `mlt` run as the scene's
//! `render.manifold` says, resolved as `caustic render` resolves it (Auto by default: on for the
//! path tracer and BDPT where Auto picks a light; for mlt only where it picks a small area light,
//! point and spot lights being left to the chains); a suffix overrides the scene:
//! `-manifold` is `render.manifold: On` (`caustic render --manifold`), `-nomanifold` is Off
//! (`--no-manifold`). So `--integrators pt,bdpt,bdpt-nomanifold` measures the path tracer and BDPT
//! with manifold sampling beside BDPT without it. The name is the one in the CSVs, file names,
//! plots and tables.

use crate::integrator::Integrator;
use pathspace::integrators::manifold::{ManifoldMode, ManifoldSettings};
use pathspace::integrators::{render_passes, PassOutcome, PassPlan, Progress};
use pathspace::scene::Scene;

/// The manifold switch of a [`Variant`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Switch {
    /// The scene's `render.manifold` (no suffix).
    Scene,
    /// `render.manifold: On` (suffix `-manifold`).
    On,
    /// `render.manifold: Off` (suffix `-nomanifold`).
    Off,
}

/// An integrator with its manifold switch.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct Variant {
    pub integrator: Integrator,
    pub manifold: Switch,
}

impl From<Integrator> for Variant {
    /// The integrator as the scene's `render.manifold` says.
    fn from(integrator: Integrator) -> Self {
        Variant { integrator, manifold: Switch::Scene }
    }
}

impl Variant {
    /// The path tracer as the scene says: the baseline of the summary.
    pub const PT: Variant = Variant { integrator: Integrator::Pt, manifold: Switch::Scene };

    /// Every variant, in the order of the tables.
    pub fn all() -> impl Iterator<Item = Variant> {
        let switches = [Switch::Scene, Switch::On, Switch::Off];
        Integrator::ALL
            .into_iter()
            .flat_map(move |integrator| switches.map(|manifold| Variant { integrator, manifold }))
    }

    /// The name on the command line and in CSVs, file names and tables.
    pub fn name(self) -> &'static str {
        use Integrator::{Bdpt, Mlt, Pt};
        match (self.integrator, self.manifold) {
            (Pt, Switch::Scene) => "pt",
            (Pt, Switch::On) => "pt-manifold",
            (Pt, Switch::Off) => "pt-nomanifold",
            (Bdpt, Switch::Scene) => "bdpt",
            (Bdpt, Switch::On) => "bdpt-manifold",
            (Bdpt, Switch::Off) => "bdpt-nomanifold",
            (Mlt, Switch::Scene) => "mlt",
            (Mlt, Switch::On) => "mlt-manifold",
            (Mlt, Switch::Off) => "mlt-nomanifold",
        }
    }

    /// What its work per pixel counts (`spp` or `mutations`).
    pub fn work_unit(self) -> &'static str {
        self.integrator.work_unit()
    }

    /// Its line's colour in the plots: the integrator's, lighter with manifold sampling forced off,
    /// darker with it forced on.
    pub fn plot_color(self) -> (u8, u8, u8) {
        let (r, g, b) = self.integrator.plot_color();
        match self.manifold {
            Switch::Scene => (r, g, b),
            Switch::Off => (r / 2 + 120, g / 2 + 120, b / 2 + 120),
            Switch::On => (r / 2, g / 2, b / 2),
        }
    }

    /// The scene's manifold switch under this variant's override.
    pub fn mode(self, scene: &Scene) -> ManifoldMode {
        match self.manifold {
            Switch::Scene => scene.settings.manifold,
            Switch::On => ManifoldMode::On,
            Switch::Off => ManifoldMode::Off,
        }
    }

    /// The manifold settings this variant renders `scene` with, resolved as `caustic render`
    /// resolves them ([`Integrator::manifold_settings`]).
    pub fn settings(self, scene: &Scene) -> ManifoldSettings {
        self.integrator.manifold_settings(self.mode(scene), scene)
    }

    /// Renders `scene` with the pixel estimator of `pt` or `bdpt` (paths as long as the scene's
    /// `max_depth`) and this variant's manifold settings as `plan` says, on rayon's current pool.
    /// Fails for `mlt`.
    pub fn render_pixels(self, scene: &Scene, plan: PassPlan) -> anyhow::Result<PassOutcome> {
        let estimator = self
            .integrator
            .pixel_estimator_with(scene.settings.max_depth, self.settings(scene))
            .ok_or_else(|| anyhow::anyhow!("{self} does not render by pixel passes"))?;
        Ok(render_passes(scene, estimator.as_ref(), plan, &Progress::default(), &mut |_| {})?)
    }

    /// A comma-separated list (`pt, BDPT-nomanifold`: spaces and case ignored), in the order given,
    /// without repeats; at least one.
    pub fn parse_list(text: &str) -> anyhow::Result<Vec<Variant>> {
        let mut v: Vec<Variant> = Vec::new();
        for part in text.split(',').map(str::trim).filter(|s| !s.is_empty()) {
            let x: Variant = part.parse()?;
            anyhow::ensure!(!v.contains(&x), "{x} is listed twice in {text:?}");
            v.push(x);
        }
        anyhow::ensure!(!v.is_empty(), "no integrators in {text:?}");
        Ok(v)
    }
}

impl std::fmt::Display for Variant {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.pad(self.name())
    }
}

impl std::str::FromStr for Variant {
    type Err = anyhow::Error;

    /// A name, in any case and with spaces around it ignored.
    fn from_str(s: &str) -> anyhow::Result<Self> {
        let name = s.trim().to_lowercase();
        Variant::all().find(|v| v.name() == name).ok_or_else(|| {
            anyhow::anyhow!(
                "unknown integrator {name:?} (pt, bdpt or mlt, each also with -manifold or -nomanifold appended)"
            )
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_parse_back_and_lists_keep_their_order() {
        for v in Variant::all() {
            assert_eq!(v.name().parse::<Variant>().unwrap(), v);
        }
        assert_eq!(Variant::all().count(), 9);
        assert_eq!("pt".parse::<Variant>().unwrap(), Variant::PT);
        let list = Variant::parse_list(" PT, bdpt ,BDPT-NoManifold").unwrap();
        let off = Variant { integrator: Integrator::Bdpt, manifold: Switch::Off };
        assert_eq!(list, vec![Variant::PT, Variant::from(Integrator::Bdpt), off]);
        for bad in ["pt,vcm", " , ", "pt,pt", "pt-auto", "bdpt-no-manifold"] {
            assert!(Variant::parse_list(bad).is_err(), "{bad:?} accepted");
        }
        let colors: std::collections::HashSet<_> = Variant::all().map(Variant::plot_color).collect();
        assert_eq!(colors.len(), 9);
    }

    #[test]
    fn switches_resolve_as_caustic_render_does() {
        let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
        let scene = pathspace::scene::load_scene(&root.join("scenes/point-caustic.ron")).unwrap();
        assert_eq!(scene.settings.manifold, ManifoldMode::Auto);
        let on = |name: &str| name.parse::<Variant>().unwrap().settings(&scene).enabled;
        assert!(on("pt") && on("bdpt") && on("pt-manifold") && on("mlt-manifold"));
        assert!(!on("mlt") && !on("pt-nomanifold") && !on("bdpt-nomanifold") && !on("mlt-nomanifold"));
        // pool's light is a small area light: Auto takes it for mlt too, as `caustic render` does.
        let pool = pathspace::scene::load_scene(&root.join("scenes/pool.ron")).unwrap();
        for name in ["pt", "bdpt", "mlt"] {
            let v: Variant = name.parse().unwrap();
            assert_eq!(v.settings(&pool), v.integrator.manifold_settings(ManifoldMode::Auto, &pool), "{name}");
            assert!(v.settings(&pool).enabled, "{name}");
        }
    }
}
