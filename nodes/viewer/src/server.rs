//! The HTTP side: tiny_http serves the page, `/state` and `/events` (Server-Sent Events).
//!
//! Threads: one serves requests, one publishes snapshots at most `max_fps` times a second,
//! and each `/events` client gets its own writer thread fed by a small mailbox. The node
//! only ever takes the state lock for a moment: it never waits for a browser.

use crate::state::ViewState;
use std::collections::VecDeque;
use std::io::Write;
use std::net::{IpAddr, SocketAddr};
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::{Arc, Condvar, Mutex, MutexGuard};
use std::thread::JoinHandle;
use std::time::{Duration, Instant};
use tiny_http::{Header, Method, Request, Response};

const PAGE: &str = include_str!("page.html");
/// Events queued per client; a slow client loses the oldest (each event is a whole
/// snapshot, so only the newest matters).
const MAILBOX: usize = 8;
/// Concurrent `/events` streams; each holds a thread.
const MAX_CLIENTS: usize = 32;
/// An idle stream gets a comment this often: keeps proxies quiet and finds dead clients.
const KEEPALIVE: Duration = Duration::from_secs(10);
/// How often the request thread looks at the stop flag.
const POLL: Duration = Duration::from_millis(100);

/// A client's queue: bounded, drops the oldest, and `close` lets the writer drain and stop.
pub struct Mailbox {
    queue: Mutex<(VecDeque<Arc<str>>, bool)>,
    ready: Condvar,
}

pub enum Pop {
    Event(Arc<str>),
    Idle,
    Closed,
}

impl Mailbox {
    fn new() -> Self {
        Mailbox {
            queue: Mutex::new((VecDeque::with_capacity(MAILBOX), false)),
            ready: Condvar::new(),
        }
    }

    /// Never blocks beyond the lock; returns false once the mailbox is closed.
    pub fn push(&self, event: Arc<str>) -> bool {
        let mut q = lock(&self.queue);
        if q.1 {
            return false;
        }
        if q.0.len() == MAILBOX {
            q.0.pop_front();
        }
        q.0.push_back(event);
        self.ready.notify_one();
        true
    }

    /// The next event; after `close`, the queued ones first, then `Closed`.
    pub fn pop(&self, timeout: Duration) -> Pop {
        let mut q = lock(&self.queue);
        let deadline = Instant::now() + timeout;
        loop {
            if let Some(e) = q.0.pop_front() {
                return Pop::Event(e);
            }
            if q.1 {
                return Pop::Closed;
            }
            let now = Instant::now();
            if now >= deadline {
                return Pop::Idle;
            }
            q = self
                .ready
                .wait_timeout(q, deadline - now)
                .unwrap_or_else(|e| e.into_inner())
                .0;
        }
    }

    pub fn close(&self) {
        lock(&self.queue).1 = true;
        self.ready.notify_all();
    }

    fn is_closed(&self) -> bool {
        lock(&self.queue).1
    }
}

/// A poisoned lock only means a panic elsewhere; the data (a snapshot) is still usable.
fn lock<T>(m: &Mutex<T>) -> MutexGuard<'_, T> {
    m.lock().unwrap_or_else(|e| e.into_inner())
}

fn sse(event: &str, data: &str) -> Arc<str> {
    format!("event: {event}\ndata: {data}\n\n").into()
}

struct Shared {
    state: Mutex<ViewState>,
    /// Signals the publisher: new data, or stop.
    wake: Condvar,
    clients: Mutex<Vec<Arc<Mailbox>>>,
    n_clients: AtomicUsize,
    stop: AtomicBool,
}

impl Shared {
    fn fan_out(&self, events: &[Arc<str>]) {
        let mut clients = lock(&self.clients);
        clients.retain(|c| events.iter().all(|e| c.push(e.clone())));
        self.n_clients.store(clients.len(), Ordering::Relaxed);
    }
}

pub struct Server {
    shared: Arc<Shared>,
    addr: SocketAddr,
    threads: Vec<JoinHandle<()>>,
}

