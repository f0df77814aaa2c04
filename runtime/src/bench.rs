pub fn run(_m: usize, _s: usize) -> Result<std::process::ExitCode, String> { Err("todo".into()) }
