//! `train`: the paper's DNN / ResNet / LSTM cluster classifiers on the pipeline's feature CSV,
//! trained with candle over many seeded runs, scored on a subject split (unseen object
//! identities) and the paper's random row split, the best run of each exported to ONNX.

mod data;
mod metrics;
mod models;
mod onnx;
#[cfg(test)]
mod onnx_tests;
mod plots;
mod train;
mod vectors;

use std::path::PathBuf;
use std::time::Instant;

use clap::Parser;
use indicatif::{ProgressBar, ProgressStyle};
use serde::Serialize;

use data::{CLASSES, Dataset, Split, SplitKind};
use metrics::{ClassScores, Confusion};
use models::Kind;
use train::Curve;

#[derive(Parser)]
#[command(about = "Train the cluster classifiers and export them to ONNX")]
struct Args {
    /// Feature CSV written by `graphs/dataset-features.yaml`.
    #[arg(long, default_value = "out/features.csv")]
    data: PathBuf,
    /// Also train and test on the noise rows of these feature CSVs (hard negatives, e.g.
    /// `out/features-raw.csv` from the same graph); comma-separated or repeated.
    #[arg(long, value_delimiter = ',')]
    noise_from: Vec<PathBuf>,
    /// Also train and test on every row of these feature CSVs: a domain-randomised
    /// simulator run (graphs/dataset-features-randomized.yaml), real recordings' clusters
    /// (graphs/dataset-features-real.yaml). Their scenarios are split like --data's (name
    /// real ones `real-w1-…` to keep them on the training side).
    #[arg(long, value_delimiter = ',')]
    also: Vec<PathBuf>,
    /// Where the .onnx files, report.json and the PNGs go.
    #[arg(long, default_value = "nodes/classify/models")]
    out: PathBuf,
    /// Runs per model and split (run r uses seed + r).
    #[arg(long, default_value_t = 20)]
    runs: usize,
    /// Runs for the random split (default: --runs); it is the slower, less telling one.
    #[arg(long)]
    random_runs: Option<usize>,
    #[arg(long, default_value_t = 1)]
    seed: u64,
    #[arg(long, value_delimiter = ',', default_value = "dnn,resnet,lstm")]
    models: Vec<Kind>,
    /// Maximum epochs per run (early stopping usually ends sooner).
    #[arg(long, default_value_t = 30)]
    epochs: usize,
    /// Maximum epochs for the LSTM: each of its epochs costs ~10× a DNN epoch on 2 cores,
    /// and it is the paper's weakest model, so it gets a shorter budget by default.
    #[arg(long, default_value_t = 10)]
    lstm_epochs: usize,
    #[arg(long, default_value_t = 4)]
    patience: usize,
    #[arg(long, default_value_t = 256)]
    batch: usize,
    #[arg(long, default_value_t = 2e-3)]
    lr: f64,
    /// Runs trained in parallel (results do not depend on it).
    #[arg(long, default_value_t = 2)]
    jobs: usize,
    #[arg(long, value_enum, default_value = "both")]
    split: SplitArg,
    /// Write a synthetic dataset in the pipeline's format to this path and exit.
    #[arg(long)]
    write_synthetic: Option<PathBuf>,
    /// Train the `mlp` (400 sigmoid hidden units) on this `vector-dataset` CSV instead of
    /// the feature models (graphs/dataset-lidar.yaml → out/lidar-vectors.csv).
    #[arg(long)]
    vectors: Option<PathBuf>,
    /// With --vectors: the test CSV, from another sim seed (required).
    #[arg(long)]
    vectors_test: Option<PathBuf>,
    /// With --vectors: the layout name the `classify-vectors` node checks against
    /// `ClusterVectors::names` (xz-projection's default is `xz52x30`).
    #[arg(long, default_value = "xz52x30")]
    vector_layout: String,
}

#[derive(Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
enum SplitArg {
    Subject,
    Random,
    Both,
}

