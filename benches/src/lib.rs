//! Seeded inputs shared by the criterion benchmarks in `benches/` and the peer
//! export (`cargo run -p benches --bin export-peers`): pure functions, no IO.

use causality::{Data, LagMatrix, NoiseReference, Problem};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, StandardNormal};

pub mod plant_size;

/// The arguments of a Granger diagnosis.
#[derive(Clone, Debug)]
pub struct GrangerData {
    /// `ds_i`, one series per output.
    pub ds: Vec<Vec<f64>>,
    /// `u_j`, one series per input.
    pub inputs: Vec<Vec<f64>>,
    /// `s_ij = d_ij + 1`.
    pub nominal_lags: LagMatrix,
    /// The assistant noise model's reference.
    pub reference: NoiseReference<'static>,
}

impl GrangerData {
    /// The series and lags as the problem every method takes.
    pub fn problem(&self) -> Problem<'_> {
        Problem::new(Data::new(&self.ds, &self.inputs), self.nominal_lags.clone())
            .expect("seeded data of one length, finite")
    }
}

/// The lag matrix of `rows`, which the callers build rectangular with `s ≥ 1`.
fn lags(rows: Vec<Vec<usize>>) -> LagMatrix {
    LagMatrix::new(rows).expect("rectangular lags, every s = d + 1 ≥ 1")
}

/// Path of the Wood-Berry reference data (`u1, u2, ds_y1, ds_y2`, 5 000 samples).
pub const WOOD_BERRY_DATA: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/../test_data/diagnosis-wood-berry-g21/data.csv"
);

/// The Wood-Berry reference data from the text of [`WOOD_BERRY_DATA`], with the
/// model's nominal lags and noise reference.
pub fn wood_berry_from_csv(text: &str) -> GrangerData {
    let mut columns = vec![Vec::new(); 4];
    for line in text.lines().skip(1).filter(|l| !l.is_empty()) {
        for (c, field) in line.split(',').enumerate() {
            columns[c].push(field.trim().parse::<f64>().expect("a number"));
        }
    }
    GrangerData {
        ds: vec![columns[2].clone(), columns[3].clone()],
        inputs: vec![columns[0].clone(), columns[1].clone()],
        nominal_lags: lags(vec![vec![2, 4], vec![8, 4]]),
        reference: NoiseReference::Configured(vec![vec![0.8], vec![0.9]]),
    }
}

/// A seeded 2 × 2 data set of `n` samples: AR(1) inputs and AR(1) disturbances,
/// output 2 driven by input 1 with dead time 7.
pub fn synthetic_2x2(n: usize) -> GrangerData {
    let mut rng = ChaCha8Rng::seed_from_u64(1);
    let mut draw = move || -> f64 { StandardNormal.sample(&mut rng) };
    let mut u = vec![vec![0.0; n]; 2];
    let mut ds = vec![vec![0.0; n]; 2];
    for t in 1..n {
        u[0][t] = 0.6 * u[0][t - 1] + draw();
        u[1][t] = 0.5 * u[1][t - 1] + 0.3 * u[0][t] + draw();
        ds[0][t] = 0.8 * ds[0][t - 1] + draw();
        let drive = if t >= 8 { 0.2 * u[0][t - 8] } else { 0.0 };
        ds[1][t] = 0.9 * ds[1][t - 1] + drive + draw();
    }
    GrangerData {
        ds,
        inputs: u,
        nominal_lags: lags(vec![vec![2, 2], vec![8, 2]]),
        reference: NoiseReference::Configured(vec![vec![0.8], vec![0.9]]),
    }
}

/// The shape of [`square_system`]'s data set.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct SquareSystem {
    /// Inputs = outputs.
    pub size: usize,
    /// Samples per series.
    pub samples: usize,
}

/// A seeded `size × size` data set of `n` samples: AR(1) inputs, each mixing in
/// its predecessor; AR(1) disturbances; output `i` driven by input `i` with dead
/// time `1 + i mod 5` (a diagonal mismatch).
pub fn square_system(shape: SquareSystem) -> GrangerData {
    let SquareSystem { size, samples: n } = shape;
    let mut rng = ChaCha8Rng::seed_from_u64(size as u64);
    let mut draw = move || -> f64 { StandardNormal.sample(&mut rng) };
    let mut u = vec![vec![0.0; n]; size];
    let mut ds = vec![vec![0.0; n]; size];
    let dead = |i: usize| 1 + i % 5;
    for t in 1..n {
        for j in 0..size {
            let mix = if j > 0 { 0.3 * u[j - 1][t] } else { 0.0 };
            u[j][t] = 0.5 * u[j][t - 1] + mix + draw();
        }
        for i in 0..size {
            let d = dead(i);
            let drive = if t > d { 0.2 * u[i][t - d - 1] } else { 0.0 };
            ds[i][t] = 0.8 * ds[i][t - 1] + drive + draw();
        }
    }
    GrangerData {
        ds,
        inputs: u,
        nominal_lags: lags(
            (0..size)
                .map(|i| {
                    (0..size)
                        .map(|j| dead(if i == j { i } else { j }) + 1)
                        .collect()
                })
                .collect(),
        ),
        reference: NoiseReference::Configured(vec![vec![0.8]; size]),
    }
}

