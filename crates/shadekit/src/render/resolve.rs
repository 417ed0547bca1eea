//! Resolve: components → the final pixel and each AOV.
//!
//! textbook: `clip(a + d + s + e)` per channel, no transfer function. threejs: the linear sum is
//! tone mapped, sRGB-encoded (exponent 0.41666) and clipped by the 8-bit write. A term AOV is
//! that same chain applied to the term alone; the washout mask marks channels whose sum (linear,
//! before tone mapping) exceeded 1 (SHADING.md §A.4).

use super::pixel::Sample;
use super::prepare::Prepared;
use crate::color::{quantize_u8, SrgbBytes};
use crate::image::Aov;
use crate::scene::LightingModel;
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
        let m = self.mapped(linear);
        match self.model {
            LightingModel::Textbook => bytes(m),
            LightingModel::ThreeJs => {
                let t = SrgbBytes::get();
                [t.byte(m.x), t.byte(m.y), t.byte(m.z)]
            }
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
