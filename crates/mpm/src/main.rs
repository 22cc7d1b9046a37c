//! `mpm`: find model-plant mismatch in MPC loops from closed-loop data.
//!
//! The command-line program of SPEC §7. All file IO and printing of the project
//! happen here; the library crates compute. This file holds the command line and
//! its dispatch; each command's body is a module of `commands/`.

mod charts;
mod commands;
mod corrected;
mod csv_io;
mod error;
mod out_dir;
mod output;
mod progress;
mod text;

use std::process::ExitCode;

use anyhow::Result;
use clap::{Parser, Subcommand};

use crate::commands::{diagnose, list, run, simulate, sweep};
use crate::error::exit_code;

#[derive(Parser)]
#[command(
    name = "mpm",
    version,
    about = "Locate model-plant mismatch in MPC loops (Granger causality, assistant noise model, decussation)"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Simulate scenarios under MPC, diagnose them by every method, print a report.
    /// With no scenario: the paper's three Wood-Berry cases in one table.
    Run(run::RunArgs),
    /// Simulate one scenario and write the closed-loop data CSV.
    Simulate(simulate::SimulateArgs),
    /// Diagnose recorded data against the controller's model.
    // Boxed: its flags are the most by far (clippy::large_enum_variant).
    Diagnose(Box<diagnose::DiagnoseArgs>),
    /// Monte-Carlo rates of every method: detected, exact location, false channel and
    /// ambiguous, with Wilson 95 % intervals, per magnitude and data length.
    ///
    /// Families (--scenario NAME): g21-gain, two-mismatch, noise-change (false alarms
    /// only), g11-tau; or any built-in scenario or scenario file. Run r uses data seed
    /// SEED + 2r and baseline seed SEED + 2r + 1, so `mpm run --seed` reproduces it.
    Sweep(sweep::SweepArgs),
    /// List the built-in scenarios, or print one as TOML to copy and edit.
    Scenarios(list::ScenariosArgs),
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    match dispatch(cli.command) {
        Ok(()) => ExitCode::SUCCESS,
        Err(err) => {
            eprintln!("mpm: {err:#}");
            if let Some(hint) = error::hint(&err) {
                eprintln!("hint: {hint}");
            }
            ExitCode::from(exit_code(&err) as u8)
        }
    }
}

fn dispatch(command: Command) -> Result<()> {
    match command {
        Command::Run(args) => run::run(&args),
        Command::Simulate(args) => simulate::run(&args),
        Command::Diagnose(args) => diagnose::run(*args),
        Command::Sweep(args) => sweep::run(args),
        Command::Scenarios(args) => list::run(&args),
    }
}
