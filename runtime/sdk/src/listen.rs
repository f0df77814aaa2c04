//! Config rules for nodes that open a server (the viewer, foxglove): the `bind` address,
//! loopback-only unless `allow_remote`, and bind errors worded for the graph's author.

use crate::NodeError;
use std::io::ErrorKind;
use std::net::{IpAddr, Ipv4Addr, SocketAddr};

/// `config.bind` as an address (`localhost` = 127.0.0.1). A non-loopback address is refused
/// unless `allow_remote`: these servers have no authentication, and `exposes` says what a
/// stranger would see (e.g. "the viewer has no authentication, so anyone who can reach it
/// would see the live tracks").
pub fn bind_ip(bind: &str, allow_remote: bool, exposes: &str) -> Result<IpAddr, NodeError> {
    let ip = if bind.eq_ignore_ascii_case("localhost") {
        IpAddr::V4(Ipv4Addr::LOCALHOST)
    } else {
        bind.parse().map_err(|_| {
            NodeError::new(format!(
                "config.bind: `{bind}` is not an IP address (e.g. 127.0.0.1, ::1, or 0.0.0.0 with allow_remote: true)"
            ))
        })?
    };
    if !ip.is_loopback() && !allow_remote {
        return Err(NodeError::new(format!(
            "config.bind: {ip} is not a loopback address; {exposes}. Set `allow_remote: true` to serve it there anyway"
        )));
    }
    Ok(ip)
}

/// Why listening on `addr` failed, naming the key to change. `who` is what else might
/// hold the port ("another viewer").
pub fn listen_error(addr: SocketAddr, e: &(dyn std::error::Error + 'static), who: &str) -> String {
    match e.downcast_ref::<std::io::Error>().map(|e| e.kind()) {
        Some(ErrorKind::AddrInUse) => format!(
            "config.port: port {} on {} is already in use ({who} or program listens there); \
             choose another `port`, or 0 for any free port",
            addr.port(),
            addr.ip()
        ),
        Some(ErrorKind::PermissionDenied) => format!(
            "config.port: not allowed to listen on port {} (ports below 1024 need privileges)",
            addr.port()
        ),
        _ => format!("config.bind: cannot listen on {addr}: {e}"),
    }
}

/// At the end of the stream a server node keeps serving for `linger` (0: not at all), so
/// that the last frame can still be looked at; says so once with its `url`.
pub fn linger(who: &str, url: &str, linger: std::time::Duration) {
    if !linger.is_zero() {
        tracing::info!(
            "{who}: stream ended; serving {url} for {:.0} s more",
            linger.as_secs_f64()
        );
        std::thread::sleep(linger);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bind_rules() {
        for ok in ["127.0.0.1", "127.0.0.2", "::1", "localhost", "LOCALHOST"] {
            assert!(bind_ip(ok, false, "x").unwrap().is_loopback(), "{ok}");
        }
        for remote in ["0.0.0.0", "192.168.1.20", "::"] {
            let err = bind_ip(remote, false, "it shows the tracks").unwrap_err().0;
            assert!(
                err.starts_with("config.bind:")
                    && err.contains("it shows the tracks")
                    && err.contains("allow_remote: true"),
                "{err}"
            );
            assert!(bind_ip(remote, true, "x").is_ok());
        }
        let err = bind_ip("my-laptop", true, "x").unwrap_err().0;
        assert!(
            err.contains("config.bind") && err.contains("not an IP address"),
            "{err}"
        );
    }

    #[test]
    fn listen_errors_name_the_key() {
        let addr: SocketAddr = "127.0.0.1:8090".parse().unwrap();
        let in_use = std::io::Error::from(ErrorKind::AddrInUse);
        let msg = listen_error(addr, &in_use, "another viewer");
        assert!(
            msg.starts_with("config.port: port 8090 on 127.0.0.1 is already in use"),
            "{msg}"
        );
        assert!(msg.contains("another viewer"), "{msg}");
        let denied = std::io::Error::from(ErrorKind::PermissionDenied);
        assert!(listen_error(addr, &denied, "x").contains("need privileges"));
        let other = std::io::Error::from(ErrorKind::AddrNotAvailable);
        assert!(
            listen_error(addr, &other, "x")
                .starts_with("config.bind: cannot listen on 127.0.0.1:8090")
        );
    }
}
