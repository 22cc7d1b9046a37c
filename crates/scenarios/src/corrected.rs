//! `model-corrected.toml`: the user's model (or scenario) file with the estimated
//! channels replaced, every comment, key and layout kept (`toml_edit`).

use toml_edit::{DocumentMut, Item, Value};

use crate::error::ScenarioError;
use crate::report::EstimatesReport;

/// Significant digits written for an estimate: the intervals are a few percent
/// wide, so four digits say all the data know.
const DIGITS: i32 = 4;

/// `text` (a model or scenario file, as read) with each estimated channel's
/// `gain`, `tau` and `delay` set to the estimate: in its `[[model.channel]]`
/// entry when it has one, else in the `[model]` matrices. A comment above
/// `[model]` lists the changes (before → after). The result parses as a model
/// file; `source_name` prefixes the errors.
pub fn corrected_model(
    text: &str,
    estimates: &EstimatesReport,
    source_name: &str,
) -> Result<String, ScenarioError> {
    let invalid = |key: &str, message: String| ScenarioError::Invalid {
        source_name: source_name.to_owned(),
        location: None,
        key: key.to_owned(),
        message,
    };
    let mut doc: DocumentMut =
        text.parse()
            .map_err(|e: toml_edit::TomlError| ScenarioError::Toml {
                source_name: source_name.to_owned(),
                location: None,
                message: e.message().to_owned(),
            })?;
    let model = doc
        .get_mut("model")
        .and_then(Item::as_table_like_mut)
        .ok_or_else(|| invalid("model", "the file has no [model] table".to_owned()))?;
    let mut changes = Vec::new();
    for row in &estimates.rows {
        let e = &row.estimate;
        let (i, j) = (e.channel.output, e.channel.input);
        let values = [
            ("gain", e.model.gain, rounded(e.gain.value)),
            ("tau", e.model.time_constant, rounded(e.time_constant.value)),
            ("delay", e.model.dead_time, e.dead_time),
        ];
        let entry = model
            .get_mut("channel")
            .and_then(Item::as_array_of_tables_mut)
            .and_then(|tables| {
                tables.iter_mut().find(|t| {
                    t.get("output").and_then(Item::as_integer) == Some(i as i64 + 1)
                        && t.get("input").and_then(Item::as_integer) == Some(j as i64 + 1)
                })
            });
        if let Some(entry) = entry {
            for (key, _, value) in values {
                set_number(entry.entry(key).or_insert(Item::None), value);
            }
        } else {
            for (key, _, value) in values {
                let cell = model
                    .get_mut(key)
                    .and_then(Item::as_array_mut)
                    .and_then(|rows| rows.get_mut(i))
                    .and_then(Value::as_array_mut)
                    .filter(|row| j < row.len())
                    .ok_or_else(|| {
                        invalid(
                            &format!("model.{key}"),
                            format!("no entry [{}][{}] to correct", i + 1, j + 1),
                        )
                    })?;
                let decor = cell.get(j).map(|v| v.decor().clone());
                let mut number = Value::from(value);
                if let Some(decor) = decor {
                    *number.decor_mut() = decor;
                }
                cell.replace(j, number);
            }
        }
        changes.push(format!(
            "# {}: {}",
            row.name,
            values
                .iter()
                .map(|(key, before, after)| format!("{key} {before} → {after}"))
                .collect::<Vec<_>>()
                .join(", ")
        ));
    }
    if let Some(table) = doc.get_mut("model").and_then(Item::as_table_mut) {
        let before = table
            .decor()
            .prefix()
            .and_then(|p| p.as_str())
            .unwrap_or("")
            .to_owned();
        let heading = format!(
            "# Corrected by mpm ({} verdicts; closed-loop estimates, docs/method.md):\n{}\n",
            estimates.rule,
            changes.join("\n")
        );
        table.decor_mut().set_prefix(format!("{before}{heading}"));
    }
    Ok(doc.to_string())
}

fn set_number(item: &mut Item, value: f64) {
    let decor = item.as_value().map(|v| v.decor().clone());
    let mut number = Value::from(value);
    if let Some(decor) = decor {
        *number.decor_mut() = decor;
    }
    *item = Item::Value(number);
}

/// `value` to [`DIGITS`] significant digits.
fn rounded(value: f64) -> f64 {
    if value == 0.0 || !value.is_finite() {
        return value;
    }
    let scale = 10f64.powi(DIGITS - 1 - value.abs().log10().floor() as i32);
    (value * scale).round() / scale
}

#[cfg(test)]
mod tests {
    use super::rounded;

    #[test]
    fn four_significant_digits() {
        approx::assert_abs_diff_eq!(rounded(9.65123), 9.651, epsilon = 1e-12);
        approx::assert_abs_diff_eq!(rounded(-28.3549), -28.35, epsilon = 1e-12);
        approx::assert_abs_diff_eq!(rounded(0.0123456), 0.01235, epsilon = 1e-15);
    }
}
