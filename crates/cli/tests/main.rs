//! The command line's integration tests as one test binary: each file of this folder is a module
//! here (`cargo test --release -p caustic --test cli-tests <module>::` runs one), linked once
//! instead of once per file, and a test waiting on a child process (a render being interrupted, the
//! Slurm smoke run's queue) overlaps the other tests. `Cargo.toml` sets `autotests = false`, so a
//! new file must be declared below: [`every_test_file_is_a_module_of_this_binary`] fails otherwise.

mod common;

// The Slurm smoke run spends most of its minute waiting on the queue. The harness starts tests in
// the order of their names, so this name puts it first and the other tests run beside it.
#[path = "slurm_smoke.rs"]
mod a_slurm_smoke;

mod all_integrators;
mod bench_path;
mod bench_scaling;
mod cli;
mod erpt;
mod hostile;
mod import;
mod interrupt;
mod no_light;
mod resume;
mod shards;
mod suite_scenes;
mod trade_manifold;

#[test]
fn every_test_file_is_a_module_of_this_binary() {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests");
    let this = include_str!("main.rs");
    for entry in std::fs::read_dir(&dir).unwrap() {
        let path = entry.unwrap().path();
        let Some(stem) = path.file_stem().and_then(|s| s.to_str()) else { continue };
        if path.extension().is_some_and(|e| e == "rs") && stem != "main" {
            let declared =
                this.contains(&format!("\nmod {stem};\n")) || this.contains(&format!("#[path = \"{stem}.rs\"]"));
            assert!(declared, "{} is not declared in tests/main.rs", path.display());
        }
    }
}
