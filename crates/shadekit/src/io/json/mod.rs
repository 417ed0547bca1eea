//! The loaders' own JSON document tree: [`Json`], built by serde_json's parser (`parse`), read
//! through the borrowed views [`Value`] and [`Array`].
//!
//! Scene files are mostly long arrays of numbers (vertex positions, normals, indices). A general
//! tree spends a node of 32 bytes or more on each of them (with `serde_json::Value`, loading the
//! 49 MB bunny-940k scene peaked at 22 times its vertex data); here an array whose elements are
//! all numbers is one [`Numbers`], a flat buffer of 4 or 8 bytes a number. Nothing is lost: every
//! number reads back exactly as serde_json parsed it, integer or float, so the strict reader
//! (`io/json_reader.rs`) answers as it did over `serde_json::Value`; only arrays that the
//! parser's caller reads solely as f32 may be stored as f32 (`parse::F32Rule`), which that reader
//! cannot tell apart. Objects keep their keys in file order and refuse a repeated key. The views
//! hide how an array is stored: a number of a [`Numbers`] and a [`Json::Number`] read alike.

mod numbers;
pub(crate) mod parse;

pub(crate) use numbers::Numbers;

/// A parsed JSON value.
#[derive(Clone, Debug, PartialEq)]
pub(crate) enum Json {
    Null,
    Bool(bool),
    Number(Number),
    String(String),
    /// An array with an element that is not a number (or a number [`Numbers`] cannot hold).
    Array(Vec<Json>),
    /// An array whose elements are all numbers, the empty array included.
    Numbers(Box<Numbers>),
    Object(Object),
}

/// A JSON number as serde_json parses it: a non-negative integer, a negative integer, or a
/// float (written with a fraction or an exponent, or an integer too large for 64 bits).
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) enum Number {
    PosInt(u64),
    NegInt(i64),
    Float(f64),
}

impl Number {
    /// The value as a JavaScript number (the nearest f64).
    pub fn as_f64(self) -> f64 {
        match self {
            Number::PosInt(u) => u as f64,
            Number::NegInt(i) => i as f64,
            Number::Float(x) => x,
        }
    }

    /// The value when it was written as a non-negative integer.
    pub fn as_u64(self) -> Option<u64> {
        match self {
            Number::PosInt(u) => Some(u),
            _ => None,
        }
    }
}

/// A JSON object: its entries in file order, each key once.
#[derive(Clone, Debug, Default, PartialEq)]
pub(crate) struct Object {
    entries: Vec<(String, Json)>,
    /// Indices into `entries`, sorted by key, for lookups.
    sorted: Vec<usize>,
}

impl Object {
    /// An object from its entries in file order, or the first key (in that order) that repeats.
    pub fn new(entries: Vec<(String, Json)>) -> Result<Self, String> {
        let mut sorted: Vec<usize> = (0..entries.len()).collect();
        // Stable, so equal keys stay in file order and each pair's second is the repeat.
        sorted.sort_by(|&a, &b| entries[a].0.cmp(&entries[b].0));
        let repeat = sorted.windows(2).filter(|w| entries[w[0]].0 == entries[w[1]].0).map(|w| w[1]).min();
        match repeat {
            Some(i) => Err(entries[i].0.clone()),
            None => Ok(Object { entries, sorted }),
        }
    }

    pub fn get(&self, key: &str) -> Option<&Json> {
        let found = self.sorted.binary_search_by(|&i| self.entries[i].0.as_str().cmp(key)).ok()?;
        self.entries.get(self.sorted[found]).map(|(_, v)| v)
    }

    /// The entries in file order.
    pub fn iter(&self) -> impl Iterator<Item = (&str, &Json)> {
        self.entries.iter().map(|(k, v)| (k.as_str(), v))
    }

    /// The keys in file order.
    pub fn keys(&self) -> impl Iterator<Item = &str> {
        self.entries.iter().map(|(k, _)| k.as_str())
    }

    /// The values in file order.
    pub fn values(&self) -> impl Iterator<Item = &Json> {
        self.entries.iter().map(|(_, v)| v)
    }
}

impl Json {
    /// The value as a borrowed view.
    pub fn value(&self) -> Value<'_> {
        match self {
            Json::Null => Value::Null,
            Json::Bool(b) => Value::Bool(*b),
            Json::Number(n) => Value::Number(*n),
            Json::String(s) => Value::String(s),
            Json::Array(items) => Value::Array(Array::Values(items)),
            Json::Numbers(numbers) => Value::Array(Array::Numbers(numbers)),
            Json::Object(map) => Value::Object(map),
        }
    }
}

/// A borrowed JSON value: a node of the tree, or one number of a [`Numbers`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) enum Value<'a> {
    Null,
    Bool(bool),
    Number(Number),
    String(&'a str),
    Array(Array<'a>),
    Object(&'a Object),
}

impl<'a> Value<'a> {
    pub fn is_null(self) -> bool {
        self == Value::Null
    }

    pub fn as_bool(self) -> Option<bool> {
        match self {
            Value::Bool(b) => Some(b),
            _ => None,
        }
    }

    pub fn as_number(self) -> Option<Number> {
        match self {
            Value::Number(n) => Some(n),
            _ => None,
        }
    }

    pub fn as_f64(self) -> Option<f64> {
        self.as_number().map(Number::as_f64)
    }

    pub fn as_str(self) -> Option<&'a str> {
        match self {
            Value::String(s) => Some(s),
            _ => None,
        }
    }

    pub fn as_array(self) -> Option<Array<'a>> {
        match self {
            Value::Array(a) => Some(a),
            _ => None,
        }
    }

    pub fn as_object(self) -> Option<&'a Object> {
        match self {
            Value::Object(o) => Some(o),
            _ => None,
        }
    }

    /// The field `key` of an object.
    pub fn get(self, key: &str) -> Option<Value<'a>> {
        self.as_object()?.get(key).map(Json::value)
    }
}

