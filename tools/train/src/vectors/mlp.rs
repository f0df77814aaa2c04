//! The paper's LiDAR person classifier: one hidden layer of 400 sigmoid units, softmax
//! over the classes. Weights are drawn from a seeded ChaCha RNG (PyTorch's default
//! U(±1/√fan_in)) because candle's CPU RNG cannot be seeded: same seed, same model.

use candle_core::{D, Device, Result, Tensor, Var};
use candle_nn::Optimizer;
use rand::Rng;
use rand::SeedableRng;
use rand::seq::SliceRandom;
use rand_chacha::ChaCha8Rng;

use super::data::VectorSet;

pub const HIDDEN: usize = 400;
pub const N_CLASSES: usize = 2;

pub struct Mlp {
    pub w1: Var,
    pub b1: Var,
    pub w2: Var,
    pub b2: Var,
}

fn uniform(rng: &mut ChaCha8Rng, shape: &[usize], fan_in: usize) -> Result<Var> {
    let bound = 1.0 / (fan_in as f32).sqrt();
    let n: usize = shape.iter().product();
    let v: Vec<f32> = (0..n).map(|_| rng.random_range(-bound..bound)).collect();
    Var::from_tensor(&Tensor::from_vec(v, shape, &Device::Cpu)?)
}

impl Mlp {
    pub fn new(width: usize, rng: &mut ChaCha8Rng) -> Result<Mlp> {
        Ok(Mlp {
            w1: uniform(rng, &[HIDDEN, width], width)?,
            b1: uniform(rng, &[HIDDEN], width)?,
            w2: uniform(rng, &[N_CLASSES, HIDDEN], HIDDEN)?,
            b2: uniform(rng, &[N_CLASSES], HIDDEN)?,
        })
    }

    pub fn vars(&self) -> Vec<Var> {
        vec![
            self.w1.clone(),
            self.b1.clone(),
            self.w2.clone(),
            self.b2.clone(),
        ]
    }

    /// Logits `[batch, 2]` of `x` `[batch, width]`.
    pub fn forward(&self, x: &Tensor) -> Result<Tensor> {
        let h = candle_nn::ops::sigmoid(&x.matmul(&self.w1.t()?)?.broadcast_add(&self.b1)?)?;
        h.matmul(&self.w2.t()?)?.broadcast_add(&self.b2)
    }

    pub fn snapshot(&self) -> Result<Vec<Tensor>> {
        self.vars().iter().map(|v| v.as_tensor().copy()).collect()
    }
    pub fn restore(&self, snap: &[Tensor]) -> Result<()> {
        self.vars().iter().zip(snap).try_for_each(|(v, t)| v.set(t))
    }
    /// A variable's values, row-major.
    pub fn values(v: &Var) -> Vec<f32> {
        v.as_tensor()
            .flatten_all()
            .and_then(|t| t.to_vec1())
            .expect("f32 variable")
    }
}

/// `m[true][predicted]` counts of the two classes.
#[derive(Clone, Copy, Debug, Default, PartialEq, serde::Serialize)]
pub struct Confusion2 {
    pub m: [[usize; N_CLASSES]; N_CLASSES],
}

fn ratio(a: usize, b: usize) -> f32 {
    if b == 0 { 0.0 } else { a as f32 / b as f32 }
}

impl Confusion2 {
    pub fn accuracy(&self) -> f32 {
        ratio(self.m[0][0] + self.m[1][1], self.m.iter().flatten().sum())
    }
    pub fn precision(&self, c: usize) -> f32 {
        ratio(self.m[c][c], self.m[0][c] + self.m[1][c])
    }
    pub fn recall(&self, c: usize) -> f32 {
        ratio(self.m[c][c], self.m[c].iter().sum())
    }
    /// Mean recall over the classes present in the truth.
    pub fn balanced_accuracy(&self) -> f32 {
        let present: Vec<f32> = (0..N_CLASSES)
            .filter(|&c| self.m[c].iter().sum::<usize>() > 0)
            .map(|c| self.recall(c))
            .collect();
        present.iter().sum::<f32>() / present.len().max(1) as f32
    }
}

fn batch(set: &VectorSet, idx: &[usize]) -> Result<(Tensor, Tensor)> {
    let mut x = Vec::with_capacity(idx.len() * set.width());
    for &i in idx {
        x.extend_from_slice(set.row(i));
    }
    let x = Tensor::from_vec(x, (idx.len(), set.width()), &Device::Cpu)?;
    let t = Tensor::from_vec(
        idx.iter().map(|&i| set.class[i]).collect::<Vec<u32>>(),
        idx.len(),
        &Device::Cpu,
    )?;
    Ok((x, t))
}

