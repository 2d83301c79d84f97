//! `armflow`: parses the command line and hands it to [`armflow_trainer::commands`].

use armflow_trainer::cli::{Cli, Command};
use armflow_trainer::{commands, error};
use clap::Parser;

fn main() {
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Bake(a) => commands::bake::run(&a),
        Command::Demo(a) => commands::demo::run(&a),
        Command::Train(a) => commands::train::run(&a),
        Command::Sample(a) => commands::sample::run(&a),
        Command::Eval(a) => commands::eval::run(&a),
        Command::Plot(a) => commands::plot::run(&a),
        Command::ImportTorch(a) => commands::import_torch::run(&a),
        Command::Check(a) => commands::check::run(&a),
        Command::Info(a) => commands::info::run(&a),
        Command::Velocity(a) => commands::velocity::run(&a),
        Command::Quantize(a) => commands::quantize::run(&a),
        Command::Screen(a) => commands::screen::run(&a),
        #[cfg(feature = "urdf")]
        Command::ImportUrdf(a) => commands::import_urdf::run(&a),
        #[cfg(not(feature = "urdf"))]
        Command::ImportUrdf(_) => Err(error::input(
            "this armflow was built without URDF import: build it with `--features urdf`",
        )),
        Command::Fk(a) => commands::fk::run(&a),
        Command::Reach(a) => commands::reach::run(&a),
        Command::Goals(a) => commands::reach::run_goals(&a),
    };
    if let Err(e) = result {
        if error::is_broken_pipe(&e) {
            // The reader went away (`armflow sample | head`): nothing is left to report.
            return;
        }
        eprintln!("error: {}", error::one_line(&e));
        std::process::exit(error::exit_code(&e));
    }
}
