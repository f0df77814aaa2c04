//! A Python process running one library's DBSCAN (`sklearn_dbscan.py`,
//! `open3d_dbscan.py`): one command line in, one reply line out. It stays up for the
//! whole run, so neither Python's start nor the pipe is ever timed; the scripts time
//! only the clustering call.

use std::io::{BufRead, BufReader, Write};
use std::path::Path;
use std::process::{Child, ChildStdin, ChildStdout, Command, Stdio};
use std::time::Duration;

pub struct Worker {
    /// What the script reports, e.g. "scikit-learn 1.9.1, numpy 2.3.5".
    pub library: String,
    /// The variants its `labels` and `time` commands take.
    pub variants: Vec<String>,
    script: String,
    child: Child,
    stdin: ChildStdin,
    stdout: BufReader<ChildStdout>,
}

#[derive(serde::Deserialize)]
struct Versions {
    library: String,
    variants: Vec<String>,
}

impl Worker {
    /// Starts `python script` with the extra environment `env` and asks its versions.
    pub fn start(python: &str, script: &Path, env: &[(&str, &str)]) -> Result<Self, String> {
        let mut child = Command::new(python)
            .arg(script)
            .envs(env.iter().copied())
            .stdin(Stdio::piped())
            .stdout(Stdio::piped())
            .stderr(Stdio::inherit())
            .spawn()
            .map_err(|e| format!("cannot run {python}: {e}"))?;
        let stdin = child.stdin.take().ok_or("no stdin")?;
        let stdout = BufReader::new(child.stdout.take().ok_or("no stdout")?);
        let script = script.file_name().map_or_else(|| script.display().to_string(), |f| f.to_string_lossy().into_owned());
        let mut worker = Worker { library: String::new(), variants: Vec::new(), script, child, stdin, stdout };
        let versions: Versions = serde_json::from_str(&worker.ask("versions")?).map_err(|e| format!("{}: versions: {e}", worker.script))?;
        (worker.library, worker.variants) = (versions.library, versions.variants);
        Ok(worker)
    }

    pub fn ask(&mut self, command: &str) -> Result<String, String> {
        let fail = |e: String| format!("{} worker, `{command}`: {e} (is its library installed in that Python?)", self.script);
        writeln!(self.stdin, "{command}").and_then(|()| self.stdin.flush()).map_err(|e| fail(e.to_string()))?;
        let mut line = String::new();
        if self.stdout.read_line(&mut line).map_err(|e| fail(e.to_string()))? == 0 {
            return Err(fail("it exited".into()));
        }
        let line = line.trim().to_string();
        if line.starts_with("error") { Err(fail(line)) } else { Ok(line) }
    }

    /// `count` calls back to back, after an untimed one if `warm`.
    pub fn time(&mut self, variant: &str, count: usize, warm: bool) -> Result<Vec<Duration>, String> {
        let reply = self.ask(&format!("time {variant} {count} {}", u8::from(warm)))?;
        reply
            .split_whitespace()
            .map(|t| t.parse::<f64>().map(Duration::from_secs_f64).map_err(|e| format!("{} worker sent {t:?}: {e}", self.script)))
            .collect()
    }
}

impl Drop for Worker {
    fn drop(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}
