//! Run-folder plots: a scenario run writes PNGs of the figure's size beside
//! timeseries.csv and summary.json, and they show data (not only background).

use hydromuscle_testbed::run::plots::RUN_PLOTS;
use hydromuscle_testbed::scenario::Scenario;
use hydromuscle_testbed::view::plot::{Figure, Panel, Series};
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
        // the measured angle and the bundle's total are drawn in the palette's near-black,
        // the motor units in colour
        let dark = px
            .chunks(4)
            .filter(|p| (p[0], p[1], p[2]) == hydromuscle_testbed::view::palette::MEASURED)
            .count();
        assert!(dark > 60, "{name}: no data pixels ({dark})");
    }
    let (_, _, px) = decode(&run.join(RUN_PLOTS[1]));
    assert!(coloured_share(&px) > 0.001, "tensions: no motor unit drawn");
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

/// Pixels of exactly colour `c`.
fn count(px: &[u8], c: (u8, u8, u8)) -> usize {
    px.chunks(4).filter(|p| (p[0], p[1], p[2]) == c).count()
}

/// Symptom: a 3-unit rig's plots listed MU4-MU6, a non-existent MU6 was
/// drawn at 0 V over the real traces, and MU1 was red in one plot and blue in the next.
/// Cause: every `unit<k>` column was plotted, and colours went by position. Fix: only the
/// bundle's motor units are drawn, each in its palette colour everywhere.
#[test]
fn only_existing_motor_units_are_drawn_each_in_its_own_colour() {
    use hydromuscle_testbed::view::palette::{BUNDLE, motor_unit};
    let out = tempfile::tempdir().unwrap();
    // a time series as an FMU that declares six units' channels would have written it,
    // for a bundle of 3 units x 2 fibers
    let mut header = String::from("time_s,angle_deg,rate_deg_s,bundle_tension_N");
    for k in 1..=6 {
        header.push_str(&format!(
            ",fiber{k}_tension_N,fiber{k}_own_length_m,fiber{k}_chord_m,fiber{k}_slack"
        ));
    }
    for k in 1..=6 {
        header.push_str(&format!(",unit{k}_pressure_Pa,unit{k}_valve_command_V"));
    }
    let mut text = format!("{header}\n");
    for i in 0..400 {
        let t = i as f64 * 0.01;
        let mut row = format!("{t},{},0,{}", -25.0 + t, 500.0 + 50.0 * t.sin());
        for k in 1..=6 {
            row.push_str(&format!(",{},0.17,0.17,0", 80.0 * k as f64));
        }
        for k in 1..=6 {
            let on = k <= 3;
            row.push_str(&format!(
                ",{},{}",
                if on {
                    1e5 * k as f64 * (1.0 + 0.1 * t)
                } else {
                    0.0
                },
                if on { (t + k as f64).sin() } else { 0.0 }
            ));
        }
        text.push_str(&row);
        text.push('\n');
    }
    std::fs::write(out.path().join("timeseries.csv"), text).unwrap();
    let written = hydromuscle_testbed::run::plots::write_run_plots(out.path(), "t", 2).unwrap();
    let (_, _, tensions) = decode(&out.path().join("tensions.png"));
    let (_, _, pressures) = decode(&out.path().join("pressures.png"));
    let (_, _, valves) = decode(&out.path().join("valves.png"));
    assert!(written.len() >= 4);
    for (name, px) in [
        ("tensions", &tensions),
        ("pressures", &pressures),
        ("valves", &valves),
    ] {
        for k in 1..=3 {
            assert!(
                count(px, motor_unit(k)) > 50,
                "{name}: MU{k} not in its colour"
            );
        }
        for k in 4..=6 {
            assert_eq!(count(px, motor_unit(k)), 0, "{name}: MU{k} drawn");
        }
    }
    assert!(count(&tensions, BUNDLE) > 50, "the bundle's total");
}

/// Symptom: legends covered the data. Fix: the legend sits in a column
/// right of the plotting area: a series filling the whole panel leaves the legend's
/// column free of its colour except the legend glyph.
#[test]
fn the_legend_does_not_cover_the_data() {
    let out = tempfile::tempdir().unwrap();
    let p = out.path().join("f.png");
    // a dense zigzag covering the whole plotting area, labelled
    let zig: Vec<(f64, f64)> = (0..2000)
        .map(|k| (k as f64 * 0.005, if k % 2 == 0 { 0.0 } else { 1.0 }))
        .collect();
    Figure::new("legend", "x")
        .panel(Panel::new("y").series(Series::line("a long legend label", zig).rgb((200, 0, 0))))
        .save_png(&p)
        .unwrap();
    let (w, h, px) = decode(&p);
    // the red of the data: in the plotting area, and in the legend column only the glyph
    let red_in = |x0: u32, x1: u32| {
        (Figure::TITLE_HEIGHT..h)
            .flat_map(|y| (x0..x1).map(move |x| (x, y)))
            .filter(|&(x, y)| {
                let i = ((y * w + x) * 4) as usize;
                (px[i], px[i + 1], px[i + 2]) == (200, 0, 0)
            })
            .count()
    };
    let legend_column = w - 200;
    assert!(red_in(100, legend_column - 40) > 10_000, "the data");
    assert!(
        red_in(legend_column, w) < 200,
        "data under the legend: {}",
        red_in(legend_column, w)
    );
}
