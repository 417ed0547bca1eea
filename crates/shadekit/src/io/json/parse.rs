//! Builds a [`Json`] tree as serde_json parses: a `serde` visitor, so serde_json still checks
//! the syntax, the nesting limit and UTF-8, and still gives every error its line and column.
//!
//! Each array starts as a [`Numbers`] and becomes a plain list at its first element that is not
//! a number, so a number never costs a tree node unless it shares an array with something else.
//! The caller's [`F32Rule`] names the arrays that it reads only as f32, from the key and the
//! object's earlier fields (a three.js attribute's `array` after its `"type": "Float32Array"`);
//! those are stored rounded to f32 ([`Numbers::narrowing`]). Each value knows its place as a
//! chain of keys and indices up to the root, spelled out as a JSON pointer only when an object
//! repeats a key: an error here, raised as the repeat is read (a second value for a key is almost
//! always a mistake, and readers disagree on which one wins), so a rule sees each key of an
//! object at most once.

use super::{Json, Number, Numbers, Object};
use crate::io::json_reader::escape_token;
use serde::de::{self, DeserializeSeed, MapAccess, SeqAccess, Visitor};
use std::collections::HashSet;
use std::fmt;

/// Objects up to this many keys look for a repeated key by scanning; larger ones hash.
const SCANNED_KEYS: usize = 16;

/// Whether the value of `key`, the next field of an object after `earlier`, is an array that its
/// reader reads only as f32 (so may be stored rounded to f32).
pub(crate) type F32Rule = fn(earlier: &Earlier, key: &str) -> bool;

/// The rule that keeps every number exact.
pub(crate) const EXACT: F32Rule = |_, _| false;

/// The fields of an object parsed so far, as an [`F32Rule`] sees them.
pub(crate) struct Earlier<'a>(&'a [(String, Json)]);

impl Earlier<'_> {
    /// The value of an earlier field `key` when it is a string.
    pub fn str(&self, key: &str) -> Option<&str> {
        self.0.iter().find(|(k, _)| k == key).and_then(|(_, v)| v.value().as_str())
    }
}

/// Parses a whole document from text.
pub(crate) fn from_str(text: &str, rule: F32Rule) -> serde_json::Result<Json> {
    let mut de = serde_json::Deserializer::from_str(text);
    let json = Seed::root(rule).deserialize(&mut de)?;
    de.end()?;
    Ok(json)
}

/// Parses a whole document from a reader (buffer it: serde_json reads a byte at a time).
pub(crate) fn from_reader(reader: impl std::io::Read, rule: F32Rule) -> serde_json::Result<Json> {
    let mut de = serde_json::Deserializer::from_reader(reader);
    let json = Seed::root(rule).deserialize(&mut de)?;
    de.end()?;
    Ok(json)
}

/// Where a value sits in the document.
#[derive(Clone, Copy)]
enum Place<'p> {
    Root,
    Key(&'p Place<'p>, &'p str),
    Index(&'p Place<'p>, usize),
}

impl Place<'_> {
    /// The RFC 6901 pointer of the place.
    fn pointer(&self) -> String {
        match self {
            Place::Root => String::new(),
            Place::Key(parent, key) => format!("{}/{}", parent.pointer(), escape_token(key)),
            Place::Index(parent, i) => format!("{}/{i}", parent.pointer()),
        }
    }
}

/// What parses one value: its place, the caller's rule, and whether the rule picked it.
struct Seed<'p> {
    place: Place<'p>,
    rule: F32Rule,
    narrow: bool,
}

impl Seed<'_> {
    fn root(rule: F32Rule) -> Self {
        Seed { place: Place::Root, rule, narrow: false }
    }

    /// The error for `key` repeated in this object.
    fn duplicate<E: de::Error>(&self, key: &str) -> E {
        let pointer = Place::Key(&self.place, key).pointer();
        E::custom(format!("duplicate key \"{key}\" (at {pointer})"))
    }
}

impl<'de> DeserializeSeed<'de> for Seed<'_> {
    type Value = Json;

    fn deserialize<D: de::Deserializer<'de>>(self, deserializer: D) -> Result<Json, D::Error> {
        deserializer.deserialize_any(self)
    }
}