#[derive(Serialize)]
struct RunSummary {
    seed: u64,
    best_epoch: usize,
    val_loss: f32,
    test_accuracy: f32,
    test_balanced_accuracy: f32,
    /// On the test rows of `--data` alone (without the `--noise-from` rows).
    test_pipeline_accuracy: f32,
    test_pipeline_balanced_accuracy: f32,
}

#[derive(Serialize)]
struct Result_ {
    model: Kind,
    split: SplitKind,
    runs: Vec<RunSummary>,
    mean_accuracy: f32,
    std_accuracy: f32,
    best_accuracy: f32,
    mean_balanced_accuracy: f32,
    mean_pipeline_accuracy: f32,
    mean_pipeline_balanced_accuracy: f32,
    /// The run with the lowest validation loss (the one exported): its test scores.
    best_run_seed: u64,
    best_run_accuracy: f32,
    best_run_balanced_accuracy: f32,
    best_run_classes: Vec<ClassScores>,
    best_run_confusion: Confusion,
    best_run_curve: Curve,
    train_rows: usize,
    test_rows: usize,
    seconds: f32,
}

fn main() {
    if let Err(e) = real_main() {
        eprintln!("train: {e}");
        std::process::exit(1);
    }
}

fn real_main() -> Result<(), Box<dyn std::error::Error>> {
    let args = Args::parse();
    if let Some(p) = &args.write_synthetic {
        std::fs::write(p, data::synthetic_csv(args.seed, 120))?;
        println!("wrote {}", p.display());
        return Ok(());
    }
    if let Some(train) = &args.vectors {
        let test = args
            .vectors_test
            .as_ref()
            .ok_or("--vectors needs --vectors-test (a CSV of another sim seed)")?;
        let settings = vectors::mlp::Settings {
            max_epochs: args.epochs,
            patience: args.patience,
            batch: args.batch,
            lr: args.lr,
        };
        let job = vectors::Job {
            train,
            test,
            out: &args.out,
            layout: &args.vector_layout,
            runs: args.runs,
            seed: args.seed,
            settings,
        };
        return vectors::run(&job);
    }
    let started = Instant::now();
    let mut ds = Dataset::load(&args.data)?;
    for p in &args.noise_from {
        let n = ds
            .add_noise_rows(Dataset::load(p)?)
            .map_err(|e| format!("{}: {e}", p.display()))?;
        println!("{}: {n} noise rows added", p.display());
    }
    for p in &args.also {
        let n = ds
            .add_rows(Dataset::load(p)?)
            .map_err(|e| format!("{}: {e}", p.display()))?;
        println!("{}: {n} rows added", p.display());
    }
    if ds.set != schemas::FeatureSet::Paper && args.models.contains(&Kind::Lstm) {
        return Err(format!(
            "--models lstm needs the paper's feature set: its histories chain clusters by centre_x / centre_y, which the `{}` set does not hold",
            ds.set.name()
        )
        .into());
    }
    let all: Vec<usize> = (0..ds.rows.len()).collect();
    let counts = ds.class_counts(&all);
    println!(
        "{}: {} rows, {} scenarios, `{}` features",
        args.data.display(),
        ds.rows.len(),
        ds.scenarios.len(),
        ds.set.name()
    );
    for (c, n) in CLASSES.iter().zip(counts) {
        println!(
            "  {c:>6}: {n:>8} ({:5.1} %)",
            100.0 * n as f64 / ds.rows.len().max(1) as f64
        );
    }
    let hist = ds.histories();
    let cfg = train::Config {
        max_epochs: args.epochs,
        patience: args.patience,
        batch: args.batch,
        lr: args.lr,
    };
    let splits = match args.split {
        SplitArg::Subject => vec![SplitKind::Subject],
        SplitArg::Random => vec![SplitKind::Random],
        SplitArg::Both => vec![SplitKind::Subject, SplitKind::Random],
    };
    // The subject split is the honest one, so its best run is what ships.
    let export_split = splits[0];
    std::fs::create_dir_all(&args.out)?;
    plots::register()?;
    let style = ProgressStyle::with_template("{msg:28} [{bar:30}] {pos}/{len} epochs {elapsed}")?
        .progress_chars("=> ");
    let bars = indicatif::MultiProgress::new();
    let mut results = Vec::new();
    for &sk in &splits {
        let n_runs = if sk == SplitKind::Random {
            args.random_runs.unwrap_or(args.runs)
        } else {
            args.runs
        };
        for &kind in &args.models {
            let t0 = Instant::now();
            let max_epochs = if kind == Kind::Lstm {
                args.lstm_epochs
            } else {
                args.epochs
            };
            let cfg = train::Config { max_epochs, ..cfg };
            // Runs are independent and seeded by index, so they can train side by side; the
            // results are gathered in run order and do not depend on --jobs.
            let next = std::sync::atomic::AtomicUsize::new(0);
            let done: std::sync::Mutex<Vec<Option<(Split, train::Run)>>> =
                std::sync::Mutex::new((0..n_runs).map(|_| None).collect());
            std::thread::scope(|s| -> Result<(), String> {
                let workers: Vec<_> = (0..args.jobs.max(1))
                    .map(|_| {
                        s.spawn(|| -> Result<(), String> {
                            loop {
                                let r = next.fetch_add(1, std::sync::atomic::Ordering::SeqCst);
                                if r >= n_runs {
                                    return Ok(());
                                }
                                let seed = args.seed + r as u64;
                                let split = Split::new(&ds, sk, seed);
                                let bar = bars.add(
                                    ProgressBar::new(cfg.max_epochs as u64)
                                        .with_style(style.clone()),
                                );
                                bar.set_message(format!(
                                    "{} {} run {}/{n_runs}",
                                    kind.name(),
                                    sk.name(),
                                    r + 1
                                ));
                                let run = train::run(kind, &ds, &hist, &split, seed, &cfg, &bar)
                                    .map_err(|e| e.to_string())?;
                                bar.finish();
                                done.lock().unwrap()[r] = Some((split, run));
                            }
                        })
                    })
                    .collect();
                workers
                    .into_iter()
                    .try_for_each(|w| w.join().expect("worker panicked"))
            })?;
            let (mut summaries, mut best): (Vec<RunSummary>, Option<train::Run>) = (vec![], None);
            let mut sizes = (0, 0);
            for (r, slot) in done.into_inner().unwrap().into_iter().enumerate() {
                let (split, run) = slot.expect("every run finished");
                sizes = (split.train.len(), split.test.len());
                summaries.push(RunSummary {
                    seed: args.seed + r as u64,
                    best_epoch: run.best_epoch,
                    val_loss: run.val_loss,
                    test_accuracy: run.test.accuracy(),
                    test_balanced_accuracy: run.test.balanced_accuracy(),
                    test_pipeline_accuracy: run.test_pipeline.accuracy(),
                    test_pipeline_balanced_accuracy: run.test_pipeline.balanced_accuracy(),
                });
                if best.as_ref().is_none_or(|b| run.val_loss < b.val_loss) {
                    best = Some(run);
                }
            }
            let best = best.ok_or("--runs must be at least 1")?;
            let seed = args.seed
                + summaries
                    .iter()
                    .position(|s| s.val_loss == best.val_loss)
                    .unwrap() as u64;
            if sk == export_split {
                let meta = [
                    ("train_seed", seed.to_string()),
                    ("dataset_rows", ds.rows.len().to_string()),
                    ("split", sk.name().to_string()),
                ];
                let path = args.out.join(format!("{}.onnx", kind.name()));
                std::fs::write(&path, onnx::export(&best.model, &meta))?;
            }
            let acc: Vec<f32> = summaries.iter().map(|s| s.test_accuracy).collect();
            let mean = acc.iter().sum::<f32>() / acc.len() as f32;
            let var = acc.iter().map(|a| (a - mean).powi(2)).sum::<f32>() / acc.len() as f32;
            results.push(Result_ {
                model: kind,
                split: sk,
                mean_accuracy: mean,
                std_accuracy: var.sqrt(),
                best_accuracy: acc.iter().fold(0f32, |a, &b| a.max(b)),
                mean_balanced_accuracy: summaries
                    .iter()
                    .map(|s| s.test_balanced_accuracy)
                    .sum::<f32>()
                    / acc.len() as f32,
                mean_pipeline_accuracy: summaries
                    .iter()
                    .map(|s| s.test_pipeline_accuracy)
                    .sum::<f32>()
                    / acc.len() as f32,
                mean_pipeline_balanced_accuracy: summaries
                    .iter()
                    .map(|s| s.test_pipeline_balanced_accuracy)
                    .sum::<f32>()
                    / acc.len() as f32,
                best_run_seed: seed,
                best_run_accuracy: best.test.accuracy(),
                best_run_balanced_accuracy: best.test.balanced_accuracy(),
                best_run_classes: best.test.classes(),
                best_run_confusion: best.test,
                best_run_curve: best.curve,
                runs: summaries,
                train_rows: sizes.0,
                test_rows: sizes.1,
                seconds: t0.elapsed().as_secs_f32(),
            });
        }
        let mine: Vec<&Result_> = results.iter().filter(|r| r.split == sk).collect();
        plots::curves(
            &args.out.join(format!("learning-curves-{}.png", sk.name())),
            &format!("{} split: best run per model", sk.name()),
            &by_model(&mine, |r| &r.best_run_curve),
        )?;
        plots::confusions(
            &args.out.join(format!("confusion-{}.png", sk.name())),
            &format!("{} split: test confusion, best run", sk.name()),
            &by_model(&mine, |r| &r.best_run_confusion),
        )?;
    }
    let report = serde_json::json!({
        "data": args.data,
        "noise_from": args.noise_from,
        "also": args.also,
        "dataset_rows": ds.rows.len(),
        "scenarios": ds.scenarios.len(),
        "class_counts": CLASSES.iter().zip(counts).map(|(c, n)| (c.to_string(), n)).collect::<std::collections::BTreeMap<_, _>>(),
        "seed": args.seed,
        "max_epochs": args.epochs,
        "max_epochs_lstm": args.lstm_epochs,
        "patience": args.patience,
        "batch": args.batch,
        "lr": args.lr,
        "sequence_length": data::SEQ_LEN,
        "match_radius_m": data::MATCH_RADIUS_M,
        "exported_split": export_split,
        "total_seconds": started.elapsed().as_secs_f32(),
        "results": results,
    });
    std::fs::write(
        args.out.join("report.json"),
        serde_json::to_string_pretty(&report)?,
    )?;
    print_table(&results);
    println!(
        "total {:.0} s; wrote {}",
        started.elapsed().as_secs_f32(),
        args.out.display()
    );
    Ok(())
}

