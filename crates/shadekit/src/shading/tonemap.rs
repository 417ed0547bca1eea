//! Tone mapping (SHADING.md §T5) and the final encode of the threejs model.
//!
//! Only `none` and `linear` are implemented today; the loaders refuse the other operators with
//! a clear error until they are, so none is ever silently replaced by another.

use crate::scene::ToneMapping;
use glam::Vec3;

/// Applies `op` with `exposure` to a linear colour. Returns `None` for an operator that is not
/// implemented yet.
pub fn tone_map(op: ToneMapping, exposure: f32, c: Vec3) -> Option<Vec3> {
    match op {
        ToneMapping::None => Some(c),
        ToneMapping::Linear => Some((c * exposure).clamp(Vec3::ZERO, Vec3::ONE)),
        _ => None,
    }
}

/// Whether `op` is implemented.
pub fn is_supported(op: ToneMapping) -> bool {
    tone_map(op, 1.0, Vec3::ZERO).is_some()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn linear_scales_by_exposure_and_saturates() {
        assert_eq!(tone_map(ToneMapping::Linear, 2.0, Vec3::new(0.25, 0.75, -1.0)), Some(Vec3::new(0.5, 1.0, 0.0)));
        assert_eq!(tone_map(ToneMapping::None, 2.0, Vec3::splat(3.0)), Some(Vec3::splat(3.0)));
        assert!(!is_supported(ToneMapping::AgX));
    }
}
