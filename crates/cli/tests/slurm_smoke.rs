//! The README's Slurm workflow on a real one-node Slurm (`scripts/slurm-smoke.sh`): run when Slurm
//! and munge are installed and the tests run as root, otherwise it says it skipped. It never
//! installs anything (that is `scripts/slurm-smoke.sh --install`, by hand).

use std::process::Command;

fn found(command: &str) -> bool {
    let probe = format!("command -v {command}");
    Command::new("sh").args(["-c", &probe]).output().is_ok_and(|o| o.status.success())
}

fn root() -> bool {
    Command::new("id").arg("-u").output().is_ok_and(|o| String::from_utf8_lossy(&o.stdout).trim() == "0")
}

#[test]
fn the_readme_slurm_workflow_merges_to_the_single_run_on_a_real_slurm() {
    let missing: Vec<&str> =
        ["sbatch", "sinfo", "slurmctld", "slurmd", "munged"].into_iter().filter(|c| !found(c)).collect();
    if !missing.is_empty() || !root() {
        eprintln!("skipped: needs Slurm and munge installed and root (missing: {missing:?}, root: {})", root());
        return;
    }
    let script = concat!(env!("CARGO_MANIFEST_DIR"), "/../../scripts/slurm-smoke.sh");
    // A small scene and small budgets, through the environment as the README shows:
    // examples/cluster/box.ron (cornell-caustics at 128 x 128, 6 bounces) at 32 spp, four passes of 8,
    // one per shard, and 8 mutations per pixel; the merge must still equal the single run byte for
    // byte. With one pass per shard, the lost pt task has no pass to checkpoint when SIGTERM comes;
    // the script's default budgets (64 spp per shard) exercise its resume from a checkpoint, and
    // crates/cli/tests/interrupt.rs and resume.rs cover SIGTERM and --resume without Slurm.
    let o = Command::new(script)
        .arg(env!("CARGO_BIN_EXE_caustic"))
        .envs([("SCENE", "examples/cluster/box.ron"), ("SPP", "32"), ("MPP", "8")])
        .output()
        .expect("run scripts/slurm-smoke.sh");
    let (out, err) = (String::from_utf8_lossy(&o.stdout), String::from_utf8_lossy(&o.stderr));
    assert!(o.status.success() && out.contains("slurm-smoke: passed"), "{out}\n{err}");
    assert_eq!(out.matches("cmp image.exr single.exr: identical").count(), 3, "{out}");
}
