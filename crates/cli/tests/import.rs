//! `caustic import`: the corpus of small Mitsuba files (one per feature) against the RON expected of
//! each, the refusals (file and line, never a panic, also under seeded mutation of the corpus), the
//! real scenes (their documented warnings; pt, bdpt and mlt at tiny counts), and the imported Bitterli
//! Cornell box against the same box written by hand, within noise.
//!
//! `CAUSTIC_BLESS=1 cargo test --release -p caustic --test cli-tests import::` rewrites the expected
//! RON files (then read the diff: it is the review).

use crate::common;

use caustic::import::import;
use common::{bytes, ok, refused, s};
use pathspace::integrators::{PassBudget, PassPlan};
use pathspace::scene::load_scene_str;
use pathspace::stats::{chi2_sf, Running};
use std::path::{Path, PathBuf};

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../tests/import")
}

fn files(dir: &Path, ext: &str) -> Vec<PathBuf> {
    let mut v: Vec<PathBuf> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == ext))
        .collect();
    v.sort();
    v
}

/// Imports `xml` as `ron` and compares the text with the file `ron` (or writes it when blessing).
fn check_expected(xml: &Path, ron: &Path) -> String {
    let got = import(xml, ron, &[]).unwrap_or_else(|e| panic!("{}: {e:#}", xml.display())).text;
    if std::env::var_os("CAUSTIC_BLESS").is_some() {
        std::fs::write(ron, &got).unwrap();
    }
    let want = std::fs::read_to_string(ron).unwrap_or_else(|e| panic!("{}: {e}", ron.display()));
    if got != want {
        let line = got
            .lines()
            .zip(want.lines())
            .position(|(a, b)| a != b)
            .unwrap_or(got.lines().count().min(want.lines().count()));
        panic!(
            "{} imports differently from {} at line {}:\n got: {}\nwant: {}",
            xml.display(),
            ron.display(),
            line + 1,
            got.lines().nth(line).unwrap_or("<end>"),
            want.lines().nth(line).unwrap_or("<end>")
        );
    }
    got
}

#[test]
fn the_corpus_imports_to_the_expected_ron() {
    let corpus = root().join("corpus");
    let xmls = files(&corpus, "xml");
    assert!(xmls.len() >= 25, "the corpus has {} files", xmls.len());
    for xml in &xmls {
        check_expected(xml, &xml.with_extension("ron"));
    }
    // Every feature kind has its file.
    for kind in ["sensor-", "shape-", "bsdf-", "emitter-", "transform-", "variables", "references", "include", "depth-"]
    {
        assert!(xmls.iter().any(|x| x.file_name().unwrap().to_string_lossy().starts_with(kind)), "no {kind} file");
    }
}

#[test]
fn variables_from_the_command_line_override_defaults() {
    let xml = root().join("corpus/variables.xml");
    let text = import(&xml, &root().join("corpus/variables.ron"), &["spp=3".into(), "y=2".into()]).unwrap().text;
    assert!(text.contains("spp: 3") && text.contains("center: (0, 2, 0)"), "{text}");
}

#[test]
fn refusals_name_the_file_and_line() {
    let errors = root().join("errors");
    let cases = [
        ("malformed", 6, "malformed XML"),
        ("unknown-bsdf", 5, "unknown bsdf plugin `velvetish`"),
        ("unknown-shape", 5, "unknown shape plugin `teapot`"),
        ("unknown-emitter", 4, "unknown emitter plugin `laser`"),
        ("missing-mesh", 4, "missing.obj does not exist"),
        ("circular-ref", 5, "circular reference: a -> b -> a"),
        ("circular-instance", 5, "circular reference: g -> g"),
        ("circular-include", 4, "circular include"),
        ("undefined-variable", 4, "$size is not defined"),
        ("bad-number", 4, "`one` is not a finite number"),
        ("missing-ref", 4, "no element has this id"),
        ("no-sensor", 1, "no <sensor>"),
        ("not-a-scene", 1, "expected <scene>"),
        ("negative-radius", 4, "radius"),
    ];
    assert_eq!(cases.len(), files(&errors, "xml").len(), "every file in errors/ has its case");
    for (name, line, fragment) in cases {
        let xml = errors.join(format!("{name}.xml"));
        let e = format!("{:#}", import(&xml, &errors.join("out.ron"), &[]).expect_err(name));
        let at = format!("{}:{line}: ", xml.display());
        assert!(e.starts_with(&at) && e.contains(fragment), "{name}: expected `{at}...{fragment}...`, got `{e}`");
    }
    let out = std::env::temp_dir().join(format!("caustic-import-refused-{}.ron", std::process::id()));
    let e = refused(&["import", s(&errors.join("malformed.xml")), "-o", s(&out)]);
    assert!(e.contains("malformed.xml:6: malformed XML"), "{e}");
    assert!(!out.exists(), "a refused import writes nothing");
}

/// SplitMix64: the fuzz test's own seeded generator (no rendering happens here).
struct Mix(u64);

