//! The frame's raster triangles, as the stages after set-up see them: by id, in submission order.
//!
//! Set-up runs in parallel chunks; the renderer keeps the chunks as they come ([`Chunked`])
//! instead of concatenating them into one array — a copy of every triangle, and for big
//! meshes an allocation the size of the mesh each frame. An id is the chunk number and the
//! index within it, so ids still increase in submission order, which is what binning and the
//! depth test's tie rule rely on. A plain slice is a list too (ids are indices), for tests and
//! benchmarks.

use super::setup::RasterTriangle;

/// Triangles addressed by `u32` ids that increase in submission order.
pub trait TriangleList {
    fn get(&self, id: u32) -> &RasterTriangle;
    /// Every triangle with its id, in submission order.
    fn for_each(&self, f: impl FnMut(u32, &RasterTriangle));
}

impl TriangleList for [RasterTriangle] {
    #[inline]
    fn get(&self, id: u32) -> &RasterTriangle {
        &self[id as usize]
    }

    fn for_each(&self, mut f: impl FnMut(u32, &RasterTriangle)) {
        for (i, t) in self.iter().enumerate() {
            f(i as u32, t);
        }
    }
}

impl TriangleList for Vec<RasterTriangle> {
    #[inline]
    fn get(&self, id: u32) -> &RasterTriangle {
        &self[id as usize]
    }

    fn for_each(&self, f: impl FnMut(u32, &RasterTriangle)) {
        self.as_slice().for_each(f)
    }
}

/// Bits of an id that index within a chunk.
const INDEX_BITS: u32 = 16;
/// Most triangles one chunk may hold.
pub const MAX_CHUNK_LEN: usize = 1 << INDEX_BITS;
/// Most chunks (the all-ones id stays free: the tile's "no triangle").
pub const MAX_CHUNKS: usize = (1 << (32 - INDEX_BITS)) - 1;

/// Set-up's chunks, in submission order.
#[derive(Debug, Default)]
pub struct Chunked {
    chunks: Vec<Vec<RasterTriangle>>,
}

impl Chunked {
    /// Panics when a chunk or the chunk count exceeds [`MAX_CHUNK_LEN`] / [`MAX_CHUNKS`]:
    /// the renderer sizes its set-up work so that they cannot.
    pub fn new(chunks: Vec<Vec<RasterTriangle>>) -> Chunked {
        assert!(chunks.len() <= MAX_CHUNKS, "{} set-up chunks", chunks.len());
        assert!(chunks.iter().all(|c| c.len() <= MAX_CHUNK_LEN), "a set-up chunk is too long");
        Chunked { chunks }
    }

    pub fn len(&self) -> usize {
        self.chunks.iter().map(Vec::len).sum()
    }

    pub fn is_empty(&self) -> bool {
        self.chunks.iter().all(Vec::is_empty)
    }

    pub fn chunks(&self) -> &[Vec<RasterTriangle>] {
        &self.chunks
    }

    /// The chunks back, emptied but with their allocations, for the next frame's set-up.
    pub fn into_empty_chunks(self) -> Vec<Vec<RasterTriangle>> {
        let mut chunks = self.chunks;
        // Plain data (nothing to drop): each clear is constant time.
        chunks.iter_mut().for_each(Vec::clear);
        chunks
    }

    /// The id of triangle `index` of chunk `chunk`.
    #[inline]
    pub fn id(chunk: usize, index: usize) -> u32 {
        ((chunk as u32) << INDEX_BITS) | index as u32
    }
}

impl TriangleList for Chunked {
    #[inline]
    fn get(&self, id: u32) -> &RasterTriangle {
        &self.chunks[(id >> INDEX_BITS) as usize][(id & (MAX_CHUNK_LEN as u32 - 1)) as usize]
    }

    fn for_each(&self, mut f: impl FnMut(u32, &RasterTriangle)) {
        for (c, chunk) in self.chunks.iter().enumerate() {
            for (i, t) in chunk.iter().enumerate() {
                f(Chunked::id(c, i), t);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::raster::setup::{setup_triangle, Cull, DrawSetup, Viewport};
    use glam::Vec4;

    fn triangle(n: u32) -> RasterTriangle {
        let mut out = Vec::new();
        let v = |x: f32, y: f32| Vec4::new(x, y, 0.0, 1.0);
        let viewport = Viewport { width: 8, height: 8 };
        let d = DrawSetup { viewport: &viewport, cull: Cull::None, mirrored: false, draw: 0 };
        setup_triangle([v(-0.5, -0.5), v(0.5, -0.5), v(0.0, 0.5)], &d, [n, n, n], &mut out);
        out[0]
    }

    #[test]
    fn ids_increase_in_submission_order_and_address_their_triangle() {
        let chunks = vec![vec![triangle(0), triangle(1)], vec![], vec![triangle(2)]];
        let list = Chunked::new(chunks);
        assert_eq!(list.len(), 3);
        let mut seen = Vec::new();
        list.for_each(|id, t| seen.push((id, t.vertices[0])));
        assert_eq!(seen.iter().map(|s| s.1).collect::<Vec<_>>(), [0, 1, 2]);
        assert!(seen.windows(2).all(|w| w[0].0 < w[1].0));
        for (id, n) in seen {
            assert_eq!(list.get(id).vertices[0], n);
        }
    }
}
