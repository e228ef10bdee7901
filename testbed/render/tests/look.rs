//! Renders the demo rig headless and checks the pictures as a person would: the load is
//! where the arm angle puts it, a fiber's colour follows its pressure, a slack fiber
//! bows out beyond its chord, the overlay carries text, MSAA and FXAA smooth the edges,
//! the fiber tubes have no seams and frames in flight come back in order (the long runs,
//! the MP4 and bad input: `long_runs.rs`). The PNGs are written under
//! `target/tmp/render-tests/` so they can be opened.

mod common;

use common::*;
use glam::Vec3;
use hydromuscle_render::demo::{self, DemoState, RIG, colours};
use hydromuscle_render::{Camera, FxaaStage, Image, Overlay, RenderSettings, Renderer};

#[test]
fn the_load_is_where_the_arm_angle_puts_it() {
    let mut r = renderer();
    let cam = Camera::side_view();
    for deg in [-35.0f32, -15.0, 5.0] {
        let th = deg.to_radians();
        let state = DemoState {
            arm_angle: th,
            reference_angle: th,
            ..DemoState::default()
        };
        let img = r.render(&demo::demo_scene(&state), &cam).unwrap();
        save(&img, &format!("load_at_{deg:+.0}deg.png"));
        let here = cam.project(RIG.load_centre(th), W, H).unwrap();
        let c = px(&img, here);
        assert!(
            is_load_red(c),
            "at {deg} deg the load centre pixel {here:?} is {c:?}, not the load's red"
        );
        // and the load is not where another angle would put it
        let there = cam
            .project(RIG.load_centre(th + 20f32.to_radians()), W, H)
            .unwrap();
        let c = px(&img, there);
        assert!(
            !is_load_red(c),
            "at {deg} deg the pixel for {} deg is red too: {c:?}",
            deg + 20.0
        );
    }
}

#[test]
fn a_fibers_colour_follows_its_units_pressure() {
    let mut r = renderer();
    let cam = front_of_bundle();
    // fiber 4 (unit 1) faces the camera; all units recruited so nothing bows in front
    let (a, b) = RIG.fiber_anchors(4, 0.0);
    let mid = ((Vec3::from(a) + Vec3::from(b)) * 0.5).to_array();
    let at = cam.project(mid, W, H).unwrap();
    let mut colour_at = |p_unit1: f32, name: &str| {
        let state = DemoState {
            arm_angle: 0.0,
            reference_angle: 0.0,
            unit_pressures: [5e5, p_unit1, 5e5],
            recruited_units: 3,
            ..DemoState::default()
        };
        let img = r.render(&demo::demo_scene(&state), &cam).unwrap();
        save(&img, name);
        px(&img, at)
    };
    let low = colour_at(0.5e5, "fiber_low_pressure.png");
    let high = colour_at(8.0e5, "fiber_high_pressure.png");
    // viridis: low pressure is violet-blue (blue over green), high is yellow-green
    assert!(
        low[2] > low[1] && low[0] < 120,
        "0.5 bar fiber pixel {low:?} is not violet-blue"
    );
    assert!(
        high[1] > high[2] + 40 && high[1] > 150,
        "8 bar fiber pixel {high:?} is not yellow-green"
    );
    let lum = |c: [u8; 4]| 0.2126 * c[0] as f32 + 0.7152 * c[1] as f32 + 0.0722 * c[2] as f32;
    assert!(
        lum(high) > lum(low) + 60.0,
        "luminance {} vs {}",
        lum(high),
        lum(low)
    );
}

