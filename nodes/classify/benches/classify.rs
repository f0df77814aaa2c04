//! Per-frame latency of the classify node on the tiny test models (tests/data): five
//! clusters in one `session.run`, as in a busy indoor frame.
//! `cargo bench -p node-classify --bench classify`

use criterion::{Criterion, criterion_group, criterion_main};
use node_classify::{Classify, Config};
use runtime_sdk::Node;
use runtime_sdk::schemas::{ClusterFeature, ClusterFeatures, FeatureSet, Header};
use std::hint::black_box;

fn frame(n: usize) -> ClusterFeatures {
    let clusters = (0..n)
        .map(|i| {
            let f = i as f32;
            ClusterFeature {
                cluster_id: i as i32,
                values: [
                    f - 2.0,
                    1.5 + f,
                    1.0 + 0.2 * f,
                    0.3,
                    0.3,
                    1.2,
                    12.0 + f,
                    0.5 - f,
                    8.0 + f,
                    0.4 * f,
                ],
                ..Default::default()
            }
        })
        .collect();
    ClusterFeatures {
        header: Header {
            seq: 1,
            stamp_ns: 0,
            frame_id: "radar".into(),
        },
        clusters,
        feature_set: FeatureSet::Paper,
    }
}

fn node(model: &str) -> Classify {
    let path = format!("{}/tests/data/{model}", env!("CARGO_MANIFEST_DIR"));
    Classify::new(Config {
        model: path,
        ..Config::default()
    })
    .unwrap_or_else(|e| panic!("{e}"))
}

fn bench(c: &mut Criterion) {
    let five = frame(5);
    for model in ["dense.onnx", "lstm.onnx"] {
        let mut node = node(model);
        c.bench_function(&format!("classify/{model}/5 clusters"), |b| {
            b.iter(|| node.classify(black_box(&five)).unwrap())
        });
    }
    // The trained models of models/ (tools/train), when they are there.
    for name in node_classify::NAMED_MODELS {
        let config = Config {
            model: name.into(),
            ..Config::default()
        };
        if config.model_path().is_file() {
            let mut node = Classify::new(config).unwrap_or_else(|e| panic!("{e}"));
            let mut five = five.clone();
            five.feature_set = node.model().feature_set.unwrap_or_default();
            c.bench_function(&format!("classify/models/{name}/5 clusters"), |b| {
                b.iter(|| node.classify(black_box(&five)).unwrap())
            });
        }
    }
    let mut node = node("dense.onnx");
    let one = frame(1);
    c.bench_function("classify/dense.onnx/1 cluster", |b| {
        b.iter(|| node.classify(black_box(&one)).unwrap())
    });
    let empty = frame(0);
    c.bench_function("classify/dense.onnx/0 clusters", |b| {
        b.iter(|| node.classify(black_box(&empty)).unwrap())
    });
}

criterion_group!(benches, bench);
criterion_main!(benches);
