//! The one Zenoh session of a runtime process, opened from a graph's `zenoh:` section.

use crate::graph::ZenohSpec;
use zenoh::Wait;

fn json(v: impl serde::Serialize) -> String {
    serde_json::to_string(&v).expect("plain values serialise")
}

/// Build the Zenoh config: peer mode, multicast scouting off unless asked for, explicit endpoints.
pub fn config(spec: &ZenohSpec) -> Result<zenoh::Config, String> {
    let mut c = match &spec.config {
        Some(file) => zenoh::Config::from_file(file)
            .map_err(|e| format!("zenoh.config: cannot load {}: {e}", file.display()))?,
        None => zenoh::Config::default(),
    };
    crate::graph::check_zenoh_mode(spec.mode.as_deref())?;
    let mode = spec.mode.as_deref().unwrap_or("peer");
    let set = |c: &mut zenoh::Config, key: &str, value: String| {
        c.insert_json5(key, &value)
            .map_err(|e| format!("zenoh: cannot set {key} = {value}: {e}"))
    };
    // A config file's own mode stands unless `zenoh.mode` is given.
    if spec.config.is_none() || spec.mode.is_some() {
        set(&mut c, "mode", json(mode))?;
    }
    if spec.config.is_none() || !spec.listen.is_empty() {
        set(&mut c, "listen/endpoints", json(&spec.listen))?;
    }
    if spec.config.is_none() || !spec.connect.is_empty() {
        set(&mut c, "connect/endpoints", json(&spec.connect))?;
    }
    set(
        &mut c,
        "scouting/multicast/enabled",
        json(spec.multicast_scouting),
    )?;
    // Zenoh announces shared memory to its peers whenever the feature is compiled in:
    // here only when the graph (or this host) asks for it. The runtime puts large
    // messages into its own pool ([`ShmPool`]), so Zenoh's implicit copy of large
    // network-bound messages into a second pool stays off.
    set(
        &mut c,
        "transport/shared_memory/enabled",
        json(spec.shared_memory),
    )?;
    set(
        &mut c,
        "transport/shared_memory/transport_optimization/enabled",
        json(false),
    )?;
    Ok(c)
}

/// Messages from this size on go through shared memory (smaller ones are cheaper inline).
pub const SHM_THRESHOLD: usize = 4096;
/// The shared-memory pool of one publishing process, shared by all its publishers (Zenoh
/// locks it in RAM: `ulimit -l` must allow it unless the process has CAP_IPC_LOCK). A
/// message that does not fit now (receivers still hold the older ones) goes the network
/// path instead.
pub const SHM_POOL_BYTES: usize = 64 << 20;

/// A process's shared-memory pool: publishers write encoded messages straight into it
/// and Zenoh hands receivers on the same host a reference instead of the bytes. Over a
/// transport without shared memory (another machine), Zenoh sends the bytes themselves.
pub struct ShmPool {
    provider: zenoh::shm::ShmProvider<zenoh::shm::PosixShmProviderBackend>,
    /// Set once the pool was full, so that it is said once.
    full: std::sync::atomic::AtomicBool,
}

impl ShmPool {
    pub fn new() -> Result<ShmPool, String> {
        clean_shm_after_exit();
        // Segments left by processes that were killed: removed when no live process maps them.
        zenoh::shm::cleanup_orphaned_shm_segments();
        let provider = zenoh::shm::ShmProviderBuilder::default_backend(SHM_POOL_BYTES)
            .wait()
            .map_err(|e| {
                format!(
                    "zenoh.shared_memory: cannot create a {} MiB shared-memory pool in /dev/shm: {e}\n  \
                     fix: Zenoh locks the pool in RAM: raise `ulimit -l` to at least {} (KiB) or run with CAP_IPC_LOCK, \
                     check the free space of /dev/shm, or set zenoh.shared_memory: false",
                    SHM_POOL_BYTES >> 20,
                    (SHM_POOL_BYTES >> 10) + 4096
                )
            })?;
        Ok(ShmPool {
            provider,
            full: false.into(),
        })
    }