#[test]
fn a_slack_fiber_bows_out_beyond_its_chord() {
    let mut r = renderer();
    let cam = front_of_bundle();
    let th = 0.0;
    // fiber 5 (unit 2) points to +x, -y: seen from -y its bow goes to the right of its
    // chord, in front of fiber 0 which lies behind it at the same x
    let (a, b) = RIG.fiber_anchors(5, th);
    let chord_mid = (Vec3::from(a) + Vec3::from(b)) * 0.5;
    let chord_px = cam.project(chord_mid.to_array(), W, H).unwrap();
    let radius_px = {
        let edge = cam
            .project(
                (chord_mid + Vec3::X * RIG.fiber_radius(RIG.strain(th))).to_array(),
                W,
                H,
            )
            .unwrap();
        edge[0] - chord_px[0]
    };
    let row = chord_px[1] as u32;
    let rightmost = |img: &Image| {
        (0..W)
            .rev()
            .find(|&x| !is_background(img.pixel(x, row).unwrap()))
    };
    let slack = DemoState {
        arm_angle: th,
        reference_angle: th,
        unit_pressures: [6e5, 6e5, 0.2e5],
        recruited_units: 2, // units 0 and 1 recruited (taut), unit 2 slack
        ..DemoState::default()
    };
    let taut = DemoState {
        recruited_units: 3,
        ..slack
    };
    let img_slack = r.render(&demo::demo_scene(&slack), &cam).unwrap();
    save(&img_slack, "slack_bundle_front.png");
    let img_taut = r.render(&demo::demo_scene(&taut), &cam).unwrap();
    save(&img_taut, "taut_bundle_front.png");
    let x_taut = rightmost(&img_taut).unwrap() as f32;
    let x_slack = rightmost(&img_slack).unwrap() as f32;
    // taut: nothing beyond the chord plus the swollen radius (2 px of anti-aliasing)
    assert!(
        x_taut <= chord_px[0] + radius_px + 2.0,
        "taut edge {x_taut} vs chord {} + r {radius_px}",
        chord_px[0]
    );
    // slack: the fiber's pixels reach well beyond its chord line
    assert!(
        x_slack > chord_px[0] + radius_px + 20.0,
        "slack edge {x_slack} px is not beyond chord {} + r {radius_px}",
        chord_px[0]
    );
    // and those outer pixels are the slack fiber's low-pressure violet, not the rig
    let c = img_slack.pixel(x_slack as u32 - 3, row).unwrap();
    assert!(
        c[2] > c[1] && c[0] < 150,
        "outer bow pixel {c:?} is not the slack fiber's colour"
    );
}

#[test]
fn the_overlay_has_crisp_text_in_its_box() {
    let mut r = renderer();
    let cam = Camera::side_view();
    let with = demo::demo_scene(&DemoState::default());
    let without = hydromuscle_render::Scene {
        overlay: Overlay::default(),
        ..with.clone()
    };
    let rect = r
        .overlay_rect(&with.overlay)
        .expect("the demo has an overlay");
    assert!(r.overlay_rect(&without.overlay).is_none());
    let img = r.render(&with, &cam).unwrap();
    save(&img, "overlay_side_view.png");
    let bare = r.render(&without, &cam).unwrap();
    let [x0, y0, w, h] = rect;
    let (mut text, mut full) = (0, 0);
    for y in y0..y0 + h {
        for x in x0..x0 + w {
            let c = img.pixel(x, y).unwrap();
            if c[0] > 160 && c[1] > 160 && c[2] > 160 {
                text += 1;
            }
            if c[0] >= 230 {
                full += 1;
            }
        }
    }
    assert!(
        text > 2000,
        "only {text} light text pixels in the overlay box"
    );
    // crisp: many glyph pixels reach (near) full coverage
    assert!(full > 500, "only {full} fully covered glyph pixels");
    // outside the box the overlay changes nothing
    for (x, y) in [(x0 + w + 2, y0 + 5), (x0 + 5, y0 + h + 2), (W - 5, H - 5)] {
        assert_eq!(
            img.pixel(x, y),
            bare.pixel(x, y),
            "pixel ({x}, {y}) outside the box changed"
        );
    }
}

