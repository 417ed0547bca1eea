//! A strict reader over a parsed JSON tree (`io/json`) that always knows where it is.
//!
//! The scene file is parsed into a tree first (so syntax errors keep their line and column),
//! then walked with [`At`] (a value plus its RFC 6901 JSON pointer) and [`Obj`] (an object plus
//! its pointer). Every accessor checks the JSON type ("expected a number, found a string"), that
//! numbers are finite (also after narrowing to f32), and the value's range; [`Obj::only`] checks an
//! object against the keys its kind allows, so a typo is an error that names the key instead of
//! a silently ignored field (the native loader's policy; the three.js loader warns about unknown
//! keys instead, as three.js ignores them). Long arrays are read in a loop ([`map_numbers`])
//! that builds an element's pointer only for its error. Errors are [`Invalid`] (pointer +
//! message); the caller attaches the file name. Shared by both JSON loaders. Nothing here panics
//! on any input.

use crate::color::{parse_hex, Rgb};
use crate::io::json::{Array, Json, Object, Value};
use glam::DVec3;

/// A semantic error in the file: where (JSON pointer) and what.
#[derive(Clone, Debug, PartialEq, Eq)]
pub(crate) struct Invalid {
    pub pointer: String,
    pub message: String,
}

pub(crate) type Res<T> = Result<T, Invalid>;

/// Escapes one reference token of a JSON pointer (RFC 6901: `~` → `~0`, `/` → `~1`).
pub(crate) fn escape_token(token: &str) -> String {
    token.replace('~', "~0").replace('/', "~1")
}

/// "a number", "a string", ...: the JSON type of a value, for messages.
pub(crate) fn type_name(value: Value) -> &'static str {
    match value {
        Value::Null => "null",
        Value::Bool(_) => "a boolean",
        Value::Number(_) => "a number",
        Value::String(_) => "a string",
        Value::Array(_) => "an array",
        Value::Object(_) => "an object",
    }
}

/// Formats a list of allowed names for a message: `"a", "b", "c"`.
fn quoted_list(names: &[&str]) -> String {
    names.iter().map(|n| format!("\"{n}\"")).collect::<Vec<_>>().join(", ")
}

/// A value of the file and its JSON pointer.
#[derive(Clone, Debug)]
pub(crate) struct At<'a> {
    pub value: Value<'a>,
    pub pointer: String,
}

impl<'a> At<'a> {
    /// The whole document (pointer `""`).
    pub fn root(json: &'a Json) -> Self {
        At { value: json.value(), pointer: String::new() }
    }

    /// An error at this value.
    pub fn err(&self, message: impl Into<String>) -> Invalid {
        Invalid { pointer: self.pointer.clone(), message: message.into() }
    }

    fn type_err(&self, expected: &str) -> Invalid {
        self.err(format!("expected {expected}, found {}", type_name(self.value)))
    }

    /// The element `index` of an array value (the caller knows it exists).
    pub fn index(&self, index: usize, value: Value<'a>) -> At<'a> {
        At { value, pointer: format!("{}/{index}", self.pointer) }
    }

    /// The element `index` of an array value with its pointer (the array itself if there is none).
    pub fn element(&self, index: usize) -> At<'a> {
        match self.value.as_array().and_then(|a| a.get(index)) {
            Some(value) => self.index(index, value),
            None => self.clone(),
        }
    }

