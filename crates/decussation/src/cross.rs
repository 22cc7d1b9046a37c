//! The cross (decussation) location rule.

use signal::Channel;

/// Every channel whose row and column are both abnormal: the
/// Cartesian product `abnormal_rows × abnormal_columns`, sorted and
/// without duplicates.
///
/// The rule cannot tell which mismatch flagged which index: a row flagged by
/// one mismatch and a column flagged by another produce a channel that is not
/// mismatched at all.
///
/// ```
/// use decussation::{Channel, cross};
/// let located = cross(&[0], &[1, 0]);
/// assert_eq!(located, vec![Channel::new(0, 0), Channel::new(0, 1)]);
/// ```
pub fn cross(abnormal_rows: &[usize], abnormal_columns: &[usize]) -> Vec<Channel> {
    let mut rows = abnormal_rows.to_vec();
    rows.sort_unstable();
    rows.dedup();
    let mut columns = abnormal_columns.to_vec();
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
        assert!(cross(&[0, 1], &[]).is_empty());
        assert!(cross(&[], &[0]).is_empty());
    }

    #[test]
    fn duplicates_and_order_do_not_matter() {
        assert_eq!(
            cross(&[1, 0, 1], &[1, 1]),
            vec![Channel::new(0, 1), Channel::new(1, 1)]
        );
    }
}
