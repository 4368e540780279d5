//! `render --shard I/N` and `caustic merge` as the README's cluster section uses them: the parts of
//! every integrator merged from a folder or from everything a glob for the parts gives equal the
//! single render's EXR byte for byte (`cmp`), at any thread count; auxiliary images stay out of the
//! parts' names; a missing, duplicated, foreign or truncated part, a folder without parts and
//! shards that cannot split the passes are refused, naming the file. A Metropolis render with
//! manifold sampling prints its counters (in the lines pt and bdpt print), the same at one and two
//! threads, and the merge prints the single render's.

use crate::common;
use common::{bytes, ok, refused, s, scratch};
use std::path::{Path, PathBuf};
use common::textured::{textured_scratch, write_image};

/// Three passes of 64 samples per pixel on the 32x24 box.
const SPP: &str = "192";

fn render(scene: &Path, integrator: &str, out: &Path, extra: &[&str]) -> String {
    let budget: &[&str] = match integrator {
        "mlt" => &["--mutations-per-pixel", "8"],
        _ if extra.contains(&"--spp") => &[],
        _ => &["--spp", SPP],
    };
    let base = ["render", s(scene), "--integrator", integrator, "--quiet", "-o", s(out)];
    ok(&[&base[..], budget, extra].concat())
}

/// Renders the three shards of `integrator` into `dir/part-N.exr`.
fn shards(scene: &Path, integrator: &str, dir: &Path) -> Vec<PathBuf> {
    shards_with(scene, integrator, dir, &[])
}

/// [`shards`] with the options `extra`.
fn shards_with(scene: &Path, integrator: &str, dir: &Path, extra: &[&str]) -> Vec<PathBuf> {
    (0..3)
        .map(|i| {
            let p = dir.join(format!("part-{i}.exr"));
            render(scene, integrator, &p, &[&["--shard", &format!("{i}/3"), "--threads", "2"], extra].concat());
            p
        })
        .collect()
}

/// Every file of `dir`, as a shell expands `dir/*`.
fn glob_all(dir: &Path) -> Vec<String> {
    let mut v: Vec<String> =
        std::fs::read_dir(dir).unwrap().map(|e| e.unwrap().path().to_str().unwrap().to_string()).collect();
    v.sort();
    v
}

fn merged_equals_single(integrator: &str) {
    merged_equals_single_with(integrator, "", &[]);
}

/// [`merged_equals_single`] with the options `extra` (named `name` in the scratch folder).
fn merged_equals_single_with(integrator: &str, name: &str, extra: &[&str]) -> [Vec<String>; 2] {
    let d = scratch(&format!("shards-{integrator}{name}"));
    let scene = d.join("box.ron");
    let (single, one) = (d.join("single.exr"), d.join("one.exr"));
    let said = render(&scene, integrator, &single, &[&["--threads", "2"], extra].concat());
    let said_one = render(&scene, integrator, &one, &[&["--threads", "1"], extra].concat());
    assert!(bytes(&single) == bytes(&one), "{integrator}: 1 and 2 threads give different EXR files");
    let counters = manifold_lines(&said);
    assert_eq!(counters, manifold_lines(&said_one), "{integrator}: 1 and 2 threads count differently");
    let parts = d.join("parts");
    shards_with(&scene, integrator, &parts, extra);
    // No auxiliary image matches the parts' glob: only part-N.exr end in .exr in the folder.
    let exrs: Vec<String> = glob_all(&parts).into_iter().filter(|p| p.ends_with(".exr")).collect();
    assert_eq!(exrs.len(), 3, "{integrator}: {exrs:?}");
    if integrator == "mlt" {
        assert!(parts.join("part-0.aux/direct.exr").exists() && parts.join("part-2.aux/error.exr").exists());
    }
    // The folder, and everything `parts/*` expands to (previews, records, sums, aux folders).
    let image = d.join("image.exr");
    let e = ok(&["merge", s(&parts), "-o", s(&image)]);
    assert!(e.contains("skipped") && e.contains("part-1.png: a PNG preview"), "{e}");
    assert!(bytes(&image) == bytes(&single), "{integrator}: merged folder differs from the single run");
    let mut args = vec!["merge".to_string()];
    args.extend(glob_all(&parts));
    args.extend(["-o".into(), s(&image).into()]);
    std::fs::remove_file(&image).unwrap();
    let merged = ok(&args);
    assert!(bytes(&image) == bytes(&single), "{integrator}: merged glob differs from the single run");
    [counters, manifold_lines(&merged)]
}

