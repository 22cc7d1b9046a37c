//! File lines of CSV records, right on LF, CRLF and CR files.
//!
//! The csv reader's own line count is one short on CRLF files (a record's
//! position is taken before the `\n` of the previous line's `\r\n` is consumed)
//! and never advances on CR-only files (old Mac exports), so the lines are
//! counted here from the records' byte offsets: a line ends at `\r\n`, `\n` or a
//! lone `\r` — the terminators the csv reader itself accepts.

/// Counts line ends up to increasing byte offsets.
pub(super) struct LineCounter<'a> {
    bytes: &'a [u8],
    offset: usize,
    line: usize,
}

impl<'a> LineCounter<'a> {
    pub(super) fn new(text: &'a str) -> Self {
        Self {
            bytes: text.as_bytes(),
            offset: 0,
            line: 1,
        }
    }

    /// The 1-based line of the record starting at byte `offset` (offsets given
    /// in increasing order). Line ends at the offset itself (blank lines the
    /// reader skips) are passed over first.
    pub(super) fn line_at(&mut self, offset: usize) -> usize {
        let mut offset = offset.min(self.bytes.len());
        while offset < self.bytes.len() && matches!(self.bytes[offset], b'\r' | b'\n') {
            offset += 1;
        }
        let from = self.offset.min(offset);
        let span = &self.bytes[from..offset];
        self.line += span
            .iter()
            .enumerate()
            .filter(|&(k, &b)| b == b'\n' || (b == b'\r' && span.get(k + 1) != Some(&b'\n')))
            .count();
        self.offset = offset;
        self.line
    }
}

#[cfg(test)]
mod tests {
    use super::LineCounter;

    /// The lines of every record of `text` as the csv reader splits it.
    fn record_lines(text: &str) -> Vec<usize> {
        let mut reader = csv::ReaderBuilder::new()
            .has_headers(false)
            .flexible(true)
            .from_reader(text.as_bytes());
        let mut lines = LineCounter::new(text);
        reader
            .records()
            .map(|r| lines.line_at(r.unwrap().position().unwrap().byte() as usize))
            .collect()
    }

    #[test]
    fn lf_crlf_and_cr_files_give_the_same_lines() {
        // A header, two rows, a blank line, a row: lines 1, 2, 3, 5.
        let lf = "a,b\n1,2\n3,4\n\n5,6\n";
        assert_eq!(record_lines(lf), [1, 2, 3, 5]);
        assert_eq!(record_lines(&lf.replace('\n', "\r\n")), [1, 2, 3, 5]);
        assert_eq!(record_lines(&lf.replace('\n', "\r")), [1, 2, 3, 5]);
        // Without a final line end, and a quoted field over two lines.
        assert_eq!(record_lines("a\r\n\"x\r\ny\"\r\nz"), [1, 2, 4]);
        assert_eq!(record_lines("a\r\"x\ry\"\rz"), [1, 2, 4]);
    }
}
