//! `runtime`: graph file → validated plan → this host's part → running graph → report
//! ([`pipeline`]); the command line is in [`cli`], the other subcommands in their modules.

mod autobuild;
mod bench;
mod chart;
mod check;
mod cli;
mod compare;
mod dist;
use schemas::envelope;
mod exec;
mod graph;
mod logging;
mod observe;
mod pipeline;
mod placement;
mod plugin;
mod record;
mod ros2;
mod schema;
mod stats;
mod sweep;
mod tools;
mod transport;

use clap::Parser;
use cli::{Cli, Cmd};
use std::process::ExitCode;

// Link buffers are allocated on the sending node's thread and freed on the receiving one;
// glibc's arenas serialise such cross-thread frees on a lock, mimalloc does not.
#[global_allocator]
static ALLOC: mimalloc::MiMalloc = mimalloc::MiMalloc;

fn main() -> ExitCode {
    logging::init();
    let cli = Cli::parse();
    match dispatch(cli.command) {
        Ok(code) => code,
        Err(msg) => {
            eprintln!("{msg}");
            ExitCode::from(2)
        }
    }
}

fn dispatch(cmd: Cmd) -> Result<ExitCode, String> {
    match cmd {
        Cmd::Run { g, p, speed } => {
            let compare = observe::Compare::if_declared(g.graph.clone());
            pipeline::run(&g, Some(&p), speed, vec![], vec![Box::new(compare)])
        }
        Cmd::Record(args) => observe::record(args),
        Cmd::Compare(args) => observe::compare(args),
        Cmd::Sweep { g, speed } => sweep::run(&g, speed),
        Cmd::Check { g } => pipeline::check(&g),
        Cmd::Nodes { kind } => tools::list_nodes(kind.as_deref()),
        Cmd::Graph { g, dot } => {
            let plan = pipeline::plan(&g)?;
            print!(
                "{}",
                if dot {
                    tools::dot(&plan)
                } else {
                    tools::mermaid(&plan)
                }
            );
            Ok(ExitCode::SUCCESS)
        }
        Cmd::Echo {
            key,
            tap,
            count,
            full,
        } => tools::echo(&key, tap, count, full),
        Cmd::Hz { key, tap, duration } => tools::hz(&key, tap, duration),
        Cmd::Put {
            key,
            tap,
            schema,
            json,
            payload,
            raw,
            count,
            rate_hz,
            wait,
        } => {
            let what = tools::PutWhat::from_args(schema, json, payload, raw)?;
            tools::put(&key, tap, what, count, rate_hz, wait)
        }
        Cmd::Schema { out } => schema::command(out),
        Cmd::Dist { out } => dist::command(&out),
        Cmd::Router {
            listen,
            connect,
            zenoh_config,
        } => tools::router(listen, connect, zenoh_config),
        Cmd::Bench {
            messages,
            size,
            graph,
        } => bench::run(messages, &size, graph),
        Cmd::ShmCleanup { after } => {
            transport::cleanup_after(after);
            Ok(ExitCode::SUCCESS)
        }
        Cmd::BenchPeer {
            connect,
            count,
            warmup,
            shared_memory,
        } => bench::peer(&connect, count, warmup, shared_memory),
    }
}