    /// A `len`-byte message written by `fill` into shared memory, or None when it is
    /// smaller than [`SHM_THRESHOLD`] or the pool has no room now.
    pub fn message(
        &self,
        len: usize,
        fill: impl FnOnce(&mut [u8]),
    ) -> Option<zenoh::bytes::ZBytes> {
        let mut buf = self.buffer(len)?;
        fill(&mut buf[..]);
        Some(buf.into())
    }

    /// A writable `len`-byte buffer in the pool (to fill, then send as `ZBytes::from`), or
    /// None when it is smaller than [`SHM_THRESHOLD`] or the pool has no room now.
    pub fn buffer(&self, len: usize) -> Option<zenoh::shm::ZShmMut> {
        use zenoh::shm::{Defragment, GarbageCollect};
        if len < SHM_THRESHOLD {
            return None;
        }
        match self
            .provider
            .alloc(len)
            .with_policy::<GarbageCollect<Defragment>>()
            .wait()
        {
            Ok(buf) => Some(buf),
            Err(e) => {
                if !self.full.swap(true, std::sync::atomic::Ordering::Relaxed) {
                    tracing::warn!(
                        "no room for a {len}-byte message in the {} MiB shared-memory pool ({e:?}): \
                         receivers still hold earlier messages; such messages go the network path (said once)",
                        SHM_POOL_BYTES >> 20
                    );
                }
                None
            }
        }
    }
}

/// Start (once per process) `runtime shm-cleanup --after <this pid>`, which removes the
/// shared-memory segments in /dev/shm that no live process maps once this process is gone.
/// Zenoh removes a segment only when nobody holds it, and at exit this process still
/// holds its own (and its peers' it mapped): so the last process of a run to exit leaves
/// them, and a process killed by a signal runs no exit handler at all. Run after every
/// process, the cleanup leaves nothing behind once the last one is gone; whatever a
/// machine crash leaves, the next shared-memory process removes at start.
pub fn clean_shm_after_exit() {
    #[cfg(not(test))]
    {
        static ONCE: std::sync::Once = std::sync::Once::new();
        ONCE.call_once(|| {
            let spawned = std::env::current_exe().and_then(|exe| {
                std::process::Command::new(exe)
                    .args(["shm-cleanup", "--after", &std::process::id().to_string()])
                    .stdin(std::process::Stdio::null())
                    .stdout(std::process::Stdio::null())
                    .stderr(std::process::Stdio::null())
                    .spawn()
            });
            if let Err(e) = spawned {
                tracing::warn!(
                    "cannot start the shared-memory cleanup ({e}); segments this process leaves in /dev/shm are removed by the next process with zenoh.shared_memory"
                );
            }
        });
    }
}

/// `runtime shm-cleanup --after PID`: wait until process `pid` has exited, then remove
/// the Zenoh shared-memory segments that no live process maps.
pub fn cleanup_after(pid: u32) {
    while process_holds_resources(pid) {
        std::thread::sleep(std::time::Duration::from_millis(50));
    }
    zenoh::shm::cleanup_orphaned_shm_segments();
    // A peer of the same run may exit a moment later and unmap what it mapped of this
    // process's pool: one more pass then costs a directory listing.
    std::thread::sleep(std::time::Duration::from_millis(500));
    zenoh::shm::cleanup_orphaned_shm_segments();
}

/// Whether process `pid` may still map shared memory or hold its locks. A zombie has
/// released them only once it is alone in its thread group: with `exit_group` the
/// leader thread turns `Z` while the process's other threads (Zenoh's and the nodes')
/// are still exiting, and they share its memory and file table until the last is gone.
fn process_holds_resources(pid: u32) -> bool {
    let Ok(stat) = std::fs::read_to_string(format!("/proc/{pid}/stat")) else {
        return false;
    };
    // `pid (comm) S …`: the state follows the last `)`.
    let zombie = stat
        .rsplit_once(')')
        .is_some_and(|(_, rest)| rest.trim_start().starts_with('Z'));
    if !zombie {
        return true;
    }
    std::fs::read_dir(format!("/proc/{pid}/task")).is_ok_and(|tasks| tasks.count() > 1)
}

