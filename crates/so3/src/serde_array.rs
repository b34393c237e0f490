//! Serde support for `[U; N]` of any length `N` (serde's own impls stop at 32 and do
//! not cover a generic `N`): a tuple of `N` elements, deserialized without allocation
//! (elements only need `Copy`).

use core::fmt;
use core::marker::PhantomData;

use serde::de::{Deserialize, Deserializer, Error, SeqAccess, Visitor};
use serde::ser::{Serialize, SerializeTuple, Serializer};

/// Serializes `[U; N]` as a tuple of `N` elements.
pub(crate) fn serialize<S, U, const N: usize>(
    value: &[U; N],
    serializer: S,
) -> Result<S::Ok, S::Error>
where
    S: Serializer,
    U: Serialize,
{
    let mut tuple = serializer.serialize_tuple(N)?;
    for element in value {
        tuple.serialize_element(element)?;
    }
    tuple.end()
}

struct ArrayVisitor<U, const N: usize>(PhantomData<U>);

impl<'de, U, const N: usize> Visitor<'de> for ArrayVisitor<U, N>
where
    U: Deserialize<'de> + Copy,
{
    type Value = [U; N];

    fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "an array of {N} elements")
    }

    fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<Self::Value, A::Error> {
        let Some(first) = seq.next_element::<U>()? else {
            // Only an empty array accepts an empty sequence.
            return <[U; N]>::try_from(&[][..]).map_err(|_| A::Error::invalid_length(0, &self));
        };
        if N == 0 {
            return Err(A::Error::invalid_length(1, &self));
        }
        let mut out = [first; N];
        for (i, slot) in out.iter_mut().enumerate().skip(1) {
            *slot = seq
                .next_element()?
                .ok_or_else(|| A::Error::invalid_length(i, &self))?;
        }
        if seq.next_element::<serde::de::IgnoredAny>()?.is_some() {
            return Err(A::Error::invalid_length(N + 1, &self));
        }
        Ok(out)
    }
}

/// Deserializes `[U; N]` from a sequence of exactly `N` elements.
pub(crate) fn deserialize<'de, D, U, const N: usize>(deserializer: D) -> Result<[U; N], D::Error>
where
    D: Deserializer<'de>,
    U: Deserialize<'de> + Copy,
{
    deserializer.deserialize_tuple(N, ArrayVisitor::<U, N>(PhantomData))
}
