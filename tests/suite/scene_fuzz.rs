//! Property-based fuzzing of the RON scene parser, validator and builder: files from the corpus
//! (scenes/*.ron) with bytes flipped, cut short, random tokens inserted and numbers replaced by NaN,
//! infinities, huge, tiny and negative values. No input may panic, and whatever is accepted must stay
//! within the loader's limits (a resolution of 10^9 is an error, not an allocation). The case count
//! and the seed are fixed, so CI is reproducible.

use pathspace::scene::validate::MAX_PIXELS;
use pathspace::scene::{load_scene_str_with, parse_scene_str, LoadOptions};
use proptest::prelude::*;
use proptest::test_runner::{Config, RngAlgorithm, TestRng, TestRunner};
use std::path::PathBuf;
use std::sync::atomic::{AtomicUsize, Ordering};

const CASES: u32 = 500;

fn scenes_dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("scenes")
}

fn corpus() -> Vec<String> {
    let mut files: Vec<PathBuf> = std::fs::read_dir(scenes_dir())
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "ron"))
        .collect();
    files.sort();
    assert!(!files.is_empty(), "no scenes/*.ron to fuzz from");
    files.iter().map(|p| std::fs::read_to_string(p).unwrap()).collect()
}

const TOKENS: &[&str] = &[
    "(",
    ")",
    "[",
    "]",
    "{",
    "}",
    ",",
    ":",
    "\"",
    "'",
    "NaN",
    "inf",
    "-inf",
    "1e308",
    "-1e308",
    "1e39",
    "1e-320",
    "-0",
    "0",
    "-1",
    "4294967295",
    "4294967296",
    "18446744073709551616",
    "Some(",
    "None",
    "true",
    "r#\"",
    "//",
    "/*",
    "\\u{0}",
    "é",
    "\u{feff}",
    "Mesh(path: \"../../etc/passwd\", material: \"x\"),",
    "Mesh(path: \"/etc/passwd\"),",
    "resolution: (1000000000, 1000000000),",
    "resolution: (16384, 16384),",
    "Sphere(center: (0, 0, 0), radius: 1e30, material: \"glass\"),",
    "Scale(0)",
    "Matrix(((0,0,0,0),(0,0,0,0),(0,0,0,0),(0,0,0,1)))",
    "max_depth: 4294967295,",
    "spp: 0,",
    "Point(position: (0, 0, 0), intensity: (NaN, 1, 1)),",
];

const NUMBERS: &[&str] = &[
    "NaN",
    "inf",
    "-inf",
    "1e308",
    "-1e308",
    "3.5e38",
    "1e-320",
    "-1",
    "-0.0",
    "0",
    "1e9",
    "1000000000",
    "4294967295",
    "65536",
    "-4294967296",
    "2.5",
    "1e-30",
];

#[derive(Clone, Debug)]
enum Edit {
    FlipBit(usize, u8),
    Truncate(usize),
    Insert(usize, usize),
    Number(usize, usize),
    Delete(usize, usize),
}

fn edit() -> impl Strategy<Value = Edit> {
    // Numbers most often: those edits mostly still parse, so they reach the validator and builder.
    prop_oneof![
        2 => (any::<usize>(), 0u8..8).prop_map(|(p, b)| Edit::FlipBit(p, b)),
        1 => any::<usize>().prop_map(Edit::Truncate),
        2 => (any::<usize>(), 0..TOKENS.len()).prop_map(|(p, t)| Edit::Insert(p, t)),
        8 => (any::<usize>(), 0..NUMBERS.len()).prop_map(|(k, n)| Edit::Number(k, n)),
        1 => (any::<usize>(), 1usize..40).prop_map(|(p, n)| Edit::Delete(p, n)),
    ]
}

/// Byte ranges of the numbers in `s`.
fn numbers(s: &[u8]) -> Vec<(usize, usize)> {
    let mut out = Vec::new();
    let mut i = 0;
    while i < s.len() {
        let starts = s[i].is_ascii_digit() && (i == 0 || !(s[i - 1].is_ascii_alphanumeric() || s[i - 1] == b'_'));
        if starts {
            let j = (i..s.len())
                .find(|&j| !(s[j].is_ascii_digit() || matches!(s[j], b'.' | b'e' | b'E')))
                .unwrap_or(s.len());
            out.push((i, j));
            i = j;
        } else {
            i += 1;
        }
    }
    out
}

