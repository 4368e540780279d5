//! The Metropolis options of `caustic render` (`MltArgs`, the settings they give), the parsers of
//! their named values and of `--shard I/N`.

use anyhow::{bail, Context, Result};
use clap::builder::{PossibleValuesParser, TypedValueParser};
use clap::Args;
use metropolis::render::selective_bdpt::SelectiveBase;
use metropolis::render::Shard;
use metropolis::{Estimator, ManifoldPass, MltSettings, MltTarget};

/// The command-line values of `--mlt-target`: the targets' own names.
pub fn target_parser() -> impl TypedValueParser<Value = MltTarget> {
    PossibleValuesParser::new(MltTarget::ALL.map(MltTarget::name))
        .map(|s| s.parse::<MltTarget>().expect("a possible value"))
}

/// The command-line values of `--mlt-estimator`: the estimators' own names.
pub fn estimator_parser() -> impl TypedValueParser<Value = Estimator> {
    PossibleValuesParser::new(Estimator::ALL.map(Estimator::name))
        .map(|s| s.parse::<Estimator>().expect("a possible value"))
}

/// Parses `--selective-base`.
pub fn selective_base_parser() -> impl TypedValueParser<Value = SelectiveBase> {
    PossibleValuesParser::new(SelectiveBase::ALL.map(SelectiveBase::name))
        .map(|s| s.parse::<SelectiveBase>().expect("a possible value"))
}

/// The command-line values of `--manifold-pass`: the passes' own names.
pub fn manifold_pass_parser() -> impl TypedValueParser<Value = ManifoldPass> {
    PossibleValuesParser::new(ManifoldPass::ALL.map(ManifoldPass::name))
        .map(|s| s.parse::<ManifoldPass>().expect("a possible value"))
}

