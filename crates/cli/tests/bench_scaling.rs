//! `caustic bench scaling` on a tiny setting (1k and 10k triangles, an 8 x 8 image at one sample):
//! a row per size with its memory figures, the log2 fit, and the SVG plot with both lines.

use std::process::Command;

#[test]
fn bench_scaling_reports_each_size_and_writes_the_plot() {
    let dir = std::env::temp_dir().join(format!("caustic-bench-scaling-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let plot = dir.join("scaling.svg");
    let o = Command::new(env!("CARGO_BIN_EXE_caustic"))
        .args(["bench", "scaling", "--max-triangles", "10000", "--width", "8", "--height", "8"])
        .args(["--spp", "1", "--repeats", "1", "--plot"])
        .arg(&plot)
        .output()
        .unwrap();
    let out = String::from_utf8_lossy(&o.stdout);
    assert!(o.status.success(), "{out}\n{}", String::from_utf8_lossy(&o.stderr));
    // The sphere's 960 and 9,800 triangles plus the box's 12 walls and light.
    // Twelve numbers and the tree's hexadecimal fingerprint.
    let row = |l: &&str| {
        let f: Vec<&str> = l.split_whitespace().collect();
        f.len() == 13
            && f[..12].iter().all(|x| x.parse::<f64>().is_ok())
            && u64::from_str_radix(f[12], 16).is_ok()
    };
    let rows: Vec<&str> = out.lines().filter(row).collect();
    assert_eq!(rows.len(), 2, "{out}");
    assert!(rows[0].trim_start().starts_with("972 ") && rows[1].trim_start().starts_with("10212 "), "{out}");
    for row in &rows {
        let fields: Vec<f64> = row.split_whitespace().take(12).map(|f| f.parse().unwrap()).collect();
        assert!(fields[4] > 0.0 && fields[4].is_finite(), "ns/ray in {row}");
        // Rays per sample: a camera ray at least, and the same scene at both sizes.
        assert!(fields[5] >= 1.0, "rays per sample in {row}");
        // The primitive records (52 bytes each: no shading data in this scene) and the 64-byte leaf
        // copies are counted.
        assert!(fields[8] == 52.0 && fields[9] == 64.0, "parts in {row}");
    }
    assert!(out.contains("fit: ns/ray = "), "{out}");
    let svg = std::fs::read_to_string(&plot).unwrap();
    assert!(svg.starts_with("<svg") && svg.contains("triangles"), "{}", &svg[..svg.len().min(80)]);
    // The measured line, the fit's dashes and the legend's label of the fit.
    assert!(svg.matches("<polyline").count() >= 4 && svg.contains("log2(n)"), "no fit line in the plot");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn bench_scaling_refuses_a_limit_below_the_smallest_size() {
    let o = Command::new(env!("CARGO_BIN_EXE_caustic"))
        .args(["bench", "scaling", "--max-triangles", "10", "--plot", "/nonexistent/never.svg"])
        .output()
        .unwrap();
    assert!(!o.status.success());
    assert!(String::from_utf8_lossy(&o.stderr).contains("--max-triangles 10"));
}