/// The sizes of [`fopdt_scenario`]'s scenario.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct FopdtScenario {
    /// Inputs = outputs.
    pub size: usize,
    /// The MPC's `prediction_horizon`.
    pub prediction_horizon: usize,
    /// The MPC's `control_horizon`.
    pub control_horizon: usize,
    /// Analysed samples.
    pub samples: usize,
    /// Simulated samples before them.
    pub burn_in: usize,
}

/// A scenario file for a seeded, diagonally dominant `size × size` FOPDT plant
/// (diagonal gains 5 … 10, off-diagonal −2 … 2, time constants 5 … 25, dead times
/// 0 … 6 samples), the diagonal channel of output 1 with gain × 1.3 in the plant,
/// AR(1) noise 0.8, MPC with `prediction_horizon`, `control_horizon`, and
/// `burn_in + samples` simulated samples.
pub fn fopdt_scenario(spec: &FopdtScenario) -> String {
    let FopdtScenario {
        size,
        prediction_horizon,
        control_horizon,
        samples,
        burn_in,
    } = *spec;
    let mut rng = ChaCha8Rng::seed_from_u64(0xF0_9D7);
    let mut uniform = |low: f64, high: f64| -> f64 {
        let z: f64 = StandardNormal.sample(&mut rng);
        low + (high - low) * (0.5 + 0.5 * z.tanh())
    };
    let matrix = |cell: &mut dyn FnMut(usize, usize) -> f64| {
        let rows: Vec<String> = (0..size)
            .map(|i| {
                let row: Vec<String> = (0..size).map(|j| format!("{:.3}", cell(i, j))).collect();
                format!("[{}]", row.join(", "))
            })
            .collect();
        format!("[{}]", rows.join(", "))
    };
    let gain = matrix(&mut |i, j| {
        if i == j {
            uniform(5.0, 10.0)
        } else {
            uniform(-2.0, 2.0)
        }
    });
    let tau = matrix(&mut |_, _| uniform(5.0, 25.0));
    let delay = matrix(&mut |_, _| uniform(0.0, 6.0).round());
    let names = |prefix: &str| {
        (1..=size)
            .map(|k| format!("\"{prefix}{k}\""))
            .collect::<Vec<_>>()
            .join(", ")
    };
    let repeat = |value: &str| vec![value; size].join(", ");
    let empty = vec!["[]"; size].join(", ");
    format!(
        r#"name = "fopdt-{size}x{size}"
description = "seeded diagonally dominant FOPDT plant (benchmark)"
sample_time = 1.0

[model]
inputs = [{inputs}]
outputs = [{outputs}]
gain = {gain}
tau = {tau}
delay = {delay}

[[mismatch]]
output = 1
input = 1
gain = 1.3

[noise]
ar = [{ar}]
ma = [{empty}]
variance = [{ones}]

[mpc]
prediction_horizon = {prediction_horizon}
control_horizon = {control_horizon}
output_weight = [{ones}]
move_weight = [{ones}]
setpoint = [{zeros}]

[simulation]
samples = {samples}
burn_in = {burn_in}
seed = 1
"#,
        inputs = names("u"),
        outputs = names("y"),
        ar = repeat("[0.8]"),
        ones = repeat("1.0"),
        zeros = repeat("0.0"),
    )
}

/// One condensed MPC QP family: `min ½ xᵀ H x + gᵀ x` subject to
/// `lower ≤ x ≤ upper`, for several gradients `g`.
#[derive(Clone, Debug)]
pub struct BoxQp {
    /// `H`, `n × n` row-major.
    pub hessian: Vec<f64>,
    /// Dimension `n`.
    pub size: usize,
    /// One gradient per problem.
    pub gradients: Vec<Vec<f64>>,
    /// Lower bounds of `x`.
    pub lower: Vec<f64>,
    /// Upper bounds of `x`.
    pub upper: Vec<f64>,
}

