//! Input validation errors shared by every numerics module.
//!
//! Numerics never know about HTTP, but they know which part of their input is
//! wrong. An [`Invalid`] carries an RFC 6901 JSON pointer relative to the
//! numerics input (for a graph: `/edges/3/1`); the API layer prefixes it with
//! where that input sat in the request body.

use std::fmt;

/// One rejected value: where it is, and why it is rejected.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Invalid {
    /// RFC 6901 JSON pointer to the offending value (`""` is the whole input).
    pub pointer: String,
    /// Human-readable reason, naming the accepted range where there is one.
    pub detail: String,
}

impl Invalid {
    /// A problem at `pointer`.
    pub fn new(pointer: impl Into<String>, detail: impl Into<String>) -> Self {
        Self {
            pointer: pointer.into(),
            detail: detail.into(),
        }
    }
}

/// All the problems found in one input; never empty when returned as an error.
#[derive(Debug, Clone, PartialEq, Eq, Default)]
pub struct Invalids(pub Vec<Invalid>);

/// Validation stops collecting after this many problems: a 10^6-edge request
/// full of self loops should get a readable answer, not a 100 MB one.
pub const MAX_REPORTED: usize = 20;

impl Invalids {
    /// A list with one problem.
    pub fn one(pointer: impl Into<String>, detail: impl Into<String>) -> Self {
        Self(vec![Invalid::new(pointer, detail)])
    }

    /// Adds a problem (up to [`MAX_REPORTED`]).
    pub fn push(&mut self, pointer: impl Into<String>, detail: impl Into<String>) {
        if self.0.len() < MAX_REPORTED {
            self.0.push(Invalid::new(pointer, detail));
        }
    }

    /// True when nothing was found.
    pub fn is_empty(&self) -> bool {
        self.0.is_empty()
    }

    /// True once [`MAX_REPORTED`] problems are listed.
    pub fn is_full(&self) -> bool {
        self.0.len() >= MAX_REPORTED
    }

    /// `Ok(())` when nothing was found, so collectors end with `errs.into_result()?`.
    pub fn into_result(self) -> Result<(), Invalids> {
        if self.0.is_empty() {
            Ok(())
        } else {
            Err(self)
        }
    }

    /// Re-roots every pointer under `prefix` (e.g. `/graph`).
    pub fn prefixed(mut self, prefix: &str) -> Self {
        for e in &mut self.0 {
            e.pointer = format!("{prefix}{}", e.pointer);
        }
        self
    }
}

impl fmt::Display for Invalids {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        for (k, e) in self.0.iter().enumerate() {
            if k > 0 {
                f.write_str("; ")?;
            }
            write!(f, "{}: {}", e.pointer, e.detail)?;
        }
        Ok(())
    }
}

impl std::error::Error for Invalids {}

/// Checks that a coordinate or parameter is finite and within `±bound`.
pub fn check_finite(errs: &mut Invalids, pointer: impl FnOnce() -> String, x: f64, bound: f64) {
    if !x.is_finite() || x.abs() > bound {
        errs.push(
            pointer(),
            format!("must be a finite number with magnitude at most {bound:e}, got {x}"),
        );
    }
}

/// Largest magnitude accepted for a coordinate or parameter (m, m/s, 1/s).
pub const MAX_COORD: f64 = 1e9;

/// Checks that a parameter is finite, within [`MAX_COORD`] and positive.
pub fn positive(errs: &mut Invalids, pointer: &str, x: f64) {
    check_finite(errs, || pointer.to_string(), x, MAX_COORD);
    if x <= 0.0 {
        errs.push(pointer, format!("must be positive, got {x}"));
    }
}

/// Checks that every coordinate of `pts` is finite and within [`MAX_COORD`].
pub fn points(errs: &mut Invalids, pointer: &str, pts: &[[f64; 2]]) {
    for (i, p) in pts.iter().enumerate() {
        for (k, &x) in p.iter().enumerate() {
            check_finite(errs, || format!("{pointer}/{i}/{k}"), x, MAX_COORD);
        }
    }
}

/// One path segment as an RFC 6901 reference token (`~` and `/` escaped).
pub fn escape(key: &str) -> String {
    key.replace('~', "~0").replace('/', "~1")
}

/// The RFC 6901 pointer of a serde path.
pub fn pointer_of(path: &serde_path_to_error::Path) -> String {
    use serde_path_to_error::Segment;
    let mut out = String::new();
    for seg in path.iter() {
        match seg {
            Segment::Seq { index } => out.push_str(&format!("/{index}")),
            Segment::Map { key } => {
                out.push('/');
                out.push_str(&escape(key));
            }
            Segment::Enum { .. } | Segment::Unknown => {}
        }
    }
    out
}
