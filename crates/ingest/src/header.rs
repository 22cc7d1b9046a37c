//! The header row: the delimiter, the model's columns and the time column.
//!
//! A model name matches the header `[tags]` gives it, else the header equal to
//! it, else the one header equal to it after [`fold`] (with a note; two are an
//! error listing both).
//!
//! The time column is found by name (`t`, `time`, `timestamp`, `time stamp`,
//! `date`, `datetime`, any case, see [`TIME_NAMES`]), by `--time-column`, or —
//! when no header has such a name — as the first column that is no model tag
//! and whose first cell is a date-time (with a note). A column that looks like
//! time and is not read is named in a note, never ignored silently.

use crate::Result;
use scenarios::ModelSpec;

use crate::IngestError;
use crate::time::{is_date_time, looks_like_iso};

/// Header names (trimmed, lower case) read as the time column.
pub const TIME_NAMES: [&str; 9] = [
    "t",
    "time",
    "timestamp",
    "time stamp",
    "time_stamp",
    "date",
    "datetime",
    "date time",
    "date_time",
];

/// A header that names a time column.
fn is_time_name(header: &str) -> bool {
    TIME_NAMES.contains(&header.trim().to_lowercase().as_str())
}

/// A header as compared with a model name when no header equals it: trimmed,
/// lower case, without a PI path (`\\\\PISRV01\\FIC-101.SP` → `fic-101.sp`) or a
/// unit suffix (`FIC-101.SP [t/h]`, `TI-1 (degC)` → `fic-101.sp`, `ti-1`). A
/// point attribute (`.SP`, `.PV`) is part of the name: the set point and the
/// measurement are different columns.
pub(super) fn fold(header: &str) -> String {
    let mut h = header.trim();
    if let Some(path) = h.strip_prefix("\\\\") {
        h = path.rsplit('\\').next().unwrap_or(path);
    }
    if h.ends_with([']', ')'])
        && let Some(open) = h.rfind(['[', '(']).filter(|&open| open > 0)
    {
        h = &h[..open];
    }
    h.trim().to_lowercase()
}

/// `,`, or the delimiter the header line shows when it has no comma.
pub(super) fn guess_delimiter(text: &str) -> (u8, Option<&'static str>) {
    let header = text.lines().next().unwrap_or("");
    if header.contains(',') {
        (b',', None)
    } else if header.contains(';') {
        (b';', Some("semicolon"))
    } else if header.contains('\t') {
        (b'\t', Some("tab"))
    } else {
        (b',', None)
    }
}

/// The columns a diagnosis reads, 0-based positions in the header.
pub(super) struct Columns {
    /// The model's inputs, in model order.
    pub inputs: Vec<usize>,
    /// The model's outputs, in model order.
    pub outputs: Vec<usize>,
    /// The time column, when there is one.
    pub time: Option<usize>,
}

/// Finds the model's columns and the time column in `names`; `first` is the
/// first data row (for a time column recognised by its content). Notes what it
/// decided that a user should know.
pub(super) fn columns(
    names: &[&str],
    first: Option<&csv::StringRecord>,
    model: &ModelSpec,
    time_column: Option<&str>,
    shown: &str,
    notes: &mut Vec<String>,
) -> Result<Columns> {
    for (index, name) in names.iter().enumerate() {
        if let Some(first) = names[..index].iter().position(|n| n == name) {
            return Err(IngestError::new(format!(
                "{shown}: line 1: column `{name}` appears twice (columns {} and {}); \
                 every column needs its own name",
                first + 1,
                index + 1
            )));
        }
    }
    let missing = |name: &str, role: String| {
        let one_column = if names.len() == 1 {
            " (one column only: is the delimiter right? --delimiter sets it)"
        } else {
            ""
        };
        IngestError::new(format!(
            "{shown}: no column `{name}` ({role}); the header has: {}{one_column}",
            names.join(", ")
        ))
    };
    let mut folded = Vec::new();
    let mut find = |name: &str, role: String| -> Result<usize> {
        let tagged = model.data.tags.iter().find(|(n, _)| n == name);
        let wanted = tagged.map_or(name, |(_, header)| header.as_str());
        if let Some(c) = names.iter().position(|h| *h == wanted) {
            return Ok(c);
        }
        let candidates: Vec<usize> = (0..names.len())
            .filter(|&c| fold(names[c]) == fold(wanted))
            .collect();
        match candidates.as_slice() {
            [c] => {
                folded.push(format!("`{}` → {name}", names[*c]));
                Ok(*c)
            }
            [] => Err(match tagged {
                Some((_, header)) => missing(header, format!("[tags] {name}, {role}")),
                None => missing(name, role),
            }),
            several => Err(IngestError::new(format!(
                "{shown}: line 1: {} all match `{wanted}` ({role}); name its column in the \
                 model file's [tags] table",
                several
                    .iter()
                    .map(|&c| format!("`{}` (column {})", names[c], c + 1))
                    .collect::<Vec<_>>()
                    .join(", ")
            ))),
        }
    };
    let inputs = model
        .input_names
        .iter()
        .enumerate()
        .map(|(j, n)| find(n, format!("the model's input {}", j + 1)))
        .collect::<Result<Vec<_>>>()?;
    let outputs = model
        .output_names
        .iter()
        .enumerate()
        .map(|(i, n)| find(n, format!("the model's output {}", i + 1)))
        .collect::<Result<Vec<_>>>()?;
    if !folded.is_empty() {
        notes.push(format!(
            "{shown}: columns matched after trimming, case folding and dropping a PI path or a \
             unit suffix: {} ([tags] in the model file names them exactly)",
            folded.join(", ")
        ));
    }
    let used: Vec<usize> = inputs.iter().chain(&outputs).copied().collect();
    let time = match time_column {
        Some(name) => Some(named_time_column(names, name, shown, &missing)?),
        None => found_time_column(names, &used, first, shown, notes)?,
    };
    // Every other column that looks like time is named, so none is ignored
    // without a word.
    let first_cell = |c: usize| first.and_then(|r| r.get(c)).unwrap_or("");
    let ignored: Vec<String> = (0..names.len())
        .filter(|c| !used.contains(c) && Some(*c) != time)
        .filter(|&c| {
            is_time_name(names[c]) || looks_like_iso(first_cell(c)) || is_date_time(first_cell(c))
        })
        .map(|c| format!("`{}` (column {})", names[c], c + 1))
        .collect();
    if !ignored.is_empty() {
        let read = time.map_or("no time column is read".to_owned(), |c| {
            format!("the time column is `{}`", names[c])
        });
        notes.push(format!(
            "{shown}: {} {} like time but {} not read ({read}; --time-column chooses)",
            ignored.join(", "),
            if ignored.len() == 1 { "looks" } else { "look" },
            if ignored.len() == 1 { "is" } else { "are" },
        ));
    }
    Ok(Columns {
        inputs,
        outputs,
        time,
    })
}

