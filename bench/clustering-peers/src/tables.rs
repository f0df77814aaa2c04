//! The markdown tables the run prints.

use crate::{EPS, MIN_PTS, Row};

pub fn fmt_ms(ms: f64) -> String {
    if ms < 1.0 {
        format!("{ms:.3}")
    } else if ms < 10.0 {
        format!("{ms:.2}")
    } else if ms < 1000.0 {
        format!("{ms:.1}")
    } else {
        format!("{ms:.0}")
    }
}

pub fn crate_version(name: &str) -> String {
    let lock = include_str!("../Cargo.lock");
    let needle = format!("name = \"{name}\"\nversion = \"");
    lock.find(&needle).and_then(|at| lock[at + needle.len()..].split('"').next()).map_or_else(|| "?".to_string(), |v| v.to_string())
}

/// The median of `column` on `row` in ms, `None` if skipped or absent.
fn median(row: &Row, column: &str) -> Option<f64> {
    row.cells.iter().find(|c| c.column == column).and_then(|c| c.timing).map(|t| t.median_ms)
}

fn cell(row: &Row, column: &str) -> String {
    match row.cells.iter().find(|c| c.column == column) {
        None => "–".into(),
        Some(c) => match c.timing {
            None => "skipped".into(),
            Some(t) => format!("{}{}", fmt_ms(t.median_ms), if c.verdict.is_err() { " ✗" } else { "" }),
        },
    }
}

fn ratio(row: &Row, column: &str) -> String {
    match (median(row, column), median(row, "ours")) {
        (Some(theirs), Some(ours)) => format!("{:.1}×", theirs / ours),
        _ => "–".into(),
    }
}

pub fn print(rows: &[Row], versions: &str) {
    let Some(first) = rows.first() else { return };
    let columns: Vec<&str> = first.cells.iter().map(|c| c.column.as_str()).collect();
    println!("DBSCAN eps {EPS}, min_pts {MIN_PTS}; median ms of the clustering call (repeats in the agreement table); {versions}\n");

    // The headline: single-threaded peers (and Open3D on all cores), and the speed-ups.
    let headline: Vec<&str> =
        columns.iter().copied().filter(|c| c.starts_with("Open3D") || *c == "sklearn kd_tree-1" || *c == "petal 1 thr" || *c == "linfa").collect();
    let against: Vec<&str> = headline.iter().copied().filter(|c| c.starts_with("Open3D") || c.starts_with("sklearn")).collect();
    println!(
        "| input | points | ours | {} | {} |",
        headline.join(" | "),
        against.iter().map(|c| format!("{c} / ours")).collect::<Vec<_>>().join(" | ")
    );
    println!("|---|---:|---:|{}{}", "---:|".repeat(headline.len()), "---:|".repeat(against.len()));
    for r in rows {
        let cells: Vec<String> = headline.iter().map(|c| cell(r, c)).collect();
        let ratios: Vec<String> = against.iter().map(|c| ratio(r, c)).collect();
        println!("| {} | {} | {} | {} | {} |", r.name, r.points, cell(r, "ours"), cells.join(" | "), ratios.join(" | "));
    }

    println!("\nEvery implementation (median ms):\n");
    println!("| input | points | clusters | noise | {} |", columns.join(" | "));
    println!("|---|---:|---:|---:|{}", "---:|".repeat(columns.len()));
    for r in rows {
        let cells: Vec<String> = columns.iter().map(|c| cell(r, c)).collect();
        println!("| {} | {} | {} | {} | {} |", r.name, r.points, r.clusters, r.noise, cells.join(" | "));
    }

    println!("\nSpeed-up of ours (their median / our median):\n");
    println!("| input | points | {} |", columns[1..].join(" | "));
    println!("|---|---:|{}", "---:|".repeat(columns.len() - 1));
    for r in rows {
        let cells: Vec<String> = columns[1..].iter().map(|c| ratio(r, c)).collect();
        println!("| {} | {} | {} |", r.name, r.points, cells.join(" | "));
    }

    println!("\nAgreement with ours (repeats timed):\n");
    println!("| input | implementation | repeats | result |");
    println!("|---|---|---:|---|");
    for r in rows {
        for c in &r.cells {
            let verdict = match &c.verdict {
                Ok(s) => s.clone(),
                Err(e) => format!("✗ {}", e.lines().next().unwrap_or("")),
            };
            let repeats = c.timing.map_or_else(|| "–".into(), |t| t.repeats.to_string());
            println!("| {} | {} | {repeats} | {verdict} |", r.name, c.column);
        }
    }
}
