//! Run-folder plots (issue 4): a scenario run writes PNGs of the figure's size beside
//! timeseries.csv and summary.json, and they show data (not only background).

use hydromuscle_testbed::plot::{Figure, Panel, Series};
use hydromuscle_testbed::run_plots::RUN_PLOTS;
use hydromuscle_testbed::scenario::Scenario;
use std::path::Path;

/// (width, height, RGBA pixels) of a PNG.
fn decode(path: &Path) -> (u32, u32, Vec<u8>) {
    let file = std::fs::File::open(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let mut dec = png::Decoder::new(std::io::BufReader::new(file));
    dec.set_transformations(png::Transformations::normalize_to_color8());
    let mut reader = dec.read_info().unwrap();
    let mut buf = vec![0; reader.output_buffer_size().unwrap()];
    let info = reader.next_frame(&mut buf).unwrap();
    buf.truncate(info.buffer_size());
    let rgba = match info.color_type {
        png::ColorType::Rgb => buf
            .chunks(3)
            .flat_map(|c| [c[0], c[1], c[2], 255])
            .collect(),
        png::ColorType::Rgba => buf,
        other => panic!("unexpected colour type {other:?}"),
    };
    (info.width, info.height, rgba)
}

/// Share of pixels that are neither white background nor grey (grid, axes, text).
fn coloured_share(rgba: &[u8]) -> f64 {
    let n = rgba.len() / 4;
    let coloured = rgba
        .chunks(4)
        .filter(|p| {
            let (mx, mn) = (p[0].max(p[1]).max(p[2]), p[0].min(p[1]).min(p[2]));
            mx - mn > 40
        })
        .count();
    coloured as f64 / n as f64
}

#[test]
fn a_constant_tension_run_writes_tracking_and_tension_plots() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../scenarios");
    let mut s = Scenario::from_file(&dir.join("buckling_demo_constant.toml")).unwrap();
    s.duration = 0.3;
    let out = tempfile::tempdir().unwrap();
    s.run(out.path()).unwrap();
    let run = out.path().join(&s.name);
    // the constant driver reports no pressures, valves or powers: two plots
    for name in &RUN_PLOTS[..2] {
        let p = run.join(name);
        let meta = std::fs::metadata(&p).unwrap_or_else(|e| panic!("{}: {e}", p.display()));
        assert!(meta.len() > 1000, "{} is {} bytes", p.display(), meta.len());
        let (w, h, px) = decode(&p);
        // one panel each: no recruitment level without the FMU
        assert_eq!(
            (w, h),
            (Figure::WIDTH, Figure::TITLE_HEIGHT + Figure::PANEL_HEIGHT),
            "{name}"
        );
        assert!(coloured_share(&px) > 0.001, "{name}: no coloured pixels");
    }
    for name in &RUN_PLOTS[2..] {
        assert!(
            !run.join(name).exists(),
            "{name} written without its channels"
        );
    }
}

#[test]
fn no_plots_skips_the_pngs() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../scenarios");
    let mut s = Scenario::from_file(&dir.join("buckling_demo_constant.toml")).unwrap();
    s.duration = 0.05;
    s.no_plots = true;
    let out = tempfile::tempdir().unwrap();
    s.run(out.path()).unwrap();
    let run = out.path().join(&s.name);
    assert!(run.join("summary.json").exists());
    assert!(RUN_PLOTS.iter().all(|n| !run.join(n).exists()));
}

#[test]
fn stacked_panels_draw_each_series_in_its_colour() {
    let t: Vec<f64> = (0..200).map(|k| k as f64 * 0.01).collect();
    let fig = Figure::new("two panels", "time (s)")
        .panel(
            Panel::new("angle (deg)")
                .series(Series::line("a", t.iter().map(|&t| (t, t.sin()))))
                .series(Series::dashed("b", t.iter().map(|&t| (t, t.cos())))),
        )
        .panel(Panel::new("level").series(Series::step("RL", [(0.0, 1.0), (1.0, 2.0), (2.0, 1.0)])))
        .panel(Panel::new("scatter (W)").series(Series::points(
            "p",
            (0..20).map(|k| (0.1 * k as f64, (k % 5) as f64)),
        )));
    let out = tempfile::tempdir().unwrap();
    let p = out.path().join("f.png");
    fig.save_png(&p).unwrap();
    let (w, h, px) = decode(&p);
    assert_eq!((w, h), fig.size());
    assert_eq!(h, Figure::TITLE_HEIGHT + 3 * Figure::PANEL_HEIGHT);
    // the first series' blue (palette 0) and the second's red (palette 1) both appear
    let has = |c: [u8; 3]| {
        px.chunks(4).any(|p| {
            (p[0] as i32 - c[0] as i32).abs() < 8
                && (p[1] as i32 - c[1] as i32).abs() < 8
                && (p[2] as i32 - c[2] as i32).abs() < 8
        })
    };
    assert!(has([31, 119, 180]) && has([214, 39, 40]));
    // each panel's band holds coloured pixels
    let row = (w * 4) as usize;
    for k in 0..3 {
        let y0 = (Figure::TITLE_HEIGHT + k * Figure::PANEL_HEIGHT) as usize;
        let band = &px[y0 * row..(y0 + Figure::PANEL_HEIGHT as usize) * row];
        assert!(coloured_share(band) > 0.001, "panel {k} is empty");
    }
}
