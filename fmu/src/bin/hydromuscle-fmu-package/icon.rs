//! The archives' icons (FMI 2 `model.png`; FMI 3 `terminalsAndIcons/icon.png`,
//! `icon.svg` and `terminalsAndIcons.xml`): one pictogram per model, drawn from a few
//! shapes on a 100 x 100 canvas (y down), written as SVG text and rasterised to an RGBA
//! PNG (4 x 4 supersampling; a stored-deflate zlib stream, CRC-32 and Adler-32 as the
//! PNG specification defines them).
//!
//! - HydraulicMuscleBundle: six fibers between the manifold end caps, coloured by motor
//!   unit, the third unit's pair slack and bowed (buckled, vented: RL2);
//! - MuscleArm: the elbow, the arm with its load, the tendon from the bundle at R;
//! - RecruitmentController: the three recruitment levels as a staircase beside a
//!   valve-command arrow.

/// An RGBA colour.
pub type Rgba = [u8; 4];

/// A shape on the 100 x 100 canvas.
#[derive(Clone, Copy, Debug)]
pub enum Shape {
    /// A rectangle with rounded corners (radius `r`).
    Rect {
        x: f32,
        y: f32,
        w: f32,
        h: f32,
        r: f32,
        fill: Rgba,
    },
    /// A line of width `w` with round caps.
    Line {
        a: (f32, f32),
        b: (f32, f32),
        w: f32,
        color: Rgba,
    },
    /// A filled disc.
    Disc { c: (f32, f32), r: f32, fill: Rgba },
}

const STEEL: Rgba = [90, 98, 110, 255];
const DARK: Rgba = [40, 44, 52, 255];
const UNIT: [Rgba; 3] = [[200, 60, 50, 255], [230, 140, 40, 255], [70, 130, 200, 255]];
const LOAD: Rgba = [120, 120, 128, 255];

fn polyline(points: &[(f32, f32)], w: f32, color: Rgba, out: &mut Vec<Shape>) {
    for p in points.windows(2) {
        out.push(Shape::Line {
            a: p[0],
            b: p[1],
            w,
            color,
        });
    }
}

/// The pictogram of model `name`.
pub fn shapes(name: &str) -> Vec<Shape> {
    match name {
        "HydraulicMuscleBundle" => bundle_shapes(),
        "MuscleArm" => arm_shapes(),
        _ => controller_shapes(),
    }
}

/// HydraulicMuscleBundle: the manifold end caps and six fibers coloured by motor unit,
/// the third unit's pair slack and bowed.
fn bundle_shapes() -> Vec<Shape> {
    let mut s = vec![
        Shape::Rect {
            x: 18.0,
            y: 8.0,
            w: 64.0,
            h: 10.0,
            r: 2.0,
            fill: STEEL,
        },
        Shape::Rect {
            x: 26.0,
            y: 80.0,
            w: 48.0,
            h: 10.0,
            r: 2.0,
            fill: STEEL,
        },
    ];
    for i in 0..6 {
        let top = 24.0 + i as f32 * 10.4;
        let bottom = 31.0 + i as f32 * 7.6;
        let color = UNIT[i / 2];
        if i / 2 == 2 {
            // slack: longer than its chord, bowed outward
            let bow = if i % 2 == 0 { 9.0 } else { 12.0 };
            let mid = (top + bottom) / 2.0 + bow;
            polyline(
                &[
                    (top, 18.0),
                    (mid - 2.0, 38.0),
                    (mid, 50.0),
                    (mid - 2.0, 62.0),
                    (bottom, 80.0),
                ],
                3.0,
                color,
                &mut s,
            );
        } else {
            polyline(
                &[
                    (top, 18.0),
                    ((top + bottom) / 2.0 - 1.5, 49.0),
                    (bottom, 80.0),
                ],
                5.0,
                color,
                &mut s,
            );
        }
    }
    s
}

/// MuscleArm: the bundle (vertical) pulling the tendon at R, the arm and its load.
fn arm_shapes() -> Vec<Shape> {
    vec![
        Shape::Rect {
            x: 30.0,
            y: 6.0,
            w: 14.0,
            h: 34.0,
            r: 4.0,
            fill: UNIT[0],
        },
        Shape::Line {
            a: (37.0, 40.0),
            b: (37.0, 60.0),
            w: 2.5,
            color: DARK,
        },
        Shape::Line {
            a: (22.0, 66.0),
            b: (90.0, 50.0),
            w: 7.0,
            color: STEEL,
        },
        Shape::Disc {
            c: (22.0, 66.0),
            r: 7.0,
            fill: DARK,
        },
        Shape::Rect {
            x: 10.0,
            y: 72.0,
            w: 24.0,
            h: 8.0,
            r: 1.0,
            fill: DARK,
        },
        Shape::Line {
            a: (84.0, 52.0),
            b: (84.0, 66.0),
            w: 2.0,
            color: DARK,
        },
        Shape::Rect {
            x: 74.0,
            y: 66.0,
            w: 20.0,
            h: 20.0,
            r: 2.0,
            fill: LOAD,
        },
    ]
}

