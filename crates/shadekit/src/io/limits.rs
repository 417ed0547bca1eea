//! The sizes a loaded scene may reach, each a clear error when passed (DESIGN.md §4, Limits).
//!
//! `io` is the only code that reads bytes from outside, so every size it reads (image, lights,
//! vertices, triangles, node depth and count, file size, textures) is checked here before any
//! memory is allocated for it. A front end can raise or lower them; the defaults keep a hostile
//! or mistaken file from exhausting memory. "M" counts of pixels are binary (64 M pixels =
//! 64 × 2²⁰, so an 8192 × 8192 image fits); counts of vertices, triangles and nodes are decimal.

/// Loader limits. [`Limits::default`] gives DESIGN.md's values.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Limits {
    /// Largest image width or height, pixels.
    pub max_image_side: u64,
    /// Largest image area, pixels.
    pub max_image_pixels: u64,
    /// Most lights in a scene.
    pub max_lights: usize,
    /// Most vertices in a scene: the sum over every mesh (one per geometry use).
    pub max_vertices: u64,
    /// Most triangles in a scene, counted as vertices are.
    pub max_triangles: u64,
    /// Deepest node nesting (a root object has depth 1).
    pub max_node_depth: usize,
    /// Most nodes (objects and groups) in a scene.
    pub max_nodes: usize,
    /// Largest input file, bytes.
    pub max_input_bytes: u64,
    /// Largest decoded texture, pixels.
    pub max_texture_pixels: u64,
}

impl Default for Limits {
    fn default() -> Self {
        Limits {
            max_image_side: crate::image::MAX_IMAGE_SIDE as u64,
            max_image_pixels: crate::image::MAX_IMAGE_PIXELS,
            max_lights: 256,
            max_vertices: 50_000_000,
            max_triangles: 50_000_000,
            max_node_depth: 256,
            max_nodes: 1_000_000,
            max_input_bytes: 2 << 30,
            max_texture_pixels: 64 << 20,
        }
    }
}

impl Limits {
    /// Checks an output image size (the scene's `size`, the CLI's `--size`).
    pub fn check_image_size(&self, width: u64, height: u64) -> Result<(), String> {
        if width == 0 || height == 0 {
            return Err(format!("image size {width}x{height}: width and height must be at least 1 pixel"));
        }
        if width > self.max_image_side || height > self.max_image_side {
            return Err(format!(
                "image size {width}x{height} is over the limit of {} pixels a side",
                self.max_image_side
            ));
        }
        let pixels = width.saturating_mul(height);
        if pixels > self.max_image_pixels {
            return Err(format!(
                "image size {width}x{height} ({pixels} pixels) is over the limit of {} pixels",
                self.max_image_pixels
            ));
        }
        Ok(())
    }

    /// Checks a decoded texture's size before it is decoded.
    pub fn check_texture_size(&self, width: u64, height: u64) -> Result<(), String> {
        let pixels = width.saturating_mul(height);
        if pixels > self.max_texture_pixels {
            return Err(format!(
                "texture {width}x{height} ({pixels} pixels) is over the limit of {} pixels",
                self.max_texture_pixels
            ));
        }
        Ok(())
    }

    /// Checks an input file's size.
    pub fn check_input_bytes(&self, bytes: u64) -> Result<(), String> {
        if bytes > self.max_input_bytes {
            return Err(format!("the file is {bytes} bytes, over the input limit of {} bytes", self.max_input_bytes));
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn image_sizes() {
        let l = Limits::default();
        assert!(l.check_image_size(800, 600).is_ok());
        assert!(l.check_image_size(8192, 8192).is_ok());
        assert!(l.check_image_size(16384, 1).is_ok());
        assert!(l.check_image_size(0, 600).is_err());
        assert!(l.check_image_size(16385, 1).unwrap_err().contains("a side"));
        assert!(l.check_image_size(16384, 16384).unwrap_err().contains("pixels"));
        assert!(l.check_image_size(u64::MAX, u64::MAX).is_err());
    }

    #[test]
    fn input_bytes() {
        let l = Limits::default();
        assert!(l.check_input_bytes(2 << 30).is_ok());
        assert!(l.check_input_bytes((2 << 30) + 1).is_err());
    }
}
