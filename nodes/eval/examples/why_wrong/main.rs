//! Why are Dynamic-DBSCAN frames wrong? Runs the radar simulator and
//! `node_clustering::dynamic_dbscan` directly (no runtime), scores every frame with
//! `node_eval::metrics::evaluate` (the `cluster-eval` rule) and
//!
//! 1. classifies each wrong frame of the defaults by its cause, per scene type;
//! 2. prints the points per object per frame (humans vs drones), the eps chosen, and the
//!    geometry of split pieces versus drone-above-head pairs (what a merge guard sees);
//! 3. prints the accuracy table of parameter / algorithm-choice variants.
//!
//! ```sh
//! cargo run --release -p node-eval --example why_wrong                 # everything
//! cargo run --release -p node-eval --example why_wrong -- --scenario all --skip-variants
//! ```
//!
//! Options: `--scenario paper|all|<name>` (default `paper`, the 210 × 360 frames of
//! `graphs/compare-clustering.yaml`), `--frames N` (per scenario), `--skip-causes`,
//! `--skip-variants`, `--only NAME[,NAME…]` (variants whose name contains one of them),
//! `--ignore-below K` (the proposed eval rule's column `ign<K`: objects with fewer than K
//! points are left out of the frame, default 4; cluster-eval itself is unchanged).
//! Single-threaded: about 4 s per variant on the full set.

mod accuracy;
mod causes;
mod frames;
mod overlap;
mod variants;

use accuracy::{IGNORE_BELOW, header, print_row, score};
use causes::causes;
use frames::simulate;
use node_clustering::DynamicDbscanParams;
use variants::{old_defaults, variants};

const MIN_RECALL: f64 = 0.8;
const MIN_PURITY: f64 = 0.8;

fn main() {
    let mut scenario = "paper".to_string();
    let mut frames = 360u64;
    let (mut skip_causes, mut skip_variants) = (false, false);
    let mut only: Vec<String> = Vec::new();
    let mut args = std::env::args().skip(1);
    while let Some(a) = args.next() {
        match a.as_str() {
            "--scenario" => scenario = args.next().expect("--scenario NAME"),
            "--frames" => {
                frames = args
                    .next()
                    .and_then(|v| v.parse().ok())
                    .expect("--frames N")
            }
            "--skip-causes" => skip_causes = true,
            "--skip-variants" => skip_variants = true,
            "--ignore-below" => IGNORE_BELOW.store(
                args.next()
                    .and_then(|v| v.parse().ok())
                    .expect("--ignore-below K"),
                std::sync::atomic::Ordering::Relaxed,
            ),
            "--only" => {
                only = args
                    .next()
                    .expect("--only NAMES")
                    .split(',')
                    .map(String::from)
                    .collect()
            }
            other => panic!("unknown argument {other}"),
        }
    }
    let t0 = std::time::Instant::now();
    let data = simulate(&scenario, frames);
    eprintln!(
        "simulated {} frames of `{scenario}` in {:.1} s",
        data.len(),
        t0.elapsed().as_secs_f64()
    );

    if !skip_causes {
        println!("\n# Old defaults");
        causes(&data, &old_defaults());
        println!("\n# New defaults");
        causes(&data, &DynamicDbscanParams::default());
    }
    if !skip_variants {
        println!(
            "\n## Variants: frame accuracy % (all, per scene type), mean clusters / objects per frame\n"
        );
        let list: Vec<_> = variants()
            .into_iter()
            .filter(|(n, _)| only.is_empty() || only.iter().any(|o| n.contains(o.as_str())))
            .collect();
        let width = list.iter().map(|(n, _)| n.len()).max().unwrap_or(8).max(8);
        header(width);
        for (name, params) in list {
            params.validate().expect("valid variant");
            let (table, micros) = score(&data, &params);
            print_row(&name, width, &table, micros);
        }
    }
    eprintln!("done in {:.1} s", t0.elapsed().as_secs_f64());
}
