//! The user's `.cfg` (TI's CLI profile): the commands sent to the board, and what the
//! node takes from them — the Doppler resolution the IWR1443 layout needs, the frame
//! period, a data-port baud change.

use runtime_sdk::NodeError;
use std::path::Path;

/// One command and its line in the file (from 1).
#[derive(Clone, Debug, PartialEq)]
pub struct Command {
    pub line: usize,
    pub text: String,
}

#[derive(Clone, Debug, PartialEq)]
pub struct Cfg {
    /// The file's name as the user gave it, for messages (`profile.cfg:12`).
    pub name: String,
    pub commands: Vec<Command>,
}

impl Cfg {
    /// Blank lines and `%` comments are skipped, as TI's tools do (the board would only
    /// answer `Skipped`).
    pub fn parse(name: &str, text: &str) -> Cfg {
        let commands = text
            .lines()
            .enumerate()
            .map(|(i, l)| Command { line: i + 1, text: l.trim().to_string() })
            .filter(|c| !c.text.is_empty() && !c.text.starts_with('%'))
            .collect();
        Cfg { name: name.to_string(), commands }
    }

    pub fn read(path: &Path) -> Result<Cfg, NodeError> {
        let text = std::fs::read_to_string(path)
            .map_err(|e| NodeError::new(format!("config.cfg: cannot read {}: {e}", path.display())))?;
        let cfg = Cfg::parse(&path.display().to_string(), &text);
        if cfg.commands.is_empty() {
            return Err(NodeError::new(format!(
                "config.cfg: {} has no commands (only blanks and % comments)",
                cfg.name
            )));
        }
        Ok(cfg)
    }

    /// The numeric arguments of the first `name` command.
    fn args(&self, name: &str) -> Option<Vec<f64>> {
        let c = self.commands.iter().find(|c| c.text.split_whitespace().next() == Some(name))?;
        c.text.split_whitespace().skip(1).map(|a| a.parse().ok()).collect()
    }

    pub fn starts_sensor(&self) -> bool {
        self.commands.iter().any(|c| c.text.starts_with("sensorStart"))
    }

    /// `frameCfg <chirpStart> <chirpEnd> <loops> <frames> <period ms> ...`.
    pub fn frame_period_ms(&self) -> Option<f64> {
        self.args("frameCfg")?.get(4).copied().filter(|p| p.is_finite() && *p > 0.0)
    }

    /// `configDataPort <baud> <ackPing>` (SDK 3.x) switches the data port's line rate.
    pub fn data_baud(&self) -> Option<u32> {
        let baud = *self.args("configDataPort")?.first()?;
        (baud >= 1.0 && baud <= f64::from(u32::MAX)).then_some(baud as u32)
    }

    /// m/s per Doppler bin, as TI's mmWave demo visualizer and MATLAB host scripts compute
    /// it: c / (2 · startFreq · (idleTime + rampEndTime) · numDopplerBins · numTx), with
    /// numTx the bits of channelCfg's txChannelEn and numDopplerBins the chirps per frame
    /// per Tx rounded up to a power of two (the Doppler FFT size).
    pub fn doppler_resolution_mps(&self) -> Option<f64> {
        let channel = self.args("channelCfg")?;
        let profile = self.args("profileCfg")?;
        let frame = self.args("frameCfg")?;
        let tx = f64::from((*channel.get(1)? as u32).count_ones());
        let (start_ghz, idle_us, ramp_us) = (*profile.get(1)?, *profile.get(2)?, *profile.get(4)?);
        let chirps = (frame.get(1)? - frame.first()? + 1.0) * frame.get(2)?;
        let bins = (chirps / tx).max(1.0).log2().ceil().exp2();
        let res = 3e8 / (2.0 * start_ghz * 1e9 * (idle_us + ramp_us) * 1e-6 * bins * tx);
        (res.is_finite() && res > 0.0).then_some(res)
    }
}