/// Hard steps: vertically or horizontally adjacent pixel pairs whose colours differ by
/// more than 150 (sum over RGB). An aliased silhouette is all hard steps; anti-aliasing
/// spreads each step over intermediate pixels. (The floor's checker steps are smaller.)
fn hard_steps(img: &Image) -> u64 {
    let d = |a: [u8; 4], b: [u8; 4]| {
        (0..3)
            .map(|k| (a[k] as i32 - b[k] as i32).abs())
            .sum::<i32>()
    };
    let mut n = 0;
    for y in 1..img.height {
        for x in 1..img.width {
            let p = img.pixel(x, y).unwrap();
            n += (d(p, img.pixel(x - 1, y).unwrap()) > 150) as u64;
            n += (d(p, img.pixel(x, y - 1).unwrap()) > 150) as u64;
        }
    }
    n
}

#[test]
fn msaa_smooths_the_edges() {
    let _one_at_a_time = renderer();
    let scene = hydromuscle_render::Scene {
        overlay: Overlay::default(),
        ..demo::demo_scene(&DemoState::default())
    };
    let cam = Camera::side_view();
    let render = |settings: RenderSettings, name: &str| {
        let mut r = Renderer::new(settings).unwrap();
        let img = r.render(&scene, &cam).unwrap();
        save(&img, name);
        hard_steps(&img)
    };
    let no_aa = RenderSettings {
        msaa_samples: 1,
        ..RenderSettings::HD
    };
    let none = render(no_aa, "aa_none.png");
    let msaa = render(RenderSettings::HD, "aa_msaa4.png");
    eprintln!("hard edge steps: none {none}, MSAA 4x {msaa}");
    assert!(
        none > 1000,
        "the test scene has {none} hard steps, too few to judge"
    );
    assert!(
        (msaa as f64) < 0.85 * none as f64,
        "MSAA {msaa} vs none {none}"
    );
}

#[test]
fn fxaa_smooths_the_edges_and_leaves_the_rest() {
    for stage in [FxaaStage::Cpu, FxaaStage::Gpu] {
        fxaa_smooths_the_edges_and_leaves_the_rest_on(stage);
    }
}

fn fxaa_smooths_the_edges_and_leaves_the_rest_on(stage: FxaaStage) {
    eprintln!("FXAA on the {stage:?}");
    let _one_at_a_time = renderer();
    let scene = hydromuscle_render::Scene {
        overlay: Overlay::default(),
        ..demo::demo_scene(&DemoState::default())
    };
    let cam = Camera::side_view();
    let render = |settings: RenderSettings, name: &str| {
        let mut r = Renderer::new(settings).unwrap();
        let img = r.render(&scene, &cam).unwrap();
        save(&img, name);
        img
    };
    let plain = RenderSettings {
        msaa_samples: 1,
        ..RenderSettings::HD
    };
    let none = render(plain, "aa_none_fxaa_ref.png");
    let fxaa = render(
        RenderSettings {
            fxaa: true,
            fxaa_stage: stage,
            ..plain
        },
        &format!("aa_fxaa_{stage:?}.png"),
    );
    let msaa = render(RenderSettings::HD, "aa_msaa4_fxaa_ref.png");
    let (h_none, h_fxaa) = (hard_steps(&none), hard_steps(&fxaa));
    eprintln!("hard edge steps: none {h_none}, FXAA {h_fxaa}");
    assert!(h_none > 1000, "{h_none} hard steps, too few to judge");
    assert!(
        (h_fxaa as f64) < 0.85 * h_none as f64,
        "FXAA {h_fxaa} vs none {h_none}"
    );
    // away from edges the picture is the plain one; overall it is close to 4x MSAA
    let (mut same, mut se_none, mut se_fxaa) = (0u64, 0.0f64, 0.0f64);
    for y in 0..H {
        for x in 0..W {
            let (a, b, m) = (
                none.pixel(x, y).unwrap(),
                fxaa.pixel(x, y).unwrap(),
                msaa.pixel(x, y).unwrap(),
            );
            same += (a == b) as u64;
            for k in 0..3 {
                se_none += (a[k] as f64 - m[k] as f64).powi(2);
                se_fxaa += (b[k] as f64 - m[k] as f64).powi(2);
            }
        }
    }
    let total = (W * H) as u64;
    assert!(
        same as f64 > 0.9 * total as f64,
        "FXAA changed {} of {total} pixels",
        total - same
    );
    eprintln!("squared error against MSAA 4x: none {se_none:.3e}, FXAA {se_fxaa:.3e}");
    assert!(
        se_fxaa < se_none,
        "FXAA ({se_fxaa:.3e}) must come closer to MSAA 4x than no AA ({se_none:.3e})"
    );
}

