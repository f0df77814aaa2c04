//! `train --vectors`: the LiDAR person classifier (the 400-hidden-unit MLP) on the
//! `vector-dataset` CSV of one sim seed, tested on the CSV of another seed, the best run
//! (lowest validation loss) exported as `<out>/mlp.onnx` with `<out>/report-mlp.json`.

pub mod data;
pub mod export;
pub mod mlp;

use std::path::{Path, PathBuf};
use std::time::Instant;

use rand::SeedableRng;
use rand::seq::SliceRandom;
use rand_chacha::ChaCha8Rng;

use data::{CLASSES, VectorSet};
use mlp::{Confusion2, Settings};

pub struct Job<'a> {
    pub train: &'a Path,
    pub test: &'a Path,
    pub out: &'a Path,
    pub layout: &'a str,
    pub runs: usize,
    pub seed: u64,
    pub settings: Settings,
}

/// Frames per validation block: neighbouring frames are near-duplicates, so validation
/// holds out whole 20-frame (2 s) stretches of a scenario rather than single rows.
const BLOCK_FRAMES: u64 = 20;
const VAL_SHARE: f64 = 0.15;

/// Training and validation rows of `set`: ≈15 % of the (scenario, 20-frame block) groups,
/// drawn with `seed`, for validation.
pub fn split(set: &VectorSet, seed: u64) -> (Vec<usize>, Vec<usize>) {
    let mut blocks: Vec<(usize, u64)> = (0..set.len())
        .map(|i| (set.scenario[i], set.seq[i] / BLOCK_FRAMES))
        .collect();
    blocks.sort();
    blocks.dedup();
    blocks.shuffle(&mut ChaCha8Rng::seed_from_u64(seed));
    let n_val = ((blocks.len() as f64 * VAL_SHARE).round() as usize)
        .clamp(1, blocks.len().saturating_sub(1).max(1));
    let val: std::collections::BTreeSet<(usize, u64)> = blocks[..n_val].iter().copied().collect();
    (0..set.len()).partition(|&i| !val.contains(&(set.scenario[i], set.seq[i] / BLOCK_FRAMES)))
}

#[derive(serde::Serialize)]
struct RunReport {
    seed: u64,
    best_epoch: usize,
    val_loss: f32,
    test_accuracy: f32,
    test_balanced_accuracy: f32,
}

fn scores(c: &Confusion2) -> serde_json::Value {
    let classes: Vec<serde_json::Value> = (0..2)
        .map(|k| serde_json::json!({ "class": CLASSES[k], "precision": c.precision(k), "recall": c.recall(k), "support": c.m[k].iter().sum::<usize>() }))
        .collect();
    serde_json::json!({ "accuracy": c.accuracy(), "balanced_accuracy": c.balanced_accuracy(), "classes": classes, "confusion": c.m })
}

