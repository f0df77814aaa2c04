//! Where shipped files sit in a build or install folder, for the nodes that find them at
//! run time and for `runtime dist`, which copies them: one definition for both sides.

use std::path::{Path, PathBuf};

/// `<base>/onnxruntime/onnxruntime/capi`: where the onnxruntime wheel, installed with
/// `pip install --target <base>/onnxruntime`, puts `libonnxruntime.so*`.
pub fn onnx_runtime_dir(base: &Path) -> PathBuf {
    base.join("onnxruntime").join("onnxruntime").join("capi")
}