/// Metropolis options of `caustic render`; every default is [`MltSettings::default`]'s.
#[derive(Debug, Args)]
pub struct MltArgs {
    /// Evaluator the Metropolis chains explore.
    #[arg(long, default_value_t = MltTarget::default(), value_parser = target_parser())]
    pub mlt_target: MltTarget,
    /// Mutations per pixel (total mutations = pixels x this).
    #[arg(long, default_value_t = MltSettings::default().mutations_per_pixel)]
    pub mutations_per_pixel: u64,
    /// Number of Markov chains.
    #[arg(long, default_value_t = MltSettings::default().chains)]
    pub chains: usize,
    /// Bootstrap samples per path depth.
    #[arg(long, default_value_t = MltSettings::default().bootstrap)]
    pub bootstrap: usize,
    /// Samples per path depth of an independent pilot that sizes each depth's bootstrap: depths
    /// whose light rests on a few samples get up to `--bootstrap-cap` times `--bootstrap` samples
    /// (0: no pilot, every depth takes `--bootstrap`).
    #[arg(long, default_value_t = MltSettings::default().bootstrap_pilot)]
    pub bootstrap_pilot: usize,
    /// With `--bootstrap-pilot`: the share of b a state as bright as the pilot's brightest may
    /// carry; each depth's bootstrap is sized to keep it below this.
    #[arg(long, default_value_t = MltSettings::default().bootstrap_max_share)]
    pub bootstrap_max_share: f64,
    /// With `--bootstrap-pilot`: most bootstrap samples of one depth, as a multiple of `--bootstrap`.
    #[arg(long, default_value_t = MltSettings::default().bootstrap_cap)]
    pub bootstrap_cap: f64,
    /// Probability of a large step (fresh numbers).
    #[arg(long, default_value_t = MltSettings::default().large_step_prob)]
    pub large_step_prob: f32,
    /// Standard deviation of a small step.
    #[arg(long, default_value_t = MltSettings::default().sigma)]
    pub sigma: f32,
    /// Samples per pixel of the direct pass (emitters seen directly and direct lighting, rendered
    /// per pixel beside the chains) per mutation per pixel.
    #[arg(long, default_value_t = MltSettings::default().direct_ratio)]
    pub direct_ratio: f64,
    /// Metropolis estimator: multiplexed chains normalised by the bootstrap, or energy
    /// redistribution (seeds spawning short chains that carry their own energy).
    #[arg(long, default_value_t = MltSettings::default().estimator, value_parser = estimator_parser())]
    pub mlt_estimator: Estimator,
    /// Small steps of each energy-redistribution chain (`--mlt-estimator erpt`).
    #[arg(long, default_value_t = MltSettings::default().erpt_chain_length)]
    pub erpt_chain_length: u32,
    /// Most chains one energy-redistribution seed starts.
    #[arg(long, default_value_t = MltSettings::default().erpt_max_chains)]
    pub erpt_max_chains: u32,
    /// Chains an energy-redistribution seed starts on average (sets the deposit quantum).
    #[arg(long, default_value_t = MltSettings::default().erpt_chains_per_seed)]
    pub erpt_chains_per_seed: f64,
    /// Kelemen's weights for large steps: a large step's proposal also counts as an independent
    /// sample of its depth (multiplexed chains).
    #[arg(long)]
    pub kelemen_weights: bool,
    /// Selective Metropolisation's threshold (`--mlt-estimator selective`): a splat keeps in the
    /// base pass up to this many times the pilot's robust luminance around its pixel.
    #[arg(long, default_value_t = MltSettings::default().selective_threshold)]
    pub selective_threshold: f64,
    /// Share of the mutation budget the selective base pass (independent samples) spends.
    #[arg(long, default_value_t = MltSettings::default().selective_base_share)]
    pub selective_base_share: f64,
    /// Share of the mutation budget the selective pilot (which fixes the thresholds) spends.
    #[arg(long, default_value_t = MltSettings::default().selective_pilot_share)]
    pub selective_pilot_share: f64,
    /// Selective Metropolisation's base pass: `chains` (independent samples of the chains' own
    /// targets) or `bdpt` (per-pixel BDPT, every strategy cut at the threshold).
    #[arg(long, default_value_t = MltSettings::default().selective_base, value_parser = selective_base_parser())]
    pub selective_base: SelectiveBase,
    /// Samples per pixel of the BDPT base pass (`--selective-base bdpt`) per mutation per pixel.
    #[arg(long, default_value_t = MltSettings::default().selective_bdpt_ratio)]
    pub selective_bdpt_ratio: f64,
    /// With manifold sampling on, where its class of paths is rendered: per pixel in the direct
    /// pass (`direct`), or by chains of their own over the estimate's primary samples (`chains`).
    #[arg(long, default_value_t = MltSettings::default().manifold_pass, value_parser = manifold_pass_parser())]
    pub manifold_pass: ManifoldPass,
    /// Run shard I of N (chains split into N contiguous ranges); write exact sums for `caustic merge`.
    #[arg(long, value_name = "I/N")]
    pub shard: Option<String>,
    /// Write the calibrated image (Metropolis) and the checkpoint (every integrator) every this many
    /// seconds while rendering.
    #[arg(long, value_name = "SECONDS")]
    pub snapshot_every: Option<f64>,
}

impl MltArgs {
    /// The Metropolis settings these options give with `seed`.
    pub fn settings(&self, seed: u64) -> MltSettings {
        MltSettings {
            mutations_per_pixel: self.mutations_per_pixel,
            chains: self.chains,
            bootstrap: self.bootstrap,
            bootstrap_pilot: self.bootstrap_pilot,
            bootstrap_max_share: self.bootstrap_max_share,
            bootstrap_cap: self.bootstrap_cap,
            large_step_prob: self.large_step_prob,
            sigma: self.sigma,
            seed,
            direct_ratio: self.direct_ratio,
            estimator: self.mlt_estimator,
            erpt_chain_length: self.erpt_chain_length,
            erpt_max_chains: self.erpt_max_chains,
            erpt_chains_per_seed: self.erpt_chains_per_seed,
            kelemen_weights: self.kelemen_weights,
            selective_threshold: self.selective_threshold,
            selective_base_share: self.selective_base_share,
            selective_pilot_share: self.selective_pilot_share,
            selective_base: self.selective_base,
            selective_bdpt_ratio: self.selective_bdpt_ratio,
            manifold_pass: self.manifold_pass,
        }
    }
}

/// Parses `--shard I/N`.
pub fn parse_shard(s: &str) -> Result<Shard> {
    let (i, n) = s.split_once('/').context("--shard takes I/N, e.g. 0/4")?;
    let (i, n): (usize, usize) = (
        i.trim().parse().context("--shard I must be a whole number")?,
        n.trim().parse().context("--shard N must be a whole number")?,
    );
    if n == 0 || i >= n {
        bail!("--shard {i}/{n}: need 0 <= I < N");
    }
    Ok(Shard { index: i, count: n })
}
