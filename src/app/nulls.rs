//! `null` members as absent, on the bytes: one pass over the document that
//! drops every object member whose value is `null` and reports every `null`
//! inside an array, with its pointer.
//!
//! Doing it on the bytes keeps parsing inside the request's budget: the
//! output is at most the body, so no `Value` tree of the whole document is
//! built before admission, and the typed parse that follows sees every key
//! as sent, so a duplicate key is refused whether or not the body contains
//! a `null`. A document this scanner cannot follow is passed on unchanged:
//! the typed parse reports its syntax error with a position.

use crate::validate::{escape, Invalids};

enum Frame {
    Object {
        /// Where in the output the current member starts (its comma included).
        member_start: usize,
        /// Whether a member was kept yet: the first kept one takes no comma.
        kept: bool,
        /// The current member's key, as its raw bytes between the quotes.
        key: (usize, usize),
        /// After the colon, before the value.
        want_value: bool,
    },
    Array {
        index: usize,
    },
}

/// The document with its null members dropped, or `None` when it has no
/// `null` token (or is not JSON this scanner follows); `Err` names every
/// `null` inside an array.
pub fn strip(bytes: &[u8]) -> Result<Option<Vec<u8>>, Invalids> {
    if !bytes.windows(4).any(|w| w == b"null") {
        return Ok(None);
    }
    let mut out = Vec::with_capacity(bytes.len());
    let mut stack: Vec<Frame> = Vec::new();
    let mut errs = Invalids::default();
    let mut dropped = false;
    let mut i = 0;
    while i < bytes.len() {
        let b = bytes[i];
        match b {
            b'"' => {
                let end = match string_end(bytes, i) {
                    Some(e) => e,
                    None => return Ok(None),
                };
                if let Some(Frame::Object {
                    key, want_value, ..
                }) = stack.last_mut()
                {
                    if !*want_value {
                        *key = (i + 1, end - 1);
                    }
                }
                value_starts(&mut stack);
                out.extend_from_slice(&bytes[i..end]);
                i = end;
                continue;
            }
            b'{' | b'[' => {
                value_starts(&mut stack);
                out.push(b);
                stack.push(if b == b'{' {
                    Frame::Object {
                        member_start: out.len(),
                        kept: false,
                        key: (0, 0),
                        want_value: false,
                    }
                } else {
                    Frame::Array { index: 0 }
                });
            }
            b'}' | b']' => {
                stack.pop();
                out.push(b);
            }
            b',' => match stack.last_mut() {
                Some(Frame::Object {
                    member_start, kept, ..
                }) => {
                    *member_start = out.len();
                    if *kept {
                        out.push(b',');
                    }
                }
                Some(Frame::Array { index }) => {
                    *index += 1;
                    out.push(b',');
                }
                None => return Ok(None),
            },
            b':' => {
                if let Some(Frame::Object { want_value, .. }) = stack.last_mut() {
                    *want_value = true;
                }
                out.push(b);
            }
            b'n' if bytes[i..].starts_with(b"null") => {
                i += 4;
                match stack.last_mut() {
                    Some(Frame::Object {
                        member_start,
                        want_value: want_value @ true,
                        ..
                    }) => {
                        *want_value = false;
                        out.truncate(*member_start);
                        dropped = true;
                    }
                    Some(Frame::Array { .. }) => {
                        if !errs.is_full() {
                            errs.push(pointer(bytes, &stack), "null is not a value here");
                        }
                        out.extend_from_slice(b"null");
                    }
                    _ => out.extend_from_slice(b"null"),
                }
                continue;
            }
            _ => {
                if !b.is_ascii_whitespace() {
                    value_starts(&mut stack);
                }
                out.push(b);
            }
        }
        i += 1;
    }
    errs.into_result()?;
    Ok(dropped.then_some(out))
}

/// A value (not `null`) starts in the innermost container: an object's
/// member is kept.
fn value_starts(stack: &mut [Frame]) {
    if let Some(Frame::Object {
        kept, want_value, ..
    }) = stack.last_mut()
    {
        if *want_value {
            *want_value = false;
            *kept = true;
        }
    }
}

