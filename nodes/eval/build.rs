//! Only for examples/why_wrong.rs: it links node-eval, node-clustering and node-radar-sim
//! into one executable, and each of them exports the C-ABI symbol
//! `runtime_plugin_declaration` (`runtime_sdk::export_nodes!`). The example never calls
//! it, so the linker may keep any one of the definitions. Scoped to examples: the plugin
//! library and the tests link as before.
fn main() {
    println!("cargo:rerun-if-changed=build.rs");
    if std::env::var("CARGO_CFG_TARGET_OS").as_deref() == Ok("linux") {
        println!("cargo:rustc-link-arg-examples=-Wl,--allow-multiple-definition");
    }
}
