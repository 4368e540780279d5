//! Ctrl-C (SIGINT) and SIGTERM during `caustic render`: the render stops, writes the image of the work
//! it completed, calibrated by that work, says so, and exits with code 130.
//!
//! Path tracing and BDPT: the interrupted image must be bit-identical to an uninterrupted render of
//! the completed sample count (same seed). Metropolis: the interrupted image's mean luminance must
//! agree with an uninterrupted render's (same seed, hence the same bootstrap b) within six standard
//! errors derived from both renders' error images; a calibration by the planned instead of the run
//! mutations would be off by the fraction of rounds run.

use std::io::Read;
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Output, Stdio};
use std::time::{Duration, Instant};

const SCENE: &str = r#"Scene(
    camera: (position: (0, 1, 3.6), look_at: (0, 1, 0), fov: 40, resolution: (64, 48)),
    materials: {
        "white": Diffuse(albedo: (0.7, 0.7, 0.7)),
        "red": Diffuse(albedo: (0.6, 0.1, 0.1)),
    },
    shapes: [
        Rect(transform: [RotateX(-90)], material: "white"),
        Rect(transform: [Translate((0, 1, -1))], material: "white"),
        Rect(transform: [RotateY(90), Translate((-1, 1, 0))], material: "red"),
        Rect(transform: [Scale(0.3), RotateX(90), Translate((0, 1.95, 0))], material: "white", emission: (12, 12, 12)),
    ],
    render: (max_depth: 5, seed: 3),
)"#;

