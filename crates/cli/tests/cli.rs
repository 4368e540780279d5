//! The `caustic` binary end to end: renders write both images, bad input fails before rendering with
//! a message naming the file, and nothing panics.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn caustic(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_caustic")).args(args).output().expect("run caustic")
}

fn scratch(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("caustic-cli-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn repo() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

const TINY: &str = r#"Scene(
    camera: (position: (0, 1, 3.6), look_at: (0, 1, 0), resolution: (16, 12)),
    materials: { "white": Diffuse(albedo: (0.7, 0.7, 0.7)) },
    shapes: [
        Rect(transform: [RotateX(-90)], material: "white"),
        Rect(transform: [Scale(0.2), RotateX(90), Translate((0, 1.9, 0))], material: "white", emission: (10, 10, 10)),
    ],
)"#;

#[test]
fn render_writes_exr_and_png_and_compare_reads_them() {
    let d = scratch("render");
    let scene = d.join("tiny.ron");
    std::fs::write(&scene, TINY).unwrap();
    let out = d.join("nested/tiny.exr");
    let o = caustic(&["render", scene.to_str().unwrap(), "-o", out.to_str().unwrap(), "--spp", "4", "--quiet"]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(out.exists() && out.with_extension("png").exists());
    let e = stderr(&o);
    assert!(e.contains("dropped non-finite samples: 0"), "{e}");
    assert!(e.contains("samples/s") && e.contains("rays/s"), "{e}");
    let o = caustic(&["compare", out.to_str().unwrap(), out.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(String::from_utf8_lossy(&o.stdout).contains("relative MSE     0.000000e0"));
}

/// A pipe whose reader is already gone: every write to it fails with EPIPE.
fn closed_pipe() -> std::io::PipeWriter {
    let (reader, writer) = std::io::pipe().unwrap();
    drop(reader);
    writer
}

#[test]
fn a_closed_pipe_ends_the_program_quietly() {
    let d = scratch("pipe");
    let scene = d.join("tiny.ron");
    std::fs::write(&scene, TINY).unwrap();
    let (scene, out) = (scene.to_str().unwrap(), d.join("tiny.exr"));
    let out = out.to_str().unwrap();
    assert!(caustic(&["render", scene, "-o", out, "--spp", "1", "--quiet"]).status.success());
    // `caustic compare a b | head -1` once head has gone: status 0 and not a word.
    let run = |args: &[&str], stdout: bool| {
        let mut c = Command::new(env!("CARGO_BIN_EXE_caustic"));
        c.args(args);
        if stdout {
            c.stdout(closed_pipe());
        } else {
            c.stderr(closed_pipe());
        }
        c.output().unwrap()
    };
    let o = run(&["compare", out, out], true);
    assert!(o.status.success() && o.stderr.is_empty(), "{:?}: {}", o.status, stderr(&o));
    // Standard error closed: the status of a process killed by SIGPIPE, and no panic on stdout.
    let o = run(&["render", scene, "-o", out, "--spp", "1", "--quiet"], false);
    assert_eq!(o.status.code(), Some(141), "{:?}", o.status);
    assert!(!String::from_utf8_lossy(&o.stdout).contains("panicked"));
}

#[test]
fn time_budget_renders_at_least_one_pass() {
    let d = scratch("time");
    let scene = d.join("tiny.ron");
    std::fs::write(&scene, TINY).unwrap();
    let out = d.join("t.exr");
    let o = caustic(&[
        "render",
        scene.to_str().unwrap(),
        "-o",
        out.to_str().unwrap(),
        "--time",
        "0.3",
        "--threads",
        "1",
        "--quiet",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(out.exists());
}

#[test]
fn bad_input_fails_early_with_a_clear_message() {
    let d = scratch("bad");
    let broken = d.join("broken.ron");
    std::fs::write(&broken, "Scene(\n  camera: (position: (0, 1, 3), look_at: (0, 1, 0),\n  oops\n").unwrap();
    let o = caustic(&["render", broken.to_str().unwrap(), "-o", d.join("x.exr").to_str().unwrap()]);
    assert!(!o.status.success());
    let e = stderr(&o);
    assert!(e.contains("broken.ron") && e.contains("3:"), "message must name the file and line: {e}");
    assert!(!e.contains("panicked"), "{e}");
    assert!(!d.join("x.exr").exists());

    // An output that cannot be written is refused before rendering.
    let scene = d.join("tiny.ron");
    std::fs::write(&scene, TINY).unwrap();
    let blocker = d.join("file");
    std::fs::write(&blocker, "").unwrap();
    let o = caustic(&["render", scene.to_str().unwrap(), "-o", blocker.join("x.exr").to_str().unwrap(), "--spp", "1"]);
    assert!(!o.status.success());
    assert!(stderr(&o).contains("cannot write"), "{}", stderr(&o));

    let y = d.join("y.exr");
    for args in [vec!["--spp", "0"], vec!["--threads", "0"], vec!["--time", "-1"]] {
        let mut a = vec!["render", scene.to_str().unwrap(), "-o", y.to_str().unwrap()];
        a.extend(args.iter().copied());
        let o = caustic(&a);
        assert!(!o.status.success(), "{args:?} must be refused");
        assert!(!stderr(&o).contains("panicked"), "{}", stderr(&o));
    }
    let o = caustic(&["render", d.join("missing.ron").to_str().unwrap()]);
    assert!(!o.status.success() && stderr(&o).contains("missing.ron"), "{}", stderr(&o));
}

#[test]
fn an_output_not_named_exr_is_refused_before_rendering() {
    let d = scratch("ext");
    let scene = d.join("tiny.ron");
    std::fs::write(&scene, TINY).unwrap();
    for name in ["out.jpg", "out.png", "out"] {
        let out = d.join(name);
        let o = caustic(&["render", scene.to_str().unwrap(), "-o", out.to_str().unwrap(), "--spp", "1", "--quiet"]);
        let e = stderr(&o);
        assert!(!o.status.success(), "{name} must be refused");
        assert!(e.contains(name) && e.contains("must end in .exr"), "{name}: {e}");
        assert!(!out.exists() && !d.join("out.png").exists(), "{name}: nothing is written");
    }
    let out = d.join("OUT.EXR");
    let o = caustic(&["render", scene.to_str().unwrap(), "-o", out.to_str().unwrap(), "--spp", "1", "--quiet"]);
    assert!(o.status.success() && out.exists(), "{}", stderr(&o));
}

#[test]
fn an_unreadable_scene_says_why_once() {
    let d = scratch("utf8");
    let scene = d.join("utf16.ron");
    std::fs::write(&scene, [0xff, 0xfe, b'S', 0]).unwrap();
    let o = caustic(&["render", scene.to_str().unwrap(), "-o", d.join("x.exr").to_str().unwrap()]);
    let e = stderr(&o);
    assert!(!o.status.success() && e.contains("utf16.ron"), "{e}");
    assert_eq!(e.matches("valid UTF-8").count(), 1, "{e}");
}

#[test]
fn shipped_scenes_render() {
    let d = scratch("shipped");
    for name in ["cornell-diffuse", "cornell-caustics"] {
        let scene = repo().join("scenes").join(format!("{name}.ron"));
        let out = d.join(format!("{name}.exr"));
        let o = caustic(&["render", scene.to_str().unwrap(), "-o", out.to_str().unwrap(), "--spp", "1", "--quiet"]);
        assert!(o.status.success(), "{name}: {}", stderr(&o));
        assert!(stderr(&o).contains("dropped non-finite samples: 0"), "{}", stderr(&o));
    }
}

#[test]
fn strategies_mode_writes_every_strategy() {
    let d = scratch("strategies");
    let scene = repo().join("scenes/point-caustic.ron");
    let dir = d.join("st");
    let o = caustic(&[
        "render",
        scene.to_str().unwrap(),
        "--integrator",
        "bdpt",
        "--strategies",
        dir.to_str().unwrap(),
        "--spp",
        "1",
        "-o",
        d.join("sum.exr").to_str().unwrap(),
        "--quiet",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    // Depth 0: (0, 2); depth d >= 1: d + 2 strategies; up to depth 5: 1 + 3 + 4 + 5 + 6 + 7 = 26,
    // and the manifold estimate's image (the point light's caustic: Auto turns it on).
    let exrs = |dir: &std::path::Path| {
        std::fs::read_dir(dir)
            .unwrap()
            .filter(|e| e.as_ref().unwrap().path().extension().is_some_and(|x| x == "exr"))
            .count()
    };
    assert_eq!(exrs(&dir), 27 * 2);
    assert!(dir.join("s4_t1_weighted.exr").exists() && dir.join("s0_t2_unweighted.png").exists());
    assert!(dir.join("manifold_weighted.exr").exists());
    let plain = d.join("plain");
    let o = caustic(&[
        "render",
        scene.to_str().unwrap(),
        "--integrator",
        "bdpt",
        "--no-manifold",
        "--strategies",
        plain.to_str().unwrap(),
        "--spp",
        "1",
        "-o",
        d.join("sum-plain.exr").to_str().unwrap(),
        "--quiet",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert_eq!(exrs(&plain), 26 * 2);
    let o = caustic(&[
        "render",
        scene.to_str().unwrap(),
        "--strategies",
        dir.to_str().unwrap(),
        "--spp",
        "1",
        "-o",
        d.join("x.exr").to_str().unwrap(),
    ]);
    assert!(!o.status.success() && stderr(&o).contains("--integrator bdpt"), "{}", stderr(&o));
}

#[test]
fn the_readme_scene_example_loads() {
    let readme = std::fs::read_to_string(repo().join("README.md")).unwrap();
    let start = readme.find("```ron\n").expect("README has a RON example") + 7;
    let end = start + readme[start..].find("```").unwrap();
    let d = scratch("readme");
    // The example's mesh path is relative to scenes/, where it is meant to live.
    let path = repo().join("scenes").join(format!(".readme-example-{}.ron", std::process::id()));
    std::fs::write(&path, &readme[start..end]).unwrap();
    let o =
        caustic(&["render", path.to_str().unwrap(), "--spp", "1", "-o", d.join("r.exr").to_str().unwrap(), "--quiet"]);
    let _ = std::fs::remove_file(&path);
    assert!(o.status.success(), "{}", stderr(&o));
}

fn mlt_args<'a>(scene: &'a str, out: &'a str, extra: &[&'a str]) -> Vec<&'a str> {
    let mut a = vec![
        "render",
        scene,
        "--integrator",
        "mlt",
        "-o",
        out,
        "--mutations-per-pixel",
        "16",
        "--chains",
        "24",
        "--bootstrap",
        "2000",
        "--quiet",
    ];
    a.extend_from_slice(extra);
    a
}

fn exr_bytes(p: &Path) -> Vec<u8> {
    std::fs::read(p).unwrap_or_else(|e| panic!("{}: {e}", p.display()))
}

#[test]
fn mlt_shards_merge_to_the_single_run_and_threads_do_not_matter() {
    let d = scratch("mlt");
    let scene = d.join("tiny.ron");
    std::fs::write(&scene, TINY).unwrap();
    let s = scene.to_str().unwrap();
    let single = d.join("single.exr");
    let o = caustic(&mlt_args(s, single.to_str().unwrap(), &["--threads", "2"]));
    assert!(o.status.success(), "{}", stderr(&o));
    let report = std::fs::read_to_string(single.with_extension("report.txt")).unwrap();
    for needle in ["b   ", "acceptance", "rejected invalid", "R-hat top-left quadrant", "direct pass", "bootstrap"] {
        assert!(report.contains(needle), "report lacks {needle}: {report}");
    }
    assert!(single.with_extension("error.exr").exists());
    let one = d.join("one.exr");
    let o = caustic(&mlt_args(s, one.to_str().unwrap(), &["--threads", "1"]));
    assert!(o.status.success(), "{}", stderr(&o));
    assert_eq!(exr_bytes(&single), exr_bytes(&one), "1 and 2 threads must give the same image");

    let mut parts = Vec::new();
    for i in 0..3 {
        let p = d.join(format!("part{i}.exr"));
        let shard = format!("{i}/3");
        let o = caustic(&mlt_args(s, p.to_str().unwrap(), &["--shard", &shard]));
        assert!(o.status.success(), "{}", stderr(&o));
        parts.push(p);
    }
    let merged = d.join("merged.exr");
    let mut a = vec!["merge".to_string()];
    a.extend(parts.iter().map(|p| p.to_str().unwrap().to_string()));
    a.extend(["-o".to_string(), merged.to_str().unwrap().to_string()]);
    let o = Command::new(env!("CARGO_BIN_EXE_caustic")).args(&a).output().unwrap();
    assert!(o.status.success(), "{}", stderr(&o));
    assert_eq!(exr_bytes(&merged), exr_bytes(&single), "merged shards must equal the single run bit for bit");

    // Shards of another seed are refused.
    let other = d.join("other.exr");
    let o = caustic(&mlt_args(s, other.to_str().unwrap(), &["--shard", "1/3", "--seed", "9"]));
    assert!(o.status.success(), "{}", stderr(&o));
    let o = caustic(&[
        "merge",
        parts[0].to_str().unwrap(),
        other.to_str().unwrap(),
        "-o",
        d.join("bad.exr").to_str().unwrap(),
    ]);
    assert!(!o.status.success() && stderr(&o).contains("different renders"), "{}", stderr(&o));
}

#[test]
fn mlt_without_light_says_so_and_writes_black() {
    let d = scratch("mlt-dark");
    let scene = d.join("dark.ron");
    std::fs::write(&scene, TINY.replace("emission: (10, 10, 10)", "emission: (0, 0, 0)")).unwrap();
    let out = d.join("dark.exr");
    let o = caustic(&mlt_args(scene.to_str().unwrap(), out.to_str().unwrap(), &[]));
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(stderr(&o).contains("b = 0") && stderr(&o).contains("black"), "{}", stderr(&o));
    let (_, _, px) = pathspace::film::read_exr(&out).unwrap();
    assert!(px.iter().all(|p| *p == pathspace::color::Rgb::ZERO));
}

#[test]
fn mlt_snapshots_appear_while_the_chains_run() {
    let d = scratch("snap");
    let scene = d.join("tiny.ron");
    std::fs::write(&scene, TINY).unwrap();
    let out = d.join("snap.exr");
    let mut child = Command::new(env!("CARGO_BIN_EXE_caustic"))
        .args([
            "render",
            scene.to_str().unwrap(),
            "--integrator",
            "mlt",
            "--time",
            "4",
            "--snapshot-every",
            "0.2",
            "--chains",
            "16",
            "--bootstrap",
            "2000",
            "-o",
            out.to_str().unwrap(),
            "--quiet",
        ])
        .stderr(std::process::Stdio::null())
        .spawn()
        .unwrap();
    let mut seen_while_running = false;
    loop {
        if let Some(status) = child.try_wait().unwrap() {
            assert!(status.success());
            break;
        }
        if out.exists() {
            seen_while_running = true;
            let (_, _, px) = pathspace::film::read_exr(&out).unwrap();
            assert!(px.iter().all(|p| p.is_finite()));
        }
        std::thread::sleep(std::time::Duration::from_millis(100));
    }
    assert!(seen_while_running, "no snapshot was written before the render ended");
    assert!(out.with_extension("report.txt").exists());
}