/// The GPU FXAA pass (`fxaa.wgsl`) is the algorithm of the CPU reference
/// (`fxaa_cpu`, the renderer's FXAA before the GPU pass): the two anti-aliased frames of
/// one scene agree far more closely than either does with the plain frame. They are
/// not bit-identical: the GPU pass reads the scene encoded by the shader (the CPU pass
/// the hardware-encoded sRGB target) and filters its taps in the sampler's precision.
#[test]
fn gpu_fxaa_matches_the_cpu_reference() {
    let _one_at_a_time = renderer();
    let scene = hydromuscle_render::Scene {
        overlay: Overlay::default(),
        ..demo::demo_scene(&DemoState::default())
    };
    let cam = Camera::side_view();
    let render = |settings: RenderSettings| {
        Renderer::new(settings)
            .unwrap()
            .render(&scene, &cam)
            .unwrap()
    };
    let plain = RenderSettings {
        msaa_samples: 1,
        ..RenderSettings::HD
    };
    let none = render(plain);
    let with = |stage| {
        render(RenderSettings {
            fxaa: true,
            fxaa_stage: stage,
            ..plain
        })
    };
    let (cpu, gpu) = (with(FxaaStage::Cpu), with(FxaaStage::Gpu));
    let mut reference = none.clone();
    hydromuscle_render::fxaa_cpu::CpuFxaa::default().apply(&mut reference);
    assert_eq!(cpu, reference, "the CPU stage is the reference pass");
    let (db, db_none) = (psnr(&gpu, &cpu), psnr(&none, &cpu));
    eprintln!("PSNR against CPU FXAA: GPU FXAA {db:.1} dB, no AA {db_none:.1} dB");
    assert!(db > 50.0, "GPU FXAA {db:.1} dB from the CPU reference");
    assert!(
        db > db_none + 15.0,
        "GPU FXAA ({db:.1} dB) must be much closer to the CPU reference than no AA ({db_none:.1} dB)"
    );
}

