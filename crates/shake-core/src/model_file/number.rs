//! How numbers are read from the model text. A numeric field takes any YAML
//! number: decimal, exponent and integer forms (`1150`, `1.15e3`, `0x47E`,
//! `0o2176`, `0b10001111110`), `.inf`/`.nan` (rejected later by validation as
//! not finite). A string is a type error, also one that looks like a number
//! (`"1150"`, `!!str 1150`), and a number too large for a double (`1e309`)
//! is "out of range" rather than a string.

use serde::de::{self, Deserializer, IgnoredAny, SeqAccess, Unexpected, Visitor};
use std::fmt;

/// One number, accepted in any YAML numeric form.
struct Num(f64);

impl<'de> de::Deserialize<'de> for Num {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        // `deserialize_any` lets the YAML reader honour tags and quotes
        // (`deserialize_f64` would read `!!str 1150` as a number).
        d.deserialize_any(NumVisitor).map(Num)
    }
}

struct NumVisitor;

impl<'de> Visitor<'de> for NumVisitor {
    type Value = f64;

    fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
        f.write_str("a number")
    }
    fn visit_f64<E: de::Error>(self, v: f64) -> Result<f64, E> {
        Ok(v)
    }
    fn visit_i64<E: de::Error>(self, v: i64) -> Result<f64, E> {
        Ok(v as f64)
    }
    fn visit_u64<E: de::Error>(self, v: u64) -> Result<f64, E> {
        Ok(v as f64)
    }
    fn visit_i128<E: de::Error>(self, v: i128) -> Result<f64, E> {
        Ok(v as f64)
    }
    fn visit_u128<E: de::Error>(self, v: u128) -> Result<f64, E> {
        Ok(v as f64)
    }
    fn visit_str<E: de::Error>(self, v: &str) -> Result<f64, E> {
        match v.trim().parse::<f64>() {
            // The YAML reader hands over a decimal beyond f64's range as text.
            Ok(x) if x.is_infinite() && !v.to_ascii_lowercase().contains("inf") => {
                Err(E::custom(format!(
                    "{v} is out of range: a number's magnitude must be at most 1.8e308"
                )))
            }
            Ok(_) => Err(E::custom(format!(
                "expected a number, got the string \"{v}\" (write numbers without quotes or a string tag)"
            ))),
            Err(_) => Err(E::invalid_type(Unexpected::Str(v), &self)),
        }
    }
}

/// A numeric field.
pub(super) fn number<'de, D: Deserializer<'de>>(d: D) -> Result<f64, D::Error> {
    <Num as de::Deserialize>::deserialize(d).map(|n| n.0)
}

/// `N` numbers in a sequence.
struct Arr<const N: usize>([f64; N]);

impl<'de, const N: usize> de::Deserialize<'de> for Arr<N> {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        d.deserialize_seq(ArrVisitor::<N>).map(Arr)
    }
}

struct ArrVisitor<const N: usize>;

impl<'de, const N: usize> Visitor<'de> for ArrVisitor<N> {
    type Value = [f64; N];

    fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
        write!(f, "an array of length {N}")
    }
    fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<[f64; N], A::Error> {
        let mut out = [0.0; N];
        for (i, slot) in out.iter_mut().enumerate() {
            match seq.next_element::<Num>()? {
                Some(n) => *slot = n.0,
                None => return Err(de::Error::invalid_length(i, &self)),
            }
        }
        let mut len = N;
        while seq.next_element::<IgnoredAny>()?.is_some() {
            len += 1;
        }
        if len > N {
            return Err(de::Error::invalid_length(len, &self));
        }
        Ok(out)
    }
}

/// A field of `N` numbers.
pub(super) fn array<'de, D: Deserializer<'de>, const N: usize>(d: D) -> Result<[f64; N], D::Error> {
    <Arr<N> as de::Deserialize>::deserialize(d).map(|a| a.0)
}

