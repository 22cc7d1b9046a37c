//! File lines of CSV records, right on LF, CRLF and CR files.
//!
//! The csv reader's own line count is one short on CRLF files (a record's
//! position is taken before the `\n` of the previous line's `\r\n` is consumed)
//! and never advances on CR-only files (old Mac exports), so the lines are
//! counted here from the records' byte offsets: a line ends at `\r\n`, `\n` or a
//! lone `\r` — the terminators the csv reader itself accepts.
//!
//! The raw text of a record is read here too: whether a field was quoted (the
//! csv reader does not say; a thousands separator is read in a quoted field
//! only) and a line as written, for notes.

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
        let offset = past_line_ends(self.bytes, offset);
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

/// The offset of the first byte at or after `offset` that ends no line.
fn past_line_ends(bytes: &[u8], offset: usize) -> usize {
    let mut offset = offset.min(bytes.len());
    while offset < bytes.len() && matches!(bytes[offset], b'\r' | b'\n') {
        offset += 1;
    }
    offset
}

/// Whether field `column` (0-based) of the record starting at byte `start` of
/// `text` is quoted: its first byte is `"`, as the csv reader (default quoting,
/// quotes doubled inside a quoted field) reads a quote only there.
pub(super) fn field_is_quoted(text: &str, start: usize, column: usize, delimiter: u8) -> bool {
    let bytes = text.as_bytes();
    let mut at = past_line_ends(bytes, start);
    for _ in 0..column {
        // Past one field: a quoted one to its closing quote, then to the delimiter.
        let mut quoted = bytes.get(at) == Some(&b'"');
        if quoted {
            at += 1;
        }
        loop {
            match bytes.get(at) {
                None | Some(b'\r' | b'\n') if !quoted => return false,
                None => return false,
                Some(b'"') if quoted => {
                    if bytes.get(at + 1) == Some(&b'"') {
                        at += 1;
                    } else {
                        quoted = false;
                    }
                }
                Some(&b) if b == delimiter && !quoted => break,
                Some(_) => {}
            }
            at += 1;
        }
        at += 1;
    }
    bytes.get(at) == Some(&b'"')
}

/// The line of the record starting at byte `start`, as written, up to its line
/// end.
pub(super) fn line_text(text: &str, start: usize) -> &str {
    let from = past_line_ends(text.as_bytes(), start);
    let rest = text.get(from..).unwrap_or("");
    rest.split(['\r', '\n']).next().unwrap_or("")
}

#[cfg(test)]
mod tests {
    use super::{LineCounter, field_is_quoted, line_text};

    #[test]
    fn quoted_fields_are_told_from_their_raw_text() {
        let text = "\r\n1,\"3,498.5\",\"a \"\"b\"\", c\",x\"y,\"\"\n";
        let quoted: Vec<bool> = (0..6).map(|c| field_is_quoted(text, 0, c, b',')).collect();
        assert_eq!(quoted, [false, true, true, false, true, false]);
        assert!(field_is_quoted("a;\"1.234,5\"", 0, 1, b';'));
        assert!(!field_is_quoted("a;\"1.234,5\"", 0, 1, b','));
        assert_eq!(line_text("a,b\r\nt/h,degC\r\n1,2", 3), "t/h,degC");
        assert_eq!(line_text("a\rend", 1), "end");
    }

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
