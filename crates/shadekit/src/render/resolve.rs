//! Resolve: components → the final pixel and each AOV.
//!
//! textbook: `clip(a + d + s + e)` per channel, no transfer function. threejs: the linear sum is
//! tone mapped, sRGB-encoded (exponent 0.41666) and clipped by the 8-bit write. A term AOV is
//! that same chain applied to the term alone; the washout mask marks channels whose sum (linear,
//! before tone mapping) exceeded 1 (SHADING.md §A.4).

use super::pixel::{LitBatch, Sample};
use super::prepare::Prepared;
use crate::color::{quantize_u8, SrgbBytes};
use crate::image::Aov;
use crate::scene::{LightingModel, ToneMapping};
use crate::shading::lanes::{simd_dispatch, BATCH};
use crate::shading::tonemap;
use crate::shading::tonemap::tone_map;
use glam::Vec3;

/// The final value of one pixel.
pub struct Resolved {
    pub color: [u8; 3],
    /// The final colour before encoding (tone mapped, not clipped): the EXR's value.
    pub linear: Vec3,
    pub finite: bool,
}

/// One AOV's value at a pixel.
pub enum AovValue {
    Rgb([u8; 3]),
    Gray16(u16),
}

#[inline(always)]
fn bytes(c: Vec3) -> [u8; 3] {
    [quantize_u8(c.x), quantize_u8(c.y), quantize_u8(c.z)]
}

impl Prepared<'_> {
    /// The output chain after lighting: tone map (threejs), then the value before encoding.
    fn mapped(&self, linear: Vec3) -> Vec3 {
        match self.model {
            LightingModel::Textbook => linear,
            LightingModel::ThreeJs => tone_map(self.tone_mapping, self.exposure, linear).unwrap_or(linear),
        }
    }

    /// The 8-bit output of a linear value: textbook clips the value as it is; threejs
    /// sRGB-encodes the tone-mapped value (through the exact byte table) and clips.
    #[inline]
    pub fn output_bytes(&self, linear: Vec3) -> [u8; 3] {
        self.encoding().apply(SrgbBytes::get(), linear)
    }

    /// The output chain of this frame, decided once.
    fn encoding(&self) -> Encoding {
        debug_assert!(self.model == LightingModel::Textbook || tonemap::is_supported(self.tone_mapping));
        match (self.model, self.tone_mapping) {
            (LightingModel::Textbook, _) => Encoding::Clip,
            // prepare refuses the tone mappings tonemap.rs does not implement (none, linear).
            (LightingModel::ThreeJs, ToneMapping::Linear) => Encoding::LinearSrgb(self.exposure),
            (LightingModel::ThreeJs, _) => Encoding::Srgb,
        }
    }

    pub fn resolve(&self, s: &Sample) -> Resolved {
        let sum = s.components.sum();
        let finite = sum.is_finite();
        let color = if finite { self.output_bytes(sum) } else { [0; 3] };
        Resolved { color, linear: self.mapped(sum), finite }
    }

    /// The value of `aov` at a shaded pixel (only computed when asked for).
    pub fn resolve_aov(&self, aov: Aov, s: &Sample) -> AovValue {
        let c = &s.components;
        let term = |t: Vec3| AovValue::Rgb(self.output_bytes(t));
        match aov {
            Aov::Ambient => term(c.ambient),
            Aov::Diffuse => term(c.diffuse),
            Aov::Specular => term(c.specular),
            Aov::Emissive => term(c.emissive),
            Aov::Normal => AovValue::Rgb(bytes(s.normal * 0.5 + Vec3::splat(0.5))),
            Aov::Washout => {
                let sum = c.sum();
                let over = |v: f32| if v > 1.0 { 255 } else { 0 };
                AovValue::Rgb([over(sum.x), over(sum.y), over(sum.z)])
            }
            Aov::Depth => {
                let depth = ((s.view_depth - self.near) / (self.far - self.near)).clamp(0.0, 1.0);
                AovValue::Gray16((depth * 65535.0 + 0.5) as u16)
            }
        }
    }

    /// The 8-bit colours of a lit batch's lanes into `out` (what [`Self::resolve`] gives each
    /// lane's sample, computed for the whole batch at once).
    pub fn encode_lanes(&self, batch: &LitBatch, out: &mut LaneBytes) {
        encode_lanes(batch, self.encoding(), SrgbBytes::get(), out);
    }

    /// Background pixels show the background colour exactly (three.js clears to the hex).
    pub fn background_bytes(&self) -> [u8; 3] {
        bytes(self.background)
    }

    /// The background as a linear value for the EXR.
    pub fn background_linear(&self) -> Vec3 {
        match self.model {
            LightingModel::Textbook => self.background,
            LightingModel::ThreeJs => crate::color::srgb_to_linear_rgb(self.background),
        }
    }
}