impl Mix {
    fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    }
    fn below(&mut self, n: usize) -> usize {
        (self.next() % n.max(1) as u64) as usize
    }
}

const TOKENS: &[&str] = &[
    "<",
    ">",
    "\"",
    "/",
    "$",
    "$x",
    "=",
    "-1",
    "1e999",
    "nan",
    "0",
    "-0",
    "&amp;",
    "&bogus;",
    "<ref id=\"white\"/>",
    "<shape type=\"sphere\"/>",
    "<shape type=\"instance\"><ref id=\"pair\"/></shape>",
    "<include filename=\"fuzz.xml\"/>",
    "<bsdf type=\"twosided\" id=\"white\"><ref id=\"white\"/></bsdf>",
    "<transform name=\"to_world\"><scale value=\"0\"/></transform>",
    "<float name=\"fov\" value=\"180\"/>",
    "<emitter type=\"area\"/>",
    "<default name=\"x\" value=\"$x\"/>",
];

fn mutate(text: &str, rng: &mut Mix) -> String {
    let mut b = text.as_bytes().to_vec();
    for _ in 0..1 + rng.below(3) {
        let at = rng.below(b.len());
        match rng.below(5) {
            0 => {
                let n = (1 + rng.below(20)).min(b.len() - at);
                b.drain(at..at + n);
            }
            1 => {
                let t = TOKENS[rng.below(TOKENS.len())].as_bytes();
                b.splice(at..at, t.iter().copied());
            }
            2 => {
                let n = (1 + rng.below(60)).min(b.len() - at);
                let piece = b[at..at + n].to_vec();
                let to = rng.below(b.len());
                b.splice(to..to, piece);
            }
            3 => b[at] = b"0123456789-.e,x<>\"/ $"[rng.below(21)],
            _ => b.truncate(at.max(1)),
        }
        if b.is_empty() {
            b.push(b'<');
        }
    }
    String::from_utf8_lossy(&b).into_owned()
}

