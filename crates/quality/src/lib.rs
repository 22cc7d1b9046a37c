//! The data-quality screen of recorded (historian) series, run before anything is
//! estimated: it marks every cell that must not enter a regression and every
//! column that cannot be tested, and says why, per column and per stretch.
//!
//! No IO, nothing printed: the reader hands in the cells, the caller decides what
//! a marked cell does (in `mpm`: it is missing, see `docs/real-data.md`).
//!
//! # Rules, in the order they run
//!
//! 1. **Cell text** ([`classify`]). Empty → `empty`; `NaN`, `#N/A`, `N/A`, `inf`,
//!    `#VALUE!`, … → `nan`; a historian status string ([`STATUS_STRINGS`]: PI's
//!    `Bad`, `Bad Input`, `I/O Timeout`, `Shutdown`, `Calc Failed`, `No Data`,
//!    `Pt Created`, `Scan Off`, `Comm Fail`, `Configure`, …, IP.21's and PHD's
//!    `Suspect`, `Questionable`, …; case and inner spaces ignored) → `status`;
//!    other text → `text`. Every such cell is missing.
//! 2. **Declared bad values** ([`classify`], [`classify_number`]): a number equal
//!    to one of the declared values (within [`BAD_VALUE_TOLERANCE`] of its
//!    magnitude) → `bad_value`, missing. Default: none declared (a sentinel is a
//!    number like any other until declared, or until rule 3 catches it). Model
//!    TOML `[data] bad_values = [-9999.0]`; `mpm diagnose --bad-value -9999`.
//! 3. **Spikes** (gross errors). On the column's finite values in row order, the
//!    first differences `d`; their centre `m = median(d ≠ 0)` and robust scale
//!    `σ̂ = 1.4826 · median |d − m|` over the non-zero differences (so a held or
//!    quantized column's zero steps do not shrink it to 0). A *jump* is a step
//!    with `|d − m| > T σ̂`. A jump away followed, within `spike_max_samples`
//!    steps, by a jump of the opposite sign that lands within half of the smaller
//!    jump of the level before the first, marks the cells in between as `spike`:
//!    a sentinel, a calibration zero, a short dropout to a fixed value. A jump
//!    that does not come back (a real step) is kept. `T` default **10**
//!    (`[data] spike_threshold`; a normal difference exceeds 10 σ̂ with
//!    probability below 1e-22, and a real excursion must also jump back to be
//!    removed); `spike_max_samples` default **30** samples (`[data]
//!    spike_max_time` in model time units). The test does not run with fewer than
//!    10 non-zero differences. A spike in the first or last cell has nothing on
//!    one side and is not caught: declare the sentinel.
//! 4. **Sample-and-hold.** The rows where a column changes (both neighbours
//!    finite); when at least 10 changes occur, at most every other step changes,
//!    and ≥ 90 % of the steps between consecutive changes are multiples of the
//!    most common step `k ≥ 2` (looked for up to `max_hold_period`, default 120
//!    samples), the column is *held* with period `k` and phase = the most common
//!    change row modulo `k`. A declared period (`[data.hold] TAG = k`, in
//!    samples) overrides the detection; `k = 1` declares the column not held. A
//!    held **output** is untestable (every regression needs a measurement at
//!    every sample; between updates the analyzer repeats an old value and `ds`
//!    carries the plant's response to recent inputs, which a Granger test reads
//!    as mismatch). A held input is what the plant received and stays.
//! 5. **Flatlines.** A run of identical consecutive values (bit for bit) longer
//!    than `(F + 1) k` rows — `F` the column's flatline limit in samples, `k` its
//!    hold period (1 when not held), so a held column may repeat `F` updates — is
//!    a `flatline` stretch, missing: a frozen sensor, a stuck analyzer. With
//!    `F = 5` and no hold, 7 identical values in a row are a flatline, 6 are not. Default `F` = **5**
//!    samples for outputs (`[data] flatline_time`, in time units; per tag
//!    `[data.flatline] TAG = time`, `0` turns it off for that tag) and **off** for
//!    inputs (a manipulated variable rests at a limit or between moves for real;
//!    a per-tag key turns it on).
//! 6. **Constant columns.** A column whose finite values are constant by the
//!    shared rule of [`signal::check_varying`] (or has fewer than two) is
//!    `constant` over the analysed window: untestable, inputs and outputs alike.
//!    It runs after rules 1–3, so a stale tag with declared bad cells is still
//!    constant; an undeclared sentinel in a stale tag (too few changes for the
//!    spike test) makes it vary: declare it.
//!
//! Every marked cell is also set to NaN in [`Column::values`]. The result is the
//! per-cell flags ([`Column::flags`]), a summary per column ([`ColumnScreen`]:
//! counts per kind, share screened, hold, untestable) and the rows of the report
//! ([`QualityRow`]: `{column, kind, first_line, last_line, count}`, one per run of
//! consecutive cells of one kind; a `hold` or `constant` row covers the column).
//!
//! ```
//! use quality::{Column, Kind, Role, ScreenSettings, screen};
//!
//! // A noisy output with one sentinel at row 50.
//! let mut values: Vec<f64> = (0..200).map(|r| 50.0 + (r as f64 * 0.7).sin()).collect();
//! values[50] = -9999.0;
//! let lines: Vec<usize> = (2..202).collect();
//! let mut columns = vec![Column::from_values("AI-2", Role::Output, values)];
//! let result = screen(&mut columns, &lines, &ScreenSettings::default()).unwrap();
//! assert_eq!(result.rows.len(), 1);
//! assert_eq!(result.rows[0].kind, Kind::Spike);
//! assert_eq!((result.rows[0].first_line, result.rows[0].count), (52, 1));
//! assert!(columns[0].values[50].is_nan());
//! ```

mod cell;
mod error;
mod screen;

pub use cell::{
    BAD_VALUE_TOLERANCE, Cell, Kind, STATUS_STRINGS, classify, classify_number, is_bad_value,
};
pub use error::QualityError;
pub use screen::{
    Column, ColumnScreen, Hold, QualityRow, Role, Screen, ScreenSettings, Untestable, screen,
};

/// The README's program, compiled and run as a doctest.
#[cfg(doctest)]
#[doc = include_str!("../README.md")]
pub struct ReadmeDoctests;
