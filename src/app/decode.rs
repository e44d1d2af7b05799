//! Request documents to typed requests: syntax, shape and pointers.
//!
//! Rules of the contract applied here, once, for every use case:
//! - the body is a JSON object, and so is every nested struct ([`Strict`]);
//! - `null` in an object member means the member is absent (what generated
//!   clients send for unset optional fields); `null` inside an array is an
//!   error naming its index ([`super::nulls`], on the bytes);
//! - a key given twice is refused, with or without `null` in the body;
//! - a value error carries the JSON pointer of the offending field, also for
//!   fields nested in laws (whose messages start `at /pointer: ...`).

use serde::de::DeserializeOwned;

use super::ServiceError;
use crate::strict::Strict;
use crate::validate::{escape, pointer_of};

/// Parses a JSON document into `T` (see the module docs for the rules).
pub fn parse<T: DeserializeOwned>(bytes: &[u8]) -> Result<T, ServiceError> {
    crate::control::laws::bounded::with_budget(|| parse_unbounded(bytes))
}

fn parse_unbounded<T: DeserializeOwned>(bytes: &[u8]) -> Result<T, ServiceError> {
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
    // Null members are dropped on the bytes (at most one copy of the body).
    let stripped = super::nulls::strip(bytes)?;
    let bytes = stripped.as_deref().unwrap_or(bytes);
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

/// serde_json appends " at line 1 column 42"; the pointer already says where.
fn strip_position(msg: &str) -> String {
    match msg.rfind(" at line ") {
        Some(k) => msg[..k].to_string(),
        None => msg.to_string(),
    }
}