/// Weighted mean cross-entropy (PyTorch's `CrossEntropyLoss(weight=…)`).
fn loss(logits: &Tensor, t: &Tensor, w: &Tensor) -> Result<Tensor> {
    let logp = candle_nn::ops::log_softmax(logits, D::Minus1)?;
    let picked = logp.gather(&t.unsqueeze(1)?, 1)?.squeeze(1)?;
    let w = w.index_select(t, 0)?;
    (picked * &w)?.sum_all()?.neg()? / w.sum_all()?.to_scalar::<f32>()? as f64
}

/// Weighted loss and confusion over `idx`.
pub fn evaluate(m: &Mlp, set: &VectorSet, idx: &[usize], w: &Tensor) -> Result<(f32, Confusion2)> {
    let mut conf = Confusion2::default();
    let (mut sum, mut n) = (0f64, 0usize);
    for chunk in idx.chunks(2048) {
        let (x, t) = batch(set, chunk)?;
        let logits = m.forward(&x)?;
        sum += loss(&logits, &t, w)?.to_scalar::<f32>()? as f64 * chunk.len() as f64;
        n += chunk.len();
        let pred: Vec<u32> = logits.argmax(D::Minus1)?.to_vec1()?;
        for (&i, p) in chunk.iter().zip(pred) {
            conf.m[set.class[i] as usize][p as usize] += 1;
        }
    }
    Ok(((sum / n.max(1) as f64) as f32, conf))
}

pub struct Settings {
    pub max_epochs: usize,
    pub patience: usize,
    pub batch: usize,
    pub lr: f64,
}

pub struct Trained {
    pub model: Mlp,
    pub best_epoch: usize,
    pub val_loss: f32,
    pub train_loss: Vec<f32>,
    pub val_losses: Vec<f32>,
}

/// Class weights N / (2 · n_c): both classes carry equal total weight (people outnumber
/// the non-human candidates about 2 : 1).
pub fn class_weights(set: &VectorSet, idx: &[usize]) -> Result<Tensor> {
    let n = set.class_counts(idx);
    let w: Vec<f32> = n
        .iter()
        .map(|&c| idx.len() as f32 / (N_CLASSES as f32 * c.max(1) as f32))
        .collect();
    Tensor::new(w.as_slice(), &Device::Cpu)
}

/// Adam on weighted cross-entropy, seeded batch order, early stopping on the validation
/// loss with the best epoch's weights restored.
pub fn train(
    set: &VectorSet,
    train: &[usize],
    val: &[usize],
    seed: u64,
    s: &Settings,
) -> Result<Trained> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let model = Mlp::new(set.width(), &mut rng)?;
    let w = class_weights(set, train)?;
    let mut opt = crate::train::adam(model.vars(), s.lr)?;
    let mut order = train.to_vec();
    let (mut best, mut best_epoch, mut snap) = (f32::INFINITY, 0, model.snapshot()?);
    let (mut train_loss, mut val_losses) = (vec![], vec![]);
    let started = std::time::Instant::now();
    for epoch in 0..s.max_epochs {
        order.shuffle(&mut rng);
        let (mut sum, mut n) = (0f64, 0usize);
        for chunk in order.chunks(s.batch) {
            let (x, t) = batch(set, chunk)?;
            let l = loss(&model.forward(&x)?, &t, &w)?;
            opt.backward_step(&l)?;
            sum += l.to_scalar::<f32>()? as f64 * chunk.len() as f64;
            n += chunk.len();
        }
        let (vl, _) = evaluate(&model, set, val, &w)?;
        train_loss.push((sum / n.max(1) as f64) as f32);
        val_losses.push(vl);
        let improved = vl < best;
        if improved {
            (best, best_epoch, snap) = (vl, epoch, model.snapshot()?);
        }
        // A run takes minutes to an hour on 2 cores: one line per epoch on stderr, so a
        // log file shows progress too (a progress bar is hidden without a terminal).
        eprintln!(
            "epoch {}/{}: train loss {:.4}, val loss {vl:.4} (best {best:.4} at epoch {}), {:.0} s",
            epoch + 1,
            s.max_epochs,
            train_loss[epoch],
            best_epoch + 1,
            started.elapsed().as_secs_f64()
        );
        if !improved && epoch - best_epoch >= s.patience {
            break;
        }
    }
    model.restore(&snap)?;
    Ok(Trained {
        model,
        best_epoch,
        val_loss: best,
        train_loss,
        val_losses,
    })
}