    pub fn object(&self) -> Res<Obj<'a>> {
        match self.value {
            Value::Object(map) => Ok(Obj { map, pointer: self.pointer.clone() }),
            _ => Err(self.type_err("an object")),
        }
    }

    /// The raw elements of an array.
    pub fn array(&self) -> Res<Array<'a>> {
        match self.value {
            Value::Array(items) => Ok(items),
            _ => Err(self.type_err("an array")),
        }
    }

    /// The elements of an array, each with its pointer.
    pub fn items(&self) -> Res<Vec<At<'a>>> {
        Ok(self.array()?.iter().enumerate().map(|(i, v)| self.index(i, v)).collect())
    }

    pub fn bool(&self) -> Res<bool> {
        self.value.as_bool().ok_or_else(|| self.type_err("a boolean"))
    }

    pub fn str(&self) -> Res<&'a str> {
        self.value.as_str().ok_or_else(|| self.type_err("a string"))
    }

    /// A finite number.
    pub fn f64(&self) -> Res<f64> {
        match self.value.as_f64() {
            Some(v) if v.is_finite() => Ok(v),
            Some(_) => Err(self.err("the number is not finite")),
            None => Err(self.type_err("a number")),
        }
    }

    /// A finite number that stays finite as an f32.
    pub fn f32(&self) -> Res<f32> {
        narrow_f32(self.f64()?).map_err(|m| self.err(m))
    }

    /// A finite number satisfying `ok`; `rule` completes "must be ..." in the message.
    pub fn f64_where(&self, ok: impl Fn(f64) -> bool, rule: &str) -> Res<f64> {
        let v = self.f64()?;
        if ok(v) {
            Ok(v)
        } else {
            Err(self.err(format!("must be {rule}, found {v}")))
        }
    }

    /// Like [`At::f64_where`], stored as f32.
    pub fn f32_where(&self, ok: impl Fn(f64) -> bool, rule: &str) -> Res<f32> {
        self.f64_where(ok, rule)?;
        self.f32()
    }

    /// Three finite numbers.
    pub fn vec3(&self) -> Res<DVec3> {
        let [x, y, z] = self.triple()?;
        Ok(DVec3::new(x, y, z))
    }

    /// Three finite numbers that stay finite as f32.
    pub fn triple_f32(&self) -> Res<[f32; 3]> {
        let items = self.array()?;
        if items.len() != 3 {
            return Err(self.err(format!("expected an array of 3 numbers, found {} elements", items.len())));
        }
        let mut out = [0.0f32; 3];
        for (i, v) in items.iter().enumerate() {
            out[i] = self.index(i, v).f32()?;
        }
        Ok(out)
    }

    fn triple(&self) -> Res<[f64; 3]> {
        let items = self.array()?;
        if items.len() != 3 {
            return Err(self.err(format!("expected an array of 3 numbers, found {} elements", items.len())));
        }
        let mut out = [0.0; 3];
        for (i, v) in items.iter().enumerate() {
            out[i] = self.index(i, v).f64()?;
        }
        Ok(out)
    }

    /// A colour: `"#rrggbb"` or `[r, g, b]` (finite, ≥ 0, values above 1 allowed), sRGB-encoded
    /// and stored as given.
    pub fn color(&self) -> Res<Rgb> {
        match self.value {
            Value::String(s) => parse_hex(s).ok_or_else(|| {
                self.err(format!("expected a colour \"#rrggbb\" or [r, g, b], found the string \"{s}\""))
            }),
            Value::Array(_) => {
                let items = self.array()?;
                if items.len() != 3 {
                    return Err(self.err(format!("expected a colour [r, g, b], found {} elements", items.len())));
                }
                let mut out = [0.0f32; 3];
                for (i, v) in items.iter().enumerate() {
                    let at = self.index(i, v);
                    out[i] = at.f32_where(|c| c >= 0.0, "a number ≥ 0 (a colour channel)")?;
                }
                Ok(Rgb::from_array(out))
            }
            _ => Err(self.type_err("a colour \"#rrggbb\" or [r, g, b]")),
        }
    }

    /// One of `options` (a string).
    pub fn one_of(&self, options: &[&str]) -> Res<&'a str> {
        let s = self.str()?;
        if options.contains(&s) {
            Ok(s)
        } else {
            Err(self.err(format!("expected one of {}, found \"{s}\"", quoted_list(options))))
        }
    }

    /// A segment count as three.js takes it: a finite number ≥ 0, floored.
    pub fn segments(&self) -> Res<u32> {
        let v = self.f64_where(|v| v >= 0.0, "a non-negative number (a segment count)")?;
        let floored = v.floor();
        if floored > u32::MAX as f64 {
            return Err(self.err(format!("{v} is too large for a segment count")));
        }
        Ok(floored as u32)
    }

    /// A whole number ≥ 1 (an image dimension, for example).
    pub fn positive_integer(&self) -> Res<u64> {
        let v = self.f64()?;
        if v.fract() != 0.0 || v < 1.0 {
            return Err(self.err(format!("must be a positive whole number, found {v}")));
        }
        if v > u64::MAX as f64 {
            return Err(self.err(format!("{v} is too large")));
        }
        Ok(v as u64)
    }
}

/// An object of the file and its JSON pointer.
#[derive(Clone, Debug)]
pub(crate) struct Obj<'a> {
    pub map: &'a Object,
    pub pointer: String,
}

impl<'a> Obj<'a> {
    /// An error at this object.
    pub fn err(&self, message: impl Into<String>) -> Invalid {
        Invalid { pointer: self.pointer.clone(), message: message.into() }
    }

    /// Rejects every key not in `allowed`; the error points at the first unknown key.
    pub fn only(&self, allowed: &[&str]) -> Res<()> {
        self.only_with(allowed, |_| None)
    }