/// RecruitmentController: recruitment levels RL1..RL3 as a staircase, and the
/// valve-command arrow.
fn controller_shapes() -> Vec<Shape> {
    let mut s = vec![Shape::Rect {
        x: 6.0,
        y: 14.0,
        w: 62.0,
        h: 72.0,
        r: 8.0,
        fill: [235, 238, 242, 255],
    }];
    for (k, color) in UNIT.iter().enumerate() {
        let h = 18.0 + 16.0 * k as f32;
        s.push(Shape::Rect {
            x: 14.0 + 17.0 * k as f32,
            y: 78.0 - h,
            w: 13.0,
            h,
            r: 1.5,
            fill: *color,
        });
    }
    s.push(Shape::Line {
        a: (68.0, 50.0),
        b: (92.0, 50.0),
        w: 5.0,
        color: DARK,
    });
    s.push(Shape::Line {
        a: (92.0, 50.0),
        b: (82.0, 41.0),
        w: 5.0,
        color: DARK,
    });
    s.push(Shape::Line {
        a: (92.0, 50.0),
        b: (82.0, 59.0),
        w: 5.0,
        color: DARK,
    });
    s
}

fn hex(c: Rgba) -> String {
    format!("#{:02x}{:02x}{:02x}", c[0], c[1], c[2])
}

/// The pictogram as SVG (viewBox 0 0 100 100), titled `title`.
pub fn svg(shapes: &[Shape], title: &str) -> String {
    let mut s = format!(
        "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<svg xmlns=\"http://www.w3.org/2000/svg\" viewBox=\"0 0 100 100\" width=\"200\" height=\"200\">\n<title>{title}</title>\n"
    );
    for sh in shapes {
        s.push_str(&match *sh {
            Shape::Rect { x, y, w, h, r, fill } => format!("<rect x=\"{x}\" y=\"{y}\" width=\"{w}\" height=\"{h}\" rx=\"{r}\" fill=\"{}\"/>\n", hex(fill)),
            Shape::Line { a, b, w, color } => format!(
                "<line x1=\"{}\" y1=\"{}\" x2=\"{}\" y2=\"{}\" stroke=\"{}\" stroke-width=\"{w}\" stroke-linecap=\"round\"/>\n",
                a.0, a.1, b.0, b.1, hex(color)
            ),
            Shape::Disc { c, r, fill } => format!("<circle cx=\"{}\" cy=\"{}\" r=\"{r}\" fill=\"{}\"/>\n", c.0, c.1, hex(fill)),
        });
    }
    s.push_str("</svg>\n");
    s
}

fn covers(sh: &Shape, x: f32, y: f32) -> bool {
    match *sh {
        Shape::Rect {
            x: rx,
            y: ry,
            w,
            h,
            r,
            ..
        } => {
            let cx = x.clamp(rx + r, rx + w - r);
            let cy = y.clamp(ry + r, ry + h - r);
            x >= rx
                && x <= rx + w
                && y >= ry
                && y <= ry + h
                && (x - cx).powi(2) + (y - cy).powi(2) <= r * r
        }
        Shape::Line { a, b, w, .. } => {
            let (dx, dy) = (b.0 - a.0, b.1 - a.1);
            let l2 = dx * dx + dy * dy;
            let t = if l2 > 0.0 {
                (((x - a.0) * dx + (y - a.1) * dy) / l2).clamp(0.0, 1.0)
            } else {
                0.0
            };
            let (px, py) = (a.0 + t * dx, a.1 + t * dy);
            (x - px).powi(2) + (y - py).powi(2) <= (w / 2.0).powi(2)
        }
        Shape::Disc { c, r, .. } => (x - c.0).powi(2) + (y - c.1).powi(2) <= r * r,
    }
}

fn color_of(sh: &Shape) -> Rgba {
    match *sh {
        Shape::Rect { fill, .. } | Shape::Disc { fill, .. } => fill,
        Shape::Line { color, .. } => color,
    }
}

