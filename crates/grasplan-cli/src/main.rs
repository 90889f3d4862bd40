//! `grasplan`: task-oriented optimal grasp planning from the command line.
//!
//! This binary parses arguments, loads files through the library, runs it, and formats the
//! output; no algorithm lives here.
//!
//! Exit codes: 0 success; 2 bad input (the message names the file, line and field);
//! 3 an empty result (no feasible grasp, or no grasp can hold some task); 1 anything else.

mod output;

use anyhow::{Context, Result};
use clap::{Args, Parser, Subcommand, ValueEnum};
use grasplan::contact::{ContactModel, TangentBasis};
use grasplan::files::scene::{load_scene, Scene, SceneOverrides};
use grasplan::files::FileError;
use grasplan::plan::{Observer, Phase, Planner, PlannerSettings};
use std::io::IsTerminal;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

#[derive(Parser)]
#[command(name = "grasplan", version, about = "Task-oriented optimal grasp planning", long_about = None)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Find every feasible grasp (Algorithm 1), the optimum for every task (Algorithm 3), and
    /// the cross table.
    Plan {
        /// The scene file.
        scene: PathBuf,
        #[command(flatten)]
        common: Common,
        /// Also report Q of every feasible grasp under every task (`q_by_grasp`).
        #[arg(long)]
        all_q: bool,
        /// Write the figures of the plan into DIR (grasp pictures, σ plots, Q maps in the
        /// `--formats` asked for; the interactive view; the file names are listed in the
        /// README).
        #[arg(long, value_name = "DIR")]
        figures: Option<PathBuf>,
        #[command(flatten)]
        drawing: FigureArgs,
        /// Also rank every feasible grasp by a classical metric (`eps` = `eps-l1`): the
        /// report's `classical.rank_by` gives the ε-optimal grasp and its Q under each task.
        #[arg(long, value_enum, value_name = "METRIC")]
        rank_by: Option<RankArg>,
        /// Also report the classical metrics (force closure, ε₁, GWS volume) of each task's
        /// optimum (`classical`; a 6-D hull each, about 9 ms); `--rank-by`, `--eps-linf` and
        /// `--torque-scale` imply it.
        #[arg(long)]
        classical: bool,
        /// Also compute ε∞ (the hull of the contacts' Minkowski sum: up to seconds per grasp
        /// of four contacts, `null` past 4,096 points); `--rank-by eps-linf` implies it.
        #[arg(long)]
        eps_linf: bool,
        #[command(flatten)]
        classical_args: ClassicalArgs,
        #[command(flatten)]
        refine: RefineArgs,
    },
    /// Draw the figures of a saved JSON report (`plan --out`), as `plan --figures` does.
    Render {
        /// The report (`grasplan-report/1`).
        report: PathBuf,
        /// The folder to write the figures into.
        #[arg(long, value_name = "DIR")]
        figures: PathBuf,
        /// The scene file (default: the report's `scene_file`).
        #[arg(long)]
        scene: Option<PathBuf>,
        /// Number of threads (default: all cores).
        #[arg(long, value_name = "N")]
        threads: Option<usize>,
        #[command(flatten)]
        drawing: FigureArgs,
    },
    /// Plan many items (scenes, or meshes in a template scene) on this machine's cores: one
    /// report per item in OUT/reports and the table OUT/results.csv; items already planned
    /// are skipped, an item that fails does not stop the others.
    Batch {
        /// The batch file (`grasplan-batch/1`), or give --template and --meshes.
        #[arg(required_unless_present = "meshes", conflicts_with_all = ["template", "meshes"])]
        batch: Option<PathBuf>,
        /// The scene every mesh of --meshes is planned in (its object replaced).
        #[arg(long, requires = "meshes")]
        template: Option<PathBuf>,
        /// A folder whose .stl and .obj files are the items.
        #[arg(long, value_name = "DIR", requires = "template")]
        meshes: Option<PathBuf>,
        /// The output folder.
        #[arg(long, value_name = "DIR")]
        out: PathBuf,
        /// Number of threads, shared by the items and their plans (default: all cores).
        #[arg(long, value_name = "N")]
        threads: Option<usize>,
    },
    /// Print a hand as grasplan understood it: a grasplan hand file, a hand manifest, or a
    /// robot file (URDF) with its manifest beside it.
    Hand {
        /// The hand file.
        file: PathBuf,
        /// The length unit to show lengths in.
        #[arg(long, value_enum, default_value = "mm")]
        unit: UnitArg,
        /// Write the description as JSON to stdout.
        #[arg(long)]
        json: bool,
    },
    /// Find every feasible grasp (Algorithm 1) only.
    Feasible {
        /// The scene file.
        scene: PathBuf,
        #[command(flatten)]
        common: Common,
    },
    /// Evaluate Q of one grasp of a scene under every task, or of any contact set.
    Quality {
        /// The scene file (its grasps and tasks).
        scene: Option<PathBuf>,
        /// The id of a feasible grasp (as in the `plan` or `feasible` report).
        #[arg(long, conflicts_with_all = ["placement", "contacts"])]
        grasp: Option<usize>,
        /// A placement by its parameters, e.g. `phi=0,psi=180,theta=0`, or
        /// `elevation=0,azimuth=180,theta=0` for an approach set (in the scene's angle and
        /// length units); every feasible grasp there is evaluated.
        #[arg(long, conflicts_with = "contacts")]
        placement: Option<String>,
        /// A contacts file (positions, inward normals, μ, f^U, model, tasks); with a scene,
        /// the scene's tasks are evaluated too.
        #[arg(long)]
        contacts: Option<PathBuf>,
        #[command(flatten)]
        common: Common,
        #[command(flatten)]
        classical: ClassicalArgs,
    },
}

