//! The `connctl` binary; see [`connctl::cli`].

use clap::Parser;

fn main() {
    // glibc raises its mmap threshold to the size of each large block freed
    // (up to 32 MiB), after which multi-megabyte answers come from the
    // per-thread heaps and stay in RSS once freed. A fixed 1 MiB threshold
    // maps every large matrix and JSON buffer and unmaps it when dropped.
    #[cfg(all(target_os = "linux", target_env = "gnu"))]
    // SAFETY: mallopt only sets an allocator parameter; called before any thread starts.
    unsafe {
        libc::mallopt(libc::M_MMAP_THRESHOLD, 1 << 20);
    }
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
