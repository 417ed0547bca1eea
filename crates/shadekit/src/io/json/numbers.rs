//! [`Numbers`]: a JSON array of numbers as one flat buffer instead of a tree node per number.
//!
//! The values are kept as f32 while every one of them is exactly an f32 (integers up to 2²⁴,
//! the values of a Float32Array written in full), and the whole buffer widens to f64 at the
//! first that is not; a bit per element records whether it was written as an integer or as a
//! float (`2` or `2.0`), which serde_json tells apart and mesh indices care about. So each
//! element reads back as the [`Number`] serde_json parsed. An integer beyond ±2⁵³ has no exact
//! f64, so [`Numbers::push`] hands it back and the caller keeps that array as ordinary nodes.
//!
//! The one exception is [`Numbers::narrowing`], for an array that its reader only ever reads as
//! f32: there each value is stored as `value as f32` (parsed decimal → f64 → f32, the two
//! roundings of JavaScript storing into a Float32Array), which that reader cannot tell from the
//! f64, unless it overflows f32 (kept exact, so the reader's "too large" error quotes it).

use super::Number;

/// Every integer up to this magnitude (2⁵³) is exact as an f64.
const MAX_EXACT_INTEGER: u64 = 1 << 53;

#[derive(Clone, Debug, PartialEq)]
enum Values {
    F32(Vec<f32>),
    F64(Vec<f64>),
}

/// An array of numbers, each readable exactly as parsed.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct Numbers {
    values: Values,
    /// Values are rounded to f32 (see [`Numbers::narrowing`]).
    narrow: bool,
    /// Bit `i % 64` of word `i / 64` is set when element `i` was written as a float; words past
    /// the end of the vector are all integers.
    floats: Vec<u64>,
}

impl Default for Numbers {
    fn default() -> Self {
        Numbers { values: Values::F32(Vec::new()), narrow: false, floats: Vec::new() }
    }
}

impl Numbers {
    pub fn new() -> Self {
        Self::default()
    }

    /// An array whose reader reads each element only as f32: values are stored rounded to f32
    /// (each reads back as the f64 of that f32), except those too large for an f32.
    pub fn narrowing() -> Self {
        Numbers { narrow: true, ..Self::default() }
    }

    pub fn len(&self) -> usize {
        match &self.values {
            Values::F32(v) => v.len(),
            Values::F64(v) => v.len(),
        }
    }

    /// Appends `n`, or gives it back when it cannot be held exactly (an integer beyond ±2⁵³).
    pub fn push(&mut self, n: Number) -> Result<(), Number> {
        let (x, float) = match n {
            Number::PosInt(u) if u <= MAX_EXACT_INTEGER => (u as f64, false),
            Number::NegInt(i) if i.unsigned_abs() <= MAX_EXACT_INTEGER => (i as f64, false),
            Number::Float(x) => (x, true),
            _ => return Err(n),
        };
        let index = self.len();
        let narrow = x as f32;
        match &mut self.values {
            // `==` also keeps the sign of zero: -0.0 narrows to -0.0.
            Values::F32(v) if f64::from(narrow) == x || (self.narrow && narrow.is_finite()) => v.push(narrow),
            Values::F32(v) => {
                let mut wide = Vec::with_capacity(v.capacity().max(index + 1));
                wide.extend(v.iter().map(|&f| f64::from(f)));
                wide.push(x);
                self.values = Values::F64(wide);
            }
            Values::F64(v) if self.narrow && narrow.is_finite() => v.push(f64::from(narrow)),
            Values::F64(v) => v.push(x),
        }
        if float {
            let word = index / 64;
            if self.floats.len() <= word {
                self.floats.resize(word + 1, 0);
            }
            self.floats[word] |= 1 << (index % 64);
        }
        Ok(())
    }

    /// Element `index` as parsed.
    pub fn get(&self, index: usize) -> Option<Number> {
        let x = match &self.values {
            Values::F32(v) => f64::from(*v.get(index)?),
            Values::F64(v) => *v.get(index)?,
        };
        let float = self.floats.get(index / 64).is_some_and(|w| (w >> (index % 64)) & 1 == 1);
        // An integer element is a whole number within ±2⁵³, so these casts are exact.
        Some(match float {
            true => Number::Float(x),
            false if x >= 0.0 => Number::PosInt(x as u64),
            false => Number::NegInt(x as i64),
        })
    }