fn apply(text: &str, edits: &[Edit]) -> Vec<u8> {
    let mut b = text.as_bytes().to_vec();
    for e in edits {
        let n = b.len().max(1);
        match *e {
            Edit::FlipBit(p, bit) if !b.is_empty() => b[p % n] ^= 1 << bit,
            Edit::Truncate(p) => b.truncate(p % n),
            Edit::Insert(p, t) => {
                let at = p % (b.len() + 1);
                b.splice(at..at, TOKENS[t].bytes());
            }
            Edit::Number(k, v) => {
                let spans = numbers(&b);
                if !spans.is_empty() {
                    let (s, e) = spans[k % spans.len()];
                    b.splice(s..e, NUMBERS[v].bytes());
                }
            }
            Edit::Delete(p, len) if !b.is_empty() => {
                let s = p % n;
                b.drain(s..(s + len).min(b.len()));
            }
            _ => {}
        }
    }
    b
}

/// Parses, validates and (when valid) builds one input; panics are what the test looks for. Counts
/// the inputs accepted by the validator in `accepted`.
fn check(bytes: &[u8], accepted: &AtomicUsize) -> Result<(), TestCaseError> {
    let text = String::from_utf8_lossy(bytes);
    if let Ok(desc) = parse_scene_str(&text, "fuzz.ron") {
        accepted.fetch_add(1, Ordering::Relaxed);
        let (w, h) = desc.camera.resolution;
        prop_assert!(w >= 1 && h >= 1 && (w as u64) * (h as u64) <= MAX_PIXELS, "accepted a {w}x{h} image");
        let opts = LoadOptions { max_triangles: 1 << 20, max_mesh_bytes: 1 << 26, ..LoadOptions::default() };
        if let Ok(scene) = load_scene_str_with(&text, &scenes_dir(), "fuzz.ron", &opts) {
            prop_assert!(scene.geometry.bvh_stats().primitives <= (1 << 20) + 1024);
        }
    }
    Ok(())
}

#[test]
fn mutated_scene_files_never_panic_and_stay_within_limits() {
    let corpus = corpus();
    let config = Config { cases: CASES, failure_persistence: None, ..Config::default() };
    let mut runner = TestRunner::new_with_rng(config, TestRng::from_seed(RngAlgorithm::ChaCha, &[7; 32]));
    let strategy = (0..corpus.len(), prop::collection::vec(edit(), 1..4));
    let accepted = AtomicUsize::new(0);
    runner.run(&strategy, |(i, edits)| check(&apply(&corpus[i], &edits), &accepted)).unwrap();
    // Enough inputs get past the parser for the validator and builder to be exercised too.
    let accepted = accepted.into_inner();
    assert!(accepted >= CASES as usize / 10, "only {accepted} of {CASES} mutated files parsed");
}

#[test]
fn random_bytes_and_token_soup_never_panic() {
    let config = Config { cases: CASES, failure_persistence: None, ..Config::default() };
    let mut runner = TestRunner::new_with_rng(config, TestRng::from_seed(RngAlgorithm::ChaCha, &[11; 32]));
    let soup = prop::collection::vec(
        prop_oneof![any::<u8>().prop_map(|b| vec![b]), (0..TOKENS.len()).prop_map(|t| TOKENS[t].as_bytes().to_vec())],
        0..200,
    );
    runner.run(&soup, |parts| check(&parts.concat(), &AtomicUsize::new(0))).unwrap();
}

#[test]
fn a_billion_pixel_resolution_is_an_error_not_an_allocation() {
    for text in corpus() {
        let spans = numbers(text.as_bytes());
        let at = text.find("resolution").expect("corpus scenes give a resolution");
        let (s, e) = spans.iter().copied().find(|(s, _)| *s > at).unwrap();
        let mut big = text.clone();
        big.replace_range(s..e, "1000000000");
        let err = parse_scene_str(&big, "big.ron").unwrap_err().to_string();
        assert!(err.contains("camera.resolution") && err.contains("too large"), "{err}");
    }
}
