//! Prints where a MARS recording's Kinect skeleton sits relative to the radar's own points
//! ([`node_radar_files::skeleton_fit`]): the skeleton's best translation for the whole
//! recording and for each tenth (MARS records its ten movements in order). `--spine R
//! --limb R --cap D` change the body model, to see how much the answer depends on it.
//!
//! ```text
//! cargo run --release -p node-radar-files --example kinect_registration -- \
//!     ../shared/data/radar-real/mars/subject1_radar_data_test.csv \
//!     ../shared/data/radar-real/mars/subject1_kinect_data_test.csv [--spine 0.15] [--limb 0.06] [--cap 0.3]
//! ```

use node_radar_files::skeleton_fit::{Fit, Frame, Model, NEAR_TORSO, load, register};
use std::io::{self, Write};
use std::process::ExitCode;

const USAGE: &str = "usage: kinect_registration <radar.csv> <kinect.csv> [--spine 0.15] [--limb 0.06] [--cap 0.3]";

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let (files, model) = match parse_args(&args) {
        Ok(parsed) => parsed,
        Err(e) => {
            eprintln!("kinect_registration: {e}\n{USAGE}");
            return ExitCode::from(2);
        }
    };
    match load(&files[0], &files[1], &model) {
        Ok(frames) => match report(&frames, &model) {
            // A closed pipe (`| head`) is the reader's choice, not a failure.
            Err(e) if e.kind() != io::ErrorKind::BrokenPipe => {
                eprintln!("kinect_registration: cannot write the report: {e}");
                ExitCode::FAILURE
            }
            _ => ExitCode::SUCCESS,
        },
        Err(e) => {
            eprintln!("kinect_registration: {e}");
            ExitCode::FAILURE
        }
    }
}

fn parse_args(args: &[String]) -> Result<([String; 2], Model), String> {
    let mut model = Model::default();
    let mut files = Vec::new();
    let mut rest = args.iter();
    while let Some(arg) = rest.next() {
        let slot = match arg.as_str() {
            "--spine" => &mut model.spine,
            "--limb" => &mut model.limb,
            "--cap" => &mut model.cap,
            flag if flag.starts_with("--") => return Err(format!("unknown option {flag}")),
            file => {
                files.push(file.to_string());
                continue;
            }
        };
        let value = rest.next().ok_or_else(|| format!("{arg} needs a value in metres"))?;
        *slot = value
            .parse::<f64>()
            .ok()
            .filter(|v| v.is_finite() && *v >= 0.0 && *v <= 2.0)
            .ok_or_else(|| format!("{arg} {value}: expected metres within 0..=2"))?;
    }
    if model.cap <= 0.0 {
        return Err("--cap must be > 0".into());
    }
    let [radar, kinect]: [String; 2] =
        files.try_into().map_err(|f: Vec<String>| format!("expected two files, got {}", f.len()))?;
    Ok(([radar, kinect], model))
}

fn report(frames: &[Frame], model: &Model) -> io::Result<()> {
    let mut out = io::stdout().lock();
    let points: usize = frames.iter().map(|f| f.points.len()).sum();
    writeln!(out, "{} frames, {points} radar points within {NEAR_TORSO} m of the torso", frames.len())?;
    let cap = model.cap;
    let Fit { shift, before, after } = register(frames, cap);
    writeln!(
        out,
        "all frames: the skeleton fits the points best moved by x {:+.3}, y {:+.3}, z {:+.3} m \
         (horizontal {:.1} cm); mean point-to-body distance (capped at {cap} m) {:.1} -> {:.1} cm",
        shift[0],
        shift[1],
        shift[2],
        100.0 * shift[0].hypot(shift[1]),
        100.0 * before,
        100.0 * after
    )?;
    for part in 0..10 {
        let range = part * frames.len() / 10..(part + 1) * frames.len() / 10;
        let Fit { shift, before, after } = register(&frames[range.clone()], cap);
        writeln!(
            out,
            "tenth {:>2} (frames {:>4}..{:>4}): x {:+.3}, y {:+.3}, z {:+.3} m; distance {:.1} -> {:.1} cm",
            part + 1,
            range.start,
            range.end,
            shift[0],
            shift[1],
            shift[2],
            100.0 * before,
            100.0 * after
        )?;
    }
    Ok(())
}
