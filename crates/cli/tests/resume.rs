//! `caustic render --resume`: a render stopped by its time budget or by SIGINT continues from its
//! checkpoint (`<output>.ckpt`) to exactly the EXR, byte for byte, of one uninterrupted render of the
//! same total; a checkpoint of another render, or a damaged one, is refused with a clear message.

use std::io::Read;
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

use crate::common;
use common::{bytes, ok, refused, s, scratch, SCENE};
use common::textured::{textured_scratch, write_image};

fn join<'a>(a: &[&'a str], b: &[&'a str]) -> Vec<&'a str> {
    [a, b].concat()
}

/// The number after `key` in `text`.
fn number_after(text: &str, key: &str) -> u64 {
    let at = text.find(key).unwrap_or_else(|| panic!("no {key:?} in:\n{text}")) + key.len();
    text[at..].trim_start().split(|c: char| !c.is_ascii_digit()).next().unwrap().parse().unwrap()
}

/// The samples per pixel of the checkpoint written, from "wrote checkpoint <path> at <n> spp".
fn checkpoint_spp(text: &str) -> u64 {
    let at = text.find("wrote checkpoint").unwrap_or_else(|| panic!("no checkpoint written:\n{text}"));
    number_after(&text[at..], " at ")
}

/// Starts caustic, sends SIGINT after `delay` and waits for it. Retries with a longer delay while
/// the signal came before any work completed, and with a shorter one when the render had already
/// finished. Returns the stderr of an interrupted render that completed some work (exit code 130).
fn interrupted(args: &[&str], mut delay: Duration) -> String {
    for _ in 0..5 {
        let mut child = Command::new(env!("CARGO_BIN_EXE_caustic"))
            .args(args)
            .stderr(Stdio::piped())
            .stdout(Stdio::null())
            .spawn()
            .expect("spawn caustic");
        std::thread::sleep(delay);
        let finished = child.try_wait().unwrap().is_some();
        if !finished {
            let k = Command::new("kill").args(["-INT", &child.id().to_string()]).status().unwrap();
            assert!(k.success());
        }
        let sent = Instant::now();
        let status = loop {
            if let Some(st) = child.try_wait().unwrap() {
                break st;
            }
            assert!(sent.elapsed() < Duration::from_secs(30), "caustic {args:?} did not stop after SIGINT");
            std::thread::sleep(Duration::from_millis(20));
        };
        let mut err = String::new();
        child.stderr.take().unwrap().read_to_string(&mut err).unwrap();
        if finished || status.code() == Some(0) {
            delay /= 3;
        } else if err.contains("no image written") {
            delay *= 2;
        } else {
            assert_eq!(status.code(), Some(130), "{err}");
            return err;
        }
    }
    panic!("caustic {args:?} was never interrupted part-way");
}

fn pixel_integrator_resumes_exactly(integrator: &str) {
    let d = scratch(integrator);
    let scene = d.join("box.ron");
    let (full, cut) = (d.join("full.exr"), d.join("cut.exr"));
    let base = ["render", s(&scene), "--integrator", integrator, "--quiet", "--threads", "2"];

    // Stopped by a time budget, twice, then resumed to a sample count.
    let total = if integrator == "pt" { 64 * 20 } else { 64 * 10 };
    let e = ok(&join(&base, &["--time", "0.1", "-o", s(&cut)]));
    let first = checkpoint_spp(&e);
    assert!(first > 0 && first < total, "{e}");
    assert!(cut.with_extension("ckpt").exists());
    let e = ok(&join(&base, &["--time", "0.1", "--resume", "-o", s(&cut)]));
    let second = checkpoint_spp(&e);
    assert!(second > first && second < total, "{e}");
    ok(&join(&base, &["--spp", &total.to_string(), "-o", s(&full)]));
    let e = ok(&join(&base, &["--spp", &total.to_string(), "--resume", "-o", s(&cut)]));
    assert!(e.contains(&format!("resuming from {} at {second} spp", cut.with_extension("ckpt").display())), "{e}");
    assert!(
        bytes(&cut) == bytes(&full),
        "{integrator}: resumed after a time budget, the EXR differs from the straight render"
    );
    assert!(!cut.with_extension("ckpt").exists(), "a complete render leaves no checkpoint");

    // Stopped by SIGINT, then resumed to another total than the interrupted render asked for.
    let (cut2, full2) = (d.join("cut2.exr"), d.join("full2.exr"));
    let e = interrupted(&join(&base, &["--spp", "1000000", "-o", s(&cut2)]), Duration::from_millis(800));
    let done = number_after(&e, "interrupted: completed");
    assert!(e.contains("wrote checkpoint"), "{e}");
    let total = (done + 100).to_string();
    ok(&join(&base, &["--spp", &total, "-o", s(&full2)]));
    ok(&join(&base, &["--spp", &total, "--resume", "-o", s(&cut2)]));
    assert!(bytes(&cut2) == bytes(&full2), "{integrator}: resumed after SIGINT at {done} spp, the EXR differs");
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn path_tracing_resumes_to_the_straight_image() {
    pixel_integrator_resumes_exactly("pt");
}

#[test]
fn bdpt_resumes_to_the_straight_image() {
    pixel_integrator_resumes_exactly("bdpt");
}

/// Starts `args`, which write the checkpoint `ckpt` every 0.1 s, and kills the process (SIGKILL, as a
/// failed node or a scheduler's hard limit does) once the checkpoint is there. False when the
/// render finished first.
fn killed_after_checkpoint(args: &[&str], ckpt: &std::path::Path) -> bool {
    let mut child = Command::new(env!("CARGO_BIN_EXE_caustic"))
        .args(args)
        .stderr(Stdio::null())
        .stdout(Stdio::null())
        .spawn()
        .expect("spawn caustic");
    while !ckpt.exists() {
        if child.try_wait().unwrap().is_some() {
            return false;
        }
        std::thread::sleep(Duration::from_millis(5));
    }
    child.kill().unwrap();
    !child.wait().unwrap().success()
}

#[test]
fn a_killed_pt_shard_resumes_from_its_snapshot_and_merges_to_the_single_run() {
    let d = scratch("pt-shard-killed");
    let scene = d.join("box.ron");
    let (single, merged, parts) = (d.join("single.exr"), d.join("merged.exr"), d.join("parts"));
    let base = ["render", s(&scene), "--quiet", "--threads", "2"];
    let mut total = 64 * 100;
    let (p0, p1) = (parts.join("part-0.exr"), parts.join("part-1.exr"));
    let spp = loop {
        let spp = total.to_string();
        let _ = std::fs::remove_file(p0.with_extension("ckpt"));
        let args = join(&base, &["--spp", &spp, "--shard", "0/2", "--snapshot-every", "0.1", "-o", s(&p0)]);
        if killed_after_checkpoint(&args, &p0.with_extension("ckpt")) {
            break spp;
        }
        assert!(total < 64 * 10_000, "the shard always finished before its first checkpoint");
        total *= 4;
    };
    assert!(!p0.with_extension("passes.ron").exists() && !p0.with_extension("sums").exists());
    // Resumed as another shard, the checkpoint is refused.
    let e = refused(&join(&base, &["--spp", &spp, "--shard", "1/2", "--resume", "-o", s(&p0)]));
    assert!(e.contains("shard is 1/2 here but 0/2 in the checkpoint"), "{e}");
    let e = ok(&join(&base, &["--spp", &spp, "--shard", "0/2", "--resume", "-o", s(&p0)]));
    assert!(e.contains("resuming from"), "{e}");
    ok(&join(&base, &["--spp", &spp, "--shard", "1/2", "-o", s(&p1)]));
    ok(&join(&base, &["--spp", &spp, "-o", s(&single)]));
    ok(&["merge", s(&parts), "-o", s(&merged)]);
    assert!(bytes(&merged) == bytes(&single), "a killed and resumed shard does not merge into the single run");
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn metropolis_resumes_to_the_straight_image_and_interrupted_shards_complete() {
    let d = scratch("mlt");
    let scene = d.join("box.ron");
    let base = [
        "render",
        s(&scene),
        "--integrator",
        "mlt",
        "--chains",
        "64",
        "--bootstrap",
        "20000",
        "--quiet",
        "--threads",
        "2",
    ];
    let m = ["--mutations-per-pixel", "1500"];
    let full = d.join("full.exr");
    ok(&join(&base, &[&m[..], &["-o", s(&full)]].concat()));

    // SIGINT between rounds, then the remaining rounds of the same schedule.
    let cut = d.join("cut.exr");
    let e = interrupted(&join(&base, &[&m[..], &["-o", s(&cut)]].concat()), Duration::from_millis(1000));
    let rounds = number_after(&e, "interrupted: completed");
    assert!(rounds > 0 && e.contains("wrote checkpoint"), "{e}");
    let e = ok(&join(&base, &[&m[..], &["-o", s(&cut), "--resume"]].concat()));
    assert!(e.contains(&format!("after {rounds} rounds")), "{e}");
    assert!(bytes(&cut) == bytes(&full), "resumed after {rounds} rounds, the EXR differs from the straight render");
    assert!(bytes(&cut.with_extension("error.exr")) == bytes(&full.with_extension("error.exr")));
    assert!(!cut.with_extension("ckpt").exists());

    // A time budget (rounds of one mutation per pixel), then each chain's missing steps.
    let timed = d.join("timed.exr");
    ok(&join(&base, &["--time", "0.3", "-o", s(&timed)]));
    ok(&join(&base, &[&m[..], &["-o", s(&timed), "--resume"]].concat()));
    assert!(bytes(&timed) == bytes(&full), "resumed after a time budget, the EXR differs from the straight render");

    // An interrupted shard writes no record, resumes, and then merges into the straight image.
    let (p0, p1, merged) = (d.join("p0.exr"), d.join("p1.exr"), d.join("merged.exr"));
    let e =
        interrupted(&join(&base, &[&m[..], &["--shard", "0/2", "-o", s(&p0)]].concat()), Duration::from_millis(800));
    assert!(e.contains("complete it with --resume"), "{e}");
    assert!(!p0.with_extension("sums").exists() && !p0.with_extension("mlt.ron").exists());
    let e = refused(&["merge", s(&p0), "-o", s(&merged)]);
    assert!(e.contains("p0.exr: no shard record") && e.contains("no shard parts"), "{e}");
    ok(&join(&base, &[&m[..], &["--shard", "0/2", "-o", s(&p0), "--resume"]].concat()));
    ok(&join(&base, &[&m[..], &["--shard", "1/2", "-o", s(&p1)]].concat()));
    ok(&["merge", s(&p0), s(&p1), "-o", s(&merged)]);
    assert!(bytes(&merged) == bytes(&full), "an interrupted and resumed shard does not merge into the straight image");

    // Another render's settings are refused, naming them.
    ok(&join(&base, &["--time", "0.2", "-o", s(&timed)]));
    let other =
        ["render", s(&scene), "--integrator", "mlt", "--chains", "32", "--bootstrap", "20000", "--sigma", "0.02"];
    let e = refused(&join(&other, &["-o", s(&timed), "--resume"]));
    assert!(e.contains("chains is 32 here but 64 in the checkpoint"), "{e}");
    assert!(e.contains("sigma is 0.02 here but 0.01 in the checkpoint"), "{e}");
    let e = refused(&join(&base, &["-o", s(&timed), "--resume", "--direct-ratio", "2"]));
    assert!(e.contains("direct ratio is 2 here but 1 in the checkpoint"), "{e}");
    let e = refused(&join(&base, &["-o", s(&timed), "--resume", "--shard", "1/2"]));
    assert!(e.contains("shard is 1/2 here but none in the checkpoint"), "{e}");
    let e = refused(&join(&base, &["-o", s(&timed), "--resume", "--mutations-per-pixel", "1"]));
    assert!(e.contains("already ran more mutations than --mutations-per-pixel 1"), "{e}");
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn checkpoints_of_other_renders_and_damaged_ones_are_refused() {
    let d = scratch("refuse");
    let scene = d.join("box.ron");
    let out = d.join("out.exr");
    let ckpt = out.with_extension("ckpt");
    let e = refused(&["render", s(&scene), "--spp", "64", "--resume", "-o", s(&out)]);
    assert!(e.contains("there is no checkpoint"), "{e}");
    ok(&["render", s(&scene), "--time", "0.05", "--quiet", "-o", s(&out)]);
    let good = bytes(&ckpt);
    let resume = |extra: &[&str]| {
        refused(&[&["render", s(&scene), "--spp", "100000", "--resume", "-o", s(&out)], extra].concat())
    };

    let e = resume(&["--seed", "9"]);
    assert!(e.contains("seed is 9 here but 3 in the checkpoint"), "{e}");
    let e = resume(&["--integrator", "bdpt", "--max-depth", "4"]);
    assert!(e.contains("integrator is bdpt here but pt"), "{e}");
    assert!(e.contains("max depth is 4 here but 5"), "{e}");
    let e = resume(&["--integrator", "mlt"]);
    assert!(e.contains("integrator is mlt here but pt"), "{e}");
    let e = refused(&["render", s(&scene), "--spp", "1", "--resume", "-o", s(&out)]);
    assert!(e.contains("more than --spp 1"), "{e}");
    // The same scene file with other contents (here: another resolution).
    std::fs::write(&scene, SCENE.replace("(32, 24)", "(24, 32)")).unwrap();
    let e = resume(&[]);
    assert!(e.contains("scene file contents"), "{e}");
    assert!(e.contains("resolution is 24x32 here but 32x24"), "{e}");
    std::fs::write(&scene, SCENE).unwrap();

    // Truncated, bit-flipped, foreign and empty checkpoints.
    for (what, damaged) in [
        ("truncated", good[..good.len() / 2].to_vec()),
        ("flipped", {
            let mut b = good.clone();
            let k = b.len() / 3;
            b[k] ^= 0x10;
            b
        }),
        ("foreign", b"not a checkpoint at all".to_vec()),
        ("empty", Vec::new()),
    ] {
        std::fs::write(&ckpt, &damaged).unwrap();
        let e = resume(&[]);
        assert!(
            e.contains("corrupt or truncated") || e.contains("not a caustic checkpoint") || e.contains("truncated"),
            "{what}: {e}"
        );
    }
    // The intact checkpoint still resumes.
    std::fs::write(&ckpt, &good).unwrap();
    ok(&["render", s(&scene), "--time", "0.05", "--resume", "--quiet", "-o", s(&out)]);
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn a_checkpoint_is_refused_once_a_file_the_scene_reads_has_changed() {
    let d = textured_scratch("inputs", 0.5);
    let scene = d.join("box.ron");
    let out = d.join("out.exr");
    ok(&["render", s(&scene), "--time", "0.05", "--quiet", "-o", s(&out)]);
    let resume = || refused(&["render", s(&scene), "--spp", "100000", "--resume", "-o", s(&out)]);
    // The texture regenerated with other texels; then the environment map.
    write_image(&d.join("textures/wood.exr"), 0.25);
    let e = resume();
    assert!(e.contains("contents of textures/wood.exr (FNV-1a) is") && e.contains("in the checkpoint"), "{e}");
    assert!(!e.contains("sky.exr"), "{e}");
    write_image(&d.join("textures/wood.exr"), 0.5);
    write_image(&d.join("sky.exr"), 0.25);
    let e = resume();
    assert!(e.contains("contents of sky.exr (FNV-1a) is") && !e.contains("wood.exr"), "{e}");
    // Restored, the checkpoint resumes (by time: a fixed --spp could be below what the first
    // 0.05 s already rendered on a fast machine).
    write_image(&d.join("sky.exr"), 0.5);
    ok(&["render", s(&scene), "--time", "0.05", "--resume", "--quiet", "-o", s(&out)]);
    let _ = std::fs::remove_dir_all(&d);
}
