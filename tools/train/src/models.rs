//! The paper's three classifiers in candle. Every layer's variables live in one `VarMap`
//! under fixed names (`bn_in`, `fc1`, `block0.fc`, `lstm1`, …) that the ONNX exporter reads.
//!
//! candle's CPU RNG cannot be seeded, so the weights are re-initialised and the dropout masks
//! drawn from our own seeded ChaCha RNG: same seed, same model.

#[cfg(test)]
use candle_core::D;
use candle_core::{DType, Device, Result, Tensor};
use candle_nn::rnn::{LSTM, LSTMConfig, RNN};
use candle_nn::{BatchNorm, Linear, Module, ModuleT, VarBuilder, VarMap};
use rand::Rng;
use rand_chacha::ChaCha8Rng;
use schemas::{FeatureSet, N_FEATURES};

use crate::data::{N_CLASSES, SEQ_LEN};

pub const WIDTH: usize = 64;
pub const LSTM_HIDDEN: usize = 32;
pub const DROPOUT: f32 = 0.2;
pub const BN_EPS: f64 = 1e-5;

#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Kind {
    Dnn,
    Resnet,
    Lstm,
}

impl Kind {
    pub fn name(self) -> &'static str {
        match self {
            Kind::Dnn => "dnn",
            Kind::Resnet => "resnet",
            Kind::Lstm => "lstm",
        }
    }
    pub fn is_sequence(self) -> bool {
        self == Kind::Lstm
    }
}

/// Inverted dropout with masks from our RNG; `None` means eval mode (no dropout, BatchNorm on
/// running statistics).
pub struct Dropper<'a> {
    pub rng: &'a mut ChaCha8Rng,
}

impl Dropper<'_> {
    fn apply(&mut self, x: &Tensor) -> Result<Tensor> {
        let keep = 1.0 - DROPOUT;
        let mask: Vec<f32> = (0..x.elem_count())
            .map(|_| {
                if self.rng.random::<f32>() < keep {
                    1.0 / keep
                } else {
                    0.0
                }
            })
            .collect();
        x.mul(&Tensor::from_vec(mask, x.shape(), x.device())?)
    }
}

fn drop(x: Tensor, d: &mut Option<Dropper>) -> Result<Tensor> {
    match d {
        Some(d) => d.apply(&x),
        None => Ok(x),
    }
}

struct ResBlock {
    bn1: BatchNorm,
    fc: Linear,
    bn2: BatchNorm,
}

// One per model and never stored in bulk, so the LSTM variant's size doesn't matter.
#[allow(clippy::large_enum_variant)]
enum Net {
    Dnn {
        bn_in: BatchNorm,
        fc1: Linear,
        fc2: Linear,
        out: Linear,
    },
    Resnet {
        bn_in: BatchNorm,
        fc_in: Linear,
        blocks: Vec<ResBlock>,
        out: Linear,
    },
    Lstm {
        bn_in: BatchNorm,
        lstm1: LSTM,
        lstm2: LSTM,
        out: Linear,
    },
}

pub struct Model {
    pub kind: Kind,
    pub varmap: VarMap,
    /// Training-set feature mean / std, applied first (and baked into the ONNX graph).
    pub mean: [f32; N_FEATURES],
    pub std: [f32; N_FEATURES],
    /// Training-set per-feature (min, max), written to the ONNX metadata so that the
    /// `classify` node can tell inputs unlike anything trained on (`Unknown`).
    pub ranges: Option<([f32; N_FEATURES], [f32; N_FEATURES])>,
    /// The feature set it is trained on (ONNX metadata `features` and `feature_set`).
    pub features: FeatureSet,
    mean_t: Tensor,
    std_t: Tensor,
    net: Net,
}

fn bn(n: usize, vb: VarBuilder) -> Result<BatchNorm> {
    candle_nn::batch_norm(n, BN_EPS, vb)
}

