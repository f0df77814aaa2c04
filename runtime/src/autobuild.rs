//! Developer convenience: when the runtime runs from a cargo target folder of this
//! workspace, it builds the node crates a graph needs (missing or older than their
//! sources) before loading them, so nobody has to know which crates to build first.
//! Node crates declare their kinds in `[package.metadata.runtime] kinds = [...]`.

use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::SystemTime;

pub struct NodeCrate {
    pub name: String,
    pub dir: PathBuf,
    pub kinds: Vec<String>,
}

pub struct Workspace {
    pub root: PathBuf,
    /// The folder the runtime binary (and the node libraries) live in.
    pub out_dir: PathBuf,
    pub release: bool,
    pub crates: Vec<NodeCrate>,
}

/// The workspace this runtime binary was built from, if it runs from its target folder.
pub fn detect() -> Option<Workspace> {
    let exe = std::env::current_exe().ok()?;
    let out_dir = exe.parent()?.to_path_buf();
    let release = out_dir.file_name()? == "release";
    let root = out_dir
        .ancestors()
        .skip(1)
        .take(4)
        .find(|d| is_workspace(d))?
        .to_path_buf();
    let mut crates = Vec::new();
    let mut dirs: Vec<PathBuf> = std::fs::read_dir(root.join("nodes"))
        .ok()?
        .flatten()
        .map(|e| e.path())
        .collect();
    dirs.sort();
    for dir in dirs {
        let Ok(text) = std::fs::read_to_string(dir.join("Cargo.toml")) else {
            continue;
        };
        let Ok(manifest) = text.parse::<toml::Table>() else {
            continue;
        };
        let package = manifest.get("package");
        let name = package.and_then(|p| p.get("name")).and_then(|n| n.as_str());
        let kinds = package
            .and_then(|p| p.get("metadata"))
            .and_then(|m| m.get("runtime"))
            .and_then(|r| r.get("kinds"))
            .and_then(|k| k.as_array());
        if let (Some(name), Some(kinds)) = (name, kinds) {
            let kinds = kinds
                .iter()
                .filter_map(|k| k.as_str().map(String::from))
                .collect();
            crates.push(NodeCrate {
                name: name.to_string(),
                dir,
                kinds,
            });
        }
    }
    Some(Workspace {
        root,
        out_dir,
        release,
        crates,
    })
}

fn is_workspace(dir: &Path) -> bool {
    dir.join("nodes").is_dir()
        && std::fs::read_to_string(dir.join("Cargo.toml")).is_ok_and(|t| t.contains("[workspace]"))
}

fn newest(path: &Path) -> Option<SystemTime> {
    let meta = std::fs::metadata(path).ok()?;
    if meta.is_file() {
        return meta.modified().ok();
    }
    std::fs::read_dir(path)
        .ok()?
        .flatten()
        .filter_map(|e| newest(&e.path()))
        .max()
}

/// The prerequisites of a cargo dep-info file (`target: a.rs b\ c.rs …`, spaces in
/// paths escaped with `\`); None when it cannot be read.
fn dep_info(path: &Path) -> Option<Vec<PathBuf>> {
    let text = std::fs::read_to_string(path).ok()?;
    let first = text.lines().next()?;
    let (_, deps) = first.split_once(": ")?;
    let mut files = Vec::new();
    let mut current = String::new();
    let mut chars = deps.chars();
    while let Some(c) = chars.next() {
        match c {
            '\\' => current.extend(chars.next()),
            ' ' => {
                if !current.is_empty() {
                    files.push(PathBuf::from(std::mem::take(&mut current)));
                }
            }
            c => current.push(c),
        }
    }
    if !current.is_empty() {
        files.push(PathBuf::from(current));
    }
    Some(files)
}

impl Workspace {
    pub fn library(&self, krate: &NodeCrate) -> PathBuf {
        let file = format!(
            "{}{}{}",
            std::env::consts::DLL_PREFIX,
            krate.name.replace('-', "_"),
            std::env::consts::DLL_SUFFIX
        );
        self.out_dir.join(file)
    }