/// Symptom: dark (and light) seams ran along the fiber tubes, on the
/// rim facing the light. Cause: the fragment shader flipped every normal that tipped away
/// from the viewer (a two-sided rule, pointless with back faces culled), so the rim of a
/// tube, whose interpolated normals tip just past the silhouette, was lit as its far side.
/// Fix: such a normal is bent into the plane facing the viewer. Checked on tubes of many
/// tilts without anti-aliasing: along every row across a tube the brightness has no notch
/// (a pixel darker than the pixels two to either side by more than 24 of 255), and the
/// rim facing the light is not darker than the tube a few pixels in.
#[test]
fn fiber_tubes_have_no_dark_seams() {
    use hydromuscle_render::{Fiber, FiberColour, PressureScale, Scene};
    let mut r = Renderer::new(RenderSettings {
        width: 640,
        height: 360,
        msaa_samples: 1,
        fxaa: false,
        ..RenderSettings::HD
    })
    .expect("headless adapter");
    let _guard = renderer(); // one GPU user at a time
    let mut fibers = Vec::new();
    for k in 0..9 {
        let x = -0.16 + 0.04 * k as f32;
        let tilt = 0.004 * (k as f32 - 4.0);
        fibers.push(Fiber::taut(
            [x, 0.0, 0.1],
            [x + tilt, 0.003 * k as f32, -0.1],
            0.0085,
            0.0085,
            FiberColour::Fixed([0.2, 0.6, 0.55]),
        ));
    }
    let scene = Scene {
        bodies: Vec::new(),
        fibers,
        pressure_scale: PressureScale { max_pa: 8e5 },
        floor: None,
        background: colours::BACKGROUND,
        overlay: Overlay::default(),
    };
    let cam = Camera {
        eye: [0.0, -0.55, 0.02],
        target: [0.0, 0.0, 0.0],
        ..Camera::bundle_close_up()
    };
    let img = r.render(&scene, &cam).unwrap();
    save(&img, "seams.png");
    let lum = |c: [u8; 4]| 0.2126 * c[0] as f32 + 0.7152 * c[1] as f32 + 0.0722 * c[2] as f32;
    let (mut notches, mut dark_rims, mut runs) = (0, 0, 0);
    for y in (60..300).step_by(7) {
        let row: Vec<[u8; 4]> = (0..img.width).map(|x| img.pixel(x, y).unwrap()).collect();
        let mut x = 0;
        while x < row.len() {
            if is_background(row[x]) {
                x += 1;
                continue;
            }
            let start = x;
            while x < row.len() && !is_background(row[x]) {
                x += 1;
            }
            let run: Vec<f32> = row[start..x].iter().map(|c| lum(*c)).collect();
            if run.len() < 10 {
                continue;
            }
            runs += 1;
            for i in 2..run.len() - 2 {
                if run[i] + 24.0 < run[i - 2].min(run[i + 2]) {
                    notches += 1;
                }
            }
            // the light comes from the left: the left rim is lit, not dark
            if run[0] < 0.75 * run[3] {
                dark_rims += 1;
            }
        }
    }
    assert!(runs > 100, "only {runs} tube crossings found");
    assert_eq!(
        notches, 0,
        "{notches} dark notches across {runs} tube crossings"
    );
    assert_eq!(dark_rims, 0, "{dark_rims} of {runs} lit rims are dark");
}

/// Double-buffered read-back: two frames in flight come back in order and equal to the
/// same frames rendered one at a time; a third submit and a one-at-a-time render with
/// frames in flight are refused with an error naming the call, and lose nothing.
#[test]
fn frames_in_flight_come_back_in_order_and_unchanged() {
    let _one_at_a_time = renderer();
    let mut r = Renderer::new(RenderSettings {
        width: 320,
        height: 180,
        msaa_samples: 1,
        fxaa: true,
        ..RenderSettings::HD
    })
    .unwrap();
    let cam = Camera::side_view();
    let scene_at = |k: usize| demo::demo_scene(&demo::demo_animation(k as f32 / 10.0, 1.0));
    let one_by_one: Vec<Image> = (0..5)
        .map(|k| r.render(&scene_at(k), &cam).unwrap())
        .collect();
    assert_ne!(one_by_one[0], one_by_one[4], "the demo must move");
    let mut piped = Vec::new();
    let mut frame = Image::default();
    for k in 0..5 {
        r.submit(&scene_at(k), &cam).unwrap();
        if r.in_flight() == hydromuscle_render::FRAMES_IN_FLIGHT {
            let e = r.submit(&scene_at(k), &cam).unwrap_err();
            assert!(e.to_string().contains("submit"), "{e}");
            let e = r.render_into(&scene_at(k), &cam, &mut frame).unwrap_err();
            assert!(e.to_string().contains("render_into"), "{e}");
            assert!(r.collect(&mut frame).unwrap());
            piped.push(frame.clone());
        }
    }
    while r.collect(&mut frame).unwrap() {
        piped.push(frame.clone());
    }
    assert!(!r.collect(&mut frame).unwrap(), "nothing left in flight");
    assert_eq!(piped.len(), 5);
    for (k, (a, b)) in one_by_one.iter().zip(&piped).enumerate() {
        assert!(a == b, "frame {k} differs when two are in flight");
    }
}