impl<'de> Visitor<'de> for Seed<'_> {
    type Value = Json;

    fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
        f.write_str("a JSON value")
    }

    fn visit_unit<E>(self) -> Result<Json, E> {
        Ok(Json::Null)
    }

    fn visit_bool<E>(self, b: bool) -> Result<Json, E> {
        Ok(Json::Bool(b))
    }

    fn visit_u64<E>(self, u: u64) -> Result<Json, E> {
        Ok(Json::Number(Number::PosInt(u)))
    }

    fn visit_i64<E>(self, i: i64) -> Result<Json, E> {
        Ok(Json::Number(if i >= 0 { Number::PosInt(i as u64) } else { Number::NegInt(i) }))
    }

    fn visit_f64<E>(self, x: f64) -> Result<Json, E> {
        Ok(Json::Number(Number::Float(x)))
    }

    fn visit_str<E>(self, s: &str) -> Result<Json, E> {
        Ok(Json::String(s.to_owned()))
    }

    fn visit_string<E>(self, s: String) -> Result<Json, E> {
        Ok(Json::String(s))
    }

    fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<Json, A::Error> {
        let mut numbers = if self.narrow { Numbers::narrowing() } else { Numbers::new() };
        // The elements once one is not a number that `numbers` holds.
        let mut items: Option<Vec<Json>> = None;
        let mut index = 0;
        loop {
            let seed = Seed { place: Place::Index(&self.place, index), rule: self.rule, narrow: false };
            let Some(item) = seq.next_element_seed(seed)? else { break };
            index += 1;
            let rest = match (&mut items, item) {
                (Some(_), item) => item,
                (None, Json::Number(n)) => match numbers.push(n) {
                    Ok(()) => continue,
                    Err(n) => Json::Number(n),
                },
                (None, item) => item,
            };
            items
                .get_or_insert_with(|| {
                    let mut list = Vec::with_capacity(numbers.len() + 1);
                    list.extend(numbers.iter().map(Json::Number));
                    list
                })
                .push(rest);
        }
        Ok(match items {
            Some(items) => Json::Array(items),
            None => {
                numbers.shrink_to_fit();
                Json::Numbers(Box::new(numbers))
            }
        })
    }

    fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> Result<Json, A::Error> {
        let mut entries: Vec<(String, Json)> = Vec::new();
        // The keys so far, once there are more than `SCANNED_KEYS`.
        let mut seen = HashSet::new();
        while let Some(key) = map.next_key::<String>()? {
            let repeat = if entries.len() < SCANNED_KEYS {
                entries.iter().any(|(k, _)| *k == key)
            } else {
                if seen.is_empty() {
                    seen.extend(entries.iter().map(|(k, _)| k.clone()));
                }
                !seen.insert(key.clone())
            };
            if repeat {
                return Err(self.duplicate(&key));
            }
            let narrow = (self.rule)(&Earlier(&entries), &key);
            let value = map.next_value_seed(Seed { place: Place::Key(&self.place, &key), rule: self.rule, narrow })?;
            entries.push((key, value));
        }
        Object::new(entries).map(Json::Object).map_err(|key| self.duplicate(&key))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::io::json::Value;

    fn from_str_exact(text: &str) -> serde_json::Result<Json> {
        from_str(text, EXACT)
    }

    fn from_reader_exact(bytes: &[u8]) -> serde_json::Result<Json> {
        from_reader(bytes, EXACT)
    }

    #[test]
    fn syntax_errors_keep_their_position() {
        let e = from_str_exact("{\n  \"a\": [1, 2,]\n}").unwrap_err();
        assert_eq!((e.line(), e.column()), (2, 14));
        let e = from_reader_exact("[1, 2] x".as_bytes()).unwrap_err();
        assert_eq!((e.line(), e.column()), (1, 8), "{e}");
        assert!(from_str_exact("[1e400]").unwrap_err().to_string().contains("number out of range"));
    }

    #[test]
    fn text_and_reader_give_the_same_tree() {
        let text = r#"{"a": [1, 2.5, -3], "b": [{"c": "x"}, null], "d": true}"#;
        assert_eq!(from_str_exact(text).unwrap(), from_reader_exact(text.as_bytes()).unwrap());
    }

    #[test]
    fn a_repeated_key_is_an_error_with_its_pointer() {
        let e = from_str_exact(r#"{"a": [0, {"b~/": 1, "c": 2, "b~/": 3}]}"#).unwrap_err();
        // Column 34 ends the repeated key.
        assert_eq!(e.to_string(), "duplicate key \"b~/\" (at /a/1/b~0~1) at line 1 column 34");
        let e = from_reader_exact(r#"{"type": 1, "type": 2}"#.as_bytes()).unwrap_err();
        assert!(e.to_string().starts_with("duplicate key \"type\" (at /type)"), "{e}");
        // The same key in different objects is fine.
        assert!(from_str_exact(r#"{"a": {"k": 1}, "b": {"k": 2}}"#).is_ok());
        // Past the scanned keys too, and the error comes as the repeat is read.
        let keys: Vec<String> = (0..40).map(|i| format!("\"k{i}\": {i}")).collect();
        let text = format!("{{{}, \"k7\": 0, \"k8\": [", keys.join(", "));
        let e = from_str_exact(&text).unwrap_err();
        assert!(e.to_string().starts_with("duplicate key \"k7\" (at /k7) at line 1 column "), "{e}");
        assert!(from_str_exact(&format!("{{{}}}", keys.join(", "))).is_ok());
    }

    #[test]
    fn deep_nesting_is_a_clean_error() {
        let deep = "[".repeat(10_000);
        assert!(from_str_exact(&deep).unwrap_err().to_string().contains("recursion limit"));
        assert!(from_reader_exact(deep.as_bytes()).is_err());
    }

    #[test]
    fn the_rule_picks_arrays_to_store_as_f32() {
        fn after_f32_type(earlier: &Earlier, key: &str) -> bool {
            key == "array" && earlier.str("type") == Some("Float32Array")
        }
        let text = r#"{"a": {"type": "Float32Array", "array": [0.1, [0.1], 1e39]},
                       "b": {"array": [0.1], "type": "Float32Array"},
                       "c": {"type": 5, "array": [0.1]}}"#;
        let json = from_str(text, after_f32_type).unwrap();
        let first = |p: &str, i: usize| {
            let mut v = json.value();
            for key in p.split('/') {
                v = v.get(key).unwrap();
            }
            v.as_array().and_then(|a| a.get(i))
        };
        // Picked: rounded (the nested array is not picked, and overflow stays exact).
        assert_eq!(first("a/array", 0), Some(Value::Number(Number::Float(0.1f32 as f64))));
        assert_eq!(first("a/array", 2), Some(Value::Number(Number::Float(1e39))));
        let nested = first("a/array", 1).and_then(|v| v.as_array()).and_then(|a| a.get(0));
        assert_eq!(nested, Some(Value::Number(Number::Float(0.1))));
        // Not picked: the type comes after the array, or is not the string.
        assert_eq!(first("b/array", 0), Some(Value::Number(Number::Float(0.1))));
        assert_eq!(first("c/array", 0), Some(Value::Number(Number::Float(0.1))));
        assert_eq!(json, from_reader(text.as_bytes(), after_f32_type).unwrap());
    }
}