impl Model {
    pub fn new(
        kind: Kind,
        mean: [f32; N_FEATURES],
        std: [f32; N_FEATURES],
        rng: &mut ChaCha8Rng,
    ) -> Result<Self> {
        let dev = Device::Cpu;
        let varmap = VarMap::new();
        let vb = VarBuilder::from_varmap(&varmap, DType::F32, &dev);
        let lin = candle_nn::linear;
        let net = match kind {
            Kind::Dnn => Net::Dnn {
                bn_in: bn(N_FEATURES, vb.pp("bn_in"))?,
                fc1: lin(N_FEATURES, WIDTH, vb.pp("fc1"))?,
                fc2: lin(WIDTH, WIDTH, vb.pp("fc2"))?,
                out: lin(WIDTH, N_CLASSES, vb.pp("out"))?,
            },
            Kind::Resnet => Net::Resnet {
                bn_in: bn(N_FEATURES, vb.pp("bn_in"))?,
                fc_in: lin(N_FEATURES, WIDTH, vb.pp("fc_in"))?,
                blocks: (0..2)
                    .map(|b| {
                        let vb = vb.pp(format!("block{b}"));
                        Ok(ResBlock {
                            bn1: bn(WIDTH, vb.pp("bn1"))?,
                            fc: lin(WIDTH, WIDTH, vb.pp("fc"))?,
                            bn2: bn(WIDTH, vb.pp("bn2"))?,
                        })
                    })
                    .collect::<Result<_>>()?,
                out: lin(WIDTH, N_CLASSES, vb.pp("out"))?,
            },
            Kind::Lstm => Net::Lstm {
                bn_in: bn(N_FEATURES, vb.pp("bn_in"))?,
                lstm1: candle_nn::rnn::lstm(
                    N_FEATURES,
                    LSTM_HIDDEN,
                    LSTMConfig::default(),
                    vb.pp("lstm1"),
                )?,
                lstm2: candle_nn::rnn::lstm(
                    LSTM_HIDDEN,
                    LSTM_HIDDEN,
                    LSTMConfig::default(),
                    vb.pp("lstm2"),
                )?,
                out: lin(LSTM_HIDDEN, N_CLASSES, vb.pp("out"))?,
            },
        };
        let model = Model {
            kind,
            mean_t: Tensor::new(&mean, &dev)?,
            std_t: Tensor::new(&std, &dev)?,
            mean,
            std,
            ranges: None,
            features: FeatureSet::Paper,
            varmap,
            net,
        };
        model.reinit(rng)?;
        Ok(model)
    }

    /// PyTorch's default initialisation, drawn from our RNG in name order: Linear weights and
    /// biases U(±1/√fan_in), LSTM everything U(±1/√hidden); BatchNorm keeps 1/0 and 0/1.
    fn reinit(&self, rng: &mut ChaCha8Rng) -> Result<()> {
        let vars = self.named_vars();
        for (name, var) in &vars {
            let bound = if name.starts_with("lstm") {
                1.0 / (LSTM_HIDDEN as f32).sqrt()
            } else if name.ends_with(".weight") && !name.contains("bn") {
                1.0 / (var.dims()[1] as f32).sqrt()
            } else if name.ends_with(".bias") && !name.contains("bn") {
                let w = &vars
                    .iter()
                    .find(|(n, _)| *n == name.replace(".bias", ".weight"))
                    .unwrap()
                    .1;
                1.0 / (w.dims()[1] as f32).sqrt()
            } else {
                continue;
            };
            let v: Vec<f32> = (0..var.elem_count())
                .map(|_| rng.random_range(-bound..bound))
                .collect();
            var.set(&Tensor::from_vec(v, var.shape(), var.device())?)?;
        }
        Ok(())
    }

    /// All variables sorted by name (HashMap order is random; sorting keeps runs repeatable).
    pub fn named_vars(&self) -> Vec<(String, candle_core::Var)> {
        let mut v: Vec<_> = self
            .varmap
            .data()
            .lock()
            .unwrap()
            .iter()
            .map(|(k, v)| (k.clone(), v.clone()))
            .collect();
        v.sort_by(|a, b| a.0.cmp(&b.0));
        v
    }

    /// The variables Adam updates: everything but BatchNorm running statistics.
    pub fn trainable(&self) -> Vec<candle_core::Var> {
        self.named_vars()
            .into_iter()
            .filter(|(n, _)| !n.contains("running_"))
            .map(|(_, v)| v)
            .collect()
    }

