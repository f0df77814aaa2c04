//! What domain randomisation does to the clouds: per scenario the sampled radar, mean
//! points per frame and the share of them on objects, next to the default radar; then the
//! totals over the paper's 210 scenarios and the cost of a frame. The README's figures.
//!
//! cargo run --release -p node-radar-sim --example randomized_stats [-- GRAPH [STEP]]
//!
//! GRAPH (default graphs/dataset-features-randomized.yaml) supplies the source config;
//! STEP (default 10) renders every STEP-th frame of each scenario for the totals.

use node_radar_sim::{SimConfig, Simulator, sampled};
use std::time::Instant;

/// Frames, points, object points, and the seconds it took.
#[derive(Default, Clone, Copy)]
struct Sums {
    frames: u64,
    points: u64,
    object: u64,
    secs: f64,
}

impl Sums {
    fn add(&mut self, o: Sums) {
        self.frames += o.frames;
        self.points += o.points;
        self.object += o.object;
        self.secs += o.secs;
    }
    fn per_frame(&self) -> f64 {
        self.points as f64 / self.frames.max(1) as f64
    }
    fn object_share(&self) -> f64 {
        100.0 * self.object as f64 / self.points.max(1) as f64
    }
}

/// Every `step`-th frame of the `position`-th scenario of `sim`.
fn scenario_sums(sim: &Simulator, position: usize, step: usize) -> Sums {
    let per = sim.config().frames;
    let start = Instant::now();
    let mut s = Sums::default();
    for k in (0..per).step_by(step) {
        let f = sim
            .frame(position as u64 * per + k)
            .expect("frame in range");
        s.frames += 1;
        s.points += f.cloud.points.len() as u64;
        s.object += f.truth.point_labels.iter().filter(|&&l| l >= 0).count() as u64;
    }
    s.secs = start.elapsed().as_secs_f64();
    s
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut args = std::env::args().skip(1);
    let graph = args.next().unwrap_or_else(|| {
        format!(
            "{}/../../graphs/dataset-features-randomized.yaml",
            env!("CARGO_MANIFEST_DIR")
        )
    });
    let step: usize = args.next().map(|s| s.parse()).transpose()?.unwrap_or(10);
    let yaml: serde_yaml::Value = serde_yaml::from_str(&std::fs::read_to_string(&graph)?)?;
    let mut randomized: SimConfig =
        serde_yaml::from_value(yaml["nodes"]["source"]["config"].clone())?;
    randomized.progress = false;
    randomized.log_randomization = false;
    let plain = SimConfig {
        randomize: None,
        ..randomized.clone()
    };
    let (rsim, psim) = (Simulator::new(randomized.clone())?, Simulator::new(plain)?);
    println!(
        "source config of {graph} (seed {}), every {step}th frame\n",
        randomized.seed
    );

    println!("| scenario | sampled radar | points / frame (default → randomized) | object share |");
    println!("|---|---|---|---|");
    for index in [0usize, 47, 95, 128, 171, 209] {
        let Some(position) = rsim.scenarios().iter().position(|s| s.index == index) else {
            continue;
        };
        let (r, p) = (
            scenario_sums(&rsim, position, step),
            scenario_sums(&psim, position, step),
        );
        println!(
            "| {} | {} | {:.1} → {:.1} | {:.0} % → {:.0} % |",
            rsim.scenarios()[position].name,
            sampled(&randomized, index),
            p.per_frame(),
            r.per_frame(),
            p.object_share(),
            r.object_share()
        );
    }

    let (mut rt, mut pt) = (Sums::default(), Sums::default());
    let mut per_scenario: Vec<f64> = Vec::new();
    for position in 0..rsim.scenarios().len() {
        let r = scenario_sums(&rsim, position, step);
        per_scenario.push(r.per_frame());
        rt.add(r);
        pt.add(scenario_sums(&psim, position, step));
    }
    per_scenario.sort_by(f64::total_cmp);
    let q = |f: f64| per_scenario[((per_scenario.len() - 1) as f64 * f).round() as usize];
    println!(
        "\n| all {} scenarios | points / frame | object share | µs / frame |",
        rsim.scenarios().len()
    );
    println!("|---|---|---|---|");
    for (name, s) in [("default", pt), ("randomized", rt)] {
        println!(
            "| {name} | {:.1} | {:.0} % | {:.1} |",
            s.per_frame(),
            s.object_share(),
            1e6 * s.secs / s.frames.max(1) as f64
        );
    }
    println!(
        "\nrandomized, mean points per frame of a scenario: min {:.1}, 10 % {:.1}, median {:.1}, 90 % {:.1}, max {:.1}",
        q(0.0),
        q(0.1),
        q(0.5),
        q(0.9),
        q(1.0)
    );
    Ok(())
}
