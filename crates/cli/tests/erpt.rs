//! `caustic render --integrator mlt --mlt-estimator erpt`: a render stopped by its time budget
//! resumes to the straight render's EXR byte for byte, shards merge into it, the same image comes at
//! 1 and 2 threads, and a checkpoint of the other estimator is refused.

use crate::common;
use common::{bytes, ok, refused, s, scratch};

#[test]
fn erpt_resumes_merges_and_ignores_threads_bit_for_bit() {
    let d = scratch("erpt");
    let scene = d.join("box.ron");
    let base = ["render", s(&scene), "--integrator", "mlt", "--mlt-estimator", "erpt", "--bootstrap", "20000"];
    let base = [&base[..], &["--erpt-chain-length", "20", "--quiet"]].concat();
    let m = ["--mutations-per-pixel", "400"];
    let counted = [&base[..], &m[..]].concat();
    let with = |extra: &[&str]| -> Vec<String> { counted.iter().chain(extra).map(|a| a.to_string()).collect() };
    let full = d.join("full.exr");
    let e = ok(&with(&["--threads", "2", "-o", s(&full)]));
    assert!(e.contains("estimator        erpt"), "{e}");
    let one = d.join("one.exr");
    ok(&with(&["--threads", "1", "-o", s(&one)]));
    assert!(bytes(&one) == bytes(&full), "1 and 2 threads give different images");

    // A time budget writes a checkpoint; resumed to the mutation count, it is the straight image.
    let timed = d.join("timed.exr");
    ok(&[&base[..], &["--time", "0.05", "--threads", "2", "-o", s(&timed)]].concat());
    assert!(timed.with_extension("ckpt").exists());
    ok(&with(&["--threads", "1", "-o", s(&timed), "--resume"]));
    assert!(bytes(&timed) == bytes(&full), "resumed after a time budget, the EXR differs from the straight render");

    // Shards of the seed range merge into the straight image.
    let (p0, p1, merged) = (d.join("p0.exr"), d.join("p1.exr"), d.join("merged.exr"));
    ok(&with(&["--shard", "0/2", "--threads", "2", "-o", s(&p0)]));
    ok(&with(&["--shard", "1/2", "--threads", "1", "-o", s(&p1)]));
    ok(&["merge", s(&p1), s(&p0), "-o", s(&merged)]);
    assert!(bytes(&merged) == bytes(&full), "merged erpt shards differ from the straight render");

    // A checkpoint of the other estimator is refused, and shards need a mutation budget.
    ok(&[&base[..], &["--time", "0.05", "-o", s(&timed)]].concat());
    let chains = ["render", s(&scene), "--integrator", "mlt", "--bootstrap", "20000", "--quiet"];
    let e = refused(&[&chains[..], &m[..], &["-o", s(&timed), "--resume"]].concat());
    assert!(e.contains("mlt estimator"), "{e}");
    let e = refused(&[&base[..], &["--time", "0.05", "--shard", "0/2", "-o", s(&p0)]].concat());
    assert!(e.contains("--mutations-per-pixel"), "{e}");
    // More shards than the budget buys seeds would leave shards empty (and without the direct pass).
    let few = ["--mutations-per-pixel", "1", "--shard", "0/1000", "-o", s(&p0)];
    let e = refused(&[&base[..], &few[..]].concat());
    assert!(e.contains("some shards would get none"), "{e}");
    let _ = std::fs::remove_dir_all(&d);
}
