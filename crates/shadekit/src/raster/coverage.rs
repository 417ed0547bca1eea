//! Coverage counting through the real setup, bin and tile stages, without depth or shading.
//!
//! The rasterization-rule tests use this: a mesh that tiles the screen must cover every pixel
//! exactly once, and random triangles must match an independent reference rasterizer.

use super::bin::Bins;
use super::setup::{setup_triangle, Cull, DrawSetup, RasterTriangle, Viewport};
use super::tile::for_each_covered;
use glam::Vec4;

/// How many of `triangles` (clip space, no culling) cover each pixel, row-major from the top.
pub fn coverage_counts(triangles: &[[Vec4; 3]], width: u32, height: u32) -> Vec<u32> {
    let viewport = Viewport { width, height };
    let setup = DrawSetup { viewport: &viewport, cull: Cull::None, mirrored: false, draw: 0 };
    let mut raster = Vec::new();
    for (i, t) in (0..).zip(triangles) {
        setup_triangle(*t, &setup, [3 * i, 3 * i + 1, 3 * i + 2], &mut raster);
    }
    count(&raster, width, height)
}

/// Coverage of triangles given directly in fixed-point window coordinates (1/256 px, y down),
/// either winding. Width and height must be powers of two, so that the round trip through
/// clip space is exact in f32.
pub fn coverage_counts_fixed(triangles: &[[(i32, i32); 3]], width: u32, height: u32) -> Vec<u32> {
    // Map fixed point back to clip space exactly: x_ndc = x/(W/2·256) − 1 is exact in f32 for
    // the sizes the tests use, so the snap in setup reproduces the given integers.
    let sx = width as f32 * 128.0;
    let sy = height as f32 * 128.0;
    let clip: Vec<[Vec4; 3]> = triangles
        .iter()
        .map(|t| t.map(|(x, y)| Vec4::new(x as f32 / sx - 1.0, 1.0 - y as f32 / sy, 0.0, 1.0)))
        .collect();
    coverage_counts(&clip, width, height)
}

fn count(raster: &[RasterTriangle], width: u32, height: u32) -> Vec<u32> {
    let bins = Bins::new(raster, width, height);
    let mut counts = vec![0u32; (width * height) as usize];
    for (ti, list) in bins.lists.iter().enumerate() {
        let rect = bins.tile_rect(ti, width, height);
        for &id in list {
            for_each_covered(&raster[id as usize], rect, |px, py| counts[(py * width + px) as usize] += 1);
        }
    }
    counts
}
