//! Only for examples/bench_frame.rs and benches/lidar_pipeline.rs: they link node-denoise
//! (its voxel stage, a dev-dependency) next to this crate, and both export the C-ABI
//! symbol `runtime_plugin_declaration` (`runtime_sdk::export_nodes!`). Neither executable
//! calls it, so the linker may keep any one definition. Scoped to examples and benches:
//! the plugin library and the tests link as before (same as nodes/eval/build.rs).
fn main() {
    println!("cargo:rerun-if-changed=build.rs");
    if std::env::var("CARGO_CFG_TARGET_OS").as_deref() == Ok("linux") {
        println!("cargo:rustc-link-arg-examples=-Wl,--allow-multiple-definition");
        println!("cargo:rustc-link-arg-benches=-Wl,--allow-multiple-definition");
    }
}
