//! How charts name signals and channels: the model's own tags, 1-based channels.

use plant::Channel;

/// The tag names of a model's signals, as the charts print them.
#[derive(Debug, Clone, Copy)]
pub struct Names<'a> {
    /// Input tags `u_1 … u_nu` in model order.
    pub inputs: &'a [String],
    /// Output tags `y_1 … y_ny` in model order.
    pub outputs: &'a [String],
}

impl Names<'_> {
    /// Output `i`'s tag (0-based), or `y<i+1>` when the model has no such name.
    pub fn output(&self, output: usize) -> String {
        self.outputs
            .get(output)
            .cloned()
            .unwrap_or_else(|| format!("y{}", output + 1))
    }

    /// Input `j`'s tag (0-based), or `u<j+1>` when the model has no such name.
    pub fn input(&self, input: usize) -> String {
        self.inputs
            .get(input)
            .cloned()
            .unwrap_or_else(|| format!("u{}", input + 1))
    }

    /// The regression `ds_<output> ~ <input>` of a channel's pair.
    pub fn regression(&self, channel: Channel) -> String {
        format!(
            "ds_{} ~ {}",
            self.output(channel.output),
            self.input(channel.input)
        )
    }

    /// `G21 (u1 → y2)`: a channel and its tags.
    pub fn channel(&self, channel: Channel) -> String {
        format!(
            "{channel} ({} → {})",
            self.input(channel.input),
            self.output(channel.output)
        )
    }
}
