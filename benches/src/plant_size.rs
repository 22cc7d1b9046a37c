//! Plant-size data sets (issue 23): a seeded `outputs × inputs` FOPDT model file
//! and open-loop data from it, for the benchmarks of a whole diagnosis
//! (`benches/benches/plant_size.rs`) and for timing `mpm diagnose` as a process
//! (`src/bin/write-plant-size.rs` writes the same model and data as files).
//!
//! Each output `i` has one dominant input `i mod n_u` (gain 5 … 10), the others
//! gains −1 … 1; time constants 5 … 25, dead times 0 … 6 samples. The data:
//! AR(1) inputs (0.5, each mixing in 0.3 of its predecessor), the plant = model
//! with G11's gain × 1.5 (the baseline: healthy, seed + 1), AR(1) output noise 0.8
//! of unit innovation variance. Open loop, because a 1 × 1000 controller's QP
//! (10 000 moves) is no MPC one would run; the diagnosis reads only `u` and `y`.

use plant::{Channel, Mismatch, TransferMatrix};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, StandardNormal};
use scenarios::{ModelSpec, Window};

/// One entry `(i, j)` of a model matrix, drawn with a uniform sampler `(low, high)`.
type Cell<'a> = dyn FnMut(&mut dyn FnMut(f64, f64) -> f64, usize, usize) -> f64 + 'a;

/// The model file (`sample_time`, `[model]`, `[noise]`) of the plant described in
/// the module documentation.
pub fn model_toml(outputs: usize, inputs: usize) -> String {
    let mut rng = ChaCha8Rng::seed_from_u64(0x23_0000 + (outputs * 10_000 + inputs) as u64);
    let mut uniform = |low: f64, high: f64| -> f64 {
        let z: f64 = StandardNormal.sample(&mut rng);
        low + (high - low) * (0.5 + 0.5 * z.tanh())
    };
    let mut matrix = |cell: &mut Cell<'_>| {
        let rows: Vec<String> = (0..outputs)
            .map(|i| {
                let row: Vec<String> = (0..inputs)
                    .map(|j| format!("{:.3}", cell(&mut uniform, i, j)))
                    .collect();
                format!("[{}]", row.join(", "))
            })
            .collect();
        format!("[\n{}\n]", rows.join(",\n"))
    };
    let gain = matrix(&mut |u, i, j| {
        if j == i % inputs {
            u(5.0, 10.0)
        } else {
            u(-1.0, 1.0)
        }
    });
    let tau = matrix(&mut |u, _, _| u(5.0, 25.0));
    let delay = matrix(&mut |u, _, _| u(0.0, 6.0).round());
    let names = |prefix: &str, count: usize| {
        (1..=count)
            .map(|k| format!("\"{prefix}{k}\""))
            .collect::<Vec<_>>()
            .join(", ")
    };
    format!(
        "name = \"plant-{outputs}x{inputs}\"\n\
         description = \"seeded {outputs} × {inputs} FOPDT plant (issue 23 benchmark)\"\n\
         sample_time = 1.0\n\n\
         [model]\ninputs = [{u}]\noutputs = [{y}]\ngain = {gain}\ntau = {tau}\ndelay = {delay}\n\n\
         [noise]\nar = [{ar}]\nma = [{ma}]\nvariance = [{ones}]\n",
        u = names("u", inputs),
        y = names("y", outputs),
        ar = vec!["[0.8]"; outputs].join(", "),
        ma = vec!["[]"; outputs].join(", "),
        ones = vec!["1.0"; outputs].join(", "),
    )
}

/// Open-loop inputs and outputs, `[series][sample]`, of `samples` samples: the
/// mismatched plant with `seed`, or (`healthy`) the model itself.
pub struct OpenLoopData {
    /// `u_j(k)`.
    pub inputs: Vec<Vec<f64>>,
    /// `y_i(k)`, noise included.
    pub outputs: Vec<Vec<f64>>,
}

/// The data of the module documentation for `model`.
pub fn open_loop_data(
    model: &TransferMatrix,
    samples: usize,
    seed: u64,
    healthy: bool,
) -> OpenLoopData {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut draw = move || -> f64 { StandardNormal.sample(&mut rng) };
    let (n_y, n_u) = (model.outputs(), model.inputs());
    let mut inputs = vec![vec![0.0; samples]; n_u];
    for t in 1..samples {
        for j in 0..n_u {
            let mix = if j > 0 { 0.3 * inputs[j - 1][t] } else { 0.0 };
            inputs[j][t] = 0.5 * inputs[j][t - 1] + mix + draw();
        }
    }
    let changes = if healthy {
        Vec::new()
    } else {
        vec![Mismatch {
            gain: 1.5,
            ..Mismatch::none(Channel::new(0, 0))
        }]
    };
    let plant = model
        .with_mismatch(&changes)
        .expect("G11 × 1.5 is a valid mismatch");
    let mut outputs =
        plant::simulate(&plant.discretize(), &inputs).expect("the inputs fit the plant");
    for series in &mut outputs {
        let mut noise = 0.0;
        for value in series.iter_mut() {
            noise = 0.8 * noise + draw();
            *value += noise;
        }
    }
    debug_assert_eq!(outputs.len(), n_y);
    OpenLoopData { inputs, outputs }
}

/// The model, its data (seed 1) and baseline (seed 2, healthy) as the windows
/// `mpm diagnose --model M --data D --baseline B` analyses (no burn-in: the data
/// start at rest, as the model's `ds` does).
pub fn diagnosis_input(
    outputs: usize,
    inputs: usize,
    samples: usize,
) -> (ModelSpec, Window, Window) {
    let model = ModelSpec::from_toml(&model_toml(outputs, inputs), "plant-size")
        .expect("the generated model file is valid");
    let window = |seed: u64, healthy: bool| {
        let data = open_loop_data(&model.matrix, samples, seed, healthy);
        let ds =
            plant::estimated_disturbance(&model.matrix.discretize(), &data.inputs, &data.outputs)
                .expect("the data fit the model");
        Window::from_record(&data.inputs, &ds, 0)
    };
    let data = window(1, false);
    let baseline = window(2, true);
    (model, data, baseline)
}

/// The plant's data (seed 1, G11 × 1.5) as the arguments of a Granger diagnosis:
/// `ds` from the model, its nominal lags, the configured AR(1) 0.8 reference.
pub fn granger_data(outputs: usize, inputs: usize, samples: usize) -> crate::GrangerData {
    let model = ModelSpec::from_toml(&model_toml(outputs, inputs), "plant-size")
        .expect("the generated model file is valid");
    let discrete = model.matrix.discretize();
    let data = open_loop_data(&model.matrix, samples, 1, false);
    let ds = plant::estimated_disturbance(&discrete, &data.inputs, &data.outputs)
        .expect("the data fit the model");
    crate::GrangerData {
        ds,
        inputs: data.inputs,
        nominal_lags: discrete.nominal_lags(),
        reference: causality::NoiseReference::Configured(vec![vec![0.8]; outputs]),
    }
}
