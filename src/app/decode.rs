//! Request documents to typed requests: syntax, shape and pointers.
//!
//! Rules of the contract applied here, once, for every use case:
//! - the body is a JSON object, and so is every nested struct ([`Strict`]);
//! - `null` in an object member means the member is absent (what generated
//!   clients send for unset optional fields); `null` inside an array is an
//!   error naming its index;
//! - a value error carries the JSON pointer of the offending field, also for
//!   fields nested in laws (whose messages start `at /pointer: ...`).

use serde::de::DeserializeOwned;
use serde_json::Value;

use super::ServiceError;
use crate::strict::Strict;
use crate::validate::{escape, pointer_of, Invalids};

/// Parses a JSON document into `T` (see the module docs for the rules).
pub fn parse<T: DeserializeOwned>(bytes: &[u8]) -> Result<T, ServiceError> {
    match bytes.iter().find(|b| !b.is_ascii_whitespace()) {
        Some(b'{') | None => {}
        Some(_) if serde_json::from_slice::<serde::de::IgnoredAny>(bytes).is_ok() => {
            return Err(ServiceError::invalid(
                "",
                "the request body must be a JSON object",
            ));
        }
        Some(_) => {}
    }
    // Only bodies that contain the bytes `null` pay for the second parse.
    if bytes.windows(4).any(|w| w == b"null") {
        if let Ok(mut v) = serde_json::from_slice::<Value>(bytes) {
            let mut errs = Invalids::default();
            strip_nulls(&mut v, &mut String::new(), &mut errs);
            errs.into_result()?;
            return typed(serde_path_to_error::deserialize(Strict(v)));
        }
    }
    let de = &mut serde_json::Deserializer::from_slice(bytes);
    let value = typed(serde_path_to_error::deserialize(Strict(&mut *de)))?;
    de.end()
        .map_err(|e| ServiceError::Malformed(format!("the body is not valid JSON: {e}")))?;
    Ok(value)
}

fn typed<T>(
    r: Result<T, serde_path_to_error::Error<serde_json::Error>>,
) -> Result<T, ServiceError> {
    let e = match r {
        Ok(v) => return Ok(v),
        Err(e) => e,
    };
    let mut pointer = pointer_of(e.path());
    let inner = e.into_inner();
    // JSON's grammar has no bound on exponents: 1e999 is well-formed but not
    // a finite double, so it is a value error, not a syntax one.
    let msg = inner.to_string();
    let out_of_range = msg.starts_with("number out of range");
    // A fixed-size array given too many entries ([x, y, z] for [x, y])
    // surfaces as "trailing characters" inside the document.
    let too_long = msg.starts_with("trailing characters") && !pointer.is_empty();
    if !(inner.classify() == serde_json::error::Category::Data || out_of_range || too_long) {
        return Err(ServiceError::Malformed(format!(
            "the body is not valid JSON: {inner}"
        )));
    }
    let mut detail = if too_long {
        "has more entries than expected".to_string()
    } else {
        strip_position(&msg)
    };
    // A law nested in the document reports its own inner pointer.
    if let Some(rest) = detail.strip_prefix("at /") {
        if let Some((inner_ptr, d)) = rest.split_once(": ") {
            pointer = format!("{pointer}/{inner_ptr}");
            detail = d.to_string();
        }
    }
    // serde reports a missing or unknown field at its parent; point at the field.
    for prefix in ["missing field `", "unknown field `"] {
        if let Some(name) = detail
            .strip_prefix(prefix)
            .and_then(|r| r.split('`').next())
        {
            let leaf = format!("/{}", escape(name));
            if !pointer.ends_with(&leaf) {
                pointer.push_str(&leaf);
            }
        }
    }
    Err(ServiceError::invalid(pointer, detail))
}

/// Removes null object members (absent fields); reports nulls in arrays.
fn strip_nulls(v: &mut Value, at: &mut String, errs: &mut Invalids) {
    if errs.is_full() {
        return;
    }
    let len = at.len();
    match v {
        Value::Array(items) => {
            for (k, item) in items.iter_mut().enumerate() {
                at.push_str(&format!("/{k}"));
                if item.is_null() {
                    errs.push(at.clone(), "null is not a value here");
                }
                strip_nulls(item, at, errs);
                at.truncate(len);
            }
        }
        Value::Object(map) => {
            map.retain(|_, item| !item.is_null());
            for (key, item) in map.iter_mut() {
                at.push('/');
                at.push_str(&escape(key));
                strip_nulls(item, at, errs);
                at.truncate(len);
            }
        }
        _ => {}
    }
}

/// serde_json appends " at line 1 column 42"; the pointer already says where.
fn strip_position(msg: &str) -> String {
    match msg.rfind(" at line ") {
        Some(k) => msg[..k].to_string(),
        None => msg.to_string(),
    }
}
