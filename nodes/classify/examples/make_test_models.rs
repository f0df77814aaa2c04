//! Writes the tiny test models into tests/data/ (or the folder given as argument).
//! `cargo run --release -p node-classify --example make_test_models`

#[path = "../tests/models/mod.rs"]
mod models;

fn main() {
    let dir = std::env::args()
        .nth(1)
        .map(std::path::PathBuf::from)
        .unwrap_or_else(|| std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data"));
    std::fs::create_dir_all(&dir).expect("create the output folder");
    for (name, bytes) in models::all() {
        let path = dir.join(name);
        std::fs::write(&path, &bytes).unwrap_or_else(|e| panic!("write {}: {e}", path.display()));
        println!("{} ({} bytes)", path.display(), bytes.len());
    }
}
