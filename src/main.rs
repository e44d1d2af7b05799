//! The `connctl` binary; see [`connctl::cli`].

use clap::Parser;

fn main() {
    tracing_subscriber::fmt()
        .with_env_filter(
            tracing_subscriber::EnvFilter::try_from_default_env()
                .unwrap_or_else(|_| "connctl=info,tower_http=warn".into()),
        )
        .with_writer(std::io::stderr)
        .init();
    let cli = connctl::cli::Cli::parse();
    match connctl::cli::run(cli) {
        Ok(code) => std::process::exit(code),
        Err(e) => {
            eprintln!("connctl: {e:#}");
            std::process::exit(1);
        }
    }
}