/// The manifold counters' lines of a render's or a merge's output.
fn manifold_lines(text: &str) -> Vec<String> {
    let start = text.lines().position(|l| l.starts_with("  manifold sampling: "));
    start.map_or(Vec::new(), |i| text.lines().skip(i).take(3).map(str::to_string).collect())
}

#[test]
fn pt_shards_merge_to_the_single_run_byte_for_byte() {
    merged_equals_single("pt");
}

#[test]
fn bdpt_shards_merge_to_the_single_run_byte_for_byte() {
    merged_equals_single("bdpt");
}

#[test]
fn mlt_shards_merge_from_a_folder_to_the_single_run_byte_for_byte() {
    merged_equals_single("mlt");
}

/// The box's glass sphere under manifold sampling, its class in chains of their own.
#[test]
fn mlt_shards_with_the_manifold_class_in_chains_merge_to_the_single_run_byte_for_byte() {
    let extra = ["--manifold", "--manifold-pass", "chains", "--bootstrap", "5000", "--chains", "64"];
    let [single, merged] = merged_equals_single_with("mlt", "-manifold-chains", &extra);
    assert!(
        single.len() == 3 && single[0].contains(" estimates (") && single[0].contains(" Newton steps ("),
        "{single:?}"
    );
    assert!(single[1].contains(" solutions (") && single[1].contains("Bernoulli trials per solution"), "{single:?}");
    assert!(single[2].contains(" failed solves (") && single[2].contains(" rejected (converged"), "{single:?}");
    assert!(!single[0].starts_with("  manifold sampling: 0 estimates"), "{single:?}");
    assert_eq!(merged, single, "the shards' counters add up to the single render's");
}

/// Bootstrap sizes per depth chosen by a pilot: every shard chooses the same ones.
#[test]
fn mlt_shards_with_a_bootstrap_pilot_merge_to_the_single_run_byte_for_byte() {
    let extra =
        ["--bootstrap", "3000", "--bootstrap-pilot", "3000", "--bootstrap-max-share", "0.002", "--chains", "64"];
    merged_equals_single_with("mlt", "-pilot", &extra);
}

#[test]
fn merge_refuses_sets_that_are_not_one_render() {
    let d = scratch("shards-refused");
    let scene = d.join("box.ron");
    let parts = d.join("parts");
    let p = shards(&scene, "pt", &parts);
    let out = d.join("x.exr");
    let o = s(&out);

    let e = refused(&["merge", s(&p[0]), s(&p[2]), "-o", o]);
    assert!(e.contains("shard 1 of 3 is missing"), "{e}");

    let copy = d.join("copy");
    std::fs::create_dir_all(&copy).unwrap();
    for ext in ["exr", "passes.ron", "sums"] {
        std::fs::copy(p[1].with_extension(ext), copy.join("again.exr").with_extension(ext)).unwrap();
    }
    let e = refused(&["merge", s(&parts), s(&copy), "-o", o]);
    assert!(e.contains("shard 1/3 is given twice") && e.contains("again.exr"), "{e}");

    // Another seed, another scene, another sample count, another integrator.
    let foreign = |name: &str, integrator: &str, extra: &[&str], what: &str| {
        let f = d.join(format!("{name}.exr"));
        render(&scene, integrator, &f, &[&["--shard", "1/3"], extra].concat());
        let e = refused(&["merge", s(&p[0]), s(&f), s(&p[2]), "-o", o]);
        assert!(e.contains("different renders") && e.contains(what) && e.contains(&format!("{name}.exr")), "{e}");
    };
    foreign("seed", "pt", &["--seed", "11"], "seed");
    foreign("spp", "pt", &["--spp", "256"], "samples per pixel");
    foreign("bdpt", "bdpt", &[], "integrator");
    foreign("mlt", "mlt", &[], "integrator");
    let other = d.join("other.ron");
    std::fs::write(&other, std::fs::read_to_string(&scene).unwrap().replace("(12, 12, 12)", "(11, 12, 12)")).unwrap();
    let f = d.join("scene.exr");
    ok(&["render", s(&other), "--spp", SPP, "--quiet", "--shard", "1/3", "-o", s(&f)]);
    let e = refused(&["merge", s(&p[0]), s(&f), s(&p[2]), "-o", o]);
    assert!(e.contains("scene file contents differs") && e.contains("scene.exr"), "{e}");

    // Truncated sums.
    let sums = p[2].with_extension("sums");
    let full = bytes(&sums);
    std::fs::write(&sums, &full[..full.len() - 7]).unwrap();
    let e = refused(&["merge", s(&parts), "-o", o]);
    assert!(e.contains("part-2.sums") && e.contains("truncated"), "{e}");
    std::fs::write(&sums, &full).unwrap();

    // A folder without parts, a file that is no part, a path that does not exist.
    let empty = d.join("empty");
    std::fs::create_dir_all(&empty).unwrap();
    std::fs::write(empty.join("notes.exr"), b"not an image").unwrap();
    let e = refused(&["merge", s(&empty), "-o", o]);
    assert!(e.contains("no shard parts") && e.contains("notes.exr: no shard record"), "{e}");
    let e = refused(&["merge", s(&d.join("nowhere")), "-o", o]);
    assert!(e.contains("nowhere does not exist"), "{e}");
    assert!(!out.exists());
}

