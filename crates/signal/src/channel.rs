//! The input → output channel every crate of mpm names, and the serde helpers
//! that write 0-based indices 1-based, as every report key is (code is 0-based,
//! what a user reads is 1-based).

use std::fmt;

use serde::ser::{SerializeSeq, Serializer};
use serde::{Deserialize, Deserializer, Serialize};

/// An input → output channel, 0-based in code. Displays 1-based as the engineer
/// writes it (`G21` is the channel from input 1 to output 2, `G10,3` once an index
/// has two digits) and serializes as the 1-based pair `[output, input]`.
///
/// ```
/// use signal::Channel;
/// let g21 = Channel::new(1, 0);
/// assert_eq!(g21.to_string(), "G21");
/// assert_eq!(Channel::new(9, 2).to_string(), "G10,3");
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct Channel {
    /// 0-based output index `i`.
    pub output: usize,
    /// 0-based input index `j`.
    pub input: usize,
}

impl Channel {
    /// The channel from input `input` to output `output` (both 0-based).
    pub const fn new(output: usize, input: usize) -> Self {
        Self { output, input }
    }
}

impl fmt::Display for Channel {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let (o, i) = (self.output + 1, self.input + 1);
        if o < 10 && i < 10 {
            write!(f, "G{o}{i}")
        } else {
            write!(f, "G{o},{i}")
        }
    }
}

impl Serialize for Channel {
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        [self.output + 1, self.input + 1].serialize(serializer)
    }
}

impl<'de> Deserialize<'de> for Channel {
    /// The 1-based pair `[output, input]`; 0 is refused.
    fn deserialize<D: Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        let [output, input] = <[usize; 2]>::deserialize(deserializer)?;
        if output == 0 || input == 0 {
            return Err(serde::de::Error::custom(format!(
                "channel [{output}, {input}]: indices are 1-based"
            )));
        }
        Ok(Self::new(output - 1, input - 1))
    }
}

/// Serde helpers for 0-based indices written 1-based (`#[serde(serialize_with)]`).
pub mod one_based {
    use super::{SerializeSeq, Serializer};

    /// An index `i` as `i + 1`.
    pub fn index<S: Serializer>(index: &usize, serializer: S) -> Result<S::Ok, S::Error> {
        serializer.serialize_u64(*index as u64 + 1)
    }

    /// Indices `[i, …]` as `[i + 1, …]`.
    pub fn list<S: Serializer>(indices: &[usize], serializer: S) -> Result<S::Ok, S::Error> {
        let mut seq = serializer.serialize_seq(Some(indices.len()))?;
        for index in indices {
            seq.serialize_element(&(index + 1))?;
        }
        seq.end()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn serializes_one_based_and_reads_back() {
        let channels = vec![Channel::new(1, 0), Channel::new(0, 11)];
        let json = serde_json::to_string(&channels).unwrap();
        assert_eq!(json, "[[2,1],[1,12]]");
        let back: Vec<Channel> = serde_json::from_str(&json).unwrap();
        assert_eq!(back, channels);
    }

    #[test]
    fn zero_is_not_a_one_based_index() {
        let err = serde_json::from_str::<Channel>("[0,1]").unwrap_err();
        assert!(err.to_string().contains("1-based"), "{err}");
        assert!(serde_json::from_str::<Channel>("[1]").is_err());
    }

    #[test]
    fn one_based_helpers_add_one() {
        #[derive(Serialize)]
        struct S {
            #[serde(serialize_with = "one_based::index")]
            i: usize,
            #[serde(serialize_with = "one_based::list")]
            l: Vec<usize>,
        }
        let json = serde_json::to_string(&S {
            i: 0,
            l: vec![0, 4],
        })
        .unwrap();
        assert_eq!(json, r#"{"i":1,"l":[1,5]}"#);
    }
}
