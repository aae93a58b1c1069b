//! `pm-cli`: run or check a scenario.

use clap::{Parser, Subcommand};
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use pm_cli::{DEMO_SCENARIO, Loaded, RunOptions, Status, load_file, load_str, run};
use pm_render::{ColourBy, Outputs, Plane, Progress, RenderOptions, Selection};
use std::path::PathBuf;
use std::process::ExitCode;
use std::sync::atomic::Ordering;

/// Particle simulations (MD, Brownian dynamics, DPD) from scenario files, and pictures of
/// their trajectories.
#[derive(Parser)]
#[command(version, about)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Run a scenario: progress on stderr, MCAP trajectory, summary on stdout.
    Run {
        /// Scenario file (.ron). Without one, a small built-in demo runs.
        scenario: Option<PathBuf>,
        /// Worker threads (default: one per core).
        #[arg(long, default_value_t = 0)]
        threads: usize,
        /// Trajectory output (default: out/<scenario name>.mcap).
        #[arg(long)]
        out: Option<PathBuf>,
        /// Take this many steps instead of the scenario's (for a quick look).
        #[arg(long)]
        steps: Option<u64>,
        /// Write no trajectory (for benchmarks).
        #[arg(long, conflicts_with = "out")]
        no_trajectory: bool,
        /// Also write the summary as JSON here.
        #[arg(long)]
        summary: Option<PathBuf>,
        /// No progress bar.
        #[arg(long)]
        quiet: bool,
    },
    /// Validate a scenario without running it.
    Check {
        /// Scenario file (.ron).
        scenario: PathBuf,
    },
    /// Draw particle frames of a trajectory as PNG pictures (discs coloured by species or
    /// speed, the time under each frame), one file per frame and/or a strip of them.
    Render(RenderArgs),
}

#[derive(clap::Args)]
struct RenderArgs {
    /// Trajectory written by `pm-cli run` (.mcap).
    trajectory: PathBuf,
    /// The frames nearest these times (comma-separated), e.g. --times 26,40,57,77.
    #[arg(long, value_delimiter = ',', num_args = 1.., conflicts_with = "every")]
    times: Option<Vec<f64>>,
    /// Every K-th frame, starting with the first (default: every frame).
    #[arg(long, value_name = "K")]
    every: Option<usize>,
    /// Directory for one PNG per frame (default: <trajectory stem>_frames/ beside the
    /// trajectory, unless only a strip is asked for).
    #[arg(long, value_name = "DIR")]
    out: Option<PathBuf>,
    /// Put the chosen frames side by side in this one PNG (then frame files only with --out).
    #[arg(long, value_name = "PNG")]
    strip: Option<PathBuf>,
    /// Frame width in pixels (its longer plotted edge).
    #[arg(long, value_name = "PX", default_value_t = 600)]
    size: u32,
    /// Plane to draw on; 3D runs are projected onto it (2D runs: xy only).
    #[arg(long, value_enum, default_value_t = PlaneArg::Xy)]
    plane: PlaneArg,
    /// 3D: only particles with LO <= coordinate < HI along the axis normal to the plane.
    #[arg(long, value_name = "LO,HI", value_parser = parse_slab)]
    slab: Option<[f64; 2]>,
    /// Disc colours: by species (walls grey) or by speed (viridis).
    #[arg(long, value_enum, default_value_t = ColourByArg::Species)]
    colour_by: ColourByArg,
    /// Disc radius in length units.
    #[arg(long, default_value_t = 0.5)]
    radius: f64,
    /// No progress bar.
    #[arg(long)]
    quiet: bool,
}

/// `--plane`: [`Plane`]'s values.
#[derive(Clone, Copy, clap::ValueEnum)]
enum PlaneArg {
    /// x to the right, y up, seen from +z.
    Xy,
    /// x to the right, z up, seen from -y.
    Xz,
    /// y to the right, z up, seen from +x.
    Yz,
}

impl From<PlaneArg> for Plane {
    fn from(p: PlaneArg) -> Plane {
        match p {
            PlaneArg::Xy => Plane::Xy,
            PlaneArg::Xz => Plane::Xz,
            PlaneArg::Yz => Plane::Yz,
        }
    }
}

/// `--colour-by`: [`ColourBy`]'s values.
#[derive(Clone, Copy, clap::ValueEnum)]
enum ColourByArg {
    /// One colour per species; frozen particles grey.
    Species,
    /// Viridis by speed; frozen particles grey.
    Speed,
}

impl From<ColourByArg> for ColourBy {
    fn from(c: ColourByArg) -> ColourBy {
        match c {
            ColourByArg::Species => ColourBy::Species,
            ColourByArg::Speed => ColourBy::Speed,
        }
    }
}

/// A progress bar on stderr for [`pm_render::render_with_progress`], shown for more than
/// one frame.
struct FrameBar(ProgressBar);

