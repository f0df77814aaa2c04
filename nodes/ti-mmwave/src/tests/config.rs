//! Config checks name the key; the cfg gives the Doppler resolution and frame period.

use crate::cfg::Cfg;
use crate::config::{TiMmwaveConfig, TiTlvFileConfig};
use crate::tlv::Layout;

fn live() -> TiMmwaveConfig {
    TiMmwaveConfig {
        cli_port: "/dev/ttyUSB0".into(),
        data_port: "/dev/ttyUSB1".into(),
        cfg: "profile.cfg".into(),
        ..Default::default()
    }
}

fn err(c: &TiMmwaveConfig) -> String {
    c.check().unwrap_err().0
}

#[test]
fn live_config_errors_name_the_key() {
    assert!(live().check().is_ok());
    assert!(err(&TiMmwaveConfig::default()).starts_with("config.cli_port: missing;"));
    assert!(err(&TiMmwaveConfig { data_port: " ".into(), ..live() }).starts_with("config.data_port: missing;"));
    assert!(
        err(&TiMmwaveConfig { data_port: "/dev/ttyUSB0".into(), ..live() })
            .starts_with("config.data_port: `/dev/ttyUSB0` is also")
    );
    assert!(err(&TiMmwaveConfig { cfg: "".into(), ..live() }).starts_with("config.cfg: missing;"));
    assert!(err(&TiMmwaveConfig { data_baud: 0, ..live() }).starts_with("config.data_baud: 0 is not"));
    assert!(
        err(&TiMmwaveConfig { cli_timeout_s: 0.0, ..live() }).starts_with("config.cli_timeout_s: must be a positive")
    );
    assert!(
        err(&TiMmwaveConfig { no_data_warn_s: -1.0, ..live() }).starts_with("config.no_data_warn_s: must be 0 (off)")
    );
    assert!(err(&TiMmwaveConfig { timeout_s: f64::NAN, ..live() }).starts_with("config.timeout_s"));
    assert!(err(&TiMmwaveConfig { max_frame_bytes: 10, ..live() }).starts_with("config.max_frame_bytes"));
    assert!(
        err(&TiMmwaveConfig { doppler_resolution_mps: -0.1, ..live() }).starts_with("config.doppler_resolution_mps")
    );
    let mut tilted = live();
    tilted.sensor.pitch = 100.0;
    assert!(err(&tilted).starts_with("config.sensor.pitch"));
}

#[test]
fn file_config_errors_name_the_key() {
    let ok = TiTlvFileConfig { path: "a.dat".into(), ..Default::default() };
    assert!(ok.check().is_ok());
    assert!(TiTlvFileConfig::default().check().unwrap_err().0.starts_with("config.path: missing;"));
    let bad = TiTlvFileConfig { period_ms: -5.0, ..ok };
    assert!(bad.check().unwrap_err().0.starts_with("config.period_ms"));
}

#[test]
fn configs_parse_from_json_and_refuse_unknown_keys_and_layouts() {
    let c: TiMmwaveConfig = serde_json::from_str(
        r#"{"cli_port":"COM3","data_port":"COM4","cfg":"x.cfg","layout":"iwr1443","sensor":{"height":1.2}}"#,
    )
    .unwrap();
    assert_eq!((c.layout, c.data_baud, c.sensor.height), (Layout::Iwr1443, 921_600, 1.2));
    let typo = serde_json::from_str::<TiMmwaveConfig>(r#"{"data_prot":"x"}"#).unwrap_err().to_string();
    assert!(typo.contains("data_prot"), "{typo}");
    let layout = serde_json::from_str::<TiTlvFileConfig>(r#"{"layout":"sdk2"}"#).unwrap_err().to_string();
    assert!(layout.contains("iwr1443"), "{layout}");
}

/// The IWR1443 3D profile of TI's SDK 1.x demo (as in ti_mmwave_rospkg's 1443 configs).
const IWR1443_CFG: &str = "\
sensorStop
flushCfg
dfeDataOutputMode 1
channelCfg 15 7 0
adcCfg 2 1
profileCfg 0 77 7 7 58 0 0 68 1 256 5500 0 0 30
chirpCfg 0 0 0 0 0 0 0 1
chirpCfg 1 1 0 0 0 0 0 4
chirpCfg 2 2 0 0 0 0 0 2
frameCfg 0 2 16 0 33.333 1 0
guiMonitor 1 0 0 0 0 1
configDataPort 460800 1
sensorStart
";

#[test]
fn the_cfg_gives_doppler_resolution_frame_period_and_data_baud() {
    let cfg = Cfg::parse("1443.cfg", IWR1443_CFG);
    // 3 Tx (txChannelEn 7), 3 chirps × 16 loops / 3 Tx = 16 Doppler bins, 7 + 58 µs chirps at 77 GHz.
    let expected = 3e8 / (2.0 * 77e9 * 65e-6 * 16.0 * 3.0);
    let got = cfg.doppler_resolution_mps().unwrap();
    assert!((got - expected).abs() < 1e-9, "{got} vs {expected}");
    assert!((got - 0.6244).abs() < 1e-3);
    assert_eq!(cfg.frame_period_ms(), Some(33.333));
    assert_eq!(cfg.data_baud(), Some(460_800));
    assert!(cfg.starts_sensor());
    let partial = Cfg::parse("p.cfg", "profileCfg 0 77 7 7 58\nframeCfg 0 2 16 0 100 1 0\n");
    assert_eq!(partial.doppler_resolution_mps(), None, "no channelCfg: unknown, not a guess");
    assert_eq!(
        Cfg::parse("p.cfg", "channelCfg 15 0 0\nprofileCfg 0 77 7 7 58\nframeCfg 0 2 16 0 100\n")
            .doppler_resolution_mps(),
        None
    );
}
