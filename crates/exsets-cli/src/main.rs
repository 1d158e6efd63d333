//! `exsets`: generate arm examples, fit example sets, synthesize, inspect and benchmark.
//!
//! This binary sits on top of `exsets-core` and `armsim`; neither knows about it. File formats
//! are `exsets-format`'s, described in its README.
// Every dependency in Cargo.toml is used (a test build also sees the dev-dependencies,
// which each test target uses only in part, so the check is off there).
#![cfg_attr(not(test), warn(unused_crate_dependencies))]

/// `eprintln!` through [`printable`]: for messages that hold paths or file contents.
macro_rules! say {
    ($($arg:tt)*) => {
        eprintln!("{}", $crate::printable(&format!($($arg)*)))
    };
}

mod bench;
mod commands;
mod draw;
mod image_folder;
mod import;
mod plot;
mod synth;

use exsets_format as format;

use std::path::PathBuf;
use std::process::ExitCode;

use clap::{Args, Parser, Subcommand, ValueEnum};

/// Example-based synthesis of articulated figures (Darrell 1998) on the command line.
#[derive(Debug, Parser)]
#[command(name = "exsets", version, about)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Debug, Subcommand)]
enum Command {
    /// Generate an examples file from an armsim scene.
    Gen(GenArgs),
    /// Turn frames and their masks into an examples file: contours traced from the masks.
    Import(ImportArgs),
    /// Learn example sets from an examples file and save a model file.
    Fit(FitArgs),
    /// Synthesize contours from a model at query parameters.
    Synth(SynthArgs),
    /// Print a model's learning report (sets, hull sizes, E_I, coverage, compression).
    Inspect(InspectArgs),
    /// Run the benchmark: methods × scenes, scaling, figures.
    Bench(bench::BenchArgs),
}

/// Trajectory kinds of `gen`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub(crate) enum TrajectoryKind {
    /// A smooth random walk with momentum.
    Walk,
    /// A 3:2 Lissajous curve.
    Lissajous,
    /// A serpentine grid over the canvas.
    Grid,
}

/// Scene presets.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub(crate) enum PresetArg {
    /// The paper's Fig. 1 scene.
    Paper,
    /// Three obstacles.
    Cluttered,
    /// No obstacle.
    Free,
}

impl PresetArg {
    pub(crate) fn preset(self) -> armsim::Preset {
        match self {
            Self::Paper => armsim::Preset::Paper,
            Self::Cluttered => armsim::Preset::Cluttered,
            Self::Free => armsim::Preset::Free,
        }
    }
}

#[derive(Debug, Args)]
pub(crate) struct GenArgs {
    /// Scene preset.
    #[arg(long, value_enum, default_value = "paper")]
    pub(crate) preset: PresetArg,
    /// Trajectory kind.
    #[arg(long, value_enum, default_value = "walk")]
    pub(crate) trajectory: TrajectoryKind,
    /// Samples (for `grid`, the grid is ⌈√samples⌉ on a side; unreachable points are skipped).
    #[arg(long, default_value_t = 2000)]
    pub(crate) samples: usize,
    /// RNG seed (walk only).
    #[arg(long, default_value_t = 1)]
    pub(crate) seed: u64,
    /// Also render each example's image, written as PNGs in `<out stem>_images-<run>/` (`<run>`
    /// a digest of the settings, so runs of other settings never share the folder).
    #[arg(long)]
    pub(crate) images: bool,
    /// Also write the examples as a camera and a segmentation tool would give them, to try
    /// `exsets import` on: `DIR/frames/` (the renders), `DIR/masks/` (each arm's silhouette,
    /// grey), `DIR/params.csv` (the hands) and `DIR/keypoints.csv` (the back of the shoulder and
    /// the tip of the hand, on the silhouette). `DIR` must not exist yet.
    #[arg(long, value_name = "DIR")]
    pub(crate) frames: Option<PathBuf>,
    /// The examples file to write.
    #[arg(long, short)]
    pub(crate) out: PathBuf,
}