/// A borrowed JSON array, however it is stored.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) enum Array<'a> {
    Values(&'a [Json]),
    Numbers(&'a Numbers),
}

impl<'a> Array<'a> {
    pub fn len(self) -> usize {
        match self {
            Array::Values(items) => items.len(),
            Array::Numbers(numbers) => numbers.len(),
        }
    }

    pub fn is_empty(self) -> bool {
        self.len() == 0
    }

    pub fn get(self, index: usize) -> Option<Value<'a>> {
        match self {
            Array::Values(items) => items.get(index).map(Json::value),
            Array::Numbers(numbers) => numbers.get(index).map(Value::Number),
        }
    }

    /// The elements in order.
    pub fn iter(self) -> impl Iterator<Item = Value<'a>> {
        (0..self.len()).filter_map(move |i| self.get(i))
    }
}

#[cfg(test)]
mod tests {
    use super::parse::{from_str, EXACT};
    use super::*;

    fn parse(text: &str) -> Json {
        from_str(text, EXACT).unwrap_or_else(|e| panic!("{text}: {e}"))
    }

    #[test]
    fn number_arrays_are_compact_and_read_back_exactly() {
        let v = parse("[1, -2, 0.5, 1e300, 2.0, 18446744073709551615]");
        // 2⁶⁴ − 1 is past what a Numbers holds exactly: the array stays general.
        assert!(matches!(v, Json::Array(_)), "{v:?}");
        let v = parse("[1, -2, 0.5, 1e300, 2.0, 9007199254740992]");
        let Json::Numbers(numbers) = &v else { panic!("{v:?}") };
        assert_eq!(numbers.len(), 6);
        let a = v.value().as_array().unwrap();
        let read: Vec<Number> = a.iter().filter_map(Value::as_number).collect();
        assert_eq!(
            read,
            [
                Number::PosInt(1),
                Number::NegInt(-2),
                Number::Float(0.5),
                Number::Float(1e300),
                Number::Float(2.0),
                Number::PosInt(1 << 53)
            ]
        );
        assert_eq!(a.get(6), None);
    }

    #[test]
    fn mixed_and_nested_arrays() {
        let v = parse(r#"[1, "a", [2, 3], {"k": [4.5]}, null, true, []]"#);
        let a = v.value().as_array().unwrap();
        assert!(matches!(a, Array::Values(_)));
        assert_eq!(a.len(), 7);
        assert_eq!(a.get(0), Some(Value::Number(Number::PosInt(1))));
        assert_eq!(a.get(1), Some(Value::String("a")));
        let inner = a.get(2).and_then(Value::as_array).unwrap();
        assert!(matches!(inner, Array::Numbers(_)));
        assert_eq!(inner.iter().filter_map(Value::as_f64).collect::<Vec<_>>(), [2.0, 3.0]);
        let k = a.get(3).and_then(|o| o.get("k")).and_then(Value::as_array).unwrap();
        assert_eq!(k.get(0).and_then(Value::as_f64), Some(4.5));
        assert!(a.get(4).unwrap().is_null());
        assert_eq!(a.get(5).and_then(Value::as_bool), Some(true));
        assert!(a.get(6).and_then(Value::as_array).unwrap().is_empty());
        // A number array that meets a string part-way keeps the numbers before it.
        let v = parse(r#"[0.25, 7, "x", 8]"#);
        let a = v.value().as_array().unwrap();
        assert_eq!(a.get(0), Some(Value::Number(Number::Float(0.25))));
        assert_eq!(a.get(1), Some(Value::Number(Number::PosInt(7))));
        assert_eq!(a.get(3), Some(Value::Number(Number::PosInt(8))));
    }

    #[test]
    fn objects_keep_file_order_and_find_keys() {
        let v = parse(r#"{"b": 1, "a": {"z": null}, "c": "s"}"#);
        let o = v.value().as_object().unwrap();
        assert_eq!(o.keys().collect::<Vec<_>>(), ["b", "a", "c"]);
        assert_eq!(v.value().get("c"), Some(Value::String("s")));
        assert!(v.value().get("a").and_then(|a| a.get("z")).is_some_and(Value::is_null));
        assert_eq!(v.value().get("d"), None);
        assert_eq!(parse("{}").value().as_object().map(|o| o.keys().count()), Some(0));
    }

    #[test]
    fn duplicate_keys_are_refused() {
        let two = Object::new(vec![("a".into(), Json::Null), ("b".into(), Json::Null)]);
        assert_eq!(two.map(|o| o.keys().count()), Ok(2));
        let twice = |k: &str| (k.to_string(), Json::Null);
        assert_eq!(Object::new(vec![twice("b"), twice("a"), twice("a"), twice("b")]), Err("a".to_string()));
        assert_eq!(Object::new(vec![twice("b"), twice("a"), twice("b"), twice("a")]), Err("b".to_string()));
    }
}
