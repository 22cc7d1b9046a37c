//! What a diagnosis read and how: files, tags, channels, settings, segments, and
//! the screen's summary.

use super::*;

/// What the diagnosis read and how: files, tags, channels, settings, segments.
pub(super) fn header(out: &mut dyn Write, report: &Report) -> io::Result<()> {
    writeln!(out, "mpm {}", report.version)?;
    if let Some(files) = &report.files {
        write!(out, "model {}, data {}", files.model, files.data)?;
        if let Some(b) = &files.baseline {
            write!(out, ", baseline {b}")?;
        }
        writeln!(out)?;
        if let Some(w) = &files.written {
            writeln!(out, "written to {}: {}", w.dir, w.files.join(", "))?;
            if !w.removed.is_empty() {
                writeln!(
                    out,
                    "removed from {} (an earlier run's files, listed in its {}): {}",
                    w.dir,
                    crate::out_dir::MANIFEST,
                    w.removed.join(", ")
                )?;
            }
        }
    }
    writeln!(
        out,
        "inputs: {}; outputs: {}",
        report.inputs.join(", "),
        report.outputs.join(", ")
    )?;
    let channels: Vec<String> = report
        .channels
        .iter()
        .map(|c| format!("{} = {} → {}", c.name, c.input, c.output))
        .collect();
    writeln!(out, "channels: {}", channels.join(", "))?;
    let s = &report.settings;
    let opt = |v: Option<usize>| v.map_or_else(|| "-".to_owned(), |v| v.to_string());
    writeln!(
        out,
        "settings: skip {}, baseline skip {}, from {}, to {}, settling {} samples, α {}, test order {}, max order {}, L {}, window {}, mean {}",
        opt(s.skip),
        opt(s.baseline_skip),
        s.from.as_deref().unwrap_or("-"),
        s.to.as_deref().unwrap_or("-"),
        opt(s.settling_samples),
        s.alpha,
        s.test_order,
        s.max_order,
        s.largest_lag,
        s.lag_window,
        s.mean
    )?;
    if let Some(segments) = &report.segments {
        let mut files = vec![("data", &segments.data)];
        if let Some(b) = &segments.baseline {
            files.push(("baseline", b));
        }
        for (which, r) in files {
            writeln!(
                out,
                "{which}: {} rows read, {} analysed in {} segments ({} dropped as shorter than {} rows); lost: {} with a missing value, {} samples in gaps, {} settling, {} skipped, {} in short segments",
                r.rows,
                r.rows_used,
                r.used.len(),
                r.dropped.len(),
                r.min_segment_rows,
                r.lost.missing_value,
                r.lost.gap_samples,
                r.lost.settling,
                r.lost.skip,
                r.lost.short_segments
            )?;
            for (n, seg) in r.used.iter().enumerate() {
                let cause = match which {
                    "data" => screen_cause(report, seg.first_line),
                    _ => String::new(),
                };
                writeln!(
                    out,
                    "  segment {}: lines {}–{}, {} rows, {} analysed{cause}",
                    n + 1,
                    seg.first_line,
                    seg.last_line,
                    seg.rows,
                    seg.rows_used
                )?;
            }
            for seg in &r.dropped {
                writeln!(
                    out,
                    "  dropped: lines {}–{}, {} rows (too short)",
                    seg.first_line, seg.last_line, seg.rows
                )?;
            }
        }
    }
    if let Some(rows) = &report.quality {
        screen_summary(out, rows)?;
    }
    for u in &report.untestable_inputs {
        writeln!(out, "not testable: {} — {}", u.name, u.reason)?;
    }
    Ok(())
}

/// `screen: TI-1: 1 spike (line 4002); AI-2: 1440 flatline (lines 3002–4441)`:
/// per column and kind, the cells and the lines of the first stretch.
pub(super) fn screen_summary(out: &mut dyn Write, rows: &[quality::QualityRow]) -> io::Result<()> {
    if rows.is_empty() {
        return writeln!(out, "screen: nothing found");
    }
    writeln!(
        out,
        "screen (cells per column and kind; every stretch is in the JSON `quality`):"
    )?;
    let mut columns: Vec<&str> = Vec::new();
    for row in rows {
        if !columns.contains(&row.column.as_str()) {
            columns.push(&row.column);
        }
    }
    for column in columns {
        let mut kinds: Vec<quality::Kind> = Vec::new();
        for row in rows.iter().filter(|r| r.column == column) {
            if !kinds.contains(&row.kind) {
                kinds.push(row.kind);
            }
        }
        let parts: Vec<String> = kinds
            .iter()
            .map(|&kind| {
                let of_kind: Vec<_> = rows
                    .iter()
                    .filter(|r| r.column == column && r.kind == kind)
                    .collect();
                if kind.is_column_kind() {
                    return format!("{} (the whole column)", kind.name());
                }
                let cells: usize = of_kind.iter().map(|r| r.count).sum();
                let first = of_kind[0];
                let lines = if first.first_line == first.last_line {
                    format!("line {}", first.first_line)
                } else {
                    format!("lines {}–{}", first.first_line, first.last_line)
                };
                let more = if of_kind.len() > 1 {
                    format!(", first of {} stretches", of_kind.len())
                } else {
                    String::new()
                };
                format!("{cells} {} ({lines}{more})", kind.name())
            })
            .collect();
        writeln!(out, "  {column}: {}", parts.join(", "))?;
    }
    Ok(())
}

/// ` (starts after the screened TI-1 spike, line 4002)` when a screened stretch
/// of the data ends on the line before a segment's first line.
pub(super) fn screen_cause(report: &Report, first_line: usize) -> String {
    let Some(rows) = &report.quality else {
        return String::new();
    };
    let causes: Vec<String> = rows
        .iter()
        .filter(|r| !r.kind.is_column_kind() && r.last_line + 1 == first_line)
        .map(|r| format!("{} {} on line {}", r.column, r.kind.name(), r.last_line))
        .collect();
    if causes.is_empty() {
        String::new()
    } else {
        format!(" (starts after the screened {})", causes.join(", "))
    }
}