/// A lit batch's resolved colours, packed RGB lane after lane as the image stores them (so a
/// run's pixels are one copy), and whether each lane's sum is finite (a non-finite lane is
/// black). `rgb` has a tile row's bytes past the last lane, so that a copy of a tile row's
/// length from any lane stays in bounds (the masked copies of `copy_runs` read that much).
pub struct LaneBytes {
    pub rgb: [u8; LANE_BYTES],
    pub finite: [bool; BATCH],
}

/// [`LaneBytes::rgb`]'s length: the lanes' bytes and a tile row's after them.
pub const LANE_BYTES: usize = 3 * BATCH + 3 * crate::raster::TILE_SIZE as usize;

impl Default for LaneBytes {
    fn default() -> Self {
        LaneBytes { rgb: [0; LANE_BYTES], finite: [false; BATCH] }
    }
}

/// The output chains of [`Prepared::output_bytes`].
#[derive(Clone, Copy)]
enum Encoding {
    /// textbook: clip and quantise.
    Clip,
    /// threejs, no tone mapping: sRGB encode.
    Srgb,
    /// threejs, linear tone mapping with this exposure, then the sRGB encode.
    LinearSrgb(f32),
}

impl Encoding {
    /// The bytes of a linear value.
    #[inline(always)]
    fn apply(self, table: &SrgbBytes, c: Vec3) -> [u8; 3] {
        let srgb = |c: Vec3| [table.byte(c.x), table.byte(c.y), table.byte(c.z)];
        match self {
            Encoding::Clip => bytes(c),
            Encoding::Srgb => srgb(c),
            Encoding::LinearSrgb(exposure) => srgb(tone_map(ToneMapping::Linear, exposure, c).unwrap_or(c)),
        }
    }
}

simd_dispatch! {
    /// The loop of [`Prepared::encode_lanes`]: the same operations as the pixel-at-a-time chain
    /// (the components' sum in three.js's order, the tone map, the exact byte table), branch-free
    /// per lane.
    fn encode_lanes(batch: &LitBatch, encoding: Encoding, table: &SrgbBytes, out: &mut LaneBytes) {
        // One loop per chain, so the choice is made once and not per lane.
        match encoding {
            Encoding::Clip => encode_each(batch, out, |c| Encoding::Clip.apply(table, c)),
            Encoding::Srgb => encode_each(batch, out, |c| Encoding::Srgb.apply(table, c)),
            Encoding::LinearSrgb(e) => encode_each(batch, out, |c| Encoding::LinearSrgb(e).apply(table, c)),
        }
    }
}

#[inline(always)]
fn encode_each(batch: &LitBatch, out: &mut LaneBytes, encode: impl Fn(Vec3) -> [u8; 3]) {
    match batch.sums() {
        Some(sums) => encode_sums(|i| sums.get(i), out, encode),
        None => encode_sums(|i| batch.components(i).sum(), out, encode),
    }
}

/// [`encode_each`]'s loop, given each lane's sum of its terms.
#[inline(always)]
fn encode_sums(sum: impl Fn(usize) -> Vec3, out: &mut LaneBytes, encode: impl Fn(Vec3) -> [u8; 3]) {
    for i in 0..BATCH {
        let sum = sum(i);
        let finite = sum.is_finite();
        let rgb = encode(sum);
        out.finite[i] = finite;
        for (c, &byte) in rgb.iter().enumerate() {
            out.rgb[3 * i + c] = if finite { byte } else { 0 };
        }
    }
}