    /// As [`Obj::only`], with `hint` giving a better message for keys that are known elsewhere
    /// (e.g. `specular` on a Lambert material).
    pub fn only_with(&self, allowed: &[&str], hint: impl Fn(&str) -> Option<String>) -> Res<()> {
        for key in self.map.keys() {
            if !allowed.contains(&key) {
                let pointer = self.key_pointer(key);
                let message = hint(key)
                    .unwrap_or_else(|| format!("unknown key \"{key}\" (allowed here: {})", quoted_list(allowed)));
                return Err(Invalid { pointer, message });
            }
        }
        Ok(())
    }

    fn key_pointer(&self, key: &str) -> String {
        format!("{}/{}", self.pointer, escape_token(key))
    }

    pub fn get(&self, key: &str) -> Option<At<'a>> {
        self.map.get(key).map(|value| At { value: value.value(), pointer: self.key_pointer(key) })
    }

    /// A required field.
    pub fn req(&self, key: &str) -> Res<At<'a>> {
        self.get(key).ok_or_else(|| self.err(format!("missing required field \"{key}\"")))
    }

    /// `f(field)` when the field is present.
    pub fn opt<T>(&self, key: &str, f: impl FnOnce(&At<'a>) -> Res<T>) -> Res<Option<T>> {
        self.get(key).map(|at| f(&at)).transpose()
    }

    pub fn f64_or(&self, key: &str, default: f64) -> Res<f64> {
        Ok(self.opt(key, At::f64)?.unwrap_or(default))
    }

    pub fn bool_or(&self, key: &str, default: bool) -> Res<bool> {
        Ok(self.opt(key, At::bool)?.unwrap_or(default))
    }

    pub fn vec3_or(&self, key: &str, default: DVec3) -> Res<DVec3> {
        Ok(self.opt(key, At::vec3)?.unwrap_or(default))
    }

    pub fn color_or(&self, key: &str, default: Rgb) -> Res<Rgb> {
        Ok(self.opt(key, At::color)?.unwrap_or(default))
    }

    /// A string field that must be one of `options`.
    pub fn one_of_or(&self, key: &str, options: &[&str], default: &'a str) -> Res<&'a str> {
        Ok(self.opt(key, |at| at.one_of(options))?.unwrap_or(default))
    }

    /// The `type` field, which must be one of `types`.
    pub fn kind(&self, types: &[&str]) -> Res<&'a str> {
        self.req("type")?.one_of(types)
    }
}

/// A finite number as an f32, or why it is not one.
fn narrow_f32(v: f64) -> Result<f32, String> {
    let narrow = v as f32;
    if narrow.is_finite() {
        Ok(narrow)
    } else {
        Err(format!("{v} is too large (numbers are stored as 32-bit floats)"))
    }
}

/// Every element of an array as a finite number, passed through `read` (the value to keep, or
/// why the number does not fit); the pointer of a bad element names it.
pub(crate) fn map_numbers<T>(at: &At, mut read: impl FnMut(f64) -> Result<T, String>) -> Res<Vec<T>> {
    let items = at.array()?;
    let mut out = Vec::with_capacity(items.len());
    for (i, v) in items.iter().enumerate() {
        let kept = match v.as_f64() {
            Some(x) if x.is_finite() => read(x),
            // Not a number, or not finite: the element's own reader says which.
            _ => return Err(at.index(i, v).f64().err().unwrap_or_else(|| at.index(i, v).err("invalid number"))),
        };
        match kept {
            Ok(x) => out.push(x),
            Err(message) => return Err(at.index(i, v).err(message)),
        }
    }
    Ok(out)
}

/// A flat array of finite numbers, narrowed to f32; the pointer of a bad element names it.
pub(crate) fn flat_f32(at: &At) -> Res<Vec<f32>> {
    map_numbers(at, narrow_f32)
}

/// A flat array of whole numbers in `0..=u32::MAX` (mesh indices).
pub(crate) fn flat_u32(at: &At) -> Res<Vec<u32>> {
    let items = at.array()?;
    let mut out = Vec::with_capacity(items.len());
    for (i, v) in items.iter().enumerate() {
        match v.as_number().and_then(|n| n.as_u64()) {
            Some(x) if x <= u32::MAX as u64 => out.push(x as u32),
            Some(x) => return Err(at.index(i, v).err(format!("index {x} is too large"))),
            None => {
                let el = at.index(i, v);
                return Err(match v.as_f64() {
                    Some(x) => el.err(format!("expected a non-negative whole number, found {x}")),
                    None => el.type_err("a non-negative whole number"),
                });
            }
        }
    }
    Ok(out)
}

