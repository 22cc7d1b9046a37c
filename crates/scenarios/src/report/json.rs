//! The JSON report as `mpm diagnose --json`, `mpm run --json`, `report.json`
//! and the Python front's `Diagnosis.to_dict()` give it: the [`Report`]'s
//! fields in order, and what a table of rows needs to stand on its own (SPEC
//! §7, issue 25):
//! - every object with a (1-based, as every index of the report) `output`
//!   gains `output_tag`, with an
//!   `input` index `input_tag`, with both `channel` (`G21`; the channel names of
//!   [`Report::channels`]) — the pair rows of `granger`, `assistant`, the joint
//!   rule's blocks, partial correlation's channels, the verdicts;
//! - `located_channels`: per method, the located channels as `{channel,
//!   output_tag, input_tag}` (`located` keeps its `[output, input]` pairs).

use serde_json::{Map, Value};

use super::Report;

/// The report as a JSON value (see the module documentation).
pub fn report_json(report: &Report) -> Value {
    let mut value = serde_json::to_value(report).unwrap_or(Value::Null);
    let n_u = report.inputs.len();
    // 1-based indices, as the report writes them.
    let name = |o: usize, i: usize| {
        (o >= 1 && i >= 1 && i <= n_u)
            .then(|| report.channels.get((o - 1) * n_u + (i - 1)))
            .flatten()
            .map(|c| c.name.clone())
    };
    let tag = |tags: &[String], k: usize| k.checked_sub(1).and_then(|k| tags.get(k)).cloned();
    if let Value::Object(top) = &mut value {
        let located = top.get("located").cloned();
        for (key, field) in top.iter_mut() {
            // `channels` is the name table itself.
            if key != "channels" {
                add_tags(field, report, &name, &tag);
            }
        }
        if let Some(Value::Object(methods)) = located {
            let mut by_method = Map::new();
            for (method, pairs) in methods {
                let names = pairs.as_array().map(|pairs| {
                    pairs
                        .iter()
                        .filter_map(|pair| {
                            let o = pair.get(0)?.as_u64()? as usize;
                            let i = pair.get(1)?.as_u64()? as usize;
                            Some(serde_json::json!({
                                "channel": name(o, i)?,
                                "output_tag": tag(&report.outputs, o)?,
                                "input_tag": tag(&report.inputs, i)?,
                            }))
                        })
                        .collect::<Vec<_>>()
                });
                by_method.insert(method, names.map_or(Value::Null, Value::Array));
            }
            top.insert("located_channels".to_owned(), Value::Object(by_method));
        }
    }
    value
}

/// Adds the tags (and the channel) to every object of `value` with indices.
fn add_tags(
    value: &mut Value,
    report: &Report,
    name: &dyn Fn(usize, usize) -> Option<String>,
    tag: &dyn Fn(&[String], usize) -> Option<String>,
) {
    match value {
        Value::Array(items) => items
            .iter_mut()
            .for_each(|v| add_tags(v, report, name, tag)),
        Value::Object(object) => {
            let index = |key: &str| object.get(key).and_then(Value::as_u64).map(|v| v as usize);
            let (output, input) = (index("output"), index("input"));
            let mut added = Vec::new();
            if let (Some(o), Some(i)) = (output, input)
                && let Some(channel) = name(o, i)
            {
                added.push(("channel", Value::String(channel)));
            }
            if let Some(t) = output.and_then(|o| tag(&report.outputs, o)) {
                added.push(("output_tag", Value::String(t)));
            }
            if let Some(t) = input.and_then(|i| tag(&report.inputs, i)) {
                added.push(("input_tag", Value::String(t)));
            }
            for (key, v) in object.iter_mut() {
                // `inputs` of a verdict and `channel` of an estimate are indices, not rows.
                if key != "channel" {
                    add_tags(v, report, name, tag);
                }
            }
            for (key, v) in added {
                object.entry(key.to_owned()).or_insert(v);
            }
        }
        _ => {}
    }
}
