//! One training run: Adam on class-weighted cross-entropy, mini-batches in seeded order,
//! early stopping on the validation loss with the best epoch's weights restored.

use candle_core::{D, Device, Result, Tensor};
use candle_nn::Optimizer;
use candle_nn::optim::{AdamW, ParamsAdamW};
use indicatif::ProgressBar;
use rand::SeedableRng;
use rand::seq::SliceRandom;
use rand_chacha::ChaCha8Rng;
use serde::Serialize;

use crate::data::{Dataset, N_CLASSES, SEQ_LEN, Split, mean_std, min_max};
use crate::metrics::Confusion;
use crate::models::{Dropper, Kind, Model};

#[derive(Clone, Copy)]
pub struct Config {
    pub max_epochs: usize,
    /// Epochs without a better validation loss before stopping.
    pub patience: usize,
    pub batch: usize,
    pub lr: f64,
}

/// Adam without weight decay (PyTorch's `Adam`), as both trainers use it.
pub fn adam(vars: Vec<candle_core::Var>, lr: f64) -> Result<AdamW> {
    AdamW::new(
        vars,
        ParamsAdamW {
            lr,
            weight_decay: 0.0,
            ..Default::default()
        },
    )
}

#[derive(Clone, Debug, Default, Serialize)]
pub struct Curve {
    pub train_loss: Vec<f32>,
    pub val_loss: Vec<f32>,
    pub val_accuracy: Vec<f32>,
}

pub struct Run {
    pub model: Model,
    pub best_epoch: usize,
    pub val_loss: f32,
    pub test: Confusion,
    /// The test rows from the pipeline's own file only (= `test` without added rows).
    pub test_pipeline: Confusion,
    pub curve: Curve,
}

/// Cap on a class weight: the pipeline's noise class can be a few dozen rows among 10⁵, and
/// an uncapped weight of several hundred turns its handful of rows into gradient noise.
pub const MAX_CLASS_WEIGHT: f32 = 10.0;

/// Class weights N / (3 · n_c) on the training rows (each class carries equal total weight),
/// capped at `MAX_CLASS_WEIGHT`.
fn class_weights(ds: &Dataset, idx: &[usize]) -> [f32; N_CLASSES] {
    let n = ds.class_counts(idx);
    n.map(|c| (idx.len() as f32 / (N_CLASSES as f32 * c.max(1) as f32)).min(MAX_CLASS_WEIGHT))
}

/// Weighted mean cross-entropy (PyTorch's `CrossEntropyLoss(weight=…)`).
fn loss(logits: &Tensor, targets: &Tensor, weights: &Tensor) -> Result<Tensor> {
    let logp = candle_nn::ops::log_softmax(logits, D::Minus1)?;
    let picked = logp.gather(&targets.unsqueeze(1)?, 1)?.squeeze(1)?;
    let w = weights.index_select(targets, 0)?;
    (picked * &w)?.sum_all()?.neg()? / w.sum_all()?.to_scalar::<f32>()? as f64
}

fn targets(ds: &Dataset, idx: &[usize]) -> Result<Tensor> {
    let t: Vec<u32> = idx.iter().map(|&i| ds.rows[i].class as u32).collect();
    Tensor::from_vec(t, idx.len(), &Device::Cpu)
}

/// Eval-mode weighted loss and confusion matrix over `idx`, in chunks.
pub fn evaluate(
    m: &Model,
    ds: &Dataset,
    hist: &[[usize; SEQ_LEN]],
    idx: &[usize],
    w: &Tensor,
) -> Result<(f32, Confusion)> {
    let mut conf = Confusion::default();
    let (mut sum, mut wsum) = (0f64, 0f64);
    for chunk in idx.chunks(4096) {
        let logits = m.forward(&m.input(ds, hist, chunk)?, None)?;
        let t = targets(ds, chunk)?;
        let wt = w.index_select(&t, 0)?.sum_all()?.to_scalar::<f32>()? as f64;
        sum += loss(&logits, &t, w)?.to_scalar::<f32>()? as f64 * wt;
        wsum += wt;
        let pred: Vec<u32> = logits.argmax(D::Minus1)?.to_vec1()?;
        for (&i, p) in chunk.iter().zip(pred) {
            conf.add(ds.rows[i].class, p as usize);
        }
    }
    Ok(((sum / wsum.max(1e-12)) as f32, conf))
}

pub fn run(
    kind: Kind,
    ds: &Dataset,
    hist: &[[usize; SEQ_LEN]],
    split: &Split,
    seed: u64,
    cfg: &Config,
    bar: &ProgressBar,
) -> Result<Run> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let (mean, std) = mean_std(ds, &split.train);
    let mut model = Model::new(kind, mean, std, &mut rng)?;
    model.ranges = Some(min_max(ds, &split.train));
    model.features = ds.set;
    let w = Tensor::new(&class_weights(ds, &split.train), &Device::Cpu)?;
    let mut opt = adam(model.trainable(), cfg.lr)?;
    let mut order = split.train.clone();
    let (mut best, mut best_epoch, mut snap) = (f32::INFINITY, 0, model.snapshot()?);
    let mut curve = Curve::default();
    bar.set_length(cfg.max_epochs as u64);
    for epoch in 0..cfg.max_epochs {
        order.shuffle(&mut rng);
        let (mut sum, mut n) = (0f64, 0usize);
        for batch in order.chunks(cfg.batch) {
            if batch.len() < 2 {
                continue; // BatchNorm needs two rows
            }
            let x = model.input(ds, hist, batch)?;
            let logits = model.forward(&x, Some(Dropper { rng: &mut rng }))?;
            let l = loss(&logits, &targets(ds, batch)?, &w)?;
            opt.backward_step(&l)?;
            sum += l.to_scalar::<f32>()? as f64 * batch.len() as f64;
            n += batch.len();
        }
        let (vl, vc) = evaluate(&model, ds, hist, &split.val, &w)?;
        curve.train_loss.push((sum / n.max(1) as f64) as f32);
        curve.val_loss.push(vl);
        curve.val_accuracy.push(vc.accuracy());
        bar.inc(1);
        if vl < best {
            (best, best_epoch, snap) = (vl, epoch, model.snapshot()?);
        } else if epoch - best_epoch >= cfg.patience {
            break;
        }
    }
    model.restore(&snap)?;
    let (_, test) = evaluate(&model, ds, hist, &split.test, &w)?;
    let primary: Vec<usize> = split
        .test
        .iter()
        .copied()
        .filter(|&i| i < ds.primary_rows)
        .collect();
    let (_, test_pipeline) = evaluate(&model, ds, hist, &primary, &w)?;
    Ok(Run {
        model,
        best_epoch,
        val_loss: best,
        test,
        test_pipeline,
        curve,
    })
}
