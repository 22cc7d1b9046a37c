//! The cross (decussation) location rule.

use signal::Channel;

/// The abnormal rows (outputs) and columns (inputs) of the crossing, 0-based:
/// named, so the two lists cannot be swapped.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Abnormal<'a> {
    /// Outputs `i` with `MQI_i` below its threshold.
    pub rows: &'a [usize],
    /// Inputs `j` whose CAID moved beyond its threshold.
    pub columns: &'a [usize],
}

/// Every channel whose row and column are both abnormal: the
/// Cartesian product `abnormal_rows × abnormal_columns`, sorted and
/// without duplicates.
///
/// The rule cannot tell which mismatch flagged which index: a row flagged by
/// one mismatch and a column flagged by another produce a channel that is not
/// mismatched at all.
///
/// ```
/// use decussation::{Abnormal, Channel, cross};
/// let located = cross(&Abnormal { rows: &[0], columns: &[1, 0] });
/// assert_eq!(located, vec![Channel::new(0, 0), Channel::new(0, 1)]);
/// ```
pub fn cross(abnormal: &Abnormal<'_>) -> Vec<Channel> {
    let mut rows = abnormal.rows.to_vec();
    rows.sort_unstable();
    rows.dedup();
    let mut columns = abnormal.columns.to_vec();
    columns.sort_unstable();
    columns.dedup();
    rows.iter()
        .flat_map(|&row| columns.iter().map(move |&column| Channel::new(row, column)))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn empty_side_locates_nothing() {
        assert!(
            cross(&Abnormal {
                rows: &[0, 1],
                columns: &[]
            })
            .is_empty()
        );
        assert!(
            cross(&Abnormal {
                rows: &[],
                columns: &[0]
            })
            .is_empty()
        );
    }

    #[test]
    fn duplicates_and_order_do_not_matter() {
        assert_eq!(
            cross(&Abnormal {
                rows: &[1, 0, 1],
                columns: &[1, 1]
            }),
            vec![Channel::new(0, 1), Channel::new(1, 1)]
        );
    }
}