/// `--time-column NAME`: the column of that name, or the one column that
/// matches it after trimming and case folding.
fn named_time_column(
    names: &[&str],
    name: &str,
    shown: &str,
    missing: &dyn Fn(&str, String) -> IngestError,
) -> Result<usize> {
    if let Some(c) = names.iter().position(|h| *h == name) {
        return Ok(c);
    }
    let folded = name.trim().to_lowercase();
    let matches: Vec<usize> = (0..names.len())
        .filter(|&c| names[c].trim().to_lowercase() == folded)
        .collect();
    match matches.as_slice() {
        [c] => Ok(*c),
        [] => Err(missing(name, "--time-column".to_owned())),
        several => Err(two_time_columns(names, several, shown)),
    }
}

/// The time column by name, else the first unused column whose first cell is a
/// date-time (noted), else none.
fn found_time_column(
    names: &[&str],
    used: &[usize],
    first: Option<&csv::StringRecord>,
    shown: &str,
    notes: &mut Vec<String>,
) -> Result<Option<usize>> {
    let by_name: Vec<usize> = (0..names.len())
        .filter(|c| !used.contains(c) && is_time_name(names[*c]))
        .collect();
    match by_name.as_slice() {
        [c] => return Ok(Some(*c)),
        [] => {}
        several => return Err(two_time_columns(names, several, shown)),
    }
    let Some(first) = first else {
        return Ok(None);
    };
    let by_content =
        (0..names.len()).find(|c| !used.contains(c) && is_date_time(first.get(*c).unwrap_or("")));
    if let Some(c) = by_content {
        notes.push(format!(
            "{shown}: column {} (`{}`) is read as the time column: it is no model tag and \
             its first cell `{}` is a date-time (--time-column chooses another)",
            c + 1,
            names[c],
            first.get(c).unwrap_or("")
        ));
    }
    Ok(by_content)
}

fn two_time_columns(names: &[&str], columns: &[usize], shown: &str) -> IngestError {
    let list: Vec<String> = columns
        .iter()
        .map(|&c| format!("`{}` (column {})", names[c], c + 1))
        .collect();
    IngestError::new(format!(
        "{shown}: line 1: {} all look like the time column; name the one to read with \
         --time-column (mpm reads one column of whole stamps: a date and a time of day in \
         two columns must be joined in the export)",
        list.join(", ")
    ))
}

#[cfg(test)]
mod tests {
    use super::fold;

    #[test]
    fn folding_drops_case_space_a_pi_path_and_a_unit_suffix_only() {
        assert_eq!(fold("  FIC-101.SP [t/h] "), "fic-101.sp");
        assert_eq!(fold("\\\\PISRV01\\FIC-101.SP"), "fic-101.sp");
        assert_eq!(fold("\\\\PISRV01\\UNIT7\\TI-1 (degC)"), "ti-1");
        assert_eq!(fold("ti-1"), "ti-1");
        // A point attribute stays; a bracket inside the name stays.
        assert_ne!(fold("FIC-101.PV"), fold("FIC-101.SP"));
        assert_eq!(fold("[x]"), "[x]");
        assert_eq!(fold("A(1)B"), "a(1)b");
    }
}
