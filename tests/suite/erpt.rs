//! Energy redistribution (`--mlt-estimator erpt`) plus the direct pass against the path tracer, per
//! pixel, on the diffuse box and the caustic box (tolerance from independent renders and the
//! reference's own variance); and the same image at any thread count and through a checkpoint.

use crate::common::{assert_estimator_matches_pt, caustic_box, diffuse_box, glass_box, CornellExtras};
use crate::ALPHA;
use metropolis::render::{Budget, Observer, Session, SessionConfig, SessionState};
use metropolis::{Estimator, MltSettings};
use pathspace::scene::Scene;

const DEPTH: u32 = 4;

fn settings(mpp: u64, seed: u64) -> MltSettings {
    MltSettings {
        mutations_per_pixel: mpp,
        bootstrap: 20_000,
        seed,
        estimator: Estimator::Erpt,
        erpt_chain_length: 20,
        ..MltSettings::default()
    }
}

/// Independent ERPT renders (each with its own bootstrap, seeds and direct pass) against a long
/// path-traced reference in 2x2 blocks.
fn check_against_the_path_tracer(what: &str, scene: &Scene) {
    let inspect = |session: &Session<'_>| {
        let e = session.erpt_state().expect("an erpt render");
        assert_eq!(e.sums().dropped(), 0);
        assert!(e.stats.chains > 0);
    };
    assert_estimator_matches_pt(what, scene, (DEPTH, 300, ALPHA), |seed| settings(1024, seed), inspect);
}

#[test]
fn erpt_matches_the_path_tracer_on_the_diffuse_box() {
    check_against_the_path_tracer("erpt vs pt, diffuse box", &diffuse_box(16, 16));
}

#[test]
fn erpt_matches_the_path_tracer_on_the_caustic_box() {
    check_against_the_path_tracer("erpt vs pt, caustic box", &caustic_box(16, 16));
}

/// Stops after `rounds` rounds.
struct StopAfter(u64);

impl Observer for StopAfter {
    type Error = std::convert::Infallible;

    fn stop(&mut self) -> bool {
        self.0 == 0
    }

    fn after_round(&mut self, _: &Session<'_>) -> Result<(), Self::Error> {
        self.0 -= 1;
        Ok(())
    }
}

#[test]
fn erpt_is_the_same_at_one_and_two_threads_and_through_a_checkpoint() {
    let scene = glass_box(CornellExtras::default().light_half_size, 12, 12);
    let config = SessionConfig::new(settings(200, 5), DEPTH);
    let budget = Budget::Mutations(config.settings.total_mutations(144));
    let pool = |n: usize| rayon::ThreadPoolBuilder::new().num_threads(n).build().unwrap();
    let straight = |n: usize| pool(n).install(|| Session::render(&scene, config, budget).unwrap().image());
    let one = straight(1);
    assert!(one == straight(2), "1 and 2 threads differ");
    // Three rounds, their resumable state, then the rest in a new session (the state's serde round
    // trip is metropolis's and the command line's resume tests').
    let state: SessionState = pool(2).install(|| {
        let mut s = Session::new(&scene, config).unwrap();
        s.start(budget, None).unwrap();
        let Ok(()) = s.run(&mut StopAfter(3));
        assert!(s.interrupted() && !s.is_complete());
        s.state().unwrap()
    });
    let resumed = pool(1).install(|| {
        let mut s = Session::new(&scene, config).unwrap();
        s.start(budget, Some(&state)).unwrap();
        let Ok(()) = s.run(&mut StopAfter(u64::MAX));
        assert!(s.is_complete());
        s.image()
    });
    assert!(one == resumed, "the resumed render differs from the straight one");
    let other = pool(2).install(|| {
        let c = SessionConfig::new(settings(200, 6), DEPTH);
        Session::render(&scene, c, budget).unwrap().image()
    });
    assert!(one != other, "another seed must give another image");
}