/// An OrthographicCamera's `left`, `right`, `top`, `bottom` (three.js defaults ±1), which must
/// span a non-empty rectangle. Both scene formats name them alike.
pub(crate) fn orthographic_extents(o: &Obj) -> Res<(f64, f64, f64, f64)> {
    let left = o.f64_or("left", -1.0)?;
    let right = o.f64_or("right", 1.0)?;
    let top = o.f64_or("top", 1.0)?;
    let bottom = o.f64_or("bottom", -1.0)?;
    if left == right {
        return Err(o.err(format!("left and right must differ (both are {left})")));
    }
    if top == bottom {
        return Err(o.err(format!("top and bottom must differ (both are {top})")));
    }
    Ok((left, right, top, bottom))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::io::json::parse::{from_str, EXACT};

    fn j(text: &str) -> Json {
        from_str(text, EXACT).unwrap()
    }

    fn at(v: &Json) -> At<'_> {
        At { value: v.value(), pointer: "/x".into() }
    }

    #[test]
    fn pointer_tokens_are_escaped() {
        assert_eq!(escape_token("a/b~c"), "a~1b~0c");
        let v = j(r#"{"a/b": 1, "ok": 2}"#);
        let o = At::root(&v).object().unwrap();
        let e = o.only(&["ok"]).unwrap_err();
        assert_eq!(e.pointer, "/a~1b");
        assert!(e.message.contains("unknown key \"a/b\""), "{}", e.message);
        assert!(e.message.contains("\"ok\""), "{}", e.message);
    }

    #[test]
    fn wrong_types_name_both_types() {
        let v = j(r#""5""#);
        let e = at(&v).f64().unwrap_err();
        assert_eq!(e.message, "expected a number, found a string");
        assert_eq!(e.pointer, "/x");
        let v = j(r#"[1, 2]"#);
        assert_eq!(at(&v).object().unwrap_err().message, "expected an object, found an array");
        let v = j(r#"null"#);
        assert_eq!(at(&v).bool().unwrap_err().message, "expected a boolean, found null");
    }

    #[test]
    fn f32_overflow_is_an_error() {
        let v = j(r#"1e300"#);
        assert!(at(&v).f64().is_ok());
        assert!(at(&v).f32().unwrap_err().message.contains("too large"));
    }

    #[test]
    fn colours_hex_and_triples() {
        let v = j(r##""#ff0000""##);
        assert_eq!(at(&v).color().unwrap(), Rgb::new(1.0, 0.0, 0.0));
        let v = j(r#"[0.5, 2.0, 0]"#);
        assert_eq!(at(&v).color().unwrap(), Rgb::new(0.5, 2.0, 0.0));
        let v = j(r#"[0.5, -0.1, 0]"#);
        let e = at(&v).color().unwrap_err();
        assert_eq!(e.pointer, "/x/1");
        let v = j(r#""red""#);
        assert!(at(&v).color().is_err());
        let v = j(r#"[1, 1]"#);
        assert!(at(&v).color().is_err());
        let v = j(r#"7"#);
        assert!(at(&v).color().unwrap_err().message.contains("found a number"));
    }

    #[test]
    fn segments_floor_and_reject_negatives() {
        assert_eq!(at(&j(r#"7.9"#)).segments().unwrap(), 7);
        assert_eq!(at(&j(r#"0"#)).segments().unwrap(), 0);
        assert!(at(&j(r#"-1"#)).segments().is_err());
        assert!(at(&j(r#"1e20"#)).segments().is_err());
        assert!(at(&j(r#""3""#)).segments().is_err());
    }

    #[test]
    fn positive_integers() {
        assert_eq!(at(&j(r#"800"#)).positive_integer().unwrap(), 800);
        assert!(at(&j(r#"0"#)).positive_integer().is_err());
        assert!(at(&j(r#"1.5"#)).positive_integer().is_err());
        assert!(at(&j(r#"-3"#)).positive_integer().is_err());
    }

    #[test]
    fn vectors_need_three_numbers() {
        assert_eq!(at(&j(r#"[1, 2, 3]"#)).vec3().unwrap(), DVec3::new(1.0, 2.0, 3.0));
        assert!(at(&j(r#"[1, 2]"#)).vec3().is_err());
        let e = at(&j(r#"[1, "2", 3]"#)).vec3().unwrap_err();
        assert_eq!(e.pointer, "/x/1");
    }

    #[test]
    fn one_of_lists_the_options() {
        let e = at(&j(r#""fancy""#)).one_of(&["flat", "phong"]).unwrap_err();
        assert_eq!(e.message, "expected one of \"flat\", \"phong\", found \"fancy\"");
    }

    #[test]
    fn required_and_optional_fields() {
        let v = j(r#"{"a": 1}"#);
        let o = at(&v).object().unwrap();
        assert_eq!(o.f64_or("a", 5.0).unwrap(), 1.0);
        assert_eq!(o.f64_or("b", 5.0).unwrap(), 5.0);
        let e = o.req("b").unwrap_err();
        assert_eq!(e.pointer, "/x");
        assert!(e.message.contains("missing required field \"b\""));
    }

    #[test]
    fn flat_arrays_point_at_the_bad_element() {
        let v = j(r#"[0, 1, 2.5]"#);
        assert_eq!(flat_f32(&at(&v)).unwrap(), vec![0.0, 1.0, 2.5]);
        let e = flat_u32(&at(&v)).unwrap_err();
        assert_eq!(e.pointer, "/x/2");
        let v = j(r#"[0, -1]"#);
        assert_eq!(flat_u32(&at(&v)).unwrap_err().pointer, "/x/1");
        let v = j(r#"[0, "a"]"#);
        let e = flat_f32(&at(&v)).unwrap_err();
        assert_eq!(e.pointer, "/x/1");
        assert_eq!(e.message, "expected a number, found a string");
        let v = j(r#"[0, 1e300]"#);
        assert!(flat_f32(&at(&v)).unwrap_err().message.contains("too large"));
    }

    #[test]
    fn compact_number_arrays_read_like_any_other() {
        let v = j("[0.5, 1, 1e300, 2]");
        assert!(matches!(v, Json::Numbers(_)), "{v:?}");
        let e = flat_f32(&at(&v)).unwrap_err();
        assert_eq!(e.pointer, "/x/2");
        assert!(e.message.contains("too large"), "{}", e.message);
        assert_eq!(at(&v).element(1).f64().unwrap(), 1.0);
        assert_eq!(at(&v).element(1).pointer, "/x/1");
        assert_eq!(at(&v).element(9).pointer, "/x");
        let items = at(&v).items().unwrap();
        assert_eq!(items.iter().map(|a| a.pointer.as_str()).collect::<Vec<_>>(), ["/x/0", "/x/1", "/x/2", "/x/3"]);
        assert_eq!(at(&v).object().unwrap_err().message, "expected an object, found an array");
        assert_eq!(
            map_numbers(&at(&v), |x| if x < 2.0 { Ok(x) } else { Err(format!("{x} is big")) }).unwrap_err().pointer,
            "/x/2"
        );
    }

    #[test]
    fn compact_index_arrays_stay_exact_integers() {
        let big = j("[0, 16777217, 4294967295]");
        assert_eq!(flat_u32(&at(&big)).unwrap(), [0, 16_777_217, u32::MAX]);
        // Written as a float, a whole number is still not an index (as with serde_json's Value).
        let e = flat_u32(&at(&j("[0, 1, 3.0, 4]"))).unwrap_err();
        assert_eq!(e.pointer, "/x/2");
        assert_eq!(e.message, "expected a non-negative whole number, found 3");
        let e = flat_u32(&at(&j("[0, 4294967296]"))).unwrap_err();
        assert_eq!((e.pointer.as_str(), e.message.as_str()), ("/x/1", "index 4294967296 is too large"));
        let e = flat_u32(&at(&j("[0, 18446744073709551615]"))).unwrap_err();
        assert_eq!(e.message, "index 18446744073709551615 is too large");
    }

    #[test]
    fn nested_and_mixed_arrays_point_at_the_element() {
        let v = j(r#"{"m": [[1, 2], [3, "x"], {"k": [true]}]}"#);
        let m = At::root(&v).object().unwrap().req("m").unwrap();
        let rows = m.items().unwrap();
        assert_eq!(flat_f32(&rows[0]).unwrap(), [1.0, 2.0]);
        let e = flat_f32(&rows[1]).unwrap_err();
        assert_eq!((e.pointer.as_str(), e.message.as_str()), ("/m/1/1", "expected a number, found a string"));
        let k = rows[2].object().unwrap().req("k").unwrap();
        assert_eq!(flat_f32(&k).unwrap_err().pointer, "/m/2/k/0");
        assert_eq!(m.element(1).element(0).f64().unwrap(), 3.0);
    }
}