impl FrameBar {
    /// Hidden until [`Progress::start`] is told of more than one frame.
    fn new() -> FrameBar {
        let bar = ProgressBar::hidden();
        bar.set_style(
            ProgressStyle::with_template(
                "{spinner} [{elapsed_precise}] {wide_bar} {pos}/{len} frames  eta {eta}",
            )
            .expect("static template"),
        );
        FrameBar(bar)
    }
}

impl Progress for FrameBar {
    fn start(&self, frames: usize) {
        if frames > 1 {
            self.0.set_length(frames as u64);
            self.0.set_draw_target(ProgressDrawTarget::stderr());
        }
    }
    fn frame_done(&self) {
        self.0.inc(1);
    }
    fn finish(&self) {
        self.0.finish_and_clear();
    }
}

/// `--slab LO,HI`: two numbers.
fn parse_slab(text: &str) -> Result<[f64; 2], String> {
    let expected = || format!("expected two numbers LO,HI (e.g. 4,6), found {text:?}");
    let (lo, hi) = text.split_once(',').ok_or_else(expected)?;
    let number = |x: &str| x.trim().parse::<f64>().map_err(|_| expected());
    Ok([number(lo)?, number(hi)?])
}

/// `pm-cli render`: the options from the arguments, the frames, the list of files written.
fn render(args: RenderArgs) -> ExitCode {
    let selection = match (args.times, args.every) {
        (Some(times), _) => Selection::Times(times),
        (None, Some(k)) => Selection::Every(k),
        (None, None) => Selection::All,
    };
    let opts = RenderOptions {
        selection,
        plane: args.plane.into(),
        slab: args.slab,
        colour_by: args.colour_by.into(),
        size: args.size,
        radius: args.radius,
    };
    let frames_dir = args.out.or_else(|| {
        args.strip.is_none().then(|| {
            let stem = args
                .trajectory
                .file_stem()
                .unwrap_or_default()
                .to_string_lossy();
            args.trajectory.with_file_name(format!("{stem}_frames"))
        })
    });
    let outputs = Outputs {
        frames_dir,
        strip: args.strip,
    };
    let result = if args.quiet {
        pm_render::render(&args.trajectory, &opts, &outputs)
    } else {
        pm_render::render_with_progress(&args.trajectory, &opts, &outputs, &FrameBar::new())
    };
    match result {
        Ok(files) => {
            for f in files {
                println!("{}", f.display());
            }
            ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("error: {}", error_chain(&e));
            ExitCode::from(1)
        }
    }
}

/// An error and its causes, `: `-separated.
fn error_chain(e: &dyn std::error::Error) -> String {
    let mut message = e.to_string();
    let mut source = e.source();
    while let Some(cause) = source {
        message.push_str(": ");
        message.push_str(&cause.to_string());
        source = cause.source();
    }
    message
}

fn load(path: &Option<PathBuf>) -> Result<Loaded, miette::Report> {
    match path {
        Some(p) => load_file(p).map_err(miette::Report::new),
        None => {
            eprintln!(
                "no scenario given: running the built-in demo (a small 2D Lennard-Jones liquid); see scenarios/ for more"
            );
            load_str(DEMO_SCENARIO, "built-in demo").map_err(miette::Report::new)
        }
    }
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    match cli.command {
        Command::Render(args) => render(args),
        Command::Check { scenario } => match load_file(&scenario) {
            Ok(l) => {
                println!(
                    "{}: scenario `{}` is valid",
                    scenario.display(),
                    l.scenario().name
                );
                ExitCode::SUCCESS
            }
            Err(e) => {
                eprintln!("{:?}", miette::Report::new(e));
                ExitCode::from(1)
            }
        },
        Command::Run {
            scenario,
            threads,
            out,
            no_trajectory,
            steps,
            summary,
            quiet,
        } => {
            let loaded = match load(&scenario) {
                Ok(l) => l,
                Err(e) => {
                    eprintln!("{e:?}");
                    return ExitCode::from(1);
                }
            };
            if let Err(e) =
                ctrlc::set_handler(|| pm_cli::run::INTERRUPTED.store(true, Ordering::Relaxed))
            {
                eprintln!("warning: Ctrl-C will not stop the run cleanly: {e}");
            }
            let out = (!no_trajectory).then(|| {
                out.unwrap_or_else(|| {
                    PathBuf::from("out").join(format!("{}.mcap", loaded.scenario().name))
                })
            });
            let opts = RunOptions {
                threads,
                out,
                steps,
                equilibration: None,
                progress: !quiet,
            };
            let result = match run(&loaded, &opts) {
                Ok(s) => s,
                Err(e) => {
                    eprintln!("error: {e}");
                    return ExitCode::from(2);
                }
            };
            print!("{}", result.render());
            if let Some(path) = summary {
                let json = serde_json::to_string_pretty(&result).expect("summary serialises");
                if let Err(e) = std::fs::write(&path, json + "\n") {
                    eprintln!("error: cannot write summary {}: {e}", path.display());
                    return ExitCode::from(2);
                }
            }
            match result.status {
                Status::Completed => ExitCode::SUCCESS,
                Status::Interrupted => ExitCode::from(130),
                Status::Failed(_) => ExitCode::from(3),
            }
        }
    }
}
