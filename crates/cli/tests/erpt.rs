//! `caustic render --integrator mlt --mlt-estimator erpt`: a render stopped by its time budget
//! resumes to the straight render's EXR byte for byte, shards merge into it, the same image comes at
//! 1 and 2 threads, and a checkpoint of the other estimator is refused.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

const SCENE: &str = r#"Scene(
    camera: (position: (0, 1, 3.6), look_at: (0, 1, 0), fov: 40, resolution: (32, 24)),
    materials: {
        "white": Diffuse(albedo: (0.7, 0.7, 0.7)),
        "red": Diffuse(albedo: (0.6, 0.1, 0.1)),
        "glass": Glass(ior: 1.5),
    },
    shapes: [
        Rect(transform: [RotateX(-90)], material: "white"),
        Rect(transform: [Translate((0, 1, -1))], material: "white"),
        Rect(transform: [RotateY(90), Translate((-1, 1, 0))], material: "red"),
        Sphere(center: (0.2, 0.4, 0), radius: 0.35, material: "glass"),
        Rect(transform: [Scale(0.3), RotateX(90), Translate((0, 1.95, 0))], material: "white", emission: (12, 12, 12)),
    ],
    render: (max_depth: 5, seed: 3),
)"#;

fn scratch() -> PathBuf {
    let d = std::env::temp_dir().join(format!("caustic-erpt-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    std::fs::write(d.join("box.ron"), SCENE).unwrap();
    d
}

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

fn caustic(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_caustic")).args(args).output().expect("run caustic")
}

fn ok<A: AsRef<std::ffi::OsStr>>(args: &[A]) -> String {
    let o = Command::new(env!("CARGO_BIN_EXE_caustic")).args(args).output().expect("run caustic");
    let e = String::from_utf8_lossy(&o.stderr).into_owned();
    assert!(o.status.success(), "caustic failed:\n{e}");
    e
}

fn refused(args: &[&str]) -> String {
    let o = caustic(args);
    let e = String::from_utf8_lossy(&o.stderr).into_owned();
    assert_eq!(o.status.code(), Some(1), "caustic {args:?} was not refused:\n{e}");
    assert!(!e.contains("panicked"), "{e}");
    e
}

fn bytes(p: &Path) -> Vec<u8> {
    std::fs::read(p).unwrap_or_else(|e| panic!("{}: {e}", p.display()))
}

#[test]
fn erpt_resumes_merges_and_ignores_threads_bit_for_bit() {
    let d = scratch();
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