#[derive(Debug, Args)]
pub(crate) struct ImportArgs {
    /// The frames: a folder (its PNG files, in file-name order) or PNG files in order.
    #[arg(required = true)]
    pub(crate) frames: Vec<PathBuf>,
    /// A folder with each frame's mask under the frame's file name: binary or grey (white is
    /// the figure), or an alpha matte. Without it, each frame's alpha channel is its mask.
    /// Given several times, one folder per part of the figure, in draw order (each part's whole
    /// mask, where later parts cover it too): the contour then has one closed part per folder.
    #[arg(long, value_name = "DIR")]
    pub(crate) masks: Vec<PathBuf>,
    /// A CSV of the frames' parameters: one row of numbers per frame, in the frames' order,
    /// after an optional header line.
    #[arg(long, value_name = "CSV")]
    pub(crate) params: PathBuf,
    /// A CSV of named 2-D keypoints per frame, in pixels (a header `<name>_x,<name>_y,...`,
    /// then one row per frame): contours start at the first and keep each stretch between
    /// consecutive keypoints in correspondence.
    #[arg(long, value_name = "CSV")]
    pub(crate) keypoints: Option<PathBuf>,
    /// Without keypoints, where every contour starts: its point nearest X,Y (pixels). By
    /// default the centre of the pixels every mask covers: the part of the figure that stays
    /// put (for an arm, the shoulder).
    #[arg(long, value_name = "X,Y", value_parser = parse_point, allow_hyphen_values = true)]
    pub(crate) start: Option<glam::DVec2>,
    /// Points per contour (per part, with several --masks).
    #[arg(long, default_value_t = 64)]
    pub(crate) points: usize,
    /// The mask coverage at which contours are traced, strictly between 0 and 1: ½ is a
    /// binary mask's pixel edge; a low level (0.05) encloses an antialiased matte's soft edge,
    /// which ½ cuts through.
    #[arg(long, default_value_t = 0.5)]
    pub(crate) level: f64,
    /// Keep each frame as it is for the examples' images, instead of cut out by its mask
    /// (alpha = the mask's coverage): the contour alone then bounds the figure, and the
    /// frame's own pixels around the figure's edge stay in its textures.
    #[arg(long)]
    pub(crate) uncut: bool,
    /// Regions and holes of a mask smaller than this many square pixels are ignored (specks of
    /// a segmentation); 0 refuses any.
    #[arg(long, value_name = "PX2", default_value_t = 0.0)]
    pub(crate) min_area: f64,
    /// Trace the outer boundary of a silhouette with holes (background enclosed where a limb
    /// crosses the body; the cut-out frame keeps the hole transparent) instead of refusing it.
    #[arg(long)]
    pub(crate) fill_holes: bool,
    /// Skip frames whose mask is empty, split into several regions or holed, with a warning,
    /// instead of stopping at the first.
    #[arg(long)]
    pub(crate) skip_bad: bool,
    /// The examples file to write; the frames, cut out by their masks, go to
    /// `<out stem>_images-<digest>/` next to it.
    #[arg(long, short)]
    pub(crate) out: PathBuf,
}

/// Parses `X,Y`: two finite numbers.
fn parse_point(text: &str) -> Result<glam::DVec2, String> {
    let values: Vec<Option<f64>> = text
        .split(',')
        .map(|f| f.trim().parse::<f64>().ok().filter(|v| v.is_finite()))
        .collect();
    match values[..] {
        [Some(x), Some(y)] => Ok(glam::DVec2::new(x, y)),
        _ => Err(format!(
            "{}: expected two finite numbers, X,Y",
            printable(text)
        )),
    }
}

/// Validity modes of `fit`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub(crate) enum ValidityArg {
    /// Grown over all examples where the set's network is confirmed by them, with the margin
    /// where its error bound stays below ε (the default).
    Validated,
    /// `validated` without the margin.
    ValidatedCore,
    /// The paper's convex hull of the members.
    ConvexHull,
    /// The members' supported Delaunay triangles (needs `--max-edge`).
    Support,
}

/// Kernels of `fit`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub(crate) enum KernelArg {
    /// `f(r) = r`, the paper's.
    Linear,
    /// `r² log r`.
    ThinPlate,
    /// `r³`.
    Cubic,
}

/// Tails of `fit`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub(crate) enum TailArg {
    /// No polynomial tail.
    None,
    /// A constant.
    Constant,
    /// An affine function.
    Affine,
}

/// Centre choices of `fit`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub(crate) enum CentresArg {
    /// Hull members (the paper's).
    Hull,
    /// All members.
    All,
}

/// Growth orders of `fit`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub(crate) enum OrderArg {
    /// Examples are a trajectory in observation order.
    Trajectory,
    /// Examples are in no particular order.
    Unordered,
}