impl Server {
    pub fn start(ip: IpAddr, port: u16, state: ViewState, max_fps: f64) -> Result<Server, String> {
        let wanted = SocketAddr::new(ip, port);
        let http = tiny_http::Server::http(wanted)
            .map_err(|e| runtime_sdk::listen::listen_error(wanted, e.as_ref(), "another viewer"))?;
        let addr = http.server_addr().to_ip().unwrap_or(wanted);
        let shared = Arc::new(Shared {
            state: Mutex::new(state),
            wake: Condvar::new(),
            clients: Mutex::new(Vec::new()),
            n_clients: AtomicUsize::new(0),
            stop: AtomicBool::new(false),
        });
        let s = shared.clone();
        let serve = std::thread::Builder::new()
            .name("viewer-http".into())
            .spawn(move || {
                while !s.stop.load(Ordering::Relaxed) {
                    match http.recv_timeout(POLL) {
                        Ok(Some(rq)) => handle(&s, rq),
                        Ok(None) => {}
                        Err(e) => {
                            // tiny_http's accept thread has stopped: nothing more will arrive.
                            runtime_sdk::tracing::info!(
                                "viewer: stopped accepting connections: {e}"
                            );
                            break;
                        }
                    }
                }
            });
        let s = shared.clone();
        let gap = Duration::from_secs_f64(1.0 / max_fps);
        let publish = std::thread::Builder::new()
            .name("viewer-publish".into())
            .spawn(move || publisher(&s, gap));
        let threads = [serve, publish]
            .into_iter()
            .collect::<Result<Vec<_>, _>>()
            .map_err(|e| e.to_string())?;
        Ok(Server {
            shared,
            addr,
            threads,
        })
    }

    pub fn addr(&self) -> SocketAddr {
        self.addr
    }

    /// Apply `f` to the view state and wake the publisher. Holds the lock only for `f`.
    pub fn update(&self, f: impl FnOnce(&mut ViewState)) {
        f(&mut lock(&self.shared.state));
        self.shared.wake.notify_one();
    }

    /// Marks the stream ended and sends the final picture and an `end` event at once,
    /// past the throttle, so no client misses the last frame.
    pub fn end(&self) {
        let json = {
            let mut st = lock(&self.shared.state);
            st.end();
            st.dirty = false;
            st.snapshot_json(self.shared.n_clients.load(Ordering::Relaxed))
        };
        self.shared
            .fan_out(&[sse("frame", &json), sse("end", &json)]);
    }

    /// Stops serving: joins the request and publisher threads (the listener closes with
    /// them) and lets every event stream drain and finish. Idempotent.
    pub fn shutdown(&mut self) {
        {
            // Under the state lock: the publisher checks the flag under it before waiting.
            let _st = lock(&self.shared.state);
            self.shared.stop.store(true, Ordering::Relaxed);
        }
        self.shared.wake.notify_all();
        for t in self.threads.drain(..) {
            let _ = t.join();
        }
        for c in lock(&self.shared.clients).drain(..) {
            c.close();
        }
    }
}

impl Drop for Server {
    fn drop(&mut self) {
        self.shutdown();
    }
}

/// Pushes the state to every client when it changed, at most once per `gap`.
fn publisher(s: &Shared, gap: Duration) {
    let mut last: Option<Instant> = None;
    let mut st = lock(&s.state);
    loop {
        if s.stop.load(Ordering::Relaxed) {
            return;
        }
        if !st.dirty {
            st = s.wake.wait(st).unwrap_or_else(|e| e.into_inner());
            continue;
        }
        if let Some(due) = last.map(|t| t + gap).filter(|due| *due > Instant::now()) {
            // Too soon: wait out the gap; frames arriving meanwhile just replace the state.
            st = s
                .wake
                .wait_timeout(st, due - Instant::now())
                .unwrap_or_else(|e| e.into_inner())
                .0;
            continue;
        }
        st.dirty = false;
        let json = st.snapshot_json(s.n_clients.load(Ordering::Relaxed));
        drop(st);
        s.fan_out(&[sse("frame", &json)]);
        last = Some(Instant::now());
        st = lock(&s.state);
    }
}