/// The pictogram rasterised to a `size` x `size` RGBA image (transparent background),
/// later shapes painted over earlier ones.
pub fn raster(shapes: &[Shape], size: usize) -> Vec<u8> {
    const SS: usize = 4;
    let mut img = vec![0u8; size * size * 4];
    let scale = 100.0 / size as f32;
    for py in 0..size {
        for px in 0..size {
            let mut acc = [0f32; 4];
            for sy in 0..SS {
                for sx in 0..SS {
                    let x = (px as f32 + (sx as f32 + 0.5) / SS as f32) * scale;
                    let y = (py as f32 + (sy as f32 + 0.5) / SS as f32) * scale;
                    if let Some(sh) = shapes.iter().rev().find(|sh| covers(sh, x, y)) {
                        let c = color_of(sh);
                        for k in 0..4 {
                            acc[k] += c[k] as f32;
                        }
                    }
                }
            }
            let n = (SS * SS) as f32;
            let alpha = acc[3] / n;
            let o = (py * size + px) * 4;
            for k in 0..3 {
                img[o + k] = if acc[3] > 0.0 {
                    (acc[k] * 255.0 / acc[3]).round() as u8
                } else {
                    0
                };
            }
            img[o + 3] = alpha.round() as u8;
        }
    }
    img
}

fn crc32(bytes: &[u8]) -> u32 {
    let mut c = 0xffff_ffffu32;
    for &b in bytes {
        c ^= b as u32;
        for _ in 0..8 {
            c = if c & 1 != 0 {
                0xedb8_8320 ^ (c >> 1)
            } else {
                c >> 1
            };
        }
    }
    !c
}

fn adler32(bytes: &[u8]) -> u32 {
    let (mut a, mut b) = (1u32, 0u32);
    for &x in bytes {
        a = (a + x as u32) % 65_521;
        b = (b + a) % 65_521;
    }
    (b << 16) | a
}

/// An 8-bit RGBA image as PNG: IHDR, one IDAT (zlib, stored deflate blocks, filter 0
/// per row), IEND.
pub fn png(rgba: &[u8], width: usize, height: usize) -> Vec<u8> {
    let mut raw = Vec::with_capacity((width * 4 + 1) * height);
    for row in rgba.chunks(width * 4) {
        raw.push(0);
        raw.extend_from_slice(row);
    }
    let mut z = vec![0x78, 0x01];
    let blocks: Vec<&[u8]> = raw.chunks(65_535).collect();
    for (i, blk) in blocks.iter().enumerate() {
        z.push(u8::from(i + 1 == blocks.len()));
        let n = blk.len() as u16;
        z.extend_from_slice(&n.to_le_bytes());
        z.extend_from_slice(&(!n).to_le_bytes());
        z.extend_from_slice(blk);
    }
    z.extend_from_slice(&adler32(&raw).to_be_bytes());
    let mut out = vec![0x89, b'P', b'N', b'G', 0x0d, 0x0a, 0x1a, 0x0a];
    let mut chunk = |ty: &[u8; 4], data: &[u8]| {
        out.extend_from_slice(&(data.len() as u32).to_be_bytes());
        let mut c = ty.to_vec();
        c.extend_from_slice(data);
        out.extend_from_slice(&c);
        out.extend_from_slice(&crc32(&c).to_be_bytes());
    };
    let mut ihdr = Vec::new();
    ihdr.extend_from_slice(&(width as u32).to_be_bytes());
    ihdr.extend_from_slice(&(height as u32).to_be_bytes());
    ihdr.extend_from_slice(&[8, 6, 0, 0, 0]);
    chunk(b"IHDR", &ihdr);
    chunk(b"IDAT", &z);
    chunk(b"IEND", &[]);
    out
}

/// `terminalsAndIcons/terminalsAndIcons.xml`: the icon over the default coordinate
/// system (-100..100, 0.1 mm per unit: 20 mm on screen).
pub fn terminals_and_icons_xml() -> String {
    "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<fmiTerminalsAndIcons fmiVersion=\"3.0\">\n  <GraphicalRepresentation>\n    <CoordinateSystem x1=\"-100\" y1=\"-100\" x2=\"100\" y2=\"100\" suggestedScalingFactorTo_mm=\"0.1\"/>\n    <Icon x1=\"-100\" y1=\"-100\" x2=\"100\" y2=\"100\"/>\n  </GraphicalRepresentation>\n</fmiTerminalsAndIcons>\n".to_string()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn crc32_and_adler32_match_their_check_values() {
        assert_eq!(crc32(b"123456789"), 0xcbf4_3926);
        assert_eq!(adler32(b"Wikipedia"), 0x11e6_0398);
    }

    #[test]
    fn every_model_has_a_pictogram_that_covers_part_of_the_canvas() {
        for name in [
            "HydraulicMuscleBundle",
            "MuscleArm",
            "RecruitmentController",
        ] {
            let img = raster(&shapes(name), 32);
            let opaque = img.chunks(4).filter(|p| p[3] > 0).count();
            assert!(
                opaque > 100 && opaque < 32 * 32,
                "{name}: {opaque} opaque pixels"
            );
        }
    }
}