    /// A variable's values, for the exporter.
    pub fn values(&self, name: &str) -> Vec<f32> {
        let data = self.varmap.data().lock().unwrap();
        let var = data
            .get(name)
            .unwrap_or_else(|| panic!("no variable {name}"));
        var.as_tensor()
            .flatten_all()
            .and_then(|t| t.to_vec1())
            .expect("f32 variable")
    }

    /// Logits for raw (un-normalised) features: `[batch, 10]`, or `[batch, 8, 10]` for the LSTM.
    pub fn forward(&self, x: &Tensor, mut d: Option<Dropper>) -> Result<Tensor> {
        let train = d.is_some();
        let x = x.broadcast_sub(&self.mean_t)?.broadcast_div(&self.std_t)?;
        match &self.net {
            Net::Dnn {
                bn_in,
                fc1,
                fc2,
                out,
            } => {
                let h = bn_in.forward_t(&x, train)?;
                let h = drop(fc1.forward(&h)?.relu()?, &mut d)?;
                let h = drop(fc2.forward(&h)?.relu()?, &mut d)?;
                out.forward(&h)
            }
            Net::Resnet {
                bn_in,
                fc_in,
                blocks,
                out,
            } => {
                let mut h = fc_in.forward(&bn_in.forward_t(&x, train)?)?;
                for b in blocks {
                    let r = b.bn1.forward_t(&h, train)?.relu()?;
                    let r = b.bn2.forward_t(&b.fc.forward(&r)?, train)?;
                    h = drop((r + &h)?.relu()?, &mut d)?;
                }
                out.forward(&h)
            }
            Net::Lstm {
                bn_in,
                lstm1,
                lstm2,
                out,
            } => {
                // BatchNorm over features: fold time into the batch so dim 1 is the feature.
                let (b, t, f) = x.dims3()?;
                let h = bn_in
                    .forward_t(&x.reshape((b * t, f))?, train)?
                    .reshape((b, t, f))?;
                let h1 = lstm1.states_to_tensor(&lstm1.seq(&h)?)?;
                let last = lstm2.seq(&h1)?.pop().expect("non-empty sequence").h;
                out.forward(&drop(last, &mut d)?)
            }
        }
    }

    /// Class probabilities in eval mode (what the ONNX graph outputs).
    #[cfg(test)]
    pub fn probabilities(&self, x: &Tensor) -> Result<Tensor> {
        candle_nn::ops::softmax(&self.forward(x, None)?, D::Minus1)
    }

    /// A copy of every variable, to restore the best epoch after early stopping.
    pub fn snapshot(&self) -> Result<Vec<(String, Tensor)>> {
        self.named_vars()
            .into_iter()
            .map(|(n, v)| Ok((n, v.as_tensor().copy()?)))
            .collect()
    }

    pub fn restore(&self, snap: &[(String, Tensor)]) -> Result<()> {
        let data = self.varmap.data().lock().unwrap();
        for (n, t) in snap {
            data[n].set(t)?;
        }
        Ok(())
    }

    /// Input tensor for rows `idx`: `[n, 10]`, or `[n, 8, 10]` gathered through `hist`.
    pub fn input(
        &self,
        ds: &crate::data::Dataset,
        hist: &[[usize; SEQ_LEN]],
        idx: &[usize],
    ) -> Result<Tensor> {
        let mut v = Vec::with_capacity(
            idx.len() * N_FEATURES * if self.kind.is_sequence() { SEQ_LEN } else { 1 },
        );
        for &i in idx {
            if self.kind.is_sequence() {
                for &j in &hist[i] {
                    v.extend_from_slice(&ds.rows[j].x);
                }
            } else {
                v.extend_from_slice(&ds.rows[i].x);
            }
        }
        if self.kind.is_sequence() {
            Tensor::from_vec(v, (idx.len(), SEQ_LEN, N_FEATURES), &Device::Cpu)
        } else {
            Tensor::from_vec(v, (idx.len(), N_FEATURES), &Device::Cpu)
        }
    }
}