#[test]
fn mutated_xml_is_refused_cleanly_or_imported_never_a_panic() {
    let dir = std::env::temp_dir().join(format!("caustic-import-fuzz-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(dir.join("meshes")).unwrap();
    std::fs::create_dir_all(dir.join("parts")).unwrap();
    for m in files(&root().join("corpus/meshes"), "obj").into_iter().chain(files(&root().join("corpus/meshes"), "ply"))
    {
        std::fs::copy(&m, dir.join("meshes").join(m.file_name().unwrap())).unwrap();
    }
    std::fs::copy(root().join("corpus/parts/walls.xml"), dir.join("parts/walls.xml")).unwrap();
    let mut sources = files(&root().join("corpus"), "xml");
    sources.extend(files(&root().join("errors"), "xml"));
    let (xml, ron) = (dir.join("fuzz.xml"), dir.join("fuzz.ron"));
    let mut rng = Mix(20261215);
    let (mut imported, mut refused) = (0, 0);
    for round in 0..12 {
        for src in &sources {
            let text = mutate(&std::fs::read_to_string(src).unwrap(), &mut rng);
            std::fs::write(&xml, &text).unwrap();
            let r = std::panic::catch_unwind(|| import(&xml, &ron, &[]));
            match r {
                Err(_) => panic!("round {round}: import panicked on a mutation of {}:\n{text}", src.display()),
                Ok(Ok(_)) => imported += 1,
                Ok(Err(e)) => {
                    let e = format!("{e:#}");
                    assert!(e.contains("fuzz.xml"), "the error names no file: {e}\n{text}");
                    refused += 1;
                }
            }
        }
    }
    eprintln!("fuzz: {imported} mutations imported, {refused} refused");
    assert!(imported > 0 && refused > 0);
    std::fs::remove_dir_all(&dir).unwrap();
}

/// The three real scenes: (XML, the RON written beside it).
fn real() -> [(PathBuf, PathBuf); 3] {
    let r = root().join("real");
    [
        (r.join("bitterli-cornell-box/scene.xml"), r.join("bitterli-cornell-box/scene.ron")),
        (r.join("bitterli-veach-mis/scene.xml"), r.join("bitterli-veach-mis/scene.ron")),
        (r.join("peer-box/mitsuba/cornell.xml"), r.join("peer-box/cornell.ron")),
    ]
}

/// The scene at `res` x `res` and at most `depth` bounces, for tiny renders.
fn small(text: &str, res: u32, depth: u32) -> String {
    let cut = |t: &str, key: &str, with: String| {
        let i = t.find(key).unwrap() + key.len();
        let j = i + t[i..].find([',', ')']).unwrap();
        let j = if key == "resolution: " { i + t[i..].find(')').unwrap() + 1 } else { j };
        format!("{}{with}{}", &t[..i], &t[j..])
    };
    let t = cut(text, "resolution: ", format!("({res}, {res})"));
    cut(&t, "max_depth: ", depth.to_string())
}

#[test]
fn real_scenes_import_with_their_documented_warnings_and_render_with_every_integrator() {
    let dir = common::scratch("import-real");
    for (k, (xml, ron)) in real().iter().enumerate() {
        check_expected(xml, ron);
        // The same import written to the scratch folder (mesh paths from there), made tiny.
        let tiny = dir.join(format!("scene{k}.ron"));
        let imported = import(xml, &tiny, &[]).unwrap();
        std::fs::write(&tiny, small(&imported.text, 12, 4)).unwrap();
        for (integrator, count) in [("pt", "--spp"), ("bdpt", "--spp"), ("mlt", "--mutations-per-pixel")] {
            let out = dir.join(format!("scene{k}-{integrator}.exr"));
            let mut args = vec!["render", s(&tiny), "--integrator", integrator, count, "2", "--quiet", "-o", s(&out)];
            if imported.outside_paths {
                args.push("--allow-outside-paths");
            }
            ok(&args);
            let (_, _, px) = pathspace::film::read_exr(&out).unwrap();
            assert!(px.iter().any(|p| p.x + p.y + p.z > 0.0), "{} with {integrator} is black", xml.display());
        }
    }
}

#[test]
fn import_render_writes_the_ron_and_the_image() {
    let dir = common::scratch("import-render");
    let ron = dir.join("peer.ron");
    let xml = root().join("real/peer-box/mitsuba/cornell.xml");
    let e = ok(&["import", s(&xml), "-o", s(&ron), "--render", "--", "--spp", "1", "--quiet"]);
    assert!(e.contains("warning(s)") && e.contains("cornell.xml:"), "{e}");
    assert!(e.contains("--allow-outside-paths"), "the meshes lie outside the scratch folder: {e}");
    assert!(ron.is_file() && dir.join("peer.exr").is_file() && dir.join("peer.png").is_file());
    // The same as the pair of commands it stands for.
    let other = dir.join("other.exr");
    ok(&["render", s(&ron), "--spp", "1", "--quiet", "--allow-outside-paths", "-o", s(&other)]);
    assert!(bytes(&other) == bytes(&dir.join("peer.exr")), "import --render and render give different images");
}

/// Per-block mean luminance of `seeds` pt renders of `text` at `res`² with `spp` samples each.
fn block_means(text: &str, base: &Path, res: u32, spp: u32, seeds: std::ops::Range<u64>, block: u32) -> Vec<Running> {
    let scene = load_scene_str(text, base, "scene").unwrap();
    let nb = (res / block) as usize;
    let mut stats = vec![Running::default(); nb * nb];
    for seed in seeds {
        let out = caustic::integrator::Integrator::Pt
            .render_pixels(&scene, PassPlan::new(PassBudget::Samples(spp), seed))
            .unwrap();
        let img = out.state.image();
        let mut sums = vec![0.0; nb * nb];
        for (i, p) in img.iter().enumerate() {
            let (x, y) = (i as u32 % res / block, i as u32 / res / block);
            sums[(y as usize) * nb + x as usize] += pathspace::color::luminance(*p) as f64;
        }
        for (st, v) in stats.iter_mut().zip(sums) {
            st.push(v / (block * block) as f64);
        }
    }
    stats
}

#[test]
fn the_imported_cornell_box_renders_within_noise_of_the_handwritten_one() {
    // Bitterli's box is not McGuire's (scenes/cornell-diffuse.ron: other walls, camera and light), so
    // the reference is the same box written by hand with clean rotations where the XML has matrices.
    let dir = root().join("real/bitterli-cornell-box");
    let imported = import(&dir.join("scene.xml"), &dir.join("scene.ron"), &[]).unwrap().text;
    let hand = std::fs::read_to_string(dir.join("handwritten.ron")).unwrap();
    let (res, spp, seeds, block) = (24, 8, 24, 3);
    // Different seeds on each side, so that the two estimates are independent.
    let a = block_means(&small(&imported, res, 6), &dir, res, spp, 0..seeds, block);
    let b = block_means(&small(&hand, res, 6), &dir, res, spp, seeds..2 * seeds, block);
    // One z per block from the seed-to-seed spread of each side; their squares sum to a chi-square
    // with one degree of freedom per block (blocks are disjoint, hence independent).
    let mut chi2 = 0.0;
    let mut n = 0;
    for (x, y) in a.iter().zip(&b) {
        let var = x.variance() / seeds as f64 + y.variance() / seeds as f64;
        if var > 0.0 {
            chi2 += (x.mean() - y.mean()).powi(2) / var;
            n += 1;
        } else {
            assert_eq!(x.mean(), y.mean(), "a noiseless block differs");
        }
    }
    let p = chi2_sf(chi2, n as f64);
    eprintln!("imported vs hand-written Cornell box: chi2 {chi2:.1} over {n} blocks, p = {p:.3}");
    assert!(n >= 40, "only {n} blocks carry light");
    assert!(
        p > 1e-4,
        "the imported box differs from the hand-written one: chi2 {chi2:.1} over {n} blocks, p = {p:.2e}"
    );
}
