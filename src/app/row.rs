//! [`Row`]: one per-agent row on the wire (a point, a vector, a pose) held
//! inline, so a request of n agents does not allocate n little vectors on
//! the way in, nor a response on the way out.
//!
//! A row of any length deserializes (its length is kept, and checked
//! against the team's dimension where the row is read, so a 4-wide row is
//! a 422 at its pointer, never a parse error); only its first three
//! numbers are stored.

use serde::de::{IgnoredAny, SeqAccess, Visitor};
use serde::ser::SerializeSeq;
use serde::{Deserialize, Deserializer, Serialize, Serializer};

use crate::control::P3;

/// Up to three numbers and how many the row had.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Row {
    count: usize,
    v: P3,
}

impl Row {
    /// The first `width` entries of `p` (2 or 3), for a response.
    pub fn of(p: P3, width: usize) -> Self {
        Self {
            count: width.min(3),
            v: p,
        }
    }

    /// How many numbers the row had.
    pub fn count(&self) -> usize {
        self.count
    }

    /// The numbers kept (at most three).
    pub fn entries(&self) -> &[f64] {
        &self.v[..self.count.min(3)]
    }
}

/// Rows of a point per agent, cut to `width` entries (a response's rows).
pub fn rows(points: &[P3], width: usize) -> Vec<Row> {
    points.iter().map(|&p| Row::of(p, width)).collect()
}

/// What a row checker reads: the entries and how many there were.
pub trait Entries {
    /// The numbers (at most the first three for a [`Row`]).
    fn entries(&self) -> &[f64];
    /// How many numbers the row had.
    fn count(&self) -> usize {
        self.entries().len()
    }
}

impl Entries for Row {
    fn entries(&self) -> &[f64] {
        Row::entries(self)
    }
    fn count(&self) -> usize {
        self.count
    }
}

impl AsRef<[f64]> for Row {
    fn as_ref(&self) -> &[f64] {
        self.entries()
    }
}

impl Entries for Vec<f64> {
    fn entries(&self) -> &[f64] {
        self
    }
}

impl<'de> Deserialize<'de> for Row {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct V;
        impl<'de> Visitor<'de> for V {
            type Value = Row;
            fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
                f.write_str("an array of numbers")
            }
            fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<Row, A::Error> {
                let mut row = Row::default();
                while row.count < 3 {
                    match seq.next_element::<f64>()? {
                        Some(x) => {
                            row.v[row.count] = x;
                            row.count += 1;
                        }
                        None => return Ok(row),
                    }
                }
                // Entries past the third are counted (a width error later).
                while seq.next_element::<IgnoredAny>()?.is_some() {
                    row.count += 1;
                }
                Ok(row)
            }
        }
        d.deserialize_seq(V)
    }
}

impl Serialize for Row {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        let e = self.entries();
        let mut seq = s.serialize_seq(Some(e.len()))?;
        for x in e {
            seq.serialize_element(x)?;
        }
        seq.end()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rows_round_trip_and_keep_their_width() {
        let r: Vec<Row> = serde_json::from_str("[[1, 2], [3, 4, 5], [6, 7, 8, 9, 10]]").unwrap();
        assert_eq!(r[0].entries(), &[1.0, 2.0]);
        assert_eq!(r[1].entries(), &[3.0, 4.0, 5.0]);
        assert_eq!((r[2].count(), r[2].entries()), (5, &[6.0, 7.0, 8.0][..]));
        assert_eq!(
            serde_json::to_string(&r[..2]).unwrap(),
            "[[1.0,2.0],[3.0,4.0,5.0]]"
        );
        assert!(serde_json::from_str::<Row>("[1, \"x\"]").is_err());
    }
}
