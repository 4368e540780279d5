//! The log-log plot of relative MSE against render time of `caustic trade`, as SVG (plotters'
//! SVG backend; text is written as SVG text, so no font library is needed).

use super::summary::curve;
use super::trade::Row;
use super::variant::Variant;
use plotters::prelude::*;
use std::path::Path;

/// Writes the mean relative MSE over seeds against mean render time, one line per integrator, with
/// every single render as a faint dot.
pub fn error_vs_time(path: &Path, scene: &str, rows: &[Row], integrators: &[Variant]) -> anyhow::Result<()> {
    let pos: Vec<&Row> = rows.iter().filter(|r| r.rel_mse > 0.0 && r.seconds > 0.0).collect();
    anyhow::ensure!(!pos.is_empty(), "nothing to plot for {scene}");
    let (mut t0, mut t1, mut e0, mut e1) = (f64::MAX, 0.0f64, f64::MAX, 0.0f64);
    for r in &pos {
        t0 = t0.min(r.seconds);
        t1 = t1.max(r.seconds);
        e0 = e0.min(r.rel_mse);
        e1 = e1.max(r.rel_mse);
    }
    let root = SVGBackend::new(path, (640, 480)).into_drawing_area();
    let err = |e: DrawingAreaErrorKind<std::io::Error>| anyhow::anyhow!("plotting {}: {e}", path.display());
    root.fill(&WHITE).map_err(err)?;
    let mut chart = ChartBuilder::on(&root)
        .caption(format!("{scene}: relative MSE vs time"), ("sans-serif", 20))
        .margin(12)
        .x_label_area_size(40)
        .y_label_area_size(70)
        .build_cartesian_2d((t0 / 1.3..t1 * 1.3).log_scale(), (e0 / 1.5..e1 * 1.5).log_scale())
        .map_err(err)?;
    chart
        .configure_mesh()
        .x_desc("seconds (2 threads)")
        .y_desc("relative MSE")
        .y_label_formatter(&|v| format!("{v:.0e}"))
        .draw()
        .map_err(err)?;
    for &integ in integrators {
        let (r, g, b) = integ.plot_color();
        let c = RGBColor(r, g, b);
        let pts: Vec<(f64, f64)> = curve(rows, integ).iter().filter(|p| p.1 > 0.0).map(|p| (p.0, p.1)).collect();
        chart
            .draw_series(LineSeries::new(pts.clone(), c.stroke_width(2)))
            .map_err(err)?
            .label(integ.name())
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], c.stroke_width(2)));
        chart.draw_series(pts.iter().map(|p| Circle::new(*p, 4, c.filled()))).map_err(err)?;
        let singles = pos
            .iter()
            .filter(|r| r.integrator == integ)
            .map(|r| Circle::new((r.seconds, r.rel_mse), 2, c.mix(0.35).filled()));
        chart.draw_series(singles).map_err(err)?;
    }
    chart.configure_series_labels().border_style(BLACK).background_style(WHITE.mix(0.8)).draw().map_err(err)?;
    root.present().map_err(err)?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::integrator::Integrator;

    #[test]
    fn writes_an_svg_with_one_line_per_integrator() {
        let rows: Vec<Row> = [Variant::PT, Integrator::Mlt.into()]
            .iter()
            .flat_map(|&i| {
                [1.0, 2.0, 4.0].map(|b| Row {
                    scene: "s".into(),
                    integrator: i,
                    budget: b,
                    seed: 0,
                    seconds: b,
                    work_per_pixel: b,
                    rel_mse: 0.1 / b,
                    mean_lum: 1.0,
                    ref_mean_lum: 1.0,
                })
            })
            .collect();
        let path = std::env::temp_dir().join(format!("caustic-trade-plot-{}.svg", std::process::id()));
        error_vs_time(&path, "s", &rows, &[Variant::PT, Integrator::Mlt.into()]).unwrap();
        let svg = std::fs::read_to_string(&path).unwrap();
        let _ = std::fs::remove_file(&path);
        assert!(svg.starts_with("<svg"), "{}", &svg[..svg.len().min(80)]);
        assert!(svg.matches("<polyline").count() >= 2, "no lines in the plot");
        assert!(svg.contains("relative MSE"));
        assert!(error_vs_time(&path, "s", &[], &[Variant::PT]).is_err());
    }
}
