//! Every node crate exports the plugin entry point `runtime_plugin_declaration`
//! (`runtime_sdk::export_nodes!`); this binary links three of them (node-clustering,
//! node-lidar-seg, node-denoise) as plain libraries and calls none of those entry points,
//! so the duplicates are harmless: let the linker keep the first.
fn main() {
    println!("cargo:rustc-link-arg=-Wl,--allow-multiple-definition");
}
