//! Thin adapters from the libraries to the node ABI.

use crate::cfg::Cfg;
use crate::config::{TiMmwaveConfig, TiTlvFileConfig};
use crate::emit::Log;
use crate::file::TlvReader;
use crate::live::Live;
use runtime_sdk::prelude::*;
use std::fs::File;
use std::io::BufReader;

pub struct TiMmwave {
    live: Live,
}

impl Node for TiMmwave {
    node_spec!(config: TiMmwaveConfig, kind: "ti-mmwave",
        description: "a TI mmWave board live: sends the .cfg on the CLI port, decodes the TLV frames of the data port",
        outputs: [Port::of::<PointCloud>("cloud")],
        docs: TiMmwaveConfig::DOCS, validate: check);
    fn new(config: TiMmwaveConfig) -> Result<Self, NodeError> {
        Ok(TiMmwave { live: Live::open(config, Log::echo(Self::KIND))? })
    }
    fn next(&mut self, out: &mut Output<'_>) -> Result<Poll, NodeError> {
        let Some(clouds) = self.live.poll()? else { return Ok(Poll::Done) };
        for cloud in &clouds {
            out.send("cloud", cloud)?;
        }
        Ok(Poll::Ready)
    }
    fn finish(&mut self, _out: &mut Output<'_>) -> Result<(), NodeError> {
        // Stops the board: not inside the log macro, which skips its arguments when the
        // line is filtered out.
        let summary = self.live.finish();
        runtime_sdk::tracing::info!("{}: {summary}", Self::KIND);
        Ok(())
    }
}

pub struct TiTlvFile {
    reader: TlvReader<BufReader<File>>,
}

impl Node for TiTlvFile {
    node_spec!(config: TiTlvFileConfig, kind: "ti-tlv-file",
        description: "replays a raw TI mmWave data-port capture (TLV frames) as point clouds",
        outputs: [Port::of::<PointCloud>("cloud")],
        docs: TiTlvFileConfig::DOCS, validate: check);
    fn new(config: TiTlvFileConfig) -> Result<Self, NodeError> {
        let cfg = if config.cfg.as_os_str().is_empty() { None } else { Some(Cfg::read(&config.cfg)?) };
        let file = File::open(&config.path).map_err(|e| {
            NodeError::new(format!("config.path: cannot open {} for reading: {e}", config.path.display()))
        })?;
        let name = config.path.display().to_string();
        let reader = TlvReader::new(BufReader::new(file), &name, &config, cfg.as_ref(), Log::echo(Self::KIND));
        Ok(TiTlvFile { reader })
    }
    fn next(&mut self, out: &mut Output<'_>) -> Result<Poll, NodeError> {
        match self.reader.next_cloud()? {
            Some(cloud) => {
                out.send("cloud", &cloud)?;
                Ok(Poll::Ready)
            }
            None => Ok(Poll::Done),
        }
    }
    fn finish(&mut self, _out: &mut Output<'_>) -> Result<(), NodeError> {
        runtime_sdk::tracing::info!("{}: {}", Self::KIND, self.reader.summary());
        Ok(())
    }
}