pub fn run(job: &Job) -> Result<(), Box<dyn std::error::Error>> {
    let started = Instant::now();
    let train_set = VectorSet::load(job.train)?;
    let test_set = VectorSet::load(job.test)?;
    if test_set.width() != train_set.width() {
        return Err(format!(
            "{} has width {}, but {} has width {}",
            job.test.display(),
            test_set.width(),
            job.train.display(),
            train_set.width()
        )
        .into());
    }
    for (name, set) in [(job.train, &train_set), (job.test, &test_set)] {
        let all: Vec<usize> = (0..set.len()).collect();
        let n = set.class_counts(&all);
        println!(
            "{}: {} rows of width {} ({} non-human incl. {} noise, {} human), {} scenarios",
            name.display(),
            set.len(),
            set.width(),
            n[0],
            set.noise_rows,
            n[1],
            set.scenarios.len()
        );
    }
    let test_idx: Vec<usize> = (0..test_set.len()).collect();
    let mut reports = Vec::new();
    let mut best: Option<(u64, mlp::Trained, Confusion2)> = None;
    for r in 0..job.runs.max(1) {
        let seed = job.seed + r as u64;
        let (tr, val) = split(&train_set, seed);
        let trained = mlp::train(&train_set, &tr, &val, seed, &job.settings)?;
        let w = mlp::class_weights(&train_set, &tr)?;
        let (_, test) = mlp::evaluate(&trained.model, &test_set, &test_idx, &w)?;
        println!(
            "run {}/{}: seed {seed}, best epoch {}, val loss {:.4}, test accuracy {:.4}, balanced {:.4}",
            r + 1,
            job.runs.max(1),
            trained.best_epoch + 1,
            trained.val_loss,
            test.accuracy(),
            test.balanced_accuracy()
        );
        reports.push(RunReport {
            seed,
            best_epoch: trained.best_epoch,
            val_loss: trained.val_loss,
            test_accuracy: test.accuracy(),
            test_balanced_accuracy: test.balanced_accuracy(),
        });
        if best
            .as_ref()
            .is_none_or(|(_, b, _)| trained.val_loss < b.val_loss)
        {
            best = Some((seed, trained, test));
        }
    }
    let (seed, trained, test) = best.ok_or("no run")?;
    std::fs::create_dir_all(job.out)?;
    let meta = [
        ("train_seed", seed.to_string()),
        ("dataset_rows", train_set.len().to_string()),
        ("split", "sim-seed".to_string()),
        ("train_data", job.train.display().to_string()),
        ("test_data", job.test.display().to_string()),
    ];
    let onnx_path: PathBuf = job.out.join("mlp.onnx");
    std::fs::write(
        &onnx_path,
        export::export(&trained.model, job.layout, &meta),
    )?;
    let acc: Vec<f32> = reports.iter().map(|r| r.test_accuracy).collect();
    let mean = acc.iter().sum::<f32>() / acc.len() as f32;
    let sd = (acc.iter().map(|a| (a - mean).powi(2)).sum::<f32>() / acc.len() as f32).sqrt();
    let bal = reports
        .iter()
        .map(|r| r.test_balanced_accuracy)
        .sum::<f32>()
        / acc.len() as f32;
    let report = serde_json::json!({
        "model": "mlp", "hidden": mlp::HIDDEN, "activation": "sigmoid", "classes": CLASSES,
        "train_data": job.train, "test_data": job.test, "train_rows": train_set.len(), "test_rows": test_set.len(),
        "width": train_set.width(), "layout": job.layout, "seed": job.seed,
        "max_epochs": job.settings.max_epochs, "patience": job.settings.patience, "batch": job.settings.batch, "lr": job.settings.lr,
        "runs": reports, "mean_test_accuracy": mean, "sd_test_accuracy": sd, "mean_test_balanced_accuracy": bal,
        "best_run_seed": seed, "best_run_test": scores(&test),
        "best_run_curve": { "train_loss": trained.train_loss, "val_loss": trained.val_losses },
        "total_seconds": started.elapsed().as_secs_f32(),
    });
    std::fs::write(
        job.out.join("report-mlp.json"),
        serde_json::to_string_pretty(&report)?,
    )?;
    println!(
        "\n| model | runs | test acc mean ± sd | test bal. acc mean | best-val run (seed {seed}): acc / bal. acc | precision / recall non-human | precision / recall human |"
    );
    println!("|---|---|---|---|---|---|---|");
    println!(
        "| mlp 400 sigmoid | {} | {mean:.4} ± {sd:.4} | {bal:.4} | {:.4} / {:.4} | {:.4} / {:.4} | {:.4} / {:.4} |",
        reports.len(),
        test.accuracy(),
        test.balanced_accuracy(),
        test.precision(0),
        test.recall(0),
        test.precision(1),
        test.recall(1)
    );
    println!(
        "confusion (rows true, cols predicted; non-human, human): {:?}",
        test.m
    );
    println!(
        "total {:.0} s; wrote {}",
        started.elapsed().as_secs_f32(),
        onnx_path.display()
    );
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Two separable classes: humans light the top rows, non-humans only the bottom ones.
    fn toy(rows: usize, seed: u64) -> VectorSet {
        use rand::Rng;
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let mut text = String::from("scenario,seq,cluster_id,object_id,label,purity");
        for i in 0..16 {
            text += &format!(",v{i}");
        }
        for r in 0..rows {
            let human = r % 3 != 0;
            text += &format!(
                "\ns{},{},0,1,{},1",
                r % 4,
                r,
                if human {
                    1
                } else if r % 2 == 0 {
                    0
                } else {
                    -1
                }
            );
            for i in 0..16 {
                let on = if human { i < 8 } else { i >= 8 } && rng.random::<f32>() < 0.8;
                text += if on { ",1" } else { ",0" };
            }
        }
        VectorSet::parse(&text).unwrap()
    }

    #[test]
    fn the_validation_split_holds_out_whole_blocks() {
        let set = toy(400, 1);
        let (tr, val) = split(&set, 3);
        assert_eq!(tr.len() + val.len(), 400);
        assert!(!val.is_empty() && val.len() < 120, "{}", val.len());
        let key = |i: usize| (set.scenario[i], set.seq[i] / BLOCK_FRAMES);
        assert!(val.iter().all(|&v| tr.iter().all(|&t| key(t) != key(v))));
        assert_eq!(split(&set, 3), (tr, val));
    }

    #[test]
    fn the_mlp_learns_a_separable_toy_and_its_onnx_carries_the_contract() {
        let (train, test) = (toy(300, 1), toy(120, 2));
        let (tr, val) = split(&train, 1);
        let s = Settings {
            max_epochs: 40,
            patience: 5,
            batch: 32,
            lr: 1e-2,
        };
        let trained = mlp::train(&train, &tr, &val, 1, &s).unwrap();
        let w = mlp::class_weights(&train, &tr).unwrap();
        let (_, c) = mlp::evaluate(
            &trained.model,
            &test,
            &(0..test.len()).collect::<Vec<_>>(),
            &w,
        )
        .unwrap();
        assert!(c.balanced_accuracy() > 0.95, "{c:?}");
        let bytes = export::export(&trained.model, "toy16", &[("train_seed", "1".into())]);
        let parsed = onnx_rs::parse(&bytes).expect("exported model parses");
        let meta: std::collections::BTreeMap<&str, &str> = parsed
            .metadata_props
            .iter()
            .map(|p| (p.key, p.value))
            .collect();
        assert_eq!(meta["classes"], "non-human,human");
        assert_eq!(
            (meta["width"], meta["vector"], meta["model"]),
            ("16", "toy16", "mlp")
        );
        assert!(meta["features"].starts_with("v0,v1,") && meta["features"].ends_with(",v15"));
        let graph = parsed.graph.unwrap();
        let ops: Vec<&str> = graph.node.iter().map(|n| n.op_type.as_str()).collect();
        assert_eq!(ops, ["Gemm", "Sigmoid", "Gemm", "Softmax"]);
        // Same seed, same model, same bytes.
        let again = mlp::train(&train, &tr, &val, 1, &s).unwrap();
        assert_eq!(
            export::export(&again.model, "toy16", &[("train_seed", "1".into())]),
            bytes
        );
    }
}
