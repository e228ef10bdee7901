//! An RGBA8 image (sRGB, rows top to bottom) and PNG output.

use std::fs::File;
use std::io::BufWriter;
use std::path::Path;

use crate::error::{RenderError, Result};

/// An 8-bit RGBA image, sRGB encoded, row-major from the top-left pixel.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct Image {
    /// Width in pixels.
    pub width: u32,
    /// Height in pixels.
    pub height: u32,
    /// `width * height * 4` bytes.
    pub rgba: Vec<u8>,
}

impl Image {
    /// A black, opaque image.
    pub fn new(width: u32, height: u32) -> Image {
        let mut img = Image::default();
        img.resize(width, height);
        img
    }

    /// Sets the size, keeping the allocation where it is large enough.
    pub fn resize(&mut self, width: u32, height: u32) {
        self.width = width;
        self.height = height;
        self.rgba.resize(width as usize * height as usize * 4, 255);
    }

    /// The pixel at (x, y) as RGBA; `None` outside the image.
    pub fn pixel(&self, x: u32, y: u32) -> Option<[u8; 4]> {
        if x >= self.width || y >= self.height {
            return None;
        }
        let i = (y as usize * self.width as usize + x as usize) * 4;
        Some([
            self.rgba[i],
            self.rgba[i + 1],
            self.rgba[i + 2],
            self.rgba[i + 3],
        ])
    }

    /// Writes the image as an 8-bit RGBA PNG (fast compression).
    pub fn write_png(&self, path: impl AsRef<Path>) -> Result<()> {
        let path = path.as_ref();
        let name = path.display().to_string();
        let file = File::create(path).map_err(|source| RenderError::Io {
            path: name.clone(),
            source,
        })?;
        let mut enc = png::Encoder::new(BufWriter::new(file), self.width, self.height);
        enc.set_color(png::ColorType::Rgba);
        enc.set_depth(png::BitDepth::Eight);
        enc.set_compression(png::Compression::Fast);
        enc.set_source_srgb(png::SrgbRenderingIntent::Perceptual);
        let png_err = |source| RenderError::Png {
            path: name.clone(),
            source,
        };
        let mut writer = enc.write_header().map_err(png_err)?;
        writer.write_image_data(&self.rgba).map_err(png_err)?;
        writer.finish().map_err(png_err)?;
        Ok(())
    }
}
