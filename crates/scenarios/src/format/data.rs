//! `[data]` (the screen of recorded data) and `[tags]` (the model's names as
//! a data file's headers): validation, errors naming the key.

use std::collections::BTreeMap;

use toml::Spanned;

use crate::error::ScenarioError;

use super::DataSettings;

/// The keys of `[data]`, as a model file writes them (the Python front routes a
/// keyword setting to `[data]` when it is one of them, else to `[analysis]`).
pub const DATA_KEYS: &[&str] = &[
    "bad_values",
    "spike_threshold",
    "spike_max_time",
    "flatline_time",
    "max_screened_share",
    "resample",
    "max_gap",
    "max_interpolated_share",
    "flatline",
    "hold",
    "time_format",
    "time_zone",
    "duplicates",
];
use super::raw::RawData;
use super::spans::Context;

impl Context<'_> {
    /// `[data]`: finite bad values, positive times, tags of the model.
    pub(super) fn data(
        &self,
        raw: Option<&Spanned<RawData>>,
        inputs: &[String],
        outputs: &[String],
    ) -> Result<DataSettings, ScenarioError> {
        let mut settings = DataSettings::default();
        let Some(raw) = raw else { return Ok(settings) };
        let span = Some(raw.span());
        let r = raw.get_ref();
        let bad = |key: String, message: String| self.invalid(key, span.clone(), message);
        for v in &r.bad_values {
            if !v.is_finite() {
                return Err(bad(
                    "data.bad_values".to_owned(),
                    format!("{v}: expected finite numbers"),
                ));
            }
        }
        settings.bad_values = r.bad_values.clone();
        let time = |key: &str, v: f64, zero: bool| {
            if v.is_finite() && (v > 0.0 || (zero && v == 0.0)) {
                Ok(v)
            } else {
                Err(bad(
                    key.to_owned(),
                    format!(
                        "{v}: expected a finite time {} (model time units)",
                        if zero { "≥ 0" } else { "> 0" }
                    ),
                ))
            }
        };
        if let Some(v) = r.spike_threshold {
            if !(v.is_finite() && v >= 0.0) {
                return Err(bad(
                    "data.spike_threshold".to_owned(),
                    format!("{v}: expected a number > 0 (robust σ), or 0 to turn the test off"),
                ));
            }
            settings.spike_threshold = (v > 0.0).then_some(v);
        }
        if let Some(v) = r.spike_max_time {
            settings.spike_max_time = Some(time("data.spike_max_time", v, false)?);
        }
        if let Some(v) = r.flatline_time {
            settings.flatline_time = Some(time("data.flatline_time", v, true)?);
        }
        let share = |key: &str, v: f64| {
            if (0.0..=1.0).contains(&v) {
                Ok(v)
            } else {
                Err(bad(
                    key.to_owned(),
                    format!("{v}: expected a share between 0 and 1"),
                ))
            }
        };
        if let Some(v) = r.max_screened_share {
            settings.max_screened_share = share("data.max_screened_share", v)?;
        }
        if let Some(name) = &r.resample {
            settings.resample = crate::recorded::Resample::from_name(name).ok_or_else(|| {
                bad(
                    "data.resample".to_owned(),
                    format!("`{name}`: expected \"none\", \"linear\" or \"hold\""),
                )
            })?;
        }
        if let Some(name) = &r.duplicates {
            settings.duplicates = super::Duplicates::from_name(name).ok_or_else(|| {
                bad(
                    "data.duplicates".to_owned(),
                    format!("`{name}`: expected \"refuse\", \"first\" or \"last\""),
                )
            })?;
        }
        if let Some(v) = r.max_interpolated_share {
            settings.max_interpolated_share = share("data.max_interpolated_share", v)?;
        }
        if let Some(v) = r.max_gap {
            settings.max_gap = Some(time("data.max_gap", v, false)?);
        }
        let tag = |table: &str, name: &str| {
            if inputs.iter().chain(outputs).any(|t| t == name) {
                Ok(())
            } else {
                Err(bad(
                    format!("data.{table}.{name}"),
                    format!(
                        "`{name}` is not a tag of the model; expected one of: {}",
                        inputs
                            .iter()
                            .chain(outputs)
                            .cloned()
                            .collect::<Vec<_>>()
                            .join(", ")
                    ),
                ))
            }
        };
        for (name, &v) in &r.flatline {
            tag("flatline", name)?;
            settings.flatline.push((
                name.clone(),
                time(&format!("data.flatline.{name}"), v, true)?,
            ));
        }
        for (name, &v) in &r.hold {
            tag("hold", name)?;
            settings
                .hold
                .push((name.clone(), time(&format!("data.hold.{name}"), v, false)?));
        }
        if let Some(text) = &r.time_format {
            settings.time_format = Some(
                super::TimeFormat::parse(text)
                    .map_err(|why| bad("data.time_format".to_owned(), why))?,
            );
        }
        if let Some(name) = &r.time_zone {
            settings.time_zone =
                Some(super::time_zone(name).map_err(|why| bad("data.time_zone".to_owned(), why))?);
        }
        Ok(settings)
    }

    /// `[tags]`: every key a model name, every header written once.
    pub(super) fn tags(
        &self,
        raw: Option<&Spanned<BTreeMap<String, String>>>,
        inputs: &[String],
        outputs: &[String],
    ) -> Result<Vec<(String, String)>, ScenarioError> {
        let Some(raw) = raw else {
            return Ok(Vec::new());
        };
        let span = Some(raw.span());
        let mut tags: Vec<(String, String)> = Vec::new();
        for (name, header) in raw.get_ref() {
            let key = format!("tags.{name}");
            if !inputs.iter().chain(outputs).any(|t| t == name) {
                return Err(self.invalid(
                    key,
                    span.clone(),
                    format!(
                        "`{name}` is not a name of the model; expected one of: {}",
                        inputs
                            .iter()
                            .chain(outputs)
                            .cloned()
                            .collect::<Vec<_>>()
                            .join(", ")
                    ),
                ));
            }
            if header.trim().is_empty() {
                return Err(self.invalid(key, span.clone(), "an empty header"));
            }
            if let Some((other, _)) = tags.iter().find(|(_, h)| h == header) {
                return Err(self.invalid(
                    key,
                    span.clone(),
                    format!("`{header}` is also the header of `{other}`: one column per name"),
                ));
            }
            tags.push((name.clone(), header.clone()));
        }
        Ok(tags)
    }
}

