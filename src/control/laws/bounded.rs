//! A law's JSON read into a `Value` with a bound on its size.
//!
//! A law is parsed through a `Value` (its `kind` decides the type of the
//! rest), and a `Value` tree takes about 60 times the bytes of the text it
//! comes from: a 32 MiB `sum` of bare names would be gigabytes before any
//! check. [`with_budget`] gives one parse a count of JSON values its laws may
//! hold together ([`MAX_LAW_VALUES`]); [`read`] builds each law's tree
//! against it and stops at the value that exceeds it, so the memory of a
//! request's laws is bounded before they are built. A key given twice in a
//! law is refused here too (a `Value` map would keep the last).

use std::cell::Cell;
use std::fmt;

use serde::de::{self, Deserializer, MapAccess, SeqAccess, Visitor};
use serde_json::{Map, Number, Value};

/// The JSON values (numbers, names, objects, ...) the laws of one request may
/// hold together: far beyond any law tree a controller needs (the largest
/// documented one has a few dozen), far below what hurts the service.
pub const MAX_LAW_VALUES: usize = 4096;

thread_local! {
    static LEFT: Cell<Option<usize>> = const { Cell::new(None) };
}

/// Runs `f` (one request's parse) with [`MAX_LAW_VALUES`] for its laws;
/// outside it laws are read without a bound (scenario files, tests).
pub fn with_budget<T>(f: impl FnOnce() -> T) -> T {
    struct Restore(Option<usize>);
    impl Drop for Restore {
        fn drop(&mut self) {
            LEFT.with(|c| c.set(self.0));
        }
    }
    let _restore = Restore(LEFT.with(|c| c.replace(Some(MAX_LAW_VALUES))));
    f()
}

/// Reads one law's JSON as a `Value`, counting every value against the budget.
pub fn read<'de, D: Deserializer<'de>>(d: D) -> Result<Value, D::Error> {
    d.deserialize_any(Counted)
}

fn take<E: de::Error>() -> Result<(), E> {
    LEFT.with(|c| match c.get() {
        None => Ok(()),
        Some(0) => Err(E::custom(format!(
            "the laws of one request may hold at most {MAX_LAW_VALUES} JSON values; send a smaller law (fewer terms)"
        ))),
        Some(k) => {
            c.set(Some(k - 1));
            Ok(())
        }
    })
}

struct Counted;

impl<'de> Visitor<'de> for Counted {
    type Value = Value;

    fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
        f.write_str("a law object {\"kind\": ...} or a kind name")
    }

    fn visit_bool<E: de::Error>(self, v: bool) -> Result<Value, E> {
        take()?;
        Ok(Value::Bool(v))
    }

    fn visit_i64<E: de::Error>(self, v: i64) -> Result<Value, E> {
        take()?;
        Ok(Value::Number(v.into()))
    }

    fn visit_u64<E: de::Error>(self, v: u64) -> Result<Value, E> {
        take()?;
        Ok(Value::Number(v.into()))
    }

    fn visit_f64<E: de::Error>(self, v: f64) -> Result<Value, E> {
        take()?;
        Ok(Number::from_f64(v).map_or(Value::Null, Value::Number))
    }

    fn visit_str<E: de::Error>(self, v: &str) -> Result<Value, E> {
        take()?;
        Ok(Value::String(v.to_owned()))
    }

    fn visit_unit<E: de::Error>(self) -> Result<Value, E> {
        take()?;
        Ok(Value::Null)
    }

    fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<Value, A::Error> {
        take()?;
        let mut v = Vec::new();
        while let Some(x) = seq.next_element_seed(Seed)? {
            v.push(x);
        }
        Ok(Value::Array(v))
    }

    fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> Result<Value, A::Error> {
        take()?;
        let mut m = Map::new();
        while let Some(k) = map.next_key::<String>()? {
            take()?;
            if m.contains_key(&k) {
                return Err(de::Error::custom(format!("duplicate field `{k}`")));
            }
            let v = map.next_value_seed(Seed)?;
            m.insert(k, v);
        }
        Ok(Value::Object(m))
    }
}

struct Seed;

impl<'de> de::DeserializeSeed<'de> for Seed {
    type Value = Value;
    fn deserialize<D: Deserializer<'de>>(self, d: D) -> Result<Value, D::Error> {
        read(d)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_budget_stops_the_value_that_exceeds_it_and_only_inside_a_parse() {
        let names = vec!["consensus"; MAX_LAW_VALUES];
        let doc = serde_json::to_string(&names).unwrap();
        // The array itself is one value, so the last name is one too many.
        let r = with_budget(|| read(&mut serde_json::Deserializer::from_str(&doc)));
        assert!(r.unwrap_err().to_string().contains("at most 4096"));
        let fits = serde_json::to_string(&names[1..]).unwrap();
        let r = with_budget(|| read(&mut serde_json::Deserializer::from_str(&fits)));
        assert_eq!(r.unwrap().as_array().unwrap().len(), MAX_LAW_VALUES - 1);
        assert!(read(&mut serde_json::Deserializer::from_str(&doc)).is_ok());
    }

    #[test]
    fn every_kind_of_value_reads_as_serde_json_reads_it_and_counts_once() {
        let doc =
            r#"{"a":true,"b":-3,"c":7,"d":1.5,"e":"s\u00e9","f":null,"g":[1,[]],"h":{"i":{}}}"#;
        let ours = read(&mut serde_json::Deserializer::from_str(doc)).unwrap();
        assert_eq!(ours, serde_json::from_str::<Value>(doc).unwrap());
        for one in ["true", "-3", "7", "1.5", "\"s\"", "null", "[]", "{}"] {
            let many = |k: usize| format!("[{}]", vec![one; k].join(","));
            let parse = |d: String| {
                with_budget(|| read(&mut serde_json::Deserializer::from_str(&d)).is_ok())
            };
            assert!(
                parse(many(MAX_LAW_VALUES - 1)),
                "{one}: the array and 4095 fit"
            );
            assert!(
                !parse(many(MAX_LAW_VALUES)),
                "{one}: the 4097th value is refused"
            );
        }
        // A member's key counts too: 2047 members hold 1 + 2 * 2047 values.
        let members = |k: usize| {
            let m: Vec<String> = (0..k).map(|i| format!("\"k{i}\":1")).collect();
            format!("{{{}}}", m.join(","))
        };
        let parse =
            |d: String| with_budget(|| read(&mut serde_json::Deserializer::from_str(&d)).is_ok());
        assert!(parse(members(2047)));
        assert!(!parse(members(2048)));
    }

    #[test]
    fn a_key_given_twice_is_refused() {
        let r = read(&mut serde_json::Deserializer::from_str(
            r#"{"kind":"goal","gain":1,"gain":2}"#,
        ));
        assert!(r
            .unwrap_err()
            .to_string()
            .contains("duplicate field `gain`"));
    }
}
