//! The serde form of the three-component types ([`crate::Pose2`], [`crate::Twist2`],
//! [`crate::Wrench2`]): written as an object with named fields (`{"x", "y", "theta"}`,
//! `{"vx", "vy", "omega"}`, `{"fx", "fy", "torque"}`), read from that object or from a
//! three-number array in the same order (`[x, y, θ]`), so that a hand-written data file
//! may use either. Unknown or missing fields are refused by name.

use serde::de::{self, MapAccess, SeqAccess, Visitor};
use std::fmt;
use std::marker::PhantomData;

/// A type with three named `f64` components.
pub(crate) trait Triple: Sized {
    /// The type's name in messages.
    const NAME: &'static str;
    /// The component names, in order.
    const FIELDS: [&'static str; 3];
    /// The value from its components.
    fn from_components(c: [f64; 3]) -> Self;
}

struct TripleVisitor<T>(PhantomData<T>);

impl<'de, T: Triple> Visitor<'de> for TripleVisitor<T> {
    type Value = T;

    fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
        let [a, b, c] = T::FIELDS;
        write!(
            f,
            "a {} as {{\"{a}\", \"{b}\", \"{c}\"}} or [{a}, {b}, {c}]",
            T::NAME
        )
    }

    fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<T, A::Error> {
        let mut c = [0.0; 3];
        for (i, slot) in c.iter_mut().enumerate() {
            *slot = seq
                .next_element()?
                .ok_or_else(|| de::Error::invalid_length(i, &self))?;
        }
        if seq.next_element::<de::IgnoredAny>()?.is_some() {
            return Err(de::Error::invalid_length(4, &self));
        }
        Ok(T::from_components(c))
    }

    fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> Result<T, A::Error> {
        let mut c: [Option<f64>; 3] = [None; 3];
        while let Some(key) = map.next_key::<String>()? {
            let Some(i) = T::FIELDS.iter().position(|f| *f == key) else {
                return Err(de::Error::unknown_field(&key, &T::FIELDS));
            };
            if c[i].is_some() {
                return Err(de::Error::duplicate_field(T::FIELDS[i]));
            }
            c[i] = Some(map.next_value()?);
        }
        let mut out = [0.0; 3];
        for i in 0..3 {
            out[i] = c[i].ok_or_else(|| de::Error::missing_field(T::FIELDS[i]))?;
        }
        Ok(T::from_components(out))
    }
}

/// Deserialises a [`Triple`] from its object or array form.
pub(crate) fn deserialize<'de, T: Triple, D: de::Deserializer<'de>>(d: D) -> Result<T, D::Error> {
    d.deserialize_any(TripleVisitor::<T>(PhantomData))
}

/// Implements `Deserialize` through [`deserialize`] and `Serialize` as the named object.
macro_rules! triple_serde {
    ($ty:ident, $name:literal, $a:ident, $b:ident, $c:ident) => {
        impl $crate::triple::Triple for $ty {
            const NAME: &'static str = $name;
            const FIELDS: [&'static str; 3] = [stringify!($a), stringify!($b), stringify!($c)];
            fn from_components(c: [f64; 3]) -> Self {
                Self::new(c[0], c[1], c[2])
            }
        }

        impl<'de> serde::Deserialize<'de> for $ty {
            fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
                $crate::triple::deserialize(d)
            }
        }

        impl serde::Serialize for $ty {
            fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
                use serde::ser::SerializeStruct;
                let mut st = s.serialize_struct($name, 3)?;
                st.serialize_field(stringify!($a), &self.$a)?;
                st.serialize_field(stringify!($b), &self.$b)?;
                st.serialize_field(stringify!($c), &self.$c)?;
                st.end()
            }
        }
    };
}
pub(crate) use triple_serde;

#[cfg(test)]
mod tests {
    use crate::{Pose2, Twist2, Wrench2};

    #[test]
    fn object_and_array_forms() {
        let p: Pose2 = serde_json::from_str(r#"{"x": 1, "y": 2.5, "theta": -0.5}"#).unwrap();
        assert_eq!(p, Pose2::new(1.0, 2.5, -0.5));
        let q: Pose2 = serde_json::from_str("[1, 2.5, -0.5]").unwrap();
        assert_eq!(p, q);
        assert_eq!(
            serde_json::to_string(&p).unwrap(),
            r#"{"x":1.0,"y":2.5,"theta":-0.5}"#
        );
        let t: Twist2 = serde_json::from_str("[0.1, 0, 2]").unwrap();
        assert_eq!(t, Twist2::new(0.1, 0.0, 2.0));
        let w: Wrench2 = serde_json::from_str(r#"{"torque": 3, "fx": 1, "fy": 2}"#).unwrap();
        assert_eq!(w, Wrench2::new(1.0, 2.0, 3.0));
        for bad in [
            "[1, 2]",
            "[1, 2, 3, 4]",
            r#"{"x": 1, "y": 2}"#,
            r#"{"x": 1, "y": 2, "theta": 3, "z": 0}"#,
            r#"{"x": 1, "x": 1, "y": 2, "theta": 3}"#,
            r#""pose""#,
        ] {
            let e = serde_json::from_str::<Pose2>(bad).unwrap_err().to_string();
            assert!(!e.is_empty(), "{bad}");
        }
        let e = serde_json::from_str::<Pose2>(r#"{"x": 1, "y": 2, "th": 3}"#)
            .unwrap_err()
            .to_string();
        assert!(e.contains("unknown field `th`"), "{e}");
    }
}
