//! The inputs a diagnosis tests, and the one map from the tested inputs' numbers
//! (what the method crates see) back to the model's (what the report says).
//!
//! An input constant over the analysed samples cannot be a regressor, so the
//! methods run on the other inputs only; every result they return is remapped
//! through [`InputMap`] once, by [`RemapInputs`].

use causality::{AssistantPair, GrangerPair, JointDiagnosis, Located, OutputVerdict, Segments};
use decussation::DecussationResult;
use partial_correlation::PartialCorrelationResult;
use signal::Channel;

use super::types::UntestableInput;

/// Why a constant input is left out (the report's `untestable_inputs[].reason`).
const CONSTANT_INPUT: &str = "constant over the analysed samples (saturated, in manual, or not \
                              recorded); it cannot be a regressor, so its channels were not tested";

/// The tested inputs of a diagnosis, in model order: entry `k` is the model's input
/// number of the methods' input `k`.
#[derive(Debug, Clone, PartialEq, Eq)]
pub(crate) struct InputMap {
    tested: Vec<usize>,
    model_inputs: usize,
}

impl InputMap {
    /// Every input of `inputs` that varies within the analysed `segments`; the
    /// constant ones as untestable inputs named by `names`.
    pub(crate) fn of_varying(
        inputs: &[Vec<f64>],
        segments: &Segments,
        names: &[String],
    ) -> (Self, Vec<UntestableInput>) {
        let (tested, constant): (Vec<usize>, Vec<usize>) =
            (0..inputs.len()).partition(|&j| !signal::is_constant(&inputs[j], segments));
        let untestable = constant
            .into_iter()
            .map(|j| UntestableInput {
                input: j,
                name: names[j].clone(),
                reason: CONSTANT_INPUT.to_owned(),
            })
            .collect();
        let map = Self {
            tested,
            model_inputs: inputs.len(),
        };
        (map, untestable)
    }

    /// The model's input numbers of the tested inputs.
    pub(crate) fn tested(&self) -> &[usize] {
        &self.tested
    }

    /// Whether every input of the model is tested.
    pub(crate) fn is_all(&self) -> bool {
        self.tested.len() == self.model_inputs
    }

    /// The model's input number of the methods' input `input`.
    pub(crate) fn to_model(&self, input: usize) -> usize {
        self.tested[input]
    }

    /// `row[j]` for the tested inputs only, in their order.
    pub(crate) fn select<T: Clone>(&self, row: &[T]) -> Vec<T> {
        self.tested.iter().map(|&j| row[j].clone()).collect()
    }

    /// A row over the tested inputs widened to the model's inputs; untested
    /// entries are `fill`.
    pub(crate) fn widen(&self, row: &[f64], fill: f64) -> Vec<f64> {
        let mut full = vec![fill; self.model_inputs];
        for (value, &j) in row.iter().zip(&self.tested) {
            full[j] = *value;
        }
        full
    }
}

/// A result whose input numbers are the methods' and must become the model's.
pub(crate) trait RemapInputs {
    /// Rewrites every input number through `map`.
    fn remap_inputs(&mut self, map: &InputMap);
}

impl<T: RemapInputs> RemapInputs for [T] {
    fn remap_inputs(&mut self, map: &InputMap) {
        self.iter_mut().for_each(|item| item.remap_inputs(map));
    }
}

impl<T: RemapInputs> RemapInputs for Vec<T> {
    fn remap_inputs(&mut self, map: &InputMap) {
        self.as_mut_slice().remap_inputs(map);
    }
}

impl<T: RemapInputs> RemapInputs for Option<T> {
    fn remap_inputs(&mut self, map: &InputMap) {
        if let Some(inner) = self {
            inner.remap_inputs(map);
        }
    }
}

impl RemapInputs for Channel {
    fn remap_inputs(&mut self, map: &InputMap) {
        self.input = map.to_model(self.input);
    }
}

impl RemapInputs for OutputVerdict {
    fn remap_inputs(&mut self, map: &InputMap) {
        self.inputs
            .iter_mut()
            .for_each(|input| *input = map.to_model(*input));
    }
}

impl RemapInputs for GrangerPair {
    fn remap_inputs(&mut self, map: &InputMap) {
        self.input = map.to_model(self.input);
    }
}

impl RemapInputs for AssistantPair {
    fn remap_inputs(&mut self, map: &InputMap) {
        self.input = map.to_model(self.input);
    }
}

impl RemapInputs for Located {
    fn remap_inputs(&mut self, map: &InputMap) {
        self.granger.remap_inputs(map);
        self.granger_wald.remap_inputs(map);
    }
}

impl RemapInputs for JointDiagnosis {
    fn remap_inputs(&mut self, map: &InputMap) {
        self.located.remap_inputs(map);
        for output in &mut self.outputs {
            output
                .blocks
                .iter_mut()
                .for_each(|block| block.input = map.to_model(block.input));
        }
        self.verdicts.remap_inputs(map);
    }
}

impl RemapInputs for PartialCorrelationResult {
    fn remap_inputs(&mut self, map: &InputMap) {
        self.located.remap_inputs(map);
        self.channels
            .iter_mut()
            .for_each(|channel| channel.input = map.to_model(channel.input));
        self.verdicts.remap_inputs(map);
    }
}

/// The untested inputs' CAID entries and column shifts become NaN (`null` in JSON).
impl RemapInputs for DecussationResult {
    fn remap_inputs(&mut self, map: &InputMap) {
        if map.is_all() {
            return;
        }
        self.caid = self.caid.iter().map(|r| map.widen(r, f64::NAN)).collect();
        self.caid_baseline = self
            .caid_baseline
            .iter()
            .map(|r| map.widen(r, f64::NAN))
            .collect();
        self.column_shift = map.widen(&self.column_shift, f64::NAN);
        self.abnormal_columns
            .iter_mut()
            .for_each(|j| *j = map.to_model(*j));
        self.located.remap_inputs(map);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn map() -> InputMap {
        let inputs = vec![vec![1.0, 2.0, 3.0], vec![5.0; 3], vec![0.0, 1.0, 0.0]];
        let names = ["a", "b", "c"].map(str::to_owned);
        let (map, untestable) = InputMap::of_varying(&inputs, &Segments::whole(3), &names);
        assert_eq!(untestable.len(), 1);
        assert_eq!((untestable[0].input, untestable[0].name.as_str()), (1, "b"));
        map
    }

    #[test]
    fn the_methods_inputs_map_back_to_the_models() {
        let map = map();
        assert_eq!(map.tested(), &[0, 2]);
        assert!(!map.is_all());
        let mut channel = Channel::new(1, 1);
        channel.remap_inputs(&map);
        assert_eq!(channel, Channel::new(1, 2));
        assert_eq!(map.select(&["x", "y", "z"]), vec!["x", "z"]);
        let wide = map.widen(&[7.0, 8.0], f64::NAN);
        assert_eq!((wide[0], wide[2]), (7.0, 8.0));
        assert!(wide[1].is_nan());
    }
}