#[cfg(test)]
mod tests {
    use crate::format::ModelSpec;
    use crate::recorded::Resample;

    fn model(data: &str) -> Result<ModelSpec, String> {
        ModelSpec::from_toml(
            &format!(
                "sample_time = 2.0\n[model]\ninputs = [\"u1\"]\noutputs = [\"y1\"]\n\
                 gain = [[2.0]]\ntau = [[3.0]]\ndelay = [[1.0]]\n[data]\n{data}\n"
            ),
            "m.toml",
        )
        .map_err(|e| e.to_string())
    }

    #[test]
    fn the_resampling_keys_are_read_and_bad_values_name_their_key() {
        let ok =
            model("resample = \"hold\"\nmax_gap = 6.0\nmax_interpolated_share = 0.05").unwrap();
        assert_eq!(ok.data.resample, Resample::Hold);
        assert_eq!(ok.data.max_gap, Some(6.0));
        assert!((ok.data.max_interpolated_share - 0.05).abs() < 1e-15);
        let defaults = model("").unwrap();
        assert_eq!(defaults.data.resample, Resample::None);
        assert_eq!(defaults.data.max_gap, None);
        for (data, key) in [
            ("resample = \"spline\"", "data.resample"),
            ("max_gap = 1.5", "data.max_gap"),
            ("max_gap = -1.0", "data.max_gap"),
            (
                "max_interpolated_share = 1.5",
                "data.max_interpolated_share",
            ),
            ("max_screened_share = -0.1", "data.max_screened_share"),
        ] {
            let err = model(data).unwrap_err();
            assert!(err.contains(key), "{data}: {err}");
        }
        // A gap of exactly one sample time is allowed.
        assert!(model("max_gap = 2.0").is_ok());
    }
}

#[cfg(test)]
mod keys {
    use super::DATA_KEYS;
    use crate::ModelSpec;

    /// The keys `table` accepts, from the reader's refusal of an unknown key,
    /// which lists the ones it expects.
    fn accepted_keys(table: &str) -> Vec<String> {
        let text = format!(
            "sample_time = 1.0\n[model]\ninputs = [\"u\"]\noutputs = [\"y\"]\n\
             gain = [[1.0]]\ntau = [[2.0]]\ndelay = [[1.0]]\n[{table}]\nnot_a_key = 1\n"
        );
        let err = ModelSpec::from_toml(&text, "m").unwrap_err().to_string();
        let expected = err.split("expected one of ").nth(1).expect(&err);
        let mut listed: Vec<String> = expected
            .split(',')
            .map(|k| {
                k.trim()
                    .trim_matches(|c: char| c == '`' || !c.is_ascii_graphic())
            })
            .map(|k| k.trim_matches('`').to_owned())
            .filter(|k| !k.is_empty())
            .collect();
        listed.sort_unstable();
        listed
    }

    /// DATA_KEYS are exactly the keys the `[data]` table accepts.
    #[test]
    fn data_keys_are_the_tables_keys() {
        let mut keys = DATA_KEYS.to_vec();
        keys.sort_unstable();
        assert_eq!(accepted_keys("data"), keys);
    }

    /// `mpm scenarios --show`'s help names every key of `[analysis]` and
    /// `[data]` in that table's paragraph.
    #[test]
    fn the_tables_help_names_every_analysis_and_data_key() {
        let help = crate::format::builtin::TABLES_HELP;
        for table in ["analysis", "data"] {
            let start = help
                .find(&format!("# [{table}]"))
                .unwrap_or_else(|| panic!("no [{table}] paragraph"));
            let rest = &help[start + 3..];
            let end = rest.find("\n# [").map_or(rest.len(), |e| e);
            let paragraph = &rest[..end];
            let words: Vec<&str> = paragraph
                .split(|c: char| !(c.is_ascii_alphanumeric() || c == '_'))
                .collect();
            for key in accepted_keys(table) {
                assert!(
                    words.contains(&key.as_str()),
                    "[{table}] help does not name `{key}`: {paragraph}"
                );
            }
        }
    }
}
