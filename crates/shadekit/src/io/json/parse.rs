//! Builds a [`Json`] tree as serde_json parses: a `serde` visitor, so serde_json still checks
//! the syntax, the nesting limit and UTF-8, and still gives every error its line and column.
//!
//! Each array starts as a [`Numbers`] and becomes a plain list at its first element that is not
//! a number, so a number never costs a tree node unless it shares an array with something else.
//! Each value knows its place as a chain of keys and indices up to the root, spelled out as a
//! JSON pointer only when an object repeats a key (an error here: a second value for a key is
//! almost always a mistake, and readers disagree on which one wins).

use super::{Json, Number, Numbers, Object};
use crate::io::json_reader::escape_token;
use serde::de::{self, DeserializeSeed, MapAccess, SeqAccess, Visitor};
use std::fmt;

/// Parses a whole document from text.
pub(crate) fn from_str(text: &str) -> serde_json::Result<Json> {
    let mut de = serde_json::Deserializer::from_str(text);
    let json = Place::Root.deserialize(&mut de)?;
    de.end()?;
    Ok(json)
}

/// Parses a whole document from a reader (buffer it: serde_json reads a byte at a time).
pub(crate) fn from_reader(reader: impl std::io::Read) -> serde_json::Result<Json> {
    let mut de = serde_json::Deserializer::from_reader(reader);
    let json = Place::Root.deserialize(&mut de)?;
    de.end()?;
    Ok(json)
}

/// Where a value sits in the document; also the seed that parses it.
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

impl<'de> DeserializeSeed<'de> for Place<'_> {
    type Value = Json;

    fn deserialize<D: de::Deserializer<'de>>(self, deserializer: D) -> Result<Json, D::Error> {
        deserializer.deserialize_any(self)
    }
}

impl<'de> Visitor<'de> for Place<'_> {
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
        let mut numbers = Numbers::new();
        // The elements once one is not a number that `numbers` holds.
        let mut items: Option<Vec<Json>> = None;
        let mut index = 0;
        while let Some(item) = seq.next_element_seed(Place::Index(&self, index))? {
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
        let mut entries = Vec::new();
        while let Some(key) = map.next_key::<String>()? {
            let value = map.next_value_seed(Place::Key(&self, &key))?;
            entries.push((key, value));
        }
        Object::new(entries).map(Json::Object).map_err(|key| {
            let pointer = Place::Key(&self, &key).pointer();
            de::Error::custom(format!("duplicate key \"{key}\" (at {pointer})"))
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn syntax_errors_keep_their_position() {
        let e = from_str("{\n  \"a\": [1, 2,]\n}").unwrap_err();
        assert_eq!((e.line(), e.column()), (2, 14));
        let e = from_reader("[1, 2] x".as_bytes()).unwrap_err();
        assert_eq!((e.line(), e.column()), (1, 8), "{e}");
        assert!(from_str("[1e400]").unwrap_err().to_string().contains("number out of range"));
    }

    #[test]
    fn text_and_reader_give_the_same_tree() {
        let text = r#"{"a": [1, 2.5, -3], "b": [{"c": "x"}, null], "d": true}"#;
        assert_eq!(from_str(text).unwrap(), from_reader(text.as_bytes()).unwrap());
    }

    #[test]
    fn a_repeated_key_is_an_error_with_its_pointer() {
        let e = from_str(r#"{"a": [0, {"b~/": 1, "c": 2, "b~/": 3}]}"#).unwrap_err();
        assert_eq!(e.to_string(), "duplicate key \"b~/\" (at /a/1/b~0~1) at line 1 column 38");
        let e = from_reader(r#"{"type": 1, "type": 2}"#.as_bytes()).unwrap_err();
        assert!(e.to_string().starts_with("duplicate key \"type\" (at /type)"), "{e}");
        // The same key in different objects is fine.
        assert!(from_str(r#"{"a": {"k": 1}, "b": {"k": 2}}"#).is_ok());
    }

    #[test]
    fn deep_nesting_is_a_clean_error() {
        let deep = "[".repeat(10_000);
        assert!(from_str(&deep).unwrap_err().to_string().contains("recursion limit"));
        assert!(from_reader(deep.as_bytes()).is_err());
    }
}
