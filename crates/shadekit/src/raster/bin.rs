//! Binning: which triangles touch which 64×64 tile, in submission order.
//!
//! Each tile's list holds triangle indices in increasing order, so a tile sees its triangles in
//! the order they were drawn and the LessEqual depth test resolves ties as three.js does (the
//! later draw wins).

use super::triangles::TriangleList;
use super::TILE_SIZE;

pub struct Bins {
    pub tiles_x: u32,
    pub tiles_y: u32,
    /// Triangle indices per tile, row-major over tiles.
    pub lists: Vec<Vec<u32>>,
}

impl Bins {
    pub fn new<T: TriangleList + ?Sized>(triangles: &T, width: u32, height: u32) -> Bins {
        let tiles_x = width.div_ceil(TILE_SIZE);
        let tiles_y = height.div_ceil(TILE_SIZE);
        let mut lists = vec![Vec::new(); (tiles_x * tiles_y) as usize];
        triangles.for_each(|id, t| {
            let [x0, y0, x1, y1] = t.bounds;
            for ty in y0 / TILE_SIZE..=y1 / TILE_SIZE {
                for tx in x0 / TILE_SIZE..=x1 / TILE_SIZE {
                    lists[(ty * tiles_x + tx) as usize].push(id);
                }
            }
        });
        Bins { tiles_x, tiles_y, lists }
    }

    /// Pixel rectangle `[x0, y0, x1, y1]` (inclusive) of tile `index`.
    pub fn tile_rect(&self, index: usize, width: u32, height: u32) -> [u32; 4] {
        let tx = index as u32 % self.tiles_x;
        let ty = index as u32 / self.tiles_x;
        let x0 = tx * TILE_SIZE;
        let y0 = ty * TILE_SIZE;
        [x0, y0, (x0 + TILE_SIZE).min(width) - 1, (y0 + TILE_SIZE).min(height) - 1]
    }
}