    /// Why `krate` needs building, if it does.
    fn stale(&self, krate: &NodeCrate) -> Option<&'static str> {
        let library = self.library(krate);
        let Some(built) = newest(&library) else {
            return Some("not built yet");
        };
        // cargo's own list of the files the library was compiled from (`<lib>.d` beside
        // it): a file compiled only in tests (`#[cfg(test)] mod tests;`) is not on it, so
        // editing a test does not make the library look stale (which rebuilt nine crates
        // with `-p` feature unification, 70 s, after a pull that touched an SDK test).
        if let Some(files) = dep_info(&library.with_extension("d")) {
            let mut newest_source = None;
            for f in &files {
                match newest(f) {
                    Some(t) => newest_source = newest_source.max(Some(t)),
                    // A listed source that is gone (renamed, deleted): cargo will rebuild.
                    None => return Some("its sources changed"),
                }
            }
            for f in [krate.dir.join("Cargo.toml"), krate.dir.join("models")] {
                newest_source = newest_source.max(newest(&f));
            }
            return (newest_source? > built).then_some("its sources changed");
        }
        // What cargo rebuilds the library for: sources and manifests of the crate and of
        // the two crates every node depends on (not READMEs, which cargo ignores), and the
        // files a node ships beside its library (`models/`, copied by its build script).
        let crates = [
            krate.dir.clone(),
            self.root.join("schemas"),
            self.root.join("runtime/sdk"),
        ];
        let inputs = crates
            .iter()
            .flat_map(|d| [d.join("src"), d.join("Cargo.toml"), d.join("models")]);
        let newest_source = inputs.filter_map(|p| newest(&p)).max()?;
        (newest_source > built).then_some("its sources changed")
    }

    /// Build the node crates that provide `kinds` and are missing or stale.
    pub fn ensure(&self, kinds: &[&str]) -> Result<(), String> {
        let mut todo = Vec::new();
        for krate in &self.crates {
            if !krate.kinds.iter().any(|k| kinds.contains(&k.as_str())) {
                continue;
            }
            if let Some(why) = self.stale(krate) {
                todo.push((krate, why));
            }
        }
        if todo.is_empty() {
            return Ok(());
        }
        let cargo = std::env::var_os("CARGO").unwrap_or_else(|| "cargo".into());
        let mut cmd = Command::new(&cargo);
        cmd.arg("build").current_dir(&self.root);
        if self.release {
            cmd.arg("--release");
        }
        for (krate, _) in &todo {
            cmd.args(["-p", &krate.name]);
        }
        let what: Vec<String> = todo
            .iter()
            .map(|(k, why)| format!("{} ({why})", k.name))
            .collect();
        tracing::info!("building node crates: {}", what.join(", "));
        tracing::info!("$ {}", shown(&cmd));
        let status = cmd
            .status()
            .map_err(|e| format!("cannot run {}: {e}", cargo.to_string_lossy()))?;
        if !status.success() {
            return Err(format!(
                "building node crates failed ({status}); run `{}` to see why",
                shown(&cmd)
            ));
        }
        Ok(())
    }
}

fn shown(cmd: &Command) -> String {
    let mut s = cmd.get_program().to_string_lossy().to_string();
    for a in cmd.get_args() {
        s.push(' ');
        s.push_str(&a.to_string_lossy());
    }
    s
}

/// Run a node's `build:` command (in the graph's folder) when its `path:` is missing.
pub fn run_build_step(node: &str, command: &str, dir: &Path, file: &Path) -> Result<(), String> {
    tracing::info!(
        "node `{node}`: {} is missing; building it: {command}",
        file.display()
    );
    let status = Command::new("sh")
        .args(["-c", command])
        .current_dir(dir)
        .status()
        .map_err(|e| format!("nodes.{node}.build: cannot run `{command}`: {e}"))?;
    if !status.success() {
        return Err(format!("nodes.{node}.build: `{command}` failed ({status})"));
    }
    if !file.exists() {
        return Err(format!(
            "nodes.{node}.build: `{command}` succeeded but {} still does not exist; check `path:`",
            file.display()
        ));
    }
    Ok(())
}

#[cfg(test)]
mod dep_info_tests {
    use super::*;

    #[test]
    fn dep_info_lists_the_prerequisites_with_escaped_spaces() {
        let dir = tempfile::tempdir().unwrap();
        let d = dir.path().join("libnode_x.d");
        std::fs::write(
            &d,
            "/t/libnode_x.rlib: /w/nodes/x/src/lib.rs /w/my\\ dir/a.rs /w/sdk/src/node.rs\n\n/w/nodes/x/src/lib.rs:\n",
        )
        .unwrap();
        let files = dep_info(&d).unwrap();
        assert_eq!(
            files,
            [
                PathBuf::from("/w/nodes/x/src/lib.rs"),
                PathBuf::from("/w/my dir/a.rs"),
                PathBuf::from("/w/sdk/src/node.rs")
            ]
        );
        assert!(dep_info(&dir.path().join("missing.d")).is_none());
        std::fs::write(&d, "no colon here").unwrap();
        assert!(dep_info(&d).is_none());
    }
}
