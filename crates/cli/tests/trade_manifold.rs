//! `caustic trade` with the manifold switch in the integrator names (`bdpt-nomanifold`), and
//! `caustic bench manifold`, on tiny images: the names parse, reach the CSV, the plots and the
//! summary's tables and read back; a misspelt name is refused; the bench prints a row per scene.

use super::common::{caustic, s, scratch};
use std::path::{Path, PathBuf};

fn repo() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn stdout_of(args: &[&str]) -> String {
    let o = caustic(args);
    assert!(o.status.success(), "caustic {args:?} failed:\n{}", String::from_utf8_lossy(&o.stderr));
    String::from_utf8_lossy(&o.stdout).into_owned()
}

#[test]
fn the_ladder_runs_an_integrator_with_manifold_sampling_off() {
    let dir = scratch("trade-manifold");
    let scene = repo().join("scenes/point-caustic.ron");
    let (refs, out) = (dir.join("refs"), dir.join("trade"));
    let tiny = ["--width", "12"];
    stdout_of(
        &[
            &["trade", "refs", s(&scene), "--integrator", "pt", "--time", "0.1", "--batches", "2"][..],
            &tiny,
            &["--out-dir", s(&refs)],
        ]
        .concat(),
    );
    let record = std::fs::read_to_string(refs.join("point-caustic.txt")).unwrap();
    assert!(record.contains("\nmanifold = Auto (on)\n"), "{record}");

    let ladder =
        ["trade", "run", s(&scene), "--budgets", "0.05", "--seeds", "1", "--refs", s(&refs), "--out-dir", s(&out)];
    let text = stdout_of(&[&ladder[..], &tiny, &["--integrators", "pt,bdpt-nomanifold"]].concat());
    assert!(text.contains("manifold sampling: pt on, bdpt-nomanifold off"), "{text}");
    let csv = std::fs::read_to_string(out.join("point-caustic.csv")).unwrap();
    assert!(csv.contains("\npoint-caustic,bdpt-nomanifold,0.05,1000,"), "{csv}");
    assert!(out.join("point-caustic-bdpt-nomanifold-0.05s.exr").exists());
    let summary = std::fs::read_to_string(out.join("summary.md")).unwrap();
    assert!(summary.contains("| PT time | BDPT-NOMANIFOLD time | PT / BDPT-NOMANIFOLD |"), "{summary}");
    assert!(summary.contains("| scene | BDPT-NOMANIFOLD / PT |\n"), "{summary}");

    // The CSV's names read back (its times are rounded, so the tables' figures may differ in the
    // last digit, not their columns).
    std::fs::remove_file(out.join("summary.md")).unwrap();
    stdout_of(&["trade", "summary", s(&out), "--refs", s(&refs)]);
    let again = std::fs::read_to_string(out.join("summary.md")).unwrap();
    let headers = |t: &str| t.lines().filter(|l| l.starts_with("| scene |")).map(String::from).collect::<Vec<_>>();
    assert_eq!(headers(&again), headers(&summary));
    assert_eq!(headers(&summary).len(), 4, "{summary}");

    let o = caustic(&[&ladder[..], &tiny, &["--integrators", "pt,bdpt-nomanifld"]].concat());
    let e = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(1), "{e}");
    assert!(e.contains("bdpt-nomanifld") && e.contains("-nomanifold"), "{e}");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn bench_manifold_prints_a_row_per_scene() {
    let (caster, free) = (repo().join("scenes/point-caustic.ron"), repo().join("scenes/cornell-diffuse.ron"));
    let args = ["bench", "manifold", s(&caster), s(&free), "--width", "12", "--seconds", "0.01"];
    let text = stdout_of(&[&args[..], &["--threads", "1", "--repeats", "1"]].concat());
    assert!(text.contains("| scene | Auto | threads | spp |"), "{text}");
    assert!(text.contains("\n| point-caustic | on for 1 of 1 lights | 1 |"), "{text}");
    assert!(text.contains("\n| cornell-diffuse | off (no casters) | 1 |"), "{text}");
}
