//! The primary sample: lazy small steps equal explicit ones in distribution, large steps redraw,
//! values stay in [0, 1), and rejection restores the state bit for bit.

use super::stats::{ks_one_sample, ks_two_sample};
use crate::{wrap_unit, PrimarySample};
use pathspace::sampling::{Sampler, Stream};
use pathspace::stats::{sidak, SIGNIFICANCE};

const SIGMA: f64 = 0.05;
const TRIALS: u64 = 20_000;

/// Displacement on the circle, in [-1/2, 1/2).
fn displacement(from: f64, to: f64) -> f64 {
    wrap_unit(to - from + 0.5) - 0.5
}

/// A sample with coordinate 0 drawn by an accepted large step; returns it with that value.
fn fresh(key: u64) -> (PrimarySample, f64) {
    let mut ps = PrimarySample::new(key, SIGMA);
    ps.start_iteration(true);
    let x0 = ps.coordinate(0);
    ps.accept();
    (ps, x0)
}

/// Coordinate 0 read after each of `n` accepted small steps.
fn explicit(key: u64, n: u64) -> f64 {
    let (mut ps, x0) = fresh(key);
    let mut x = x0;
    for _ in 0..n {
        ps.start_iteration(false);
        x = ps.coordinate(0);
        ps.accept();
    }
    displacement(x0, x)
}

/// Coordinate 0 read only after `n` accepted small steps (the others read coordinate 3), with a
/// rejected proposal that did read coordinate 0 after every accepted step (rejections must not count).
fn lazy(key: u64, n: u64) -> f64 {
    let (mut ps, x0) = fresh(key);
    for _ in 0..n - 1 {
        ps.start_iteration(false);
        ps.coordinate(3);
        ps.accept();
        ps.start_iteration(false);
        ps.coordinate(0);
        ps.reject();
    }
    ps.start_iteration(false);
    let x = ps.coordinate(0);
    ps.accept();
    displacement(x0, x)
}

#[test]
fn lazy_small_steps_equal_explicit_steps_in_distribution() {
    let ns = [1u64, 5, 50];
    let alpha = sidak(SIGNIFICANCE, ns.len());
    for n in ns {
        let a: Vec<f64> = (0..TRIALS).map(|t| explicit(t, n)).collect();
        let b: Vec<f64> = (0..TRIALS).map(|t| lazy(TRIALS + t, n)).collect();
        let (d, p) = ks_two_sample(&a, &b);
        eprintln!("n = {n}: KS D = {d:.5}, p = {p:.4}");
        assert!(p >= alpha, "n = {n}: lazy and explicit steps differ, KS D = {d}, p = {p}");
    }
}

#[test]
fn a_coordinate_left_out_of_a_large_step_is_redrawn_when_next_read() {
    // After an accepted large step that did not read coordinate 0, its next value is uniform and
    // independent of the old one, even after further small steps: the displacement is uniform.
    let d: Vec<f64> = (0..TRIALS)
        .map(|t| {
            let (mut ps, x0) = fresh(t);
            ps.start_iteration(true);
            ps.coordinate(3);
            ps.accept();
            ps.start_iteration(false);
            ps.coordinate(3);
            ps.accept();
            ps.start_iteration(false);
            displacement(x0, ps.coordinate(0))
        })
        .collect();
    let (stat, p) = ks_one_sample(&d, |x| (x + 0.5).clamp(0.0, 1.0));
    assert!(p >= SIGNIFICANCE, "KS D = {stat}, p = {p}");
}

#[test]
fn values_stay_below_one() {
    assert!(wrap_unit(-1e-20) < 1.0);
    assert!(wrap_unit(-f64::MIN_POSITIVE) < 1.0);
    assert_eq!(wrap_unit(1.0), 0.0);
    assert!(wrap_unit(-0.25) == 0.75);
    // Many coordinates walked with large steps stay in [0, 1) as f32.
    let mut ps = PrimarySample::new(9, 0.3);
    for it in 0..2000 {
        ps.start_iteration(it % 7 == 0);
        for _ in 0..16 {
            let v = ps.next_1d();
            assert!((0.0..1.0).contains(&v), "{v}");
        }
        ps.accept();
    }
}

/// Reads `count` numbers from each stream.
fn read(ps: &mut PrimarySample, count: usize) -> Vec<f32> {
    let mut out = Vec::new();
    for stream in [Stream::Light, Stream::Camera, Stream::Connection] {
        ps.start_stream(stream);
        out.extend((0..count).map(|_| ps.next_1d()));
    }
    out
}

#[test]
fn rejection_restores_the_state_bit_exactly() {
    let mut ps = PrimarySample::new(3, 0.01);
    for it in 0..50 {
        ps.start_iteration(it % 4 == 0);
        read(&mut ps, 1 + it % 5);
        ps.accept();
    }
    for (large, count) in [(false, 2), (false, 9), (true, 3), (true, 12), (false, 0)] {
        let before = ps.state().clone();
        ps.start_iteration(large);
        read(&mut ps, count);
        ps.reject();
        assert_eq!(ps.state(), &before, "large = {large}, count = {count}");
    }
    // After a rejection the next accepted proposal moves from the restored state: a small step of
    // sigma 0.01 stays within 8 sigma (p < 1e-14 per coordinate) of the value before.
    let before = ps.state().clone();
    ps.start_iteration(false);
    read(&mut ps, 4);
    ps.accept();
    for (a, b) in before.coords.iter().zip(&ps.state().coords) {
        if b.modified == ps.state().iteration && a.modified >= before.last_large_step {
            let steps = (b.modified - a.modified) as f64;
            assert!(displacement(a.value, b.value).abs() < 8.0 * 0.01 * steps.sqrt());
        }
    }
}

#[test]
fn streams_are_interleaved() {
    // The k-th number of stream s is coordinate s + 3 k, whatever the other streams read.
    let mut a = PrimarySample::new(4, 0.01);
    a.start_iteration(true);
    a.start_stream(Stream::Light);
    let la: Vec<f32> = (0..4).map(|_| a.next_1d()).collect();
    a.start_stream(Stream::Camera);
    let ca = a.next_1d();
    let coords = a.state().coords.clone();
    assert_eq!(coords.len(), 1 + 3 * 3 + 1);
    for (k, v) in la.iter().enumerate() {
        assert_eq!(*v, coords[1 + 3 * k].value as f32);
    }
    assert_eq!(ca, coords[0].value as f32);
    // Switching back continues a stream where it left off within the iteration.
    a.start_stream(Stream::Light);
    a.next_1d();
    assert_eq!(a.state().coords.len(), 1 + 3 * 4 + 1);
}
