//! The `shading-explorer` command: a thin layer over the library.

use std::io::Write as _;
use std::process::ExitCode;

use clap::{Parser, Subcommand};
use shading_explorer::cli;

/// Explore the Phong and modified Phong (Blinn) lighting models on spheres and Utah teapots.
#[derive(Parser)]
#[command(version, about)]
struct Cli {
    #[command(subcommand)]
    command: Option<Command>,
    /// Scene file to open in the app.
    #[arg(long)]
    scene: Option<std::path::PathBuf>,
    /// Write a screenshot of the app's viewport to this PNG after the first frames, then exit.
    #[arg(long)]
    screenshot: Option<std::path::PathBuf>,
    /// Log every picture the app's viewport shows to this file (time, draft or full, size, ms).
    #[arg(long)]
    frame_log: Option<std::path::PathBuf>,
}

#[derive(Subcommand)]
enum Command {
    /// Evaluate the lighting model at one surface point and print every term.
    Eval(cli::EvalArgs),
    /// Render a scene to a PNG file.
    Render(cli::RenderArgs),
    /// Time offscreen frames of a scene.
    Bench(cli::BenchArgs),
    /// Render a labelled grid of one scene under varied parameters.
    Compare(cli::CompareArgs),
    /// Measure speed against accuracy and draw a chart.
    Chart(cli::ChartArgs),
    /// Render the failure gallery as one captioned grid.
    Gallery(cli::GalleryArgs),
}

/// Prints a command's result. A closed pipe (`| head`) ends quietly, as Unix tools do; any
/// other failure (a full disk) is one line on stderr and a failing exit status.
fn print_result(text: &str) -> ExitCode {
    if text.is_empty() {
        return ExitCode::SUCCESS;
    }
    let mut out = std::io::stdout().lock();
    match writeln!(out, "{text}").and_then(|()| out.flush()) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) if e.kind() == std::io::ErrorKind::BrokenPipe => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: cannot write to standard output: {e}");
            ExitCode::FAILURE
        }
    }
}

/// Stops on Ctrl-C (SIGINT) or `kill` (SIGTERM) without leaving a temporary file behind: a
/// thread waits for either, removes the files being written and ends the process by that
/// signal (the shell sees 130 or 143); the files they were to replace are untouched.
#[cfg(unix)]
fn remove_temporaries_on_stop() {
    use signal_hook::consts::{SIGINT, SIGTERM};
    let mut signals = match signal_hook::iterator::Signals::new([SIGINT, SIGTERM]) {
        Ok(signals) => signals,
        Err(e) => return eprintln!("note: cannot catch Ctrl-C ({e}); a write it stops may leave a temporary file"),
    };
    std::thread::spawn(move || {
        if let Some(signal) = signals.forever().next() {
            shading_explorer::io::remove_temporaries_then(|| {
                signal_hook::low_level::emulate_default_handler(signal).ok();
                std::process::exit(128 + signal)
            });
        }
    });
}

/// Elsewhere the default handlers stay (an interrupted write may leave its temporary file).
#[cfg(not(unix))]
fn remove_temporaries_on_stop() {}

/// Ends the process on a command line clap refused (or `--help`, `--version`), as clap would,
/// but with a long bad value quoted short: clap echoes the value whole.
fn exit_on(error: &clap::Error) -> ! {
    if !error.use_stderr() {
        error.exit();
    }
    let text = shading_explorer::scene::shorten_quoted(&error.render().to_string(), &['\'']);
    eprint!("{text}");
    std::process::exit(error.exit_code())
}

fn main() -> ExitCode {
    shading_explorer::render::gpu::keep_freed_memory();
    // SAFETY: first in main, before the signal thread or any other starts.
    unsafe { shading_explorer::render::gpu::quiet_wayland_probe() };
    remove_temporaries_on_stop();
    let args = Cli::try_parse().unwrap_or_else(|e| exit_on(&e));
    let result = match &args.command {
        Some(Command::Eval(a)) => cli::eval(a),
        Some(Command::Render(a)) => cli::render(a),
        Some(Command::Bench(a)) => cli::bench(a),
        Some(Command::Compare(a)) => cli::compare(a),
        Some(Command::Chart(a)) => cli::chart(a),
        Some(Command::Gallery(a)) => cli::gallery(a),
        None => shading_explorer::app::run(shading_explorer::app::Options {
            scene: args.scene.clone(),
            screenshot: args.screenshot.clone(),
            frame_log: args.frame_log.clone(),
            ..shading_explorer::app::Options::default()
        })
        .map(|()| String::new()),
    };
    match result {
        Ok(text) => print_result(&text),
        Err(e) => {
            eprintln!("error: {e:#}");
            ExitCode::FAILURE
        }
    }
}
