//! Colour values and the sRGB transfer functions.
//!
//! Scene files hold colours as sRGB-encoded values (hex strings or float triples), exactly as a
//! colour picker shows them. The `textbook` model uses those numbers as given; the `threejs`
//! model decodes them to linear with [`srgb_to_linear`] and encodes the lit result with
//! [`linear_to_srgb`], whose exponent is three.js's literal `0.41666` (SHADING.md §T1.3, §T5).

use glam::Vec3;

/// An RGB triple. What it means (sRGB-encoded or linear) is said where it is stored.
pub type Rgb = Vec3;

/// sRGB EOTF (decode), as three.js's CPU-side `SRGBToLinear`.
pub fn srgb_to_linear(c: f32) -> f32 {
    let c = c as f64;
    let l = if c < 0.04045 { c * 0.0773993808 } else { (c * 0.9478672986 + 0.0521327014).powf(2.4) };
    l as f32
}

/// sRGB OETF (encode), as three.js's shader `sRGBTransferOETF`: not clamped, exponent 0.41666.
/// The power is the shading models' own ([`crate::shading::transcendental::pow`]), not libm's,
/// so the byte table built from this is the same on every CPU.
pub fn linear_to_srgb(c: f32) -> f32 {
    if c <= 0.0031308 {
        c * 12.92
    } else {
        1.055 * crate::shading::transcendental::pow(c, 0.41666) - 0.055
    }
}

/// Decodes each channel of an sRGB-encoded triple.
pub fn srgb_to_linear_rgb(c: Rgb) -> Rgb {
    Vec3::new(srgb_to_linear(c.x), srgb_to_linear(c.y), srgb_to_linear(c.z))
}

/// The 8-bit quantisation used everywhere: clip to [0, 1], then `floor(255·c + 0.5)`.
/// A non-finite value quantises to 0 (the renderer counts such pixels separately).
///
/// Branch-free and without a float-to-int cast, so that a loop over lanes (the textbook
/// model's encode) runs in vectors: Rust's saturating `as u8` was compiled lane by lane there.
/// `t = 255·c + 0.5` lies in [0.5, 255.5]; adding and subtracting 1.5·2²³ rounds it to the
/// nearest integer, one step down where that went past `t` makes it the floor, and the
/// integer is then the low byte of `floor + 1.5·2²³`'s bit pattern (all exact in that range).
#[inline(always)]
pub fn quantize_u8(c: f32) -> u8 {
    const ROUND_MAGIC: f32 = 12_582_912.0;
    let t = c.clamp(0.0, 1.0) * 255.0 + 0.5;
    let nearest = (t + ROUND_MAGIC) - ROUND_MAGIC;
    let floor = if nearest > t { nearest - 1.0 } else { nearest };
    let byte = (floor + ROUND_MAGIC).to_bits() as u8;
    if c.is_finite() {
        byte
    } else {
        0
    }
}

/// The 8-bit result of the sRGB encode, `quantize_u8(linear_to_srgb(c))`, without a `powf` per
/// channel: for every byte b the table holds the smallest f32 whose encoded, quantised value
/// is ≥ b, found once by bisection over f32 bit patterns with the very same functions. The
/// lookup then returns exactly what the direct computation returns, because the encode is
/// monotonic; a test checks it on every f32 from 0 to 1.
pub struct SrgbBytes {
    /// `thresholds[b]`: the smallest value of byte b + 1; `thresholds[255] = ∞` (what the
    /// buckets are made of; kept for the tests).
    #[cfg(test)]
    thresholds: [f32; 256],
    /// Per bucket of 2¹⁶ f32 bit patterns below 1.0: `start·2¹⁶ + (2¹⁶ − offset)`, where
    /// `start` is the byte at the bucket's start and `offset` where the bucket's threshold
    /// (`thresholds[start]`) lies in it, counted in bit patterns from its start — 2¹⁶ when it
    /// lies beyond. A bucket spans 1/128 of an octave, where the encoded value moves by less
    /// than one byte (at most 0.88 of one, just below 1.0), so it holds at most one threshold;
    /// and non-negative floats order as their bit patterns, so `c` in the bucket is at or above
    /// the threshold exactly when its own offset (its low 16 bits) is at least `offset`, which
    /// is when adding it to the entry carries into the byte: a lookup is one 32-bit load, an
    /// add and a shift (in SIMD lanes, one 32-bit gather).
    buckets: Box<[u32; BUCKETS]>,
}