/// An optional field of `N` numbers (`null` is absent).
pub(super) fn optional_array<'de, D: Deserializer<'de>, const N: usize>(
    d: D,
) -> Result<Option<[f64; N]>, D::Error> {
    <Option<Arr<N>> as de::Deserialize>::deserialize(d).map(|a| a.map(|a| a.0))
}

/// `N` numbers from a sequence already opened by another visitor (a field
/// that takes either a word or numbers, such as an excitation's `torque`).
pub(super) fn array_in_seq<'de, A: SeqAccess<'de>, const N: usize>(
    seq: A,
) -> Result<[f64; N], A::Error> {
    ArrVisitor::<N>.visit_seq(seq)
}

/// Numbers from a sequence already opened by another visitor (a field that
/// takes either one number or a list).
pub(super) fn list_in_seq<'de, A: SeqAccess<'de>>(seq: A) -> Result<Vec<f64>, A::Error> {
    ListVisitor.visit_seq(seq)
}

/// A sequence of numbers of any length.
struct List(Vec<f64>);

impl<'de> de::Deserialize<'de> for List {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        d.deserialize_seq(ListVisitor).map(List)
    }
}

struct ListVisitor;

impl<'de> Visitor<'de> for ListVisitor {
    type Value = Vec<f64>;

    fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
        f.write_str("a list of numbers")
    }
    fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<Vec<f64>, A::Error> {
        let mut out = Vec::new();
        while let Some(n) = seq.next_element::<Num>()? {
            out.push(n.0);
        }
        Ok(out)
    }
}

/// A list of numbers; its length is bounded by the text's.
pub(super) fn list<'de, D: Deserializer<'de>>(d: D) -> Result<Vec<f64>, D::Error> {
    <List as de::Deserialize>::deserialize(d).map(|a| a.0)
}

/// An optional list of numbers (`null` is absent); its length is bounded
/// by the text's.
pub(super) fn optional_list<'de, D: Deserializer<'de>>(d: D) -> Result<Option<Vec<f64>>, D::Error> {
    <Option<List> as de::Deserialize>::deserialize(d).map(|a| a.map(|a| a.0))
}

/// An optional field of `R` rows of `N` numbers (`null` is absent).
pub(super) fn optional_rows<'de, D: Deserializer<'de>, const R: usize, const N: usize>(
    d: D,
) -> Result<Option<[[f64; N]; R]>, D::Error> {
    struct Rows<const R: usize, const N: usize>([[f64; N]; R]);
    impl<'de, const R: usize, const N: usize> de::Deserialize<'de> for Rows<R, N> {
        fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
            d.deserialize_seq(RowsVisitor::<R, N>).map(Rows)
        }
    }
    struct RowsVisitor<const R: usize, const N: usize>;
    impl<'de, const R: usize, const N: usize> Visitor<'de> for RowsVisitor<R, N> {
        type Value = [[f64; N]; R];
        fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
            write!(f, "{R} rows of {N} numbers")
        }
        fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<Self::Value, A::Error> {
            let mut out = [[0.0; N]; R];
            for (i, slot) in out.iter_mut().enumerate() {
                match seq.next_element::<Arr<N>>()? {
                    Some(row) => *slot = row.0,
                    None => return Err(de::Error::invalid_length(i, &self)),
                }
            }
            let mut len = R;
            while seq.next_element::<IgnoredAny>()?.is_some() {
                len += 1;
            }
            if len > R {
                return Err(de::Error::invalid_length(len, &self));
            }
            Ok(out)
        }
    }
    <Option<Rows<R, N>> as de::Deserialize>::deserialize(d).map(|a| a.map(|a| a.0))
}

/// An optional numeric field (`null` is absent).
pub(super) fn optional_number<'de, D: Deserializer<'de>>(d: D) -> Result<Option<f64>, D::Error> {
    <Option<Num> as de::Deserialize>::deserialize(d).map(|a| a.map(|a| a.0))
}