/// The QP of `wood-berry-constrained` (Wood-Berry, P = 100, M = 10, q = λ = 1,
/// `|Δu| ≤ 0.6`) as `mpc` condenses it (SPEC §3): `Θ` from the step response,
/// `H = 2(ΘᵀΘ + I)`, `ΔU` move-major; gradients `g = 2Θᵀ(Ŷ_free − R)` for `count`
/// seeded constant predicted errors per output (set-point changes of standard
/// deviation 3, so that the move bound binds in most problems).
pub fn wood_berry_qp(count: usize) -> BoxQp {
    let model = plant::TransferMatrix::wood_berry().discretize();
    let (outputs, inputs) = (model.outputs(), model.inputs());
    let settings = mpc::MpcSettings::paper(mpc::Size { outputs, inputs }); // P = 100, M = 10
    let horizon = settings.prediction_horizon;
    let size = inputs * settings.control_horizon;
    let matrix = mpc::dynamic_matrix(&model, &settings);
    let theta = |row: usize, col: usize| matrix[(row, col)];
    let rows = outputs * horizon;
    let mut hessian = vec![0.0; size * size];
    for a in 0..size {
        for b in 0..size {
            let dot: f64 = (0..rows).map(|r| theta(r, a) * theta(r, b)).sum();
            hessian[a * size + b] = 2.0 * dot + if a == b { 2.0 } else { 0.0 };
        }
    }
    let mut rng = ChaCha8Rng::seed_from_u64(42);
    let gradients = (0..count)
        .map(|_| {
            let error: Vec<f64> = (0..outputs)
                .map(|_| {
                    let z: f64 = StandardNormal.sample(&mut rng);
                    3.0 * z
                })
                .collect();
            (0..size)
                .map(|col| {
                    2.0 * (0..rows)
                        .map(|r| theta(r, col) * error[r % outputs])
                        .sum::<f64>()
                })
                .collect()
        })
        .collect();
    BoxQp {
        hessian,
        size,
        gradients,
        lower: vec![-0.6; size],
        upper: vec![0.6; size],
    }
}

/// The QP of `qp` with gradient `gradient` in Clarabel's form: `P` (upper
/// triangle), `q`, `A = [I; −I]`, `b = [upper; −lower]`, one nonnegative cone.
pub struct ClarabelQp {
    /// Upper triangle of `H`, compressed columns.
    pub p: clarabel::algebra::CscMatrix<f64>,
    /// The gradient.
    pub q: Vec<f64>,
    /// Constraint rows.
    pub a: clarabel::algebra::CscMatrix<f64>,
    /// Constraint bounds.
    pub b: Vec<f64>,
    /// The cones of the rows.
    pub cones: Vec<clarabel::solver::SupportedConeT<f64>>,
}

impl BoxQp {
    /// Problem `index` in Clarabel's form.
    pub fn clarabel(&self, index: usize) -> ClarabelQp {
        use clarabel::algebra::CscMatrix;
        let n = self.size;
        let (mut colptr, mut rowval, mut nzval) = (vec![0], Vec::new(), Vec::new());
        for c in 0..n {
            for r in 0..=c {
                rowval.push(r);
                nzval.push(self.hessian[r * n + c]);
            }
            colptr.push(rowval.len());
        }
        let p = CscMatrix::new(n, n, colptr, rowval, nzval);
        let (mut colptr, mut rowval, mut nzval) = (vec![0], Vec::new(), Vec::new());
        for c in 0..n {
            rowval.extend([c, n + c]);
            nzval.extend([1.0, -1.0]);
            colptr.push(rowval.len());
        }
        let a = CscMatrix::new(2 * n, n, colptr, rowval, nzval);
        let b = self
            .upper
            .iter()
            .copied()
            .chain(self.lower.iter().map(|l| -l))
            .collect();
        ClarabelQp {
            p,
            q: self.gradients[index].clone(),
            a,
            b,
            cones: vec![clarabel::solver::NonnegativeConeT(2 * n)],
        }
    }

    /// Solves problem `index` with Clarabel's default settings (verbose off), a
    /// new solver each time; returns `x`.
    pub fn solve_clarabel(&self, index: usize) -> Vec<f64> {
        use clarabel::solver::{DefaultSettings, DefaultSolver, IPSolver};
        let qp = self.clarabel(index);
        let settings = DefaultSettings {
            verbose: false,
            ..DefaultSettings::default()
        };
        let mut solver = DefaultSolver::new(&qp.p, &qp.q, &qp.a, &qp.b, &qp.cones, settings)
            .expect("a valid QP");
        solver.solve();
        solver.solution.x.clone()
    }
}