/// f32 bit patterns per bucket of [`SrgbBytes::buckets`].
const BUCKET_SHIFT: u32 = 16;
/// Buckets below 1.0.
const BUCKETS: usize = (0x3F80_0000u32 >> BUCKET_SHIFT) as usize;
const _: () = assert!(1f32.to_bits() == 0x3F80_0000);

impl SrgbBytes {
    /// The shared table (computed on first use: ~8k `powf` calls).
    pub fn get() -> &'static SrgbBytes {
        static TABLE: std::sync::OnceLock<SrgbBytes> = std::sync::OnceLock::new();
        TABLE.get_or_init(SrgbBytes::build)
    }

    fn build() -> SrgbBytes {
        let direct = |bits: u32| quantize_u8(linear_to_srgb(f32::from_bits(bits)));
        let mut thresholds = [f32::INFINITY; 256];
        for (i, t) in thresholds[..255].iter_mut().enumerate() {
            let b = i as u8 + 1;
            // Smallest non-negative f32 (ordered by bit pattern) with direct(bits) ≥ b.
            let (mut lo, mut hi) = (0u32, 1f32.to_bits());
            while lo < hi {
                let mid = lo + (hi - lo) / 2;
                if direct(mid) >= b {
                    hi = mid;
                } else {
                    lo = mid + 1;
                }
            }
            *t = f32::from_bits(lo);
        }
        let mut buckets = Box::new([0u32; BUCKETS]);
        for (k, bucket) in buckets.iter_mut().enumerate() {
            let first = (k as u32) << BUCKET_SHIFT;
            // At most 255: thresholds[255] = ∞ is never ≤ a bucket's start.
            let start = thresholds.partition_point(|&t| t <= f32::from_bits(first));
            // Above 0: a threshold at the bucket's first bit pattern is counted in `start`.
            let offset = (thresholds[start].to_bits() - first).min(1 << BUCKET_SHIFT);
            *bucket = ((start as u32) << BUCKET_SHIFT) + ((1 << BUCKET_SHIFT) - offset);
        }
        SrgbBytes {
            #[cfg(test)]
            thresholds,
            buckets,
        }
    }

    /// `quantize_u8(linear_to_srgb(c))` for a finite `c`. Branch-free, so a loop over
    /// channels vectorises.
    #[inline(always)]
    pub fn byte(&self, c: f32) -> u8 {
        // Negative values, NaN and values ≥ 1 land past the last bucket; the selects below
        // give them their bytes.
        let bits = c.to_bits();
        let entry = self.buckets[((bits >> BUCKET_SHIFT) as usize).min(BUCKETS - 1)];
        // The start byte, plus one where the low bits reach the threshold's offset (the sum
        // of the two parts below 2¹⁶ is below 2¹⁷, so it carries at most one).
        let b = ((entry + (bits & ((1 << BUCKET_SHIFT) - 1))) >> BUCKET_SHIFT) as u8;
        // Zero, negative values and NaN encode to ≤ 0 (or are written black by the caller).
        let b = if c >= 1.0 { 255 } else { b };
        if c > 0.0 {
            b
        } else {
            0
        }
    }
}

/// Parses `#rrggbb` (case-insensitive) into an sRGB-encoded triple in 0–1.
pub fn parse_hex(s: &str) -> Option<Rgb> {
    let hex = s.strip_prefix('#')?;
    if hex.len() != 6 || !hex.bytes().all(|b| b.is_ascii_hexdigit()) {
        return None;
    }
    let v = u32::from_str_radix(hex, 16).ok()?;
    Some(from_hex_u32(v))
}

