//! The `swarmex` command line: argument parsing, file I/O and printing around the swarmex libraries.

mod commands;
mod input;
mod output;

use clap::{CommandFactory, FromArgMatches, Parser, Subcommand};
use std::process::ExitCode;

/// Simulate a robot swarm exploring an unknown grid (Tang & Jarvis 2003 and friends).
#[derive(Parser)]
#[command(name = "swarmex", version, about, long_about = None)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Run one exploration and print its summary (or JSON), optionally drawing it.
    Run(commands::run::Args),
    /// Draw the paper's figures 2-9 for a moment of a run: snapshot, Self-/Others-Maps, candidates, gaps.
    Figures(commands::figures::Args),
    /// Plan one moment from a JSON snapshot and print each robot's target and next step.
    Plan(commands::plan::Args),
    /// Run the paper's efficiency study (4 environments x 1-10 robots x 200 trials) and compare.
    Reproduce(commands::reproduce::Args),
    /// Run an experiment file: the product of its maps, strategies, option values, team sizes, trials.
    Sweep(commands::sweep::Args),
    /// Run every strategy head to head (a sweep) and tabulate strategies against team sizes.
    Compare(commands::compare::Args),
    /// Merge results folders of one experiment (e.g. its shards) and rebuild summaries and charts.
    Merge(commands::merge::Args),
    /// Run an experiment as a Slurm job array: write the job script, submit it, and with --wait merge.
    Slurm(commands::slurm::Args),
    /// How far each results folder is (its shard, the runs it holds of its runs), from its files alone.
    Status(commands::status::Args),
    /// Time the distance transform, the planner's kernels and a whole run on this machine.
    Bench(commands::bench::Args),
    /// Look at map files (show) and convert them between MovingAI, ROS YAML + PGM, PNG and ASCII.
    Maps(commands::maps::Args),
    /// Write one of the paper's environments, freshly generated from a seed, as an ASCII map.
    Generate(commands::generate::Args),
    /// Serve a viewer on 127.0.0.1: start runs in the browser and watch them step.
    Serve(commands::serve::Args),
    /// Coordinate a ROS 2 robot team's exploration over DDS: targets as Nav2 goals or advice.
    Ros(commands::ros::Args),
    /// Play a team of Nav2 robots on a map over DDS, for trying `swarmex ros` without robots.
    RosTeam(commands::ros::TeamArgs),
    /// Write a run as a rosbag2 MCAP recording, or shrink a bag to the topics a replay needs.
    Bag(commands::bag::Args),
    /// Replay a recorded run (rosbag2 MCAP or .db3): what each strategy would choose, moment by moment.
    Replay(commands::recorded::ReplayArgs),
    /// Why exploration stops on a recorded map: every frontier region and why it is not a target.
    Diagnose(commands::recorded::DiagnoseArgs),
    /// Score a recorded run against a ground-truth map: coverage over time, map quality, paths.
    Score(commands::recorded::ScoreArgs),
}

/// Sets the two signals a file write can raise. A closed pipe ends the process quietly, as it does any
/// Unix filter: `swarmex maps show --full FILE | head` stops when `head` has what it wants, with no
/// error (Rust ignores SIGPIPE, which would turn every later write to standard output into a panic).
/// A file-size limit (`ulimit -f`) is ignored, so that a write past it fails with EFBIG: the error is
/// reported, temporary files are removed, and the results folder stays resumable, where the signal
/// would kill the process mid-write.
fn set_write_signals() {
    #[cfg(unix)]
    // SAFETY: setting signals' dispositions before any thread is started.
    unsafe {
        libc::signal(libc::SIGPIPE, libc::SIG_DFL);
        libc::signal(libc::SIGXFSZ, libc::SIG_IGN);
    }
}

fn main() -> ExitCode {
    set_write_signals();
    let _crash_points = swarmex_lab::crash::setup();
    let command = input::describe_option_flags(Cli::command());
    let cli = Cli::from_arg_matches(&command.get_matches()).unwrap_or_else(|e| e.exit());
    let result = match cli.command {
        Command::Run(args) => commands::run::run(args),
        Command::Plan(args) => commands::plan::run(args),
        Command::Figures(args) => commands::figures::run(args),
        Command::Reproduce(args) => commands::reproduce::run(args),
        Command::Sweep(args) => commands::sweep::run(args),
        Command::Compare(args) => commands::compare::run(args),
        Command::Merge(args) => commands::merge::run(args),
        Command::Status(args) => commands::status::run(args),
        Command::Slurm(args) => commands::slurm::run(args),
        Command::Generate(args) => commands::generate::run(args),
        Command::Bench(args) => commands::bench::run(args),
        Command::Maps(args) => commands::maps::run(args),
        Command::Serve(args) => commands::serve::run(args),
        Command::Ros(args) => commands::ros::run(args),
        Command::RosTeam(args) => commands::ros::run_team(args),
        Command::Bag(args) => commands::bag::run(args),
        Command::Replay(args) => commands::recorded::replay(args),
        Command::Diagnose(args) => commands::recorded::diagnose(args),
        Command::Score(args) => commands::recorded::score(args),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(err) => {
            eprintln!("swarmex: error: {err:#}");
            if err.downcast_ref::<input::BadInput>().is_some() {
                ExitCode::from(2)
            } else if err.downcast_ref::<input::Stalled>().is_some() {
                ExitCode::from(3)
            } else {
                ExitCode::from(1)
            }
        }
    }
}
