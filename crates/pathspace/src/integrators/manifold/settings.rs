//! Settings of specular manifold sampling, and the switch a scene and the command line give it
//! ([`ManifoldMode`]): `Auto` (the default), `On` or `Off`, resolved for a scene into settings by
//! [`ManifoldSettings::resolve`] and asked per light by [`ManifoldSettings::covers`].
//!
//! ```ron render
//! (max_depth: 8, manifold: Auto)
//! ```

use crate::scene::Scene;
use serde::de::{self, Deserializer};
use serde::Deserialize;

/// Where specular manifold sampling renders caustics: the scene's `render.manifold`, which the
/// command line's `--manifold` (On) and `--no-manifold` (Off) override.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum ManifoldMode {
    /// The default: on for the lights where it pays ([`auto`](super::auto)): every point and spot
    /// light, and every area light that is small seen from the casters; never for lights at
    /// infinity; off altogether in a scene without casters.
    #[default]
    Auto,
    /// On for every light with a position (area, point, spot), whatever its size. `true` in a scene
    /// file means this.
    On,
    /// Off: every path is left to the integrator's own strategies. `false` in a scene file means this.
    Off,
}

impl ManifoldMode {
    /// The name in a scene file.
    pub fn name(self) -> &'static str {
        match self {
            ManifoldMode::Auto => "Auto",
            ManifoldMode::On => "On",
            ManifoldMode::Off => "Off",
        }
    }
}

impl std::fmt::Display for ManifoldMode {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.pad(self.name())
    }
}

/// Reads `Auto`, `On`, `Off`, or the older `true` (On) and `false` (Off). (A RON reader hands a bare
/// name to a self-describing read as a string, and `true`/`false` as booleans.)
impl<'de> Deserialize<'de> for ManifoldMode {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        #[derive(Deserialize)]
        #[serde(untagged, expecting = "Auto, On, Off, true or false")]
        enum Raw {
            Flag(bool),
            Name(String),
        }
        match Raw::deserialize(d)? {
            Raw::Flag(true) => Ok(ManifoldMode::On),
            Raw::Flag(false) => Ok(ManifoldMode::Off),
            Raw::Name(name) => match name.as_str() {
                "Auto" => Ok(ManifoldMode::Auto),
                "On" => Ok(ManifoldMode::On),
                "Off" => Ok(ManifoldMode::Off),
                _ => Err(de::Error::unknown_variant(&name, &["Auto", "On", "Off", "true", "false"])),
            },
        }
    }
}

/// How the reciprocal probability of finding a solution is estimated.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Deserialize)]
#[serde(deny_unknown_fields)]
pub enum Reciprocal {
    /// Unbiased (the default): Bernoulli trials, new seeds until the solution is found again; their
    /// count has mean 1/p.
    #[default]
    Bernoulli,
    /// Biased: a fixed number of seeds ([`ManifoldSettings::fixed_trials`]), each distinct solution
    /// among them counted once. A solution found with probability p per seed is missed with
    /// probability (1 - p)^M, so the estimate is low by that fraction of its light.
    Fixed,
}

/// Specular manifold sampling settings. Not read from a scene file except its switch (the
/// `render:` block's `manifold`, a [`ManifoldMode`]); defaults are documented per field.
#[derive(Clone, Copy, Debug, PartialEq, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ManifoldSettings {
    /// Whether the path tracer samples specular chains to lights at its diffuse and rough vertices.
    /// Default false in the library (so every estimator built from `PtSettings::default()` stays
    /// what it was); the `caustic` binary sets it from the scene's `render.manifold` and the command
    /// line ([`ManifoldSettings::resolve`]).
    pub enabled: bool,
    /// When enabled: false (the default) renders the caustics of every light with a position; true
    /// only those of the lights [`ManifoldMode::Auto`] picks (`Casters::auto_light`). Which lights
    /// are covered is asked through [`ManifoldSettings::covers`] alone.
    pub auto: bool,
    /// When enabled: true (the default) renders the caustics of point and spot lights too; false
    /// leaves them to the integrator's own strategies (Metropolis under Auto, whose chains render a
    /// point light's caustic seen directly better than the estimate: measured in
    /// `metropolis::render::manifold`). Asked through [`ManifoldSettings::covers`] alone.
    pub delta_lights: bool,
    /// Longest specular chain solved, 1 or 2. Default 2.
    pub max_chain: u32,
    /// Newton steps before a solve fails. Default 20.
    pub max_iterations: u32,
    /// Largest constraint value accepted as a solution (the sine of the angle between the
    /// half-vector and the normal, roughly). Default 1e-9.
    pub tolerance: f64,
    /// Two solutions are the same when every vertex lies within this fraction of its distance from
    /// the shading point of the other's. Default 1e-5.
    pub uniqueness: f64,
    /// Unbiased or fixed-trial estimate of 1/p. Default [`Reciprocal::Bernoulli`].
    pub reciprocal: Reciprocal,
    /// Cap on the Bernoulli trials of one estimate (reaching it is counted). Default 100000.
    pub max_trials: u32,
    /// Seeds of the fixed-trial estimate. Default 8.
    pub fixed_trials: u32,
}