fn header(name: &str, value: &str) -> Header {
    Header::from_bytes(name.as_bytes(), value.as_bytes()).expect("static header")
}

fn handle(s: &Arc<Shared>, rq: Request) {
    if !matches!(rq.method(), Method::Get | Method::Head) {
        let _ = rq.respond(Response::from_string("only GET\n").with_status_code(405));
        return;
    }
    let path = rq.url().split(['?', '#']).next().unwrap_or("/").to_string();
    let no_store = header("Cache-Control", "no-store");
    let result = match path.as_str() {
        "/" | "/index.html" => rq.respond(
            Response::from_string(PAGE)
                .with_header(header("Content-Type", "text/html; charset=utf-8"))
                .with_header(no_store),
        ),
        "/state" => {
            let json = lock(&s.state).snapshot_json(s.n_clients.load(Ordering::Relaxed));
            rq.respond(
                Response::from_string(json)
                    .with_header(header("Content-Type", "application/json"))
                    .with_header(no_store),
            )
        }
        // HEAD must not open a stream that never ends.
        "/events" if *rq.method() == Method::Head => rq
            .respond(Response::empty(200).with_header(header("Content-Type", "text/event-stream"))),
        "/events" => {
            events(s, rq);
            Ok(())
        }
        "/favicon.ico" => rq.respond(Response::empty(204)),
        _ => rq.respond(
            Response::from_string("not found: try /, /state or /events\n").with_status_code(404),
        ),
    };
    if let Err(e) = result {
        runtime_sdk::tracing::info!("viewer: {path}: {e}");
    }
}

/// Starts an event stream: the current picture at once, then whatever the publisher sends.
fn events(s: &Arc<Shared>, rq: Request) {
    let mailbox = Arc::new(Mailbox::new());
    {
        // Under the state lock, so that an `end` cannot slip between snapshot and registration.
        let st = lock(&s.state);
        let mut clients = lock(&s.clients);
        clients.retain(|c| !c.is_closed());
        if clients.len() >= MAX_CLIENTS {
            drop((st, clients));
            let _ = rq.respond(Response::from_string("too many viewers\n").with_status_code(503));
            return;
        }
        let json = st.snapshot_json(clients.len() + 1);
        mailbox.push(sse("frame", &json));
        if st.ended() {
            mailbox.push(sse("end", &json));
        }
        clients.push(mailbox.clone());
        s.n_clients.store(clients.len(), Ordering::Relaxed);
    }
    // tiny_http's own responses buffer a chunked body until 8 KiB, which would hold events
    // back; the raw writer lets each event be flushed as it is written.
    let mut w = rq.into_writer();
    let orphan = mailbox.clone();
    let spawned = std::thread::Builder::new().name("viewer-sse".into()).spawn(move || {
        let head = "HTTP/1.1 200 OK\r\nContent-Type: text/event-stream\r\nCache-Control: no-cache\r\n\
                    Connection: close\r\nX-Accel-Buffering: no\r\n\r\nretry: 1000\n\n";
        let mut ok = w.write_all(head.as_bytes()).and_then(|_| w.flush()).is_ok();
        while ok {
            let chunk = match mailbox.pop(KEEPALIVE) {
                Pop::Event(e) => e,
                Pop::Idle => ": keepalive\n\n".into(),
                Pop::Closed => break,
            };
            ok = w.write_all(chunk.as_bytes()).and_then(|_| w.flush()).is_ok();
        }
        // A failed write means the browser went away: the next fan-out drops this client.
        mailbox.close();
    });
    if let Err(e) = spawned {
        runtime_sdk::tracing::info!("viewer: cannot start an event stream: {e}");
        orphan.close();
    }
}