#[derive(Debug, Args)]
pub(crate) struct FitArgs {
    /// The examples file.
    pub(crate) examples: PathBuf,
    /// The model file to write.
    #[arg(long, short)]
    pub(crate) out: PathBuf,
    /// Largest accepted interpolation error ε (RMS contour-point distance, pixels).
    #[arg(long, default_value_t = 1.0)]
    pub(crate) epsilon: f64,
    /// A seed every N examples.
    #[arg(long, default_value_t = 8, conflicts_with = "seeds")]
    pub(crate) seed_every: usize,
    /// Exactly K seeds spread along the examples (instead of `--seed-every`).
    #[arg(long)]
    pub(crate) seeds: Option<usize>,
    /// RBF kernel.
    #[arg(long, value_enum, default_value = "linear")]
    pub(crate) kernel: KernelArg,
    /// RBF polynomial tail.
    #[arg(long, value_enum, default_value = "affine")]
    pub(crate) tail: TailArg,
    /// Where a set is valid (the library's default: validated regions; `convex-hull` is the
    /// paper's rule, `support` the members' short Delaunay triangles).
    #[arg(long, value_enum, default_value = "validated")]
    pub(crate) validity: ValidityArg,
    /// Longest Delaunay edge of a support region, parameter units (support mode; default 4 ×
    /// the median step between consecutive examples).
    #[arg(long)]
    pub(crate) max_edge: Option<f64>,
    /// Which members a set interpolates from (convex-hull and support validity only: a validated
    /// set interpolates from all its members and the examples its region admitted, and `all`
    /// with a validated rule is refused).
    #[arg(long, value_enum, default_value = "hull")]
    pub(crate) centres: CentresArg,
    /// How sets grow.
    #[arg(long, value_enum, default_value = "trajectory")]
    pub(crate) order: OrderArg,
    #[command(flatten)]
    pub(crate) limits: LimitArgs,
}

/// What a file loaded by `fit`, `synth` or `inspect` may make the program decode.
#[derive(Debug, Args)]
pub(crate) struct LimitArgs {
    /// At most this many image pixels over all the images the file names (4 bytes each
    /// decoded; default 2^29, 2 GiB decoded).
    #[arg(long, value_name = "N", default_value_t = format::MAX_TOTAL_IMAGE_PIXELS,
          value_parser = clap::value_parser!(u64).range(1..=1 << 40))]
    pub(crate) max_image_pixels: u64,
}

impl LimitArgs {
    /// The loaders' limits.
    pub(crate) fn limits(&self) -> format::Limits {
        format::Limits {
            image_pixels: self.max_image_pixels,
        }
    }
}

#[derive(Debug, Args)]
pub(crate) struct SynthArgs {
    /// The model file.
    pub(crate) model: PathBuf,
    /// A query parameter, comma-separated (repeatable).
    #[arg(long, value_name = "X,Y", allow_hyphen_values = true)]
    pub(crate) at: Vec<String>,
    /// A queries file: `.csv` (one query per line) or JSON (`exsets-queries`).
    #[arg(long)]
    pub(crate) queries: Option<PathBuf>,
    /// Where to write the results JSON (default, or `-`: standard output).
    #[arg(long, short)]
    pub(crate) out: Option<PathBuf>,
    /// Also draw each synthesized contour as `DIR/query_NNNN.png`.
    #[arg(long, value_name = "DIR")]
    pub(crate) png: Option<PathBuf>,
    /// Also synthesize each query's image, its set's example images blended and warped to its
    /// shape, as `DIR/image_NNNN.png` (the model's examples must have images); the results
    /// then say which examples' textures were blended with what weights.
    #[arg(long, value_name = "DIR")]
    pub(crate) images: Option<PathBuf>,
    /// The colour behind the synthesized figure in `--images`: `RRGGBB` hex, or
    /// `transparent` (the figure alone, straight alpha).
    #[arg(long, value_name = "RRGGBB", default_value = "transparent", value_parser = parse_background)]
    pub(crate) background: Background,
    /// The size of `--images`' images, `WxH` pixels (default: the examples' image size): the
    /// figure scaled by the largest factor that fits the examples' frame in it, and centred.
    #[arg(long, value_name = "WxH", value_parser = parse_size)]
    pub(crate) size: Option<(u32, u32)>,
    #[command(flatten)]
    pub(crate) limits: LimitArgs,
}