/// How the figures are written (`plan --figures`, `render`).
#[derive(Args, Clone, Debug)]
struct FigureArgs {
    /// The picture formats, comma-separated: `svg`, `png` (default both). `view.json` and
    /// `view.html` are always written.
    #[arg(long, value_enum, value_delimiter = ',', num_args = 1.., default_values_t = [FormatArg::Svg, FormatArg::Png])]
    formats: Vec<FormatArg>,
    /// PNG compression of the figures: `fast` (default) or `high` (smaller files).
    #[arg(long, value_enum, default_value = "fast")]
    png_compression: PngArg,
}

impl FigureArgs {
    fn options(&self) -> grasplan_figures::RenderOptions {
        grasplan_figures::RenderOptions {
            svg: self.formats.contains(&FormatArg::Svg),
            png: self.formats.contains(&FormatArg::Png),
            png_compression: self.png_compression.compression(),
            ..grasplan_figures::RenderOptions::default()
        }
    }
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
enum FormatArg {
    /// Vector pictures, crisp at any size.
    Svg,
    /// Raster pictures (800 × 640 grasp pictures, 900 × 500 σ plots, Q maps sized to their
    /// grid).
    Png,
}

#[derive(Clone, Copy, Debug, ValueEnum)]
enum PngArg {
    /// Fast deflate: figures cost little next to the plan.
    Fast,
    /// Smaller files (for figures kept in a repository).
    High,
}

impl PngArg {
    fn compression(self) -> grasplan_figures::PngCompression {
        match self {
            PngArg::Fast => grasplan_figures::PngCompression::Fast,
            PngArg::High => grasplan_figures::PngCompression::High,
        }
    }
}

/// The classical metrics' settings (`plan`, `quality`).
#[derive(Args, Clone, Debug)]
struct ClassicalArgs {
    /// The torque scale ρ of the classical metrics (ε, GWS volume), in the scene's (or the
    /// contacts file's) length unit: moments are divided by it. Default: the largest
    /// distance from the object's centroid of volume to its surface (for a contacts file
    /// without a scene: from the contacts' centroid to the farthest contact).
    #[arg(long, value_name = "LENGTH")]
    torque_scale: Option<f64>,
}

impl ClassicalArgs {
    fn torque_scale(&self) -> Result<Option<f64>, Failure> {
        match self.torque_scale {
            Some(r) if !(r.is_finite() && r > 0.0) => Err(Failure::Input(anyhow::anyhow!(
                "--torque-scale: must be a positive finite length, got {r}"
            ))),
            r => Ok(r),
        }
    }
}

/// The refinement of each task's optimum off the placement grid (`plan`).
#[derive(Args, Clone, Debug)]
struct RefineArgs {
    /// Refine each task's optimum off the placement grid: a local search over the
    /// continuous placement parameters from the best grid grasps (the report's
    /// `tasks[].refined`).
    #[arg(long)]
    refine: bool,
    /// Starts of the refinement per task: the grid optimum and the next best grid grasps
    /// on other placements (default 3).
    #[arg(long, value_name = "N", requires = "refine")]
    refine_starts: Option<usize>,
}

impl RefineArgs {
    fn settings(&self) -> Result<Option<grasplan::plan::refine::RefineSettings>, Failure> {
        if !self.refine {
            return Ok(None);
        }
        let mut settings = grasplan::plan::refine::RefineSettings::default();
        if let Some(n) = self.refine_starts {
            settings.starts = n;
        }
        settings
            .validate()
            .map_err(|e| Failure::Input(anyhow::anyhow!("--refine-starts: {e}")))?;
        Ok(Some(settings))
    }
}

/// A classical metric to rank by.
#[derive(Clone, Copy, PartialEq, Eq, Debug, ValueEnum)]
enum RankArg {
    /// ε in its L1 form (as `eps-l1`).
    Eps,
    /// ε₁: the hull of the union of the primitive wrenches.
    EpsL1,
    /// ε∞: the hull of their Minkowski sum.
    EpsLinf,
}

#[derive(Clone, Copy, ValueEnum)]
enum BasisArg {
    /// The rule behind the paper's palm frame.
    Paper,
    /// Frame-independent: o towards the contacts' centroid.
    Centroid,
}

/// A length unit on the command line.
#[derive(Clone, Copy, PartialEq, Eq, Debug, ValueEnum)]
enum UnitArg {
    /// Millimetres.
    Mm,
    /// Metres.
    M,
}

/// A contact model given on the command line.
#[derive(Clone, Copy, PartialEq, Eq, Debug, ValueEnum)]
enum ConeArg {
    /// Coulomb cones linearised with `--edges` edges (default 10).
    Linearized,
    /// Exact Coulomb cones (second-order cone programme).
    Exact,
    /// Frictionless point contacts.
    Frictionless,
}

#[derive(Args, Clone)]
struct Common {
    /// Write the full report as JSON to stdout.
    #[arg(long)]
    json: bool,
    /// Write the JSON report to FILE (written to a temporary file, then renamed).
    #[arg(long, value_name = "FILE")]
    out: Option<PathBuf>,
    /// Coupling tolerance on max |β_i − β_j| \[rad\].
    #[arg(long, value_name = "RAD")]
    coupling_tolerance: Option<f64>,
    /// Tangent basis of the fingertip contacts.
    #[arg(long, value_enum)]
    tangent_basis: Option<BasisArg>,
    /// The contact model of every contact, instead of the scene's.
    #[arg(long, value_enum, value_name = "CONE")]
    cone: Option<ConeArg>,
    /// Number of edges of the linearised cones (of `--cone linearized`, else of the scene's
    /// model: an error for a model without edges).
    #[arg(long, value_name = "L")]
    edges: Option<usize>,
    /// Number of samples K of every trajectory task given by formulas and every motion task.
    #[arg(long, value_name = "K")]
    samples: Option<usize>,
    /// Number of threads (default: all cores).
    #[arg(long, value_name = "N")]
    threads: Option<usize>,
}

/// An error with its exit code.
#[derive(Debug)]
enum Failure {
    /// Bad input: exit code 2.
    Input(anyhow::Error),
    /// Anything else: exit code 1.
    Other(anyhow::Error),
}

impl From<FileError> for Failure {
    fn from(e: FileError) -> Self {
        Failure::Input(e.into())
    }
}

impl From<anyhow::Error> for Failure {
    fn from(e: anyhow::Error) -> Self {
        Failure::Other(e)
    }
}

/// What a command found.
enum Outcome {
    /// A full result.
    Found,
    /// An empty result (exit code 3), with the reason shown.
    Empty,
}

fn overrides(common: &Common) -> Result<SceneOverrides, Failure> {
    let model = common.cone.map(|c| match c {
        ConeArg::Linearized => ContactModel::LinearizedFriction { edges: 10 },
        ConeArg::Exact => ContactModel::ExactCone,
        ConeArg::Frictionless => ContactModel::Frictionless,
    });
    if let Some(edges) = common.edges {
        if edges < 3 {
            return Err(Failure::Input(anyhow::anyhow!(
                "--edges {edges}: a linearised cone needs at least 3 edges"
            )));
        }
        if let Some(c @ (ConeArg::Exact | ConeArg::Frictionless)) = common.cone {
            return Err(Failure::Input(anyhow::anyhow!(
                "--edges applies to a linearised cone, not to --cone {}",
                c.to_possible_value().expect("no skipped values").get_name()
            )));
        }
    }
    if common.samples == Some(0) {
        return Err(Failure::Input(anyhow::anyhow!(
            "--samples must be at least 1"
        )));
    }
    Ok(SceneOverrides {
        coupling_tolerance: common.coupling_tolerance,
        tangent_basis: common.tangent_basis.map(|b| match b {
            BasisArg::Paper => TangentBasis::Paper,
            BasisArg::Centroid => TangentBasis::Centroid,
        }),
        model,
        edges: common.edges,
        samples: common.samples,
    })
}

fn thread_pool(common: &Common) -> Result<rayon::ThreadPool, Failure> {
    thread_pool_of(common.threads)
}

fn thread_pool_of(threads: Option<usize>) -> Result<rayon::ThreadPool, Failure> {
    let mut b = rayon::ThreadPoolBuilder::new();
    if let Some(n) = threads {
        if n == 0 {
            return Err(Failure::Input(anyhow::anyhow!(
                "--threads must be at least 1"
            )));
        }
        b = b.num_threads(n);
    }
    b.build()
        .context("cannot start the thread pool")
        .map_err(Failure::Other)
}

/// Writes `text` to `path` atomically ([`grasplan::atomic_file::write`]).
fn write_atomically(path: &Path, text: &str) -> Result<()> {
    grasplan::atomic_file::write(path, text.as_bytes())
        .with_context(|| format!("cannot write {}", path.display()))
}

/// Writes `text` to stdout. A closed pipe (`grasplan plan … | head`) ends the output
/// quietly instead of panicking.
fn print_out(text: &str) -> Result<(), Failure> {
    use std::io::Write;
    let mut out = std::io::stdout().lock();
    match out.write_all(text.as_bytes()).and_then(|()| out.flush()) {
        Ok(()) => Ok(()),
        Err(e) if e.kind() == std::io::ErrorKind::BrokenPipe => Ok(()),
        Err(e) => Err(Failure::Other(
            anyhow::Error::from(e).context("cannot write to stdout"),
        )),
    }
}

fn emit_json(common: &Common, value: &impl serde::Serialize) -> Result<(), Failure> {
    let text = serde_json::to_string_pretty(value).context("cannot serialise the report")? + "\n";
    emit_json_text(common, &text)
}

/// Writes a JSON report's `text` to `--out` and, with `--json`, to stdout.
fn emit_json_text(common: &Common, text: &str) -> Result<(), Failure> {
    if let Some(out) = &common.out {
        write_atomically(out, text)?;
    }
    if common.json {
        print_out(text)?;
    }
    Ok(())
}

fn progress_bar(total_hint: u64) -> indicatif::ProgressBar {
    if std::io::stderr().is_terminal() {
        let pb = indicatif::ProgressBar::new(total_hint);
        pb.set_style(
            indicatif::ProgressStyle::with_template("{msg:12} [{bar:40}] {pos}/{len} {elapsed}")
                .expect("valid template")
                .progress_chars("=> "),
        );
        // Only drawn when the run lasts: indicatif draws at most every 100 ms.
        pb.set_draw_target(indicatif::ProgressDrawTarget::stderr_with_hz(4));
        pb
    } else {
        indicatif::ProgressBar::hidden()
    }
}

/// Loads a scene; its warnings (repaired meshes, unusable caches, unit mistakes) go to
/// stderr.
fn load(scene: &Path, common: &Common) -> Result<Scene, Failure> {
    let scene = load_scene(scene, &overrides(common)?)?;
    for w in &scene.problem.warnings {
        eprintln!("warning: {w}");
    }
    Ok(scene)
}

/// The CLI's progress bar as an observer of the planner.
struct ProgressBar(indicatif::ProgressBar);

impl Observer for ProgressBar {
    fn progress(&self, phase: Phase, done: usize, total: usize) {
        self.0.set_length(total as u64);
        self.0.set_position(done as u64);
        self.0.set_message(match phase {
            Phase::Feasible => "feasible",
            Phase::Optimum => "optimum",
            Phase::Refine => "refine",
            Phase::Classical => "classical",
        });
    }
}

fn run_plan(
    scene_path: &Path,
    common: &Common,
    feasible_only: bool,
    settings: PlannerSettings,
    figures: Option<(&Path, grasplan_figures::RenderOptions)>,
) -> Result<Outcome, Failure> {
    let scene = load(scene_path, common)?;
    let problem = &scene.problem;
    let pool = thread_pool(common)?;
    let bar = ProgressBar(progress_bar(0));
    let planner = Planner::new(settings);
    let failed = |e: grasplan::plan::PlanError| {
        classify(anyhow::Error::from(e).context(scene_path.display().to_string()))
    };
    // The figures need Q of every grasp (scanned after the plan, so that the report keeps
    // Algorithm 3's own counts) and the scene's meshes (tessellated while the plan runs);
    // the report shows Q of every grasp only with --all-q.
    let (plan, meshes) = pool.install(|| {
        rayon::join(
            || {
                if feasible_only {
                    planner
                        .feasible_observed(problem, &bar)
                        .map(|result| grasplan::plan::Plan {
                            result,
                            refinements: None,
                            classical: None,
                        })
                } else {
                    let mut plan = planner.plan_observed(problem, &bar)?;
                    if figures.is_some() {
                        planner.fill_q_by_grasp(problem, &mut plan)?;
                    }
                    Ok(plan)
                }
            },
            || figures.map(|_| grasplan_figures::model::scene_meshes(problem)),
        )
    });
    let plan = plan.map_err(failed)?;
    bar.0.finish_and_clear();
    let report = plan.report(problem, Some(&scene.path));
    if common.json || common.out.is_some() {
        let text = grasplan::plan::report::report_json(&report, settings.all_q)
            .context("cannot serialise the report")?;
        emit_json_text(common, &text)?;
    }
    if !common.json {
        print_out(&output::text::summary(
            &scene,
            &plan.result,
            &report,
            feasible_only,
        ))?;
        if let Some(c) = &report.classical {
            print_out(&output::text::classical(problem, &report, c))?;
        }
    }
    if let Some((dir, options)) = figures {
        let meshes = meshes.transpose().map_err(|e| {
            Failure::Other(anyhow::anyhow!(e).context(format!("figures in {}", dir.display())))
        })?;
        let files =
            pool.install(|| output::figures::write(problem, &report, None, meshes, dir, &options))?;
        if !common.json {
            print_out(&output::figures::summary_line(&files, dir))?;
        }
    }
    // Without tasks (`feasible`), empty means no feasible grasp.
    Ok(if plan.is_empty() {
        Outcome::Empty
    } else {
        Outcome::Found
    })
}

fn run_batch(
    batch: Option<&Path>,
    template: Option<&Path>,
    meshes: Option<&Path>,
    out: &Path,
    pool: &rayon::ThreadPool,
) -> Result<Outcome, Failure> {
    use grasplan::files::batch::{Batch, ItemStatus};
    let batch = match (batch, template, meshes) {
        (Some(file), _, _) => Batch::load(file)?,
        (None, Some(t), Some(dir)) => Batch::folder(t, dir)?,
        _ => {
            return Err(Failure::Input(anyhow::anyhow!(
                "give a batch file, or --template SCENE and --meshes DIR"
            )))
        }
    };
    let bar = progress_bar(batch.items.len() as u64);
    bar.set_message("items");
    let start = std::time::Instant::now();
    let summary = pool
        .install(|| {
            grasplan::files::batch::run_batch(
                &batch,
                out,
                &SceneOverrides::default(),
                &PlannerSettings::default(),
                &|done, _| bar.set_position(done as u64),
            )
        })
        .map_err(|e| Failure::Other(e.into()))?;
    bar.finish_and_clear();
    print_out(&output::text::batch_summary(
        &summary,
        out,
        start.elapsed().as_secs_f64(),
    ))?;
    let count = |s: ItemStatus| summary.rows.iter().filter(|r| r.status == s).count();
    let errors = count(ItemStatus::Error);
    if summary.input_errors > 0 {
        return Err(Failure::Input(anyhow::anyhow!(
            "{errors} of {} items failed ({} on bad input); see results.csv",
            summary.rows.len(),
            summary.input_errors
        )));
    }
    if errors > 0 {
        return Err(Failure::Other(anyhow::anyhow!(
            "{errors} of {} items failed; see results.csv",
            summary.rows.len()
        )));
    }
    Ok(if count(ItemStatus::Empty) > 0 {
        Outcome::Empty
    } else {
        Outcome::Found
    })
}

/// Bad input found while running (a patch off the object, a finger that never reaches) is
/// an input error; the rest is not.
fn classify(e: anyhow::Error) -> Failure {
    match e.downcast_ref::<grasplan::plan::PlanError>() {
        Some(p) if p.is_bad_input() => Failure::Input(e),
        _ => Failure::Other(e),
    }
}

fn run() -> Result<Outcome, Failure> {
    let cli = Cli::parse();
    match &cli.command {
        Command::Plan {
            scene,
            common,
            all_q,
            figures,
            drawing,
            rank_by,
            classical: wanted,
            eps_linf,
            classical_args,
            refine,
        } => {
            let classical = (*wanted
                || rank_by.is_some()
                || *eps_linf
                || classical_args.torque_scale.is_some())
            .then(|| {
                Ok::<_, Failure>(grasplan::plan::report::ClassicalOptions {
                    torque_scale: classical_args.torque_scale()?,
                    // Every grasp only when ranking needs it (`--all-q` and the figures
                    // do not).
                    all_grasps: false,
                    linf: *eps_linf || *rank_by == Some(RankArg::EpsLinf),
                    rank_by: rank_by.map(|r| match r {
                        RankArg::Eps | RankArg::EpsL1 => grasplan::plan::report::RankBy::EpsL1,
                        RankArg::EpsLinf => grasplan::plan::report::RankBy::EpsLinf,
                    }),
                })
            })
            .transpose()?;
            let settings = PlannerSettings {
                all_q: *all_q,
                refine: refine.settings()?,
                classical,
                threads: None,
            };
            run_plan(
                scene,
                common,
                false,
                settings,
                figures.as_deref().map(|d| (d, drawing.options())),
            )
        }
        Command::Feasible { scene, common } => {
            run_plan(scene, common, true, PlannerSettings::default(), None)
        }
        Command::Batch {
            batch,
            template,
            meshes,
            out,
            threads,
        } => {
            let pool = thread_pool_of(*threads)?;
            run_batch(
                batch.as_deref(),
                template.as_deref(),
                meshes.as_deref(),
                out,
                &pool,
            )
        }
        Command::Hand { file, unit, json } => {
            let unit = match unit {
                UnitArg::Mm => grasplan::files::LengthUnit::Millimetre,
                UnitArg::M => grasplan::files::LengthUnit::Metre,
            };
            let summary = grasplan::files::hand::describe_hand(file, unit)?;
            if *json {
                let text = serde_json::to_string_pretty(&summary)
                    .context("cannot serialise the hand")?
                    + "\n";
                print_out(&text)?;
            } else {
                print_out(&output::text::hand(&summary))?;
            }
            Ok(Outcome::Found)
        }
        Command::Render {
            report,
            figures,
            scene,
            threads,
            drawing,
        } => {
            let pool = thread_pool_of(*threads)?;
            output::figures::render(report, scene.as_deref(), figures, &drawing.options(), &pool)
        }
        Command::Quality {
            scene,
            grasp,
            placement,
            contacts,
            common,
            classical,
        } => output::quality::run(
            scene.as_deref(),
            *grasp,
            placement.as_deref(),
            contacts.as_deref(),
            common,
            classical.torque_scale()?,
        ),
    }
}

fn main() -> ExitCode {
    match run() {
        Ok(Outcome::Found) => ExitCode::SUCCESS,
        Ok(Outcome::Empty) => ExitCode::from(3),
        Err(Failure::Input(e)) => {
            eprintln!("error: {e:#}");
            ExitCode::from(2)
        }
        Err(Failure::Other(e)) => {
            eprintln!("error: {e:#}");
            ExitCode::from(1)
        }
    }
}