#[test]
fn shards_that_cannot_split_the_passes_are_refused() {
    let d = scratch("shards-split");
    let scene = d.join("box.ron");
    let out = d.join("p.exr");
    let base = ["render", s(&scene), "--quiet", "-o", s(&out)];
    let e = refused(&[&base[..], &["--spp", SPP, "--shard", "0/4"]].concat());
    assert!(e.contains("make 3 passes, fewer than 4 shards"), "{e}");
    let e = refused(&[&base[..], &["--time", "1", "--shard", "0/2"]].concat());
    assert!(e.contains("--shard splits the passes of a sample count") && e.contains("--resume"), "{e}");
    let e = refused(&[&base[..], &["--integrator", "mlt", "--time", "1", "--shard", "0/2"]].concat());
    assert!(e.contains("--shard splits the chains of a mutation budget") && e.contains("--resume"), "{e}");
    let e = refused(&[&base[..], &["--spp", SPP, "--shard", "3/3"]].concat());
    assert!(e.contains("need 0 <= I < N"), "{e}");
}

/// A Metropolis part whose sums carry bytes past their end, or whose record claims a huge shard
/// count, is refused with the file named (neither may reach an assertion or a huge allocation).
#[test]
fn corrupt_metropolis_parts_are_refused() {
    let d = scratch("shards-mlt-corrupt");
    let scene = d.join("box.ron");
    let parts = d.join("parts");
    let p = shards(&scene, "mlt", &parts);
    let out = d.join("image.exr");
    let o = s(&out);
    let sums = p[1].with_extension("sums");
    let full = bytes(&sums);
    std::fs::write(&sums, [&full[..], &[0u8; 5]].concat()).unwrap();
    let e = refused(&["merge", s(&parts), "-o", o]);
    assert!(e.contains("part-1.sums") && e.contains("bytes after the shard sums"), "{e}");
    std::fs::write(&sums, &full).unwrap();
    for part in &p {
        let rec = part.with_extension("mlt.ron");
        let text = std::fs::read_to_string(&rec).unwrap();
        let i = text.find("shard: (").expect("the record names its shard");
        let (head, tail) = text.split_at(i);
        let close = tail.find(')').unwrap();
        let index = tail["shard: (".len()..close].split(',').next().unwrap().trim();
        let edited = format!("{head}shard: ({index}, 1000000000000){}", &tail[close + 1..]);
        std::fs::write(&rec, edited).unwrap();
    }
    let e = refused(&["merge", s(&parts), "-o", o]);
    assert!(e.contains("shard 3 of 1000000000000 is missing"), "{e}");
}

#[test]
fn shards_rendered_with_another_texture_are_refused_naming_it() {
    for integrator in ["pt", "mlt"] {
        let d = textured_scratch(&format!("shards-inputs-{integrator}"), 0.5);
        let scene = d.join("box.ron");
        let p: Vec<PathBuf> = (0..2).map(|i| d.join(format!("part-{i}.exr"))).collect();
        let spp: &[&str] = if integrator == "pt" { &["--spp", "128"] } else { &[] };
        render(&scene, integrator, &p[0], &[&["--shard", "0/2"], spp].concat());
        write_image(&d.join("textures/wood.exr"), 0.25);
        render(&scene, integrator, &p[1], &[&["--shard", "1/2"], spp].concat());
        let e = refused(&["merge", s(&p[0]), s(&p[1]), "-o", s(&d.join("m.exr"))]);
        assert!(e.contains("different renders (contents of textures/wood.exr differs)"), "{integrator}: {e}");
        let _ = std::fs::remove_dir_all(&d);
    }
}
