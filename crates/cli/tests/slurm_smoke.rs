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
    // Smaller budgets than the array job's defaults, through the environment as the README shows:
    // 32 spp is four passes of 8, one per shard, and 8 mutations per pixel (pool's default manifold
    // sampling makes every integrator's samples costly there), and the merge must still equal the
    // single run byte for byte.
    let o = Command::new(script)
        .arg(env!("CARGO_BIN_EXE_caustic"))
        .envs([("SPP", "32"), ("MPP", "8")])
        .output()
        .expect("run scripts/slurm-smoke.sh");
    let (out, err) = (String::from_utf8_lossy(&o.stdout), String::from_utf8_lossy(&o.stderr));
    assert!(o.status.success() && out.contains("slurm-smoke: passed"), "{out}\n{err}");
    assert_eq!(out.matches("cmp image.exr single.exr: identical").count(), 3, "{out}");
}
