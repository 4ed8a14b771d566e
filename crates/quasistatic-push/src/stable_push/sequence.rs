//! A switching sequence of at most three motions (`"PRP"`, `"RP"`, `""`).

use super::Motion;
use serde::de::{self, Deserializer};
use serde::{Deserialize, Serialize, Serializer};
use std::fmt;

/// A sequence of at most three motions, written and (de)serialised as letters (`"PRP"`,
/// `"RP"`, `""` for the empty plan).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub struct Sequence {
    motions: [Option<Motion>; 3],
}

impl Sequence {
    /// The empty sequence.
    pub const EMPTY: Sequence = Sequence { motions: [None; 3] };

    pub(crate) fn push(&mut self, m: Motion) {
        if let Some(slot) = self.motions.iter_mut().find(|s| s.is_none()) {
            *slot = Some(m);
        }
    }

    /// The motions in order.
    pub fn motions(&self) -> impl Iterator<Item = Motion> + '_ {
        self.motions.iter().flatten().copied()
    }

    /// Number of segments.
    pub fn len(&self) -> usize {
        self.motions().count()
    }

    /// Whether there is no motion at all (goal equal to start).
    pub fn is_empty(&self) -> bool {
        self.motions[0].is_none()
    }
}

impl fmt::Display for Sequence {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        for m in self.motions() {
            write!(f, "{m}")?;
        }
        Ok(())
    }
}

impl std::str::FromStr for Sequence {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        if s.chars().count() > 3 {
            return Err(format!("a plan has at most 3 segments, got {s:?}"));
        }
        let mut seq = Sequence::EMPTY;
        for c in s.chars() {
            seq.push(match c {
                'R' => Motion::R,
                'P' => Motion::P,
                _ => return Err(format!("unknown motion {c:?} in {s:?}")),
            });
        }
        Ok(seq)
    }
}

impl PartialEq<&str> for Sequence {
    fn eq(&self, other: &&str) -> bool {
        self.motions().map(Motion::letter).eq(other.chars())
    }
}

impl Serialize for Sequence {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        let mut buf = [0u8; 3];
        let mut n = 0;
        for m in self.motions() {
            buf[n] = m.letter() as u8;
            n += 1;
        }
        s.serialize_str(std::str::from_utf8(&buf[..n]).unwrap_or(""))
    }
}

impl<'de> Deserialize<'de> for Sequence {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let s = String::deserialize(d)?;
        s.parse().map_err(de::Error::custom)
    }
}