/// A 24-bit `0xRRGGBB` integer (three.js JSON) as an sRGB-encoded triple in 0–1.
pub fn from_hex_u32(v: u32) -> Rgb {
    Vec3::new(((v >> 16) & 0xff) as f32 / 255.0, ((v >> 8) & 0xff) as f32 / 255.0, (v & 0xff) as f32 / 255.0)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn decode_matches_three_js_reference_values() {
        // SHADING.md §T1.1: 0x80 → 0.2158605, 0x11 → 0.0056054, 0xff → 1.
        assert!((srgb_to_linear(128.0 / 255.0) - 0.2158605).abs() < 1e-6);
        assert!((srgb_to_linear(17.0 / 255.0) - 0.0056054).abs() < 1e-6);
        assert!((srgb_to_linear(1.0) - 1.0).abs() < 1e-6);
    }

    #[test]
    fn every_byte_round_trips_through_decode_and_encode() {
        for b in 0..=255u32 {
            let lin = srgb_to_linear(b as f32 / 255.0);
            assert_eq!(quantize_u8(linear_to_srgb(lin)) as u32, b, "byte {b}");
        }
    }

    #[test]
    fn the_srgb_byte_table_equals_the_direct_encode_on_every_f32_from_0_to_1() {
        let table = SrgbBytes::get();
        let direct = |c: f32| quantize_u8(linear_to_srgb(c));
        // All 1.07·10⁹ of them (a few seconds, on two threads).
        let check = |bits: std::ops::Range<u32>| {
            for b in bits {
                let c = f32::from_bits(b);
                assert_eq!(table.byte(c), direct(c), "at {c:e} (bits {b:#x})");
            }
        };
        let (end, half) = (1f32.to_bits() + 1, 1f32.to_bits() / 2);
        std::thread::scope(|s| {
            s.spawn(|| check(0..half));
            s.spawn(|| check(half..end));
        });
        // And across the range, including out-of-range and negative values.
        let mut x = 0x9e37_79b9u32;
        for _ in 0..200_000 {
            x ^= x << 13;
            x ^= x >> 17;
            x ^= x << 5;
            let c = (x as f32 / u32::MAX as f32) * 1.2 - 0.1;
            assert_eq!(table.byte(c), direct(c), "at {c:e}");
        }
        assert_eq!(table.byte(-0.0), 0);
        assert_eq!(table.byte(7.0), 255);
    }

    #[test]
    fn each_bucket_of_the_byte_table_holds_at_most_one_threshold() {
        // What makes the one-compare lookup exact.
        let table = SrgbBytes::get();
        for (k, &entry) in table.buckets.iter().enumerate() {
            let first = (k as u32) << BUCKET_SHIFT;
            let start = (entry >> BUCKET_SHIFT) as usize;
            // Not counting the bucket's own threshold: the bytes of all values below it.
            assert_eq!(start, table.thresholds.iter().filter(|&&t| t <= f32::from_bits(first)).count(), "bucket {k}");
            // The threshold's offset in the bucket, or 2¹⁶ where it lies beyond.
            let offset = (1 << BUCKET_SHIFT) - (entry & ((1 << BUCKET_SHIFT) - 1));
            let threshold = table.thresholds[start].to_bits();
            if threshold - first < 1 << BUCKET_SHIFT {
                assert_eq!(offset, threshold - first, "bucket {k}");
            } else {
                assert_eq!(offset, 1 << BUCKET_SHIFT, "bucket {k}");
            }
            let end = f32::from_bits(first + (1 << BUCKET_SHIFT) - 1);
            let second = table.thresholds.get(start + 1).copied().unwrap_or(f32::INFINITY);
            assert!(second > end, "bucket {k}");
        }
    }

    #[test]
    fn quantisation_rounds_half_up_and_clips() {
        assert_eq!(quantize_u8(0.5 / 255.0), 1);
        assert_eq!(quantize_u8(1.5), 255);
        assert_eq!(quantize_u8(-0.2), 0);
        assert_eq!(quantize_u8(f32::NAN), 0);
        assert_eq!(quantize_u8(f32::INFINITY), 0);
    }

    /// The branch-free quantisation is `floor(255·c + 0.5)` of the clipped value, as the cast
    /// gives it: on every 61st f32 bit pattern (both signs, every exponent: NaNs, infinities,
    /// subnormals), and on the 8 192 values around each byte's boundary `(b − ½)/255`.
    #[test]
    fn quantisation_is_the_cast_of_the_clipped_value() {
        let cast = |c: f32| if c.is_finite() { (c.clamp(0.0, 1.0) * 255.0 + 0.5) as u8 } else { 0 };
        for bits in (0..=u32::MAX).step_by(61) {
            let c = f32::from_bits(bits);
            assert_eq!(quantize_u8(c), cast(c), "{c:e} ({bits:#x})");
        }
        for b in 1..=255u32 {
            let boundary = ((b as f32 - 0.5) / 255.0).to_bits();
            for bits in boundary - 4096..boundary + 4096 {
                let c = f32::from_bits(bits);
                assert_eq!(quantize_u8(c), cast(c), "{c:e} near byte {b}");
            }
        }
    }

    #[test]
    fn hex_parsing() {
        assert_eq!(parse_hex("#ff8000"), Some(Vec3::new(1.0, 128.0 / 255.0, 0.0)));
        assert_eq!(parse_hex("#FF8000"), parse_hex("#ff8000"));
        assert_eq!(parse_hex("ff8000"), None);
        assert_eq!(parse_hex("#ff80"), None);
        assert_eq!(parse_hex("#gg8000"), None);
    }
}
