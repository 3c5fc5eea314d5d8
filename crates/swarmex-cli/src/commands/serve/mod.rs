//! `swarmex serve`: a local web viewer. An HTTP server on 127.0.0.1 (axum on tokio) whose page is
//! compiled into the binary; the page starts runs, steps them and draws what the API sends: the cells
//! that changed since the last frame, the robots, their targets and the counters.
//!
//! - `api`: the routes, each a thin function from a request to a `runs::Registry` call;
//! - `runs`: the registry of runs and uploads, the limits, reading the map a request names;
//! - `session`: one run and what its page has not been sent yet (steps, changed cells), and its GIF;
//! - `page.html`: the page, one file of HTML, CSS and JavaScript with no library.

mod api;
mod runs;
mod session;

use crate::input::bad;
use anyhow::Result;
use std::net::SocketAddr;
use std::sync::Arc;

#[derive(clap::Args)]
pub struct Args {
    /// The port to listen on, on 127.0.0.1 only (0: any free port, printed at start).
    #[arg(long, default_value_t = 8080)]
    port: u16,
    /// Open the page in the desktop's browser once the server listens.
    #[arg(long)]
    open: bool,
}

pub fn run(args: Args) -> Result<()> {
    let runtime = tokio::runtime::Builder::new_multi_thread()
        .enable_all()
        .build()?;
    runtime.block_on(async move {
        let addr = SocketAddr::from(([127, 0, 0, 1], args.port));
        let listener = tokio::net::TcpListener::bind(addr).await.map_err(|e| {
            bad(format!(
                "cannot listen on 127.0.0.1:{}: {e} (is another server using the port? give --port)",
                args.port
            ))
        })?;
        let url = format!("http://{}/", listener.local_addr()?);
        println!("swarmex serve: {url}");
        use std::io::Write;
        std::io::stdout().flush()?;
        if args.open {
            let _ = std::process::Command::new("xdg-open").arg(&url).spawn();
        }
        let state = Arc::new(runs::Registry::new(runs::Limits::default()));
        axum::serve(listener, api::router(state))
            .with_graceful_shutdown(async {
                let _ = tokio::signal::ctrl_c().await;
            })
            .await?;
        Ok(())
    })
}