/// (model name, what `field` picks of its result), one per result: what the plots take.
fn by_model<'a, T>(
    results: &[&'a Result_],
    field: impl Fn(&'a Result_) -> &'a T,
) -> Vec<(&'static str, &'a T)> {
    results.iter().map(|r| (r.model.name(), field(r))).collect()
}

fn print_table(results: &[Result_]) {
    println!(
        "\n| model | split | runs | mean acc ± sd | best acc | mean bal. acc | pipeline rows: mean acc / bal. acc | best-val run: acc / bal. acc | F1 drone / human / noise | s |"
    );
    println!("|---|---|---|---|---|---|---|---|---|---|");
    for r in results {
        let f1: Vec<String> = r
            .best_run_classes
            .iter()
            .map(|c| format!("{:.3}", c.f1))
            .collect();
        println!(
            "| {} | {} | {} | {:.4} ± {:.4} | {:.4} | {:.4} | {:.4} / {:.4} | {:.4} / {:.4} | {} | {:.0} |",
            r.model.name(),
            r.split.name(),
            r.runs.len(),
            r.mean_accuracy,
            r.std_accuracy,
            r.best_accuracy,
            r.mean_balanced_accuracy,
            r.mean_pipeline_accuracy,
            r.mean_pipeline_balanced_accuracy,
            r.best_run_accuracy,
            r.best_run_balanced_accuracy,
            f1.join(" / "),
            r.seconds
        );
    }
}