impl Default for ManifoldSettings {
    fn default() -> Self {
        Self::off()
    }
}

impl ManifoldSettings {
    /// The defaults, switched off (what [`Default`] gives).
    pub const fn off() -> Self {
        Self {
            enabled: false,
            auto: false,
            delta_lights: true,
            max_chain: 2,
            max_iterations: 20,
            tolerance: 1e-9,
            uniqueness: 1e-5,
            reciprocal: Reciprocal::Bernoulli,
            max_trials: 100_000,
            fixed_trials: 8,
        }
    }

    /// The defaults, switched on for every light with a position ([`ManifoldMode::On`]).
    pub fn on() -> Self {
        Self { enabled: true, ..Self::default() }
    }

    /// The defaults, switched on for the lights [`ManifoldMode::Auto`] picks.
    pub fn auto() -> Self {
        Self { enabled: true, auto: true, ..Self::default() }
    }

    /// The settings `mode` gives in `scene`: off when the mode is Off, when the scene has no caster,
    /// or, for Auto, when Auto picks none of its lights (then nothing is spent on manifold sampling
    /// and the image is the integrator's own, bit for bit).
    pub fn resolve(mode: ManifoldMode, scene: &Scene) -> Self {
        let picked = |s: Self| if (0..scene.lights.len()).any(|i| s.covers(scene, i)) { s } else { Self::off() };
        match mode {
            ManifoldMode::Off => Self::off(),
            ManifoldMode::On => picked(Self::on()),
            ManifoldMode::Auto => picked(Self::auto()),
        }
    }

    /// True when manifold sampling renders the caustics of light `light` of `scene`: the paths
    /// ending on it through a chain of 1 ..= [`longest_chain`](Self::longest_chain) casters after
    /// a non-specular vertex. The one question the path tracer, BDPT and the manifold estimate ask
    /// (and any other estimator that takes part in the partition must ask), so that each such path
    /// is counted once: by the manifold estimate when this is true, by the integrator's own
    /// strategies when it is false.
    #[inline]
    pub fn covers(&self, scene: &Scene, light: usize) -> bool {
        self.enabled
            && !scene.casters.is_empty()
            && scene
                .lights
                .get(light)
                .is_some_and(|l| super::partition::solves(l) && (self.delta_lights || !l.is_delta()))
            && (!self.auto || scene.casters.auto_light(light))
    }

    /// Longest chain solved: `max_chain` within 1 ..= 2, or 0 when off.
    pub fn longest_chain(&self) -> u32 {
        if self.enabled {
            self.max_chain.clamp(1, super::constraint::MAX_CHAIN as u32)
        } else {
            0
        }
    }
}

#[cfg(test)]
mod tests {
    use super::ManifoldMode;
    use crate::scene::desc::{parse_part, RenderDesc};

    #[test]
    fn the_switch_reads_auto_on_off_and_the_older_booleans() {
        let mode = |text: &str| parse_part::<RenderDesc>(text).map(|r| r.manifold);
        assert_eq!(mode("()").unwrap(), ManifoldMode::Auto);
        assert_eq!(mode("(manifold: Auto)").unwrap(), ManifoldMode::Auto);
        assert_eq!(mode("(manifold: On)").unwrap(), ManifoldMode::On);
        assert_eq!(mode("(manifold: Off)").unwrap(), ManifoldMode::Off);
        assert_eq!(mode("(manifold: true)").unwrap(), ManifoldMode::On);
        assert_eq!(mode("(manifold: false)").unwrap(), ManifoldMode::Off);
        for bad in ["(manifold: Maybe)", "(manifold: 1)", "(manifold: On(2))", "(manifold: [On])"] {
            assert!(mode(bad).is_err(), "{bad} was accepted");
        }
        let e = mode("(manifold: Maybe)").unwrap_err().to_string();
        assert!(e.contains("Maybe") && e.contains("Auto"), "{e}");
    }
}