/// What `synth --images` draws the figure over.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Background {
    /// Nothing: the figure alone, transparent around it.
    Transparent,
    /// An opaque colour.
    Colour([u8; 3]),
}

/// Parses `--size`: `WxH`, each side 1 to [`format::MAX_IMAGE_SIDE`].
fn parse_size(text: &str) -> Result<(u32, u32), String> {
    let side = |t: &str| {
        t.trim()
            .parse::<u32>()
            .ok()
            .filter(|s| (1..=format::MAX_IMAGE_SIDE).contains(s))
    };
    text.split_once(['x', 'X', '×'])
        .and_then(|(w, h)| Some((side(w)?, side(h)?)))
        .ok_or_else(|| {
            format!(
                "{}: expected WxH, two whole numbers of pixels from 1 to {}",
                printable(text),
                format::MAX_IMAGE_SIDE
            )
        })
}

/// Parses `--background`: `transparent` or six hex digits (an optional leading `#`).
fn parse_background(text: &str) -> Result<Background, String> {
    if text.eq_ignore_ascii_case("transparent") {
        return Ok(Background::Transparent);
    }
    let hex = text.strip_prefix('#').unwrap_or(text);
    let byte = |k: usize| {
        hex.get(k..k + 2)
            .and_then(|h| u8::from_str_radix(h, 16).ok())
    };
    match (hex.len(), byte(0), byte(2), byte(4)) {
        (6, Some(r), Some(g), Some(b)) => Ok(Background::Colour([r, g, b])),
        _ => Err(format!(
            "{}: expected `transparent` or a colour as six hex digits, RRGGBB",
            printable(text)
        )),
    }
}

#[derive(Debug, Args)]
pub(crate) struct InspectArgs {
    /// The model file.
    pub(crate) model: PathBuf,
    /// Print the report as JSON instead of a table.
    #[arg(long)]
    pub(crate) json: bool,
    /// Samples per side for the area fraction (0 skips it; at most 4,096).
    #[arg(long, default_value_t = 200)]
    pub(crate) area_samples: usize,
    #[command(flatten)]
    pub(crate) limits: LimitArgs,
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    // No command replaces a file it reads: `fit ex.json --out ex.json` is refused.
    format::guard_inputs();
    // Interrupted (Ctrl-C, SIGTERM): remove the temporary files of saves under way and the
    // outputs of an unfinished command, then exit as a shell expects of an interrupt.
    if let Err(e) = ctrlc::set_handler(|| format::exit_removing_unfinished(130)) {
        eprintln!(
            "warning: no interrupt handler ({e}); an interrupted save may leave a temporary file"
        );
    }
    let result = match cli.command {
        Command::Gen(a) => commands::gen_examples(&a),
        Command::Import(a) => import::import(&a),
        Command::Fit(a) => commands::fit(&a),
        Command::Synth(a) => synth::synth(&a),
        Command::Inspect(a) => commands::inspect(&a),
        Command::Bench(a) => bench::run(&a),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        // The reader of standard output has gone (`exsets inspect m.json | head`): nothing
        // to tell it, and the exit status still says the output is incomplete.
        Err(e) if reader_gone(&e) => ExitCode::FAILURE,
        Err(e) => {
            say!("error: {e:#}");
            ExitCode::FAILURE
        }
    }
}

/// Whether `e` is a write to a pipe whose reader has closed it.
fn reader_gone(e: &anyhow::Error) -> bool {
    e.chain().any(|cause| {
        cause
            .downcast_ref::<std::io::Error>()
            .map(std::io::Error::kind)
            == Some(std::io::ErrorKind::BrokenPipe)
    })
}

/// `text` with every control character but the tab written as an escape (`\u{1b}`), so text
/// taken from a file (a field name, a path) cannot move the cursor, clear the terminal or forge
/// a line of the message.
pub(crate) fn printable(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for c in text.chars() {
        if c.is_control() && c != '\t' {
            out.extend(c.escape_unicode());
        } else {
            out.push(c);
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::printable;

    #[test]
    fn control_characters_are_escaped_in_messages() {
        assert_eq!(
            printable("a\u{1b}[2Jb\nc\0d\te"),
            "a\\u{1b}[2Jb\\u{a}c\\u{0}d\te"
        );
        assert_eq!(printable("plain: ok ±1e9"), "plain: ok ±1e9");
    }
}