/// The index one past the closing quote of the string opening at `i`.
fn string_end(bytes: &[u8], i: usize) -> Option<usize> {
    let mut k = i + 1;
    while k < bytes.len() {
        match bytes[k] {
            b'\\' => k += 2,
            b'"' => return Some(k + 1),
            _ => k += 1,
        }
    }
    None
}

/// The JSON pointer of the value being read.
fn pointer(bytes: &[u8], stack: &[Frame]) -> String {
    let mut p = String::new();
    for f in stack {
        match f {
            Frame::Object { key: (a, b), .. } => {
                let raw = &bytes[*a..*b];
                let key = if raw.contains(&b'\\') {
                    let mut quoted = Vec::with_capacity(raw.len() + 2);
                    quoted.push(b'"');
                    quoted.extend_from_slice(raw);
                    quoted.push(b'"');
                    serde_json::from_slice::<String>(&quoted).unwrap_or_default()
                } else {
                    String::from_utf8_lossy(raw).into_owned()
                };
                p.push('/');
                p.push_str(&escape(&key));
            }
            Frame::Array { index } => p.push_str(&format!("/{index}")),
        }
    }
    p
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde_json::{json, Value};

    fn stripped(doc: &str) -> Value {
        let out = strip(doc.as_bytes())
            .unwrap()
            .unwrap_or(doc.as_bytes().to_vec());
        serde_json::from_slice(&out).unwrap()
    }

    #[test]
    fn null_members_go_wherever_they_stand() {
        assert_eq!(stripped(r#"{"a":null}"#), json!({}));
        assert_eq!(stripped(r#"{"a":null,"b":1}"#), json!({"b": 1}));
        assert_eq!(stripped(r#"{"b":1, "a" : null }"#), json!({"b": 1}));
        assert_eq!(
            stripped(r#"{"a":null,"b":{"c":null,"d":[1,{"e":null}]},"f":null,"g":"null"}"#),
            json!({"b": {"d": [1, {}]}, "g": "null"})
        );
        assert_eq!(stripped(r#"{"k\"null":null,"x":2}"#), json!({"x": 2}));
    }

    #[test]
    fn a_document_without_null_tokens_is_not_copied() {
        assert_eq!(strip(br#"{"a":"null"}"#).unwrap(), None);
        assert_eq!(strip(br#"{"a":1}"#).unwrap(), None);
    }

    #[test]
    fn nulls_in_arrays_are_named_by_pointer() {
        let e = strip(br#"{"p":[[0,1],null],"q\/r":[null],"s~t":[3,4,null],"u":[[null]]}"#)
            .unwrap_err();
        let pointers: Vec<&str> = e.0.iter().map(|i| i.pointer.as_str()).collect();
        assert_eq!(pointers, ["/p/1", "/q~1r/0", "/s~0t/2", "/u/0/0"]);
    }

    #[test]
    fn a_bare_word_that_is_not_null_is_left_for_the_typed_parse_to_refuse() {
        // `nan` and `nul` are no JSON: dropping their members would turn a
        // syntax error into an accepted document.
        let out = strip(br#"{"a":nan,"b":null,"c":nul}"#).unwrap().unwrap();
        assert_eq!(out, br#"{"a":nan,"c":nul}"#);
        assert!(serde_json::from_slice::<serde_json::Value>(&out).is_err());
    }

    #[test]
    fn an_unterminated_string_is_passed_on_for_the_typed_parse_to_place() {
        assert_eq!(strip(br#"{"a":null,"b":"open"#).unwrap(), None);
        assert_eq!(strip(br#"{"a":null,"b":"open\"#).unwrap(), None);
        assert_eq!(strip(br#"{"a":null,"b":""#).unwrap(), None);
    }

    #[test]
    fn duplicate_keys_survive_for_the_typed_parse_to_refuse() {
        let out = strip(br#"{"n":5,"x":null,"n":100000}"#).unwrap().unwrap();
        assert_eq!(out, br#"{"n":5,"n":100000}"#);
    }
}