fn scratch(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("caustic-int-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    std::fs::write(d.join("box.ron"), SCENE).unwrap();
    d
}

fn run(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_caustic")).args(args).output().expect("run caustic")
}

/// Starts a render, sends `signal` after `delay`, and waits (at most 20 s) for it to end.
fn interrupt(args: &[&str], signal: &str, delay: Duration) -> (Option<i32>, String) {
    let mut child: Child = Command::new(env!("CARGO_BIN_EXE_caustic"))
        .args(args)
        .stderr(Stdio::piped())
        .stdout(Stdio::null())
        .spawn()
        .expect("spawn caustic");
    std::thread::sleep(delay);
    let pid = child.id().to_string();
    let k = Command::new("kill").args([signal, &pid]).status().expect("run kill");
    assert!(k.success());
    let sent = Instant::now();
    let status = loop {
        if let Some(s) = child.try_wait().unwrap() {
            break s;
        }
        if sent.elapsed() > Duration::from_secs(20) {
            let _ = child.kill();
            panic!("caustic {args:?} did not stop within 20 s of {signal}");
        }
        std::thread::sleep(Duration::from_millis(20));
    };
    let mut err = String::new();
    child.stderr.take().unwrap().read_to_string(&mut err).unwrap();
    (status.code(), err)
}

/// [`interrupt`], again with twice the delay (up to three times) while the render was stopped before
/// any work completed, which a heavily loaded machine can cause.
fn interrupt_after_work(args: &[&str], signal: &str, mut delay: Duration) -> (Option<i32>, String) {
    for _ in 0..3 {
        let (code, err) = interrupt(args, signal, delay);
        if !err.contains("no image written") {
            return (code, err);
        }
        delay *= 2;
    }
    panic!("caustic {args:?} never completed any work before {signal}");
}

/// The number after `key` in `text`.
fn number_after(text: &str, key: &str) -> u64 {
    let at = text.find(key).unwrap_or_else(|| panic!("no {key:?} in:\n{text}")) + key.len();
    text[at..]
        .trim_start()
        .split(|c: char| !c.is_ascii_digit())
        .next()
        .unwrap()
        .parse()
        .unwrap_or_else(|_| panic!("no number after {key:?} in:\n{text}"))
}

fn read(p: &Path) -> Vec<glam::Vec3> {
    let (_, _, px) = pathspace::film::read_exr(p).unwrap_or_else(|e| panic!("{}: {e}", p.display()));
    px
}

fn mean_luminance(px: &[glam::Vec3]) -> f64 {
    px.iter().map(|p| pathspace::color::luminance(*p) as f64).sum::<f64>() / px.len() as f64
}

fn pixel_integrator_is_calibrated(integrator: &str, signal: &str) {
    let d = scratch(&format!("{integrator}{signal}"));
    let scene = d.join("box.ron");
    let (s, cut, full) = (scene.to_str().unwrap(), d.join("cut.exr"), d.join("full.exr"));
    let (code, err) = interrupt_after_work(
        &[
            "render",
            s,
            "--integrator",
            integrator,
            "--spp",
            "1000000",
            "-o",
            cut.to_str().unwrap(),
            "--quiet",
            "--threads",
            "2",
        ],
        signal,
        Duration::from_millis(1500),
    );
    assert_eq!(code, Some(130), "{err}");
    assert!(err.contains("interrupted"), "{err}");
    let done = number_after(&err, "interrupted: completed");
    assert!(done > 0, "{err}");
    let a = read(&cut);
    assert!(a.iter().all(|p| p.is_finite()), "non-finite pixels");
    let o = run(&[
        "render",
        s,
        "--integrator",
        integrator,
        "--spp",
        &done.to_string(),
        "-o",
        full.to_str().unwrap(),
        "--quiet",
        "--threads",
        "1",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let b = read(&full);
    assert!(
        a == b,
        "{integrator}: the interrupted image is not the {done}-spp image (mean luminance {} vs {})",
        mean_luminance(&a),
        mean_luminance(&b)
    );
}

#[test]
fn sigint_during_path_tracing_writes_the_completed_passes() {
    pixel_integrator_is_calibrated("pt", "-INT");
}

#[test]
fn sigterm_during_path_tracing_writes_the_completed_passes() {
    pixel_integrator_is_calibrated("pt", "-TERM");
}

#[test]
fn sigint_during_bdpt_writes_the_completed_passes() {
    pixel_integrator_is_calibrated("bdpt", "-INT");
}

/// Mean luminance and its standard error (from the per-pixel standard errors of the error image, with
/// pixels taken as independent).
fn mlt_mean(image: &Path) -> (f64, f64) {
    let px = read(image);
    let err = read(&image.with_extension("error.exr"));
    let var: f64 = err.iter().map(|e| (pathspace::color::luminance(*e) as f64).powi(2)).sum();
    (mean_luminance(&px), var.sqrt() / px.len() as f64)
}

#[test]
fn sigint_during_metropolis_writes_an_image_calibrated_by_the_mutations_run() {
    let d = scratch("mlt");
    let scene = d.join("box.ron");
    let (s, cut, full) = (scene.to_str().unwrap(), d.join("cut.exr"), d.join("full.exr"));
    let common = ["--integrator", "mlt", "--chains", "64", "--bootstrap", "20000", "--quiet", "--threads", "2"];
    let mut args = vec!["render", s, "--mutations-per-pixel", "100000", "-o", cut.to_str().unwrap()];
    args.extend(common);
    let (code, err) = interrupt_after_work(&args, "-INT", Duration::from_millis(2500));
    assert_eq!(code, Some(130), "{err}");
    let rounds = number_after(&err, "interrupted: completed");
    let planned = number_after(&err, &format!("completed {rounds} of"));
    assert!(rounds > 0 && rounds < planned, "{err}");
    let report = std::fs::read_to_string(cut.with_extension("report.txt")).unwrap();
    assert!(report.contains("interrupted"), "{report}");
    let mut args = vec!["render", s, "--mutations-per-pixel", "40", "-o", full.to_str().unwrap()];
    args.extend(common);
    let o = run(&args);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let ((m1, e1), (m2, e2)) = (mlt_mean(&cut), mlt_mean(&full));
    let tol = 6.0 * (e1 * e1 + e2 * e2).sqrt();
    assert!(
        (m1 - m2).abs() <= tol,
        "interrupted after {rounds} of {planned} rounds: mean luminance {m1} vs uninterrupted {m2} (tolerance {tol})"
    );
    assert!(read(&cut).iter().all(|p| p.is_finite()));
}

#[test]
fn sigint_during_a_long_metropolis_bootstrap_ends_at_once_without_an_image() {
    // 10^7 bootstrap samples x 5 depths take tens of seconds; the bootstrap cannot stop part-way, and
    // with nothing to save the signal ends the process (within the 20 s `interrupt` allows).
    let d = scratch("bootstrap");
    let (cut, scene) = (d.join("cut.exr"), d.join("box.ron"));
    let args = [
        "render",
        scene.to_str().unwrap(),
        "--integrator",
        "mlt",
        "--bootstrap",
        "10000000",
        "--chains",
        "64",
        "--quiet",
        "-o",
        cut.to_str().unwrap(),
    ];
    let (code, err) = interrupt(&args, "-INT", Duration::from_millis(1000));
    assert_eq!(code, Some(130), "{err}");
    assert!(err.contains("interrupted before any work completed: no image written"), "{err}");
    assert!(!cut.exists());
}