    /// The elements in order.
    pub fn iter(&self) -> impl Iterator<Item = Number> + '_ {
        (0..self.len()).filter_map(|i| self.get(i))
    }

    /// Gives back the room a growing buffer kept in reserve.
    pub fn shrink_to_fit(&mut self) {
        match &mut self.values {
            Values::F32(v) => v.shrink_to_fit(),
            Values::F64(v) => v.shrink_to_fit(),
        }
        self.floats.shrink_to_fit();
    }

    /// Bytes of number storage, for tests of compactness.
    #[cfg(test)]
    fn value_bytes(&self) -> usize {
        match &self.values {
            Values::F32(v) => v.len() * 4,
            Values::F64(v) => v.len() * 8,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn numbers(items: &[Number]) -> Numbers {
        let mut n = Numbers::new();
        for &x in items {
            n.push(x).unwrap();
        }
        n
    }

    #[test]
    fn f32_values_stay_4_bytes_until_one_is_not() {
        let mut n = numbers(&[Number::PosInt(3), Number::Float(0.5), Number::NegInt(-7), Number::Float(-0.0)]);
        assert_eq!(n.value_bytes(), 16);
        n.push(Number::Float(0.1)).unwrap();
        assert_eq!(n.value_bytes(), 40);
        let back: Vec<Number> = n.iter().collect();
        assert_eq!(
            back,
            [Number::PosInt(3), Number::Float(0.5), Number::NegInt(-7), Number::Float(-0.0), Number::Float(0.1)]
        );
        assert!(n.get(3).is_some_and(|x| x.as_f64().is_sign_negative()));
        assert_eq!(n.get(5), None);
    }

    #[test]
    fn integers_and_floats_are_told_apart_past_the_first_word() {
        let items: Vec<Number> =
            (0..200).map(|i| if i % 3 == 0 { Number::Float(i as f64) } else { Number::PosInt(i) }).collect();
        let n = numbers(&items);
        assert_eq!(n.iter().collect::<Vec<_>>(), items);
        // Trailing integers after the last float need no flag words.
        let n = numbers(&[Number::Float(1.0), Number::PosInt(1 << 30), Number::PosInt(2)]);
        assert_eq!(n.get(1), Some(Number::PosInt(1 << 30)));
        assert_eq!(n.value_bytes(), 12);
        let n = numbers(&[Number::PosInt((1 << 24) + 1)]);
        assert_eq!(n.value_bytes(), 8);
    }

    #[test]
    fn large_integers() {
        let mut n = Numbers::new();
        assert!(n.push(Number::PosInt(1 << 53)).is_ok());
        assert!(n.push(Number::NegInt(-(1 << 53))).is_ok());
        assert_eq!(n.push(Number::PosInt((1 << 53) + 1)), Err(Number::PosInt((1 << 53) + 1)));
        assert_eq!(n.push(Number::NegInt(i64::MIN)), Err(Number::NegInt(i64::MIN)));
        assert_eq!(n.iter().collect::<Vec<_>>(), [Number::PosInt(1 << 53), Number::NegInt(-(1 << 53))]);
        assert_eq!(n.len(), 2);
    }

    #[test]
    fn narrowing_rounds_to_f32_as_a_float32array_stores() {
        let mut n = Numbers::narrowing();
        for x in [Number::Float(1.301895), Number::PosInt(16_777_217), Number::Float(0.1)] {
            n.push(x).unwrap();
        }
        assert_eq!(n.value_bytes(), 12);
        let expect = [Number::Float(1.301895f32 as f64), Number::PosInt(16_777_216), Number::Float(0.1f32 as f64)];
        assert_eq!(n.iter().collect::<Vec<_>>(), expect);
        // Too large for an f32: kept exact (the array widens), and later values still round.
        n.push(Number::Float(1e39)).unwrap();
        n.push(Number::Float(0.2)).unwrap();
        assert_eq!(n.get(3), Some(Number::Float(1e39)));
        assert_eq!(n.get(4), Some(Number::Float(0.2f32 as f64)));
        assert_eq!(n.get(2), Some(Number::Float(0.1f32 as f64)));
    }
}
