//! Serde helpers that write 0-based indices 1-based, as every report key is
//! (SPEC: code is 0-based, what a user reads is 1-based). Public so that the other
//! method crates serialize their channels the same way.

use serde::ser::{SerializeSeq, Serializer};

/// `[(output, input), …]` 0-based as `[[output, input], …]` 1-based.
pub fn one_based_channels<S: Serializer>(
    channels: &[(usize, usize)],
    serializer: S,
) -> Result<S::Ok, S::Error> {
    let mut seq = serializer.serialize_seq(Some(channels.len()))?;
    for (output, input) in channels {
        seq.serialize_element(&[output + 1, input + 1])?;
    }
    seq.end()
}

/// An index `i` as `i + 1`.
pub fn one_based<S: Serializer>(index: &usize, serializer: S) -> Result<S::Ok, S::Error> {
    serializer.serialize_u64(*index as u64 + 1)
}

/// Indices `[i, …]` as `[i + 1, …]`.
pub fn one_based_list<S: Serializer>(indices: &[usize], serializer: S) -> Result<S::Ok, S::Error> {
    let mut seq = serializer.serialize_seq(Some(indices.len()))?;
    for index in indices {
        seq.serialize_element(&(index + 1))?;
    }
    seq.end()
}