/// The Zenoh ids of the peers this session has a shared-memory transport with, and of
/// those without (hex, as `Session::zid` prints them).
pub fn transports(session: &zenoh::Session) -> (Vec<String>, Vec<String>) {
    let (mut shm, mut net) = (Vec::new(), Vec::new());
    for t in session.info().transports().wait() {
        if t.is_shm() {
            shm.push(t.zid().to_string());
        } else {
            net.push(t.zid().to_string());
        }
    }
    (shm, net)
}

pub fn open(spec: &ZenohSpec) -> Result<zenoh::Session, String> {
    let c = config(spec)?;
    if spec.shared_memory {
        clean_shm_after_exit();
    }
    zenoh::open(c).wait().map_err(|e| {
        let hint = if spec.listen.is_empty() {
            "is a router or peer running there, and (TLS) does it accept this process's certificate, and this process its CA?".to_string()
        } else {
            "is another run already listening on that endpoint? change `zenoh.listen` or use --set zenoh.listen=[]".to_string()
        };
        let config = spec.config.as_ref().map(|f| format!(", config {}", f.display())).unwrap_or_default();
        format!("cannot open the Zenoh session (listen {:?}, connect {:?}{config}): {e}; {hint}", spec.listen, spec.connect)
    })
}

/// A link publisher: `Block` congestion control (a full link holds the sender back instead
/// of dropping, Zenoh's default) and express (no batching: latency over throughput).
pub fn publisher(
    session: &zenoh::Session,
    key: &str,
) -> Result<zenoh::pubsub::Publisher<'static>, String> {
    session
        .declare_publisher(key.to_string())
        .congestion_control(zenoh::qos::CongestionControl::Block)
        .express(true)
        .wait()
        .map_err(|e| format!("cannot publish on `{key}`: {e}"))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shared_memory_is_announced_only_when_asked_for() {
        let get = |spec: &ZenohSpec, key: &str| config(spec).unwrap().get_json(key).unwrap();
        let mut spec = ZenohSpec::default();
        assert_eq!(get(&spec, "transport/shared_memory/enabled"), "false");
        spec.shared_memory = true;
        assert_eq!(get(&spec, "transport/shared_memory/enabled"), "true");
        assert_eq!(
            get(
                &spec,
                "transport/shared_memory/transport_optimization/enabled"
            ),
            "false"
        );
    }

    #[test]
    fn a_pool_message_arrives_byte_identical_and_in_shared_memory() {
        let pool = ShmPool::new().unwrap();
        assert!(
            pool.message(SHM_THRESHOLD - 1, |_| ()).is_none(),
            "small: inline"
        );
        let session = open(&ZenohSpec {
            shared_memory: true,
            ..Default::default()
        })
        .unwrap();
        let sub = session.declare_subscriber("t-shm/x").wait().unwrap();
        let publisher = publisher(&session, "t-shm/x").unwrap();
        let body: Vec<u8> = (0..300_000u32).map(|i| (i % 251) as u8).collect();
        let len = schemas::envelope::data_len("PointCloud", body.len());
        let msg = pool
            .message(len, |buf| {
                schemas::envelope::write_data(buf, "PointCloud", 1, &body)
            })
            .unwrap();
        publisher.put(msg).wait().unwrap();
        let sample = sub.recv().unwrap();
        assert!(
            sample.payload().as_shm().is_some(),
            "delivered in shared memory"
        );
        let bytes = sample.payload().to_bytes();
        let schemas::envelope::Envelope::Data { payload, .. } =
            schemas::envelope::decode(&bytes).unwrap()
        else {
            panic!("not data")
        };
        assert_eq!(payload, &body[..]);
    }
}
