//! Positions in the TOML text and the errors that name them.

use crate::error::{Location, ScenarioError};

use super::raw::RawFile;

/// The text being read and its name, for errors with line, column and key.
pub(super) struct Context<'a> {
    pub(super) text: &'a str,
    pub(super) source_name: &'a str,
}

impl Context<'_> {
    pub(super) fn parse(&self) -> Result<RawFile, ScenarioError> {
        toml::from_str(self.text).map_err(|err| ScenarioError::Toml {
            source_name: self.source_name.to_owned(),
            location: err.span().map(|span| self.locate(span.start)),
            message: err.message().trim().to_owned(),
        })
    }

    pub(super) fn locate(&self, offset: usize) -> Location {
        let before = &self.text[..offset.min(self.text.len())];
        let line = before.matches('\n').count() + 1;
        let column = before.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1;
        Location { line, column }
    }

    pub(super) fn invalid(
        &self,
        key: impl Into<String>,
        span: Option<std::ops::Range<usize>>,
        message: impl Into<String>,
    ) -> ScenarioError {
        ScenarioError::Invalid {
            source_name: self.source_name.to_owned(),
            location: span.map(|s| self.locate(s.start)),
            key: key.into(),
            message: message.into(),
        }
    }
}
