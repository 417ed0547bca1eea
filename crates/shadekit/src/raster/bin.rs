//! Binning: which triangles touch which 64×64 tile, in submission order.
//!
//! Each tile's list holds triangle indices in increasing order, so a tile sees its triangles in
//! the order they were drawn and the LessEqual depth test resolves ties as three.js does (the
//! later draw wins). [`Bins::from_chunks`] bins set-up's chunks in parallel — each chunk
//! sorted by tile on its own, then each tile's list assembled from the chunks in chunk order —
//! and gives the very lists [`Bins::new`] gives.

use super::setup::RasterTriangle;
use super::triangles::{Chunked, TriangleList};
use super::TILE_SIZE;
use crate::parallel::{for_each_part, map_parts};

/// The one tile the triangle's pixel bounds lie in, where they lie in one (most triangles of a
/// big mesh do).
#[inline(always)]
fn one_tile(t: &RasterTriangle, tiles_x: u32, tiles_y: u32) -> Option<u32> {
    let [x0, y0, x1, y1] = t.bounds();
    let (tx0, ty0) = (x0 / TILE_SIZE, y0 / TILE_SIZE);
    let one = (tx0, ty0) == ((x1 / TILE_SIZE).min(tiles_x - 1), (y1 / TILE_SIZE).min(tiles_y - 1));
    one.then_some(ty0 * tiles_x + tx0)
}

/// Calls `f(tile index)` for each tile of the image the triangle's pixel bounds touch, row by row.
#[inline]
fn for_each_tile(t: &RasterTriangle, tiles_x: u32, tiles_y: u32, mut f: impl FnMut(usize)) {
    // A triangle in one tile without the loops.
    if let Some(tile) = one_tile(t, tiles_x, tiles_y) {
        return f(tile as usize);
    }
    let [x0, y0, x1, y1] = t.bounds();
    let (tx0, ty0) = (x0 / TILE_SIZE, y0 / TILE_SIZE);
    for ty in ty0..=(y1 / TILE_SIZE).min(tiles_y - 1) {
        for tx in tx0..=(x1 / TILE_SIZE).min(tiles_x - 1) {
            f((ty * tiles_x + tx) as usize);
        }
    }
}

/// Marks a triangle whose bounds touch more than one tile.
const MANY_TILES: u32 = u32::MAX;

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
        triangles.for_each(|id, t| for_each_tile(t, tiles_x, tiles_y, |tile| lists[tile].push(id)));
        Bins { tiles_x, tiles_y, lists }
    }

    /// The bins of set-up's chunks, built in parallel.
    pub fn from_chunks(triangles: &Chunked, width: u32, height: u32) -> Bins {
        Self::from_chunks_into(triangles, width, height, Vec::new())
    }

    /// [`Self::from_chunks`] into the memory of an earlier frame's `lists` (allocating a list
    /// per tile was a quarter of a small mesh's binning).
    pub fn from_chunks_into(triangles: &Chunked, width: u32, height: u32, mut lists: Vec<Vec<u32>>) -> Bins {
        let tiles_x = width.div_ceil(TILE_SIZE);
        let tiles_y = height.div_ceil(TILE_SIZE);
        let tiles = (tiles_x * tiles_y) as usize;
        // Per chunk: its ids grouped by tile (a counting sort, which keeps id order within a
        // tile), and where each tile's group starts.
        let sorted: Vec<(Vec<u32>, Vec<u32>)> = map_parts(triangles.chunks().iter().collect(), |c, chunk| {
            // The first pass keeps each triangle's one tile (or MANY_TILES), so that the
            // second does not find most triangles' bounds again.
            let mut start = vec![0u32; tiles + 1];
            let mut one = Vec::with_capacity(chunk.len());
            for t in chunk {
                let tile = one_tile(t, tiles_x, tiles_y);
                match tile {
                    Some(tile) => start[tile as usize + 1] += 1,
                    None => for_each_tile(t, tiles_x, tiles_y, |tile| start[tile + 1] += 1),
                }
                one.push(tile.unwrap_or(MANY_TILES));
            }
            for tile in 0..tiles {
                start[tile + 1] += start[tile];
            }
            let mut next = start.clone();
            let mut ids = vec![0u32; start[tiles] as usize];
            let mut add = |tile: usize, id: u32| {
                ids[next[tile] as usize] = id;
                next[tile] += 1;
            };
            for (i, (t, &tile)) in chunk.iter().zip(&one).enumerate() {
                let id = Chunked::id(c, i);
                if tile != MANY_TILES {
                    add(tile as usize, id);
                } else {
                    for_each_tile(t, tiles_x, tiles_y, |tile| add(tile, id));
                }
            }
            (ids, start)
        });
        lists.resize_with(tiles, Vec::new);
        // Each tile's list from the chunks' groups, a row of tiles per item.
        let merge = |row: usize, row_lists: &mut [Vec<u32>]| {
            for (k, list) in row_lists.iter_mut().enumerate() {
                let tile = row * tiles_x as usize + k;
                list.clear();
                for (ids, start) in &sorted {
                    list.extend_from_slice(&ids[start[tile] as usize..start[tile + 1] as usize]);
                }
            }
        };
        for_each_part(lists.chunks_mut(tiles_x as usize).collect(), merge);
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::raster::setup::{setup_triangle, Cull, DrawSetup, Viewport};
    use glam::Vec4;

    #[test]
    fn parallel_binning_of_chunks_gives_the_serial_lists() {
        // Triangles of all sizes over a 300×200 image (5×4 tiles), split into uneven chunks.
        let viewport = Viewport { width: 300, height: 200 };
        let mut seed = 7u64;
        let mut next = || {
            seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            (seed >> 40) as f32 / (1u64 << 24) as f32 * 2.4 - 1.2
        };
        let mut chunks: Vec<Vec<RasterTriangle>> = Vec::new();
        for len in [0, 37, 1, 250, 0, 80] {
            let mut chunk = Vec::new();
            while chunk.len() < len {
                let (x, y, s) = (next(), next(), next().abs() * 0.5);
                let v = |dx: f32, dy: f32| Vec4::new(x + dx * s, y + dy * s, 0.0, 1.0);
                let d = DrawSetup { viewport: &viewport, cull: Cull::None, mirrored: false, draw: 0 };
                setup_triangle([v(0.0, 0.0), v(1.0, 0.0), v(0.0, 1.0)], &d, [0, 1, 2], &mut chunk);
            }
            chunks.push(chunk);
        }
        let flat: Vec<RasterTriangle> = chunks.concat();
        let chunked = Chunked::new(chunks);
        let serial = Bins::new(&chunked, 300, 200);
        assert_eq!(Bins::from_chunks(&chunked, 300, 200).lists, serial.lists);
        // Into an earlier frame's lists, of another size and other contents: the same lists.
        let stale = vec![vec![7, 8, 9]; 50];
        assert_eq!(Bins::from_chunks_into(&chunked, 300, 200, stale).lists, serial.lists);
        let fewer = vec![vec![1]; 3];
        assert_eq!(Bins::from_chunks_into(&chunked, 300, 200, fewer).lists, serial.lists);
        // And the same triangles as one slice bin to the same tiles (ids differ: slice indices).
        let by_index = Bins::new(&flat, 300, 200);
        let sizes = |b: &Bins| b.lists.iter().map(Vec::len).collect::<Vec<_>>();
        assert_eq!(sizes(&by_index), sizes(&serial));
        assert!(serial.lists.iter().any(|l| l.len() > 10), "the test has busy tiles");
    }
}
