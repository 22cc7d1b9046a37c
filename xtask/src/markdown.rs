//! The markdown table of the generated documents, written once.

use std::fmt::Write;

/// How a column's cells sit: `---` or `---:` in the rule under the header.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Align {
    Left,
    Right,
}

/// `| a | b |`, the rule (one entry of `align` per column), one line per row,
/// then a blank line.
pub fn table(out: &mut String, header: &[String], align: &[Align], rows: &[Vec<String>]) {
    let line = |out: &mut String, cells: &[String]| {
        let _ = writeln!(out, "| {} |", cells.join(" | "));
    };
    line(out, header);
    out.push('|');
    for a in align {
        out.push_str(match a {
            Align::Left => "---|",
            Align::Right => "---:|",
        });
    }
    out.push('\n');
    for row in rows {
        line(out, row);
    }
    out.push('\n');
}

#[cfg(test)]
mod tests {
    use super::{Align, table};

    #[test]
    fn a_table_has_its_header_rule_rows_and_a_blank_line() {
        let mut out = String::new();
        let cells = |c: &[&str]| c.iter().map(|s| (*s).to_owned()).collect::<Vec<_>>();
        table(
            &mut out,
            &cells(&["method", "N"]),
            &[Align::Left, Align::Right],
            &[cells(&["F-test", "1000"]), cells(&["Wald", "—"])],
        );
        assert_eq!(
            out,
            "| method | N |\n|---|---:|\n| F-test | 1000 |\n| Wald | — |\n\n"
        );
    }
}
